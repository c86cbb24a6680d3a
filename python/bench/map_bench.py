"""Speed of a 100 × 100 stability map from Python against the same map computed in Rust alone.

Both run in this one process on the same compiled code and the same rayon pool: the Rust
baseline is ``squeal._squeal._bench_map`` (the analysis crate's ``map_counting`` called from
Rust, timed in Rust: no Python objects, no progress polling, no result conversion); the
Python figure is ``squeal.Model.map`` as a user calls it, timed around the call (argument
checks, the GIL released, the waiting thread's polling, the NumPy conversion of the result).
The two are interleaved, ``--repeat`` times each after one warm-up, in alternating order (Rust
first, then Python first) so that a drift of the machine's load hits both alike; the ratio of
the medians and of the minima (the least disturbed runs) is printed. The fixed cost of one call
(argument checks, the worker thread, the result's conversion) is printed too: a 2 × 2 map.

Run (a release build of the package, as a user installs it)::

    pip install ./python
    python python/bench/map_bench.py            # --repeat 10 --threads 2

The map is the single-wheel model's P_net 100…3000 psi × mu_brk 0.1…0.7, counted as the
command line counts (``count="reduced"``), as in the Rust benchmark ``benches/map.rs``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import numpy as np

import squeal
from squeal import _squeal

X = ("P_net", 100.0, 3000.0, 100)
Y = ("mu_brk", 0.1, 0.7, 100)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=10)
    ap.add_argument("--threads", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--count", default="reduced", choices=["reduced", "primary", "full"])
    a = ap.parse_args()

    m = squeal.Model("single_wheel")
    first = m.map(x=X, y=Y, count=a.count, threads=a.threads)  # warm-up
    _squeal._bench_map(m._study, X, Y, a.count, a.threads, 1)
    rust: list[float] = []
    python: list[float] = []

    def from_python(x=X, y=Y) -> float:
        t0 = time.perf_counter()
        r = m.map(x=x, y=y, count=a.count, threads=a.threads)
        dt = time.perf_counter() - t0
        if x is X:
            assert np.array_equal(r.max_real, first.max_real, equal_nan=True)
        return dt

    for k in range(a.repeat):
        if k % 2 == 0:
            rust += _squeal._bench_map(m._study, X, Y, a.count, a.threads, 1)
            python.append(from_python())
        else:
            python.append(from_python())
            rust += _squeal._bench_map(m._study, X, Y, a.count, a.threads, 1)
    small = ("P_net", 100.0, 3000.0, 2), ("mu_brk", 0.1, 0.7, 2)
    fixed = min(from_python(*small) for _ in range(50))
    fixed_rust = min(_squeal._bench_map(m._study, *small, a.count, a.threads, 50))

    med_r, med_p = statistics.median(rust), statistics.median(python)
    print(f"100 x 100 map of single_wheel, count={a.count}, {a.threads} threads, {a.repeat} runs each")
    print(f"  Rust   (analysis crate alone): median {med_r:.4f} s, min {min(rust):.4f} s")
    print(f"  Python (squeal.Model.map):     median {med_p:.4f} s, min {min(python):.4f} s")
    print(f"  Python / Rust: {med_p / med_r:.4f} (medians), {min(python) / min(rust):.4f} (minima)")
    print(f"  one call of a 2 x 2 map: Python {fixed * 1e3:.3f} ms, Rust {fixed_rust * 1e3:.3f} ms")


if __name__ == "__main__":
    main()
