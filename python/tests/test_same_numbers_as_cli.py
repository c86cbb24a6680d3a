"""The package computes the command line's numbers to the last bit: the same analyses, read
back from the command line's JSON and CSV output (shortest round-trip decimals)."""

from __future__ import annotations

import json

import numpy as np
import pytest

import squeal
from conftest import REPO, assert_same_bits, column, read_csv, read_json


def test_operating_points_and_eigenvalues(cli):
    for model, sets in [
        ("single_wheel", {"P_net": 300.0, "mu_brk": 0.5}),
        ("wheel_pair", {}),
        ("negative_damping", {}),
    ]:
        args = [a for k, v in sets.items() for a in ("--set", f"{k}={v!r}")]
        j = json.loads(cli("point", "--json", "--model", model, *args))
        ours = squeal.Model(model, params=sets).operating_points()
        theirs = j["operating_points"]
        assert len(ours) == len(theirs), model
        for p, q in zip(ours, theirs):
            # the command line's JSON objects are keyed by name (in name order)
            names = sorted(p.state)
            assert names == sorted(q["state"]), model
            assert_same_bits(
                [p.state[n] for n in names], [q["state"][n] for n in names], f"{model} state"
            )
            assert p.primary == q["primary"] and p.stable == q["stable"], model
            assert_same_bits(p.residual, q["residual"], f"{model} residual")
            assert_same_bits(p.max_real, q["max_real"], f"{model} max_real")
            for k in ("re", "im", "freq_hz", "damping_ratio"):
                e = [np.nan if x[k] is None else x[k] for x in q["eigenvalues"]]
                assert_same_bits(getattr(p.eigenvalues, k), e, f"{model} eigenvalues.{k}")
            names = sorted(p.outputs)
            assert names == sorted(q["outputs"]), model
            assert_same_bits(
                [p.outputs[n] for n in names], [q["outputs"][n] for n in names], f"{model} outputs"
            )


def test_map(cli, tmp_path):
    out = tmp_path / "map"
    cli(
        "map", "--quiet", "--out", str(out), "--set", "K3=9e5",
        "--x", "P_net=100:3000:12", "--y", "mu_brk=0.1:0.7:9",
    )  # fmt: skip
    m = squeal.Model("single_wheel", params={"K3": 9e5}).map(
        x=("P_net", 100, 3000, 12), y=("mu_brk", 0.1, 0.7, 9)
    )
    header, rows = read_csv(out / "map.csv")
    assert header[:2] == ["P_net", "mu_brk"]
    df_x, df_y = column(rows, header, "P_net"), column(rows, header, "mu_brk")
    gx, gy = np.meshgrid(m.x_values, m.y_values)
    assert_same_bits(gx.ravel(), df_x, "P_net")
    assert_same_bits(gy.ravel(), df_y, "mu_brk")
    for f in ("n_operating_points", "max_real", "freq_hz", "damping_ratio", "max_residual"):
        assert_same_bits(getattr(m, f).ravel(), column(rows, header, f), f)
    unstable = [r[header.index("unstable")] == "1" for r in rows]
    assert m.unstable.ravel().tolist() == unstable
    j = read_json(out / "map.json")
    assert (m.n_points, m.n_with_operating_point, m.n_unstable) == (
        j["n_points"],
        j["n_with_operating_point"],
        j["n_unstable"],
    )
    assert m.n_unstable > 0, "the grid crosses the paper's stability boundary"
    assert m.n_unstable < m.n_points


def test_map_of_the_wheel_pair_with_families(cli, tmp_path):
    out = tmp_path / "map"
    cli("map", "--quiet", "--model", "wheel_pair", "--out", str(out),
        "--x", "P_net=100:3000:5", "--y", "mu_brk=0.1:0.7:4")  # fmt: skip
    m = squeal.Model("wheel_pair").map(x=("P_net", 100, 3000, 5), y=("mu_brk", 0.1, 0.7, 4))
    header, rows = read_csv(out / "map.csv")
    assert_same_bits(m.max_real.ravel(), column(rows, header, "max_real"), "max_real")
    family = [r[header.index("family")] or None for r in rows]
    assert m.family.ravel().tolist() == family


