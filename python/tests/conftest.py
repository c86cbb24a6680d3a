"""Fixtures of the squeal package's tests.

``cli`` runs the squeal command line: the binary named by the environment variable
``SQUEAL_CLI`` (the workspace test tests/python_package.rs passes the one it built), else
``cargo run --release`` in the repository (for running pytest by hand).
"""

from __future__ import annotations

import csv
import json
import os
import subprocess
from pathlib import Path
from typing import Callable

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]


def _cli_command() -> list[str]:
    exe = os.environ.get("SQUEAL_CLI")
    if exe:
        return [exe]
    return ["cargo", "run", "--quiet", "--release", "--manifest-path", str(REPO / "Cargo.toml"), "--"]


@pytest.fixture(scope="session")
def cli() -> Callable[..., str]:
    """``cli(*args)``: run the command line, return its stdout; fail with its stderr."""
    base = _cli_command()

    def run(*args: str) -> str:
        p = subprocess.run([*base, *args], capture_output=True, text=True)
        if p.returncode != 0:
            pytest.fail(f"squeal {' '.join(args)} exited {p.returncode}:\n{p.stderr}")
        return p.stdout

    return run


def read_csv(path: Path) -> tuple[list[str], list[list[str]]]:
    """Header and rows of a CSV file the command line wrote (``#`` lines are provenance)."""
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    return rows[0], rows[1:]


def column(rows: list[list[str]], header: list[str], name: str) -> np.ndarray:
    """Column ``name`` as float64 (an empty cell is NaN, as the command line writes it)."""
    j = header.index(name)
    return np.array([float(r[j]) if r[j] != "" else np.nan for r in rows], dtype=np.float64)


def read_json(path: Path) -> dict:
    with open(path) as f:
        return json.load(f)


def assert_same_bits(a: np.ndarray, b: np.ndarray, what: str) -> None:
    """``a`` and ``b`` hold the same numbers exactly (NaN where the other has NaN). The command
    line's files print the shortest decimal that reads back as the same double, so equality
    after parsing is equality of the doubles (a zero's sign is not written)."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    assert a.shape == b.shape, f"{what}: shapes {a.shape} and {b.shape}"
    same = (a == b) | (np.isnan(a) & np.isnan(b))
    if not same.all():
        k = int(np.argmin(same.ravel()))
        pytest.fail(
            f"{what}: {int((~same).sum())} of {a.size} values differ, first at flat index {k}: "
            f"{a.ravel()[k]!r} vs {b.ravel()[k]!r}"
        )
