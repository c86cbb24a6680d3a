"""The worked example of docs/python.md (the paper's Fig. 4) runs and shows what the paper
shows."""

from __future__ import annotations

import re

import numpy as np
import pytest

from conftest import REPO


def _example(title: str) -> str:
    text = (REPO / "docs" / "python.md").read_text()
    section = text.split(f"## {title}", 1)[1]
    m = re.search(r"```python\n(.*?)```", section, re.S)
    assert m, f"docs/python.md: no python block under `## {title}`"
    return m.group(1)


def test_fig4_example(tmp_path, monkeypatch):
    mpl = pytest.importorskip("matplotlib")
    mpl.use("Agg")
    monkeypatch.chdir(tmp_path)
    scope: dict = {}
    exec(compile(_example("Example: the paper's Fig. 4"), "docs/python.md", "exec"), scope)
    assert (tmp_path / "fig4.png").stat().st_size > 10_000
    fig4 = scope["fig4"]
    assert fig4.max_real.shape == (49, 59)
    # Fig. 4: stability is reduced by increasing friction and decreasing pressure
    unstable = fig4.unstable
    assert unstable[-1, 0] and not unstable[0, -1]
    share = unstable.mean(axis=1)  # unstable share per mu_brk row
    assert share[-1] > share[0]
    assert np.all(scope["growth"] >= 0)


def test_branch_examples():
    # the first example of each branch section runs and finds what its comments say
    scope: dict = {}
    exec(compile(_example("Continuation of operating points"), "docs/python.md", "exec"), scope)
    h = scope["h"]
    assert h.onset == "hard" and 140 < h.freq_hz < 250
    exec(compile(_example("Stability boundary"), "docs/python.md", "exec"), scope)
    assert [c.label for c in scope["b"].codim2_points] == ["GH"]
    exec(compile(_example("Limit cycles"), "docs/python.md", "exec"), scope)
    cyc = scope["cyc"]
    assert cyc.hopf_point.l1 > 0
    assert [s.kind for s in cyc.special_points] == ["hopf", "fold"]