def test_sweep(cli, tmp_path):
    out = tmp_path / "sweep"
    cli("sweep", "--quiet", "--out", str(out), "--param", "mu_brk=0.1:0.7:13")
    s = squeal.Model("single_wheel").sweep(("mu_brk", 0.1, 0.7, 13))
    header, rows = read_csv(out / "sweep.csv")
    assert_same_bits(s.values, column(rows, header, "mu_brk"), "mu_brk")
    for f in ("n_operating_points", "max_real", "freq_hz", "damping_ratio", "max_residual"):
        assert_same_bits(getattr(s, f), column(rows, header, f), f)
    header, rows = read_csv(out / "eigenvalues.csv")
    ours = [
        (v, j, *e)
        for v, ops in zip(s.values, s.operating_points)
        for j, op in enumerate(ops)
        for e in zip(op.eigenvalues.re, op.eigenvalues.im)
    ]
    assert len(ours) == len(rows)
    for k, name in [(0, "mu_brk"), (2, "re"), (3, "im")]:
        assert_same_bits([o[k] for o in ours], column(rows, header, name), f"eigenvalues {name}")


def test_simulate(cli, tmp_path):
    out = tmp_path / "sim"
    sets = {"P_net": 100.0, "mu_brk": 0.7}
    cli("simulate", "--quiet", "--out", str(out), "--t-end", "0.03", "--dt", "1e-5",
        "--set", "P_net=100", "--set", "mu_brk=0.7")  # fmt: skip
    sim = squeal.Model("single_wheel", params=sets).simulate(t_end=0.03, dt=1e-5)
    header, rows = read_csv(out / "time_history.csv")
    assert header == ["t", *sim.columns]
    assert_same_bits(sim.t, column(rows, header, "t"), "t")
    for c in sim.columns:
        assert_same_bits(sim[c], column(rows, header, c), c)
    j = read_json(out / "simulate.json")
    s = sim.summary
    assert_same_bits(s.growth_rate, j["growth_rate"], "growth_rate")
    assert_same_bits(s.dominant_freq_hz, j["dominant_freq_hz"], "dominant_freq_hz")
    assert_same_bits(s.signal_amplitude, j["rod_load_amplitude"], "rod_load_amplitude")
    # spectrum.csv holds the bins up to twice the highest natural frequency
    header, rows = read_csv(out / "spectrum.csv")
    n = len(rows)
    assert 0 < n < len(sim.spectrum.freq_hz)
    assert_same_bits(sim.spectrum.freq_hz[:n], column(rows, header, "freq_hz"), "spectrum freq_hz")
    assert_same_bits(
        sim.spectrum.amplitude[:n], column(rows, header, "amplitude"), "spectrum amplitude"
    )


def test_sensitivities(cli, tmp_path):
    for flags, modes in [((), None), (("--modes", "3"), 3)]:
        out = tmp_path / f"sensitivity{len(flags)}"
        cli("sensitivity", "--quiet", "--out", str(out), *flags)
        s = squeal.Model("single_wheel").sensitivities(modes=modes)
        j = read_json(out / "sensitivity.json")
        assert len(s.modes) == len(j["modes"]) == (modes or len(s.modes))
        point = j["operating_point"]
        names = sorted(s.point.state)
        assert names == sorted(point["state"])
        assert_same_bits(
            [s.point.state[n] for n in names], [point["state"][n] for n in names], "state"
        )
        for k, (ours, theirs) in enumerate(zip(s.modes, j["modes"])):
            e = theirs["eigen"]
            assert_same_bits(
                [ours.re, ours.im, ours.freq_hz, ours.damping_ratio],
                [e[f] for f in ("re", "im", "freq_hz", "damping_ratio")],
                f"mode {k} eigenvalue",
            )
            assert ours.unstable == theirs["unstable"]
            assert_same_bits(ours.condition, theirs["condition"], f"mode {k} condition")
            assert ours.not_differentiated == theirs["not_differentiated"]
            levers = theirs["levers"]
            assert ours.names == [x["name"] for x in levers] and len(ours) == len(levers)
            assert ours.units == [x["unit"] for x in levers]
            for f in ("value", "d_re", "d_freq_hz", "p_d_re", "p_d_freq_hz"):
                assert_same_bits(getattr(ours, f), [x[f] for x in levers], f"mode {k} {f}")
            # ranked by |p·dRe λ/dp|, largest first
            assert np.all(np.diff(np.abs(ours.p_d_re)) <= 0)
        shift = j["operating_point_shift"]
        assert s.unknowns == [(u["name"], u["unit"]) for u in shift["unknowns"]]
        assert s.params == [p["name"] for p in shift["parameters"]]
        assert_same_bits(s.shift, [p["d"] for p in shift["parameters"]], "shift")
        assert s.not_differentiable == j["not_differentiable"]
        assert s.method == j["method"]
        # sensitivity.csv: the first mode's levers in rank order
        header, rows = read_csv(out / "sensitivity.csv")
        first = [r for r in rows if r[header.index("mode")] == "1"]
        assert [r[header.index("parameter")] for r in first] == s.modes[0].names
        assert_same_bits(s.modes[0].p_d_re, column(first, header, "p_d_re"), "csv p_d_re")
    with pytest.raises(squeal.RequestError, match="modes"):
        squeal.Model("single_wheel").sensitivities(modes=0)


def test_montecarlo(cli, tmp_path):
    scatter = REPO / "models" / "params" / "single_wheel_scatter.toml"
    out = tmp_path / "mc"
    cli("montecarlo", "--quiet", "--scatter", str(scatter), "--samples", "48",
        "--seed", "7", "--sampler", "sobol", "--out", str(out))
    mc = squeal.Model("single_wheel").montecarlo(scatter, samples=48, seed=7, sampler="sobol")
    j = read_json(out / "montecarlo.json")
    assert mc.counts == j["counts"] and mc.counts["samples"] == 48
    p = j["propensity"]
    assert (mc.propensity is None) == (p is None)
    if p is not None:
        assert (mc.propensity.successes, mc.propensity.trials) == (p["successes"], p["trials"])
        assert_same_bits(
            [mc.propensity.value, mc.propensity.low, mc.propensity.high],
            [p["value"], p["low"], p["high"]],
            "propensity",
        )
    assert mc.keys == [q["key"] for q in j["scattered"]]
    assert mc.sampler == j["sampler"] == "sobol" and mc.seed == j["seed"] == 7
    assert {f: list(c) for f, c in mc.histogram.items()} == dict(
        (f, c) for f, c in j["histogram"]["families"]
    )
    assert_same_bits(mc.edges_hz, j["histogram"]["edges_hz"], "histogram edges")
    header, rows = read_csv(out / "samples.csv")
    assert header[0] == "index" and header[1 : 1 + len(mc.keys)] == mc.keys
    assert [int(r[0]) for r in rows] == list(mc.index)
    assert [r[header.index("outcome")] for r in rows] == mc.outcome
    for k, key in enumerate(mc.keys):
        assert_same_bits(mc.values[:, k], column(rows, header, key), f"sampled {key}")
    assert_same_bits(mc.max_real, column(rows, header, "max_real"), "max_real")
    assert_same_bits(
        mc.dominant_freq_hz, column(rows, header, "dominant_freq_hz"), "dominant_freq_hz"
    )
    # the same request again, on one thread: the same samples, bit for bit
    again = squeal.Model("single_wheel").montecarlo(
        scatter, samples=48, seed=7, sampler="sobol", threads=1
    )
    assert_same_bits(again.values, mc.values, "values on one thread")
    assert again.outcome == mc.outcome
    with pytest.raises(squeal.RequestError, match="sampler"):
        squeal.Model("single_wheel").montecarlo(scatter, samples=4, sampler="halton")
