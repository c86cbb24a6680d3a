"""The branch analyses from Python — continuation of operating points, the traced stability
boundary, limit-cycle branches: the command line's numbers for the same request (its CSV rows
and its JSON files' keys after the stamp), closed forms of the negative-damping model (paper
Eqs. 1–2), and bad input as an exception naming the argument."""

from __future__ import annotations

import math

import numpy as np
import pytest

import squeal
from conftest import assert_same_bits, column, read_csv, read_json

#: Keys of a command line JSON file that are its provenance stamp, not the result.
STAMP = {"model", "software", "parameters", "grid"}

# negative_damping's defaults (models/src/negative_damping.rs)
I_THETA, C_THETA, K_ROD, R_E, N, A_P, MU_ND = 15.5, 850.0, 2.0e5, 12.0, 4.0, 20.0, 6.9e-4
R_EFF = 2.0 / 3.0 * (9.5**3 - 5.5**3) / (9.5**2 - 5.5**2)


def _body(path) -> dict:
    j = read_json(path)
    assert STAMP <= set(j), sorted(j)
    return {k: v for k, v in j.items() if k not in STAMP}


def test_continuation_same_as_cli(cli, tmp_path):
    out = tmp_path / "c"
    cli("continue", "--quiet", "--out", str(out), "--param", "P_net=100:3000",
        "--set", "mu_brk=0.4")  # fmt: skip
    br = squeal.Model("single_wheel", params={"mu_brk": 0.4}).continuation("P_net", 100, 3000)
    assert br.to_dict() == _body(out / "continuation.json")
    header, rows = read_csv(out / "continuation.csv")
    assert header[: 1 + len(br.unknowns)] == ["P_net", *br.unknowns]
    assert_same_bits(br.values, column(rows, header, "P_net"), "P_net")
    for j, u in enumerate(br.unknowns):
        assert_same_bits(br.x[:, j], column(rows, header, u), u)
    assert_same_bits(br.quantity_values, column(rows, header, br.quantity), br.quantity)
    for f in ("max_real", "freq_hz", "residual"):
        assert_same_bits(getattr(br, f), column(rows, header, f), f)
    assert br.stability.tolist() == [r[header.index("stability")] for r in rows]
    assert br.n_unstable_eigenvalues.tolist() == [
        int(r[header.index("n_unstable")]) for r in rows
    ]
    assert br.compressive.tolist() == [r[header.index("compressive")] == "1" for r in rows]
    # the README's example: one Hopf point, hard onset
    (h,) = br.hopf_points
    assert h.onset == "hard" and h.l1 > 0 and 140 < h.freq_hz < 250
    assert br.special_points == [h] and br.folds == []
    assert br.values[h.after] <= h.value <= br.values[h.after + 1]


def test_continuation_hopf_point_of_negative_damping_in_closed_form():
    # Eq. 1 with the linearized friction of Eq. 2: the damping C_theta - 2 N mu_nd A_p P r_eff
    # vanishes at P_h, where the pair crosses at omega^2 = K_theta / I_theta with
    # d Re(lambda)/dP = 2 N mu_nd A_p r_eff / (2 I_theta); the model is linear, so l1 = 0.
    br = squeal.Model("negative_damping").continuation()
    assert (br.param, br.start, br.stop) == ("P_net", 100.0, 3000.0)  # the declared sweep
    assert br.end_reason == "stop"
    (h,) = br.hopf_points
    p_h = C_THETA / (2 * N * MU_ND * A_P * R_EFF)
    omega = math.sqrt(R_E**2 * K_ROD / I_THETA)
    assert h.value == pytest.approx(p_h, rel=1e-10)
    assert h.omega == pytest.approx(omega, rel=1e-10)
    assert h.freq_hz == pytest.approx(omega / (2 * math.pi), rel=1e-10)
    assert h.re_lambda_slope == pytest.approx(2 * N * MU_ND * A_P * R_EFF / (2 * I_THETA), rel=1e-8)
    assert h.onset == "degenerate" and h.l1 == 0.0
    # stable below P_h, unstable above
    assert np.all(br.stable[br.values < p_h * 0.999] == 1.0)
    assert np.all(br.stable[br.values > p_h * 1.001] == 0.0)
    assert br.n_stable + br.n_unstable == br.n_points == len(br.values)


def test_boundary_same_as_cli(cli, tmp_path):
    out = tmp_path / "b"
    cli("boundary", "--quiet", "--out", str(out), "--x", "P_net=100:700",
        "--y", "mu_brk=0.1:0.7")  # fmt: skip
    b = squeal.Model("single_wheel").boundary(x=("P_net", 100, 700), y=("mu_brk", 0.1, 0.7))
    assert b.to_dict() == _body(out / "boundary.json")
    header, rows = read_csv(out / "boundary.csv")
    assert header == ["curve", "P_net", "mu_brk", "freq_hz", "omega", "l1", "onset"]
    assert_same_bits(b.curve, column(rows, header, "curve"), "curve")
    assert_same_bits(b.x_values, column(rows, header, "P_net"), "P_net")
    assert_same_bits(b.y_values, column(rows, header, "mu_brk"), "mu_brk")
    for f in ("freq_hz", "omega", "l1"):
        assert_same_bits(getattr(b, f), column(rows, header, f), f)
    assert b.onset.tolist() == [r[6] for r in rows]
    # what the command line's own test of this box finds: 2 crossings, 1 curve, a GH point
    assert len(b.edge_crossings) == 2 and len(b.curves) == 1
    assert [c.label for c in b.codim2_points] == ["GH"]
    assert {"soft", "hard"} <= set(b.onset.tolist())
    c = b.curves[0]
    assert len(c.x_values) == len(b.x_values) and c.end == "edge"


def test_boundary_of_negative_damping_is_the_closed_form_hyperbola():
    # Eq. 1: the boundary is 2 N mu_nd A_p P_net r_eff = C_theta, at omega^2 = K_theta/I_theta
    b = squeal.Model("negative_damping").boundary()  # the declared P_net × mu_nd box
    assert (b.x, b.y) == ("P_net", "mu_nd") and (b.x_unit, b.y_unit) == ("psi", "s/rad")
    assert len(b.curves) == 1 and len(b.x_values) > 10
    c = C_THETA / (2 * N * A_P * R_EFF)
    np.testing.assert_allclose(b.x_values * b.y_values, c, rtol=1e-9)
    np.testing.assert_allclose(b.omega, math.sqrt(R_E**2 * K_ROD / I_THETA), rtol=1e-9)
    for e in b.edge_crossings:
        assert e.x * e.y == pytest.approx(c, rel=1e-9)
    assert set(b.onset.tolist()) == {"degenerate"}


COULOMB_OFF = {"mu_s": 0.0, "mu_ph": 0.0, "mu_r": 0.0}


@pytest.fixture(scope="module")
def cycles_from_hopf():
    seen = []
    m = squeal.Model("single_wheel", params=COULOMB_OFF)
    c = m.cycles("mu_brk", 0.3, 0.4, progress=lambda what, done, total: seen.append(what))
    return c, seen


def test_cycles_same_as_cli(cli, tmp_path, cycles_from_hopf):
    out = tmp_path / "cy"
    cli("cycles", "--quiet", "--out", str(out), "--param", "mu_brk=0.3:0.4",
        *(a for k in COULOMB_OFF for a in ("--set", f"{k}=0")))  # fmt: skip
    c, _ = cycles_from_hopf
    ours, theirs = c.to_dict(), _body(out / "cycles.json")
    assert sorted(ours) == sorted(theirs)
    # The Hopf point, the operating points and the counts are the command line's to the bit.
    for k in ("hopf_point", "operating_points", "param", "range", "signal", "signal_unit",
              "start", "start_value", "segments", "param_unit", "n_points", "n_stable",
              "n_unstable", "stop", "notes"):  # fmt: skip
        assert ours[k] == theirs[k], k
    # The orbits agree to 1e-7 relative, not to the bit (measured 1e-10 for the amplitude,
    # 3e-9 for the largest multiplier): the shooting's Newton matrix has a condition number
    # near 1e10 (cycles.json's `condition`), which amplifies a last-bit difference between the
    # two builds of the same source (the extension, the command line; LLVM's powi, used by the
    # compiled models, has unspecified rounding) to that size.
    header, rows = read_csv(out / "cycles.csv")
    np.testing.assert_allclose(c.values, column(rows, header, "mu_brk"), rtol=1e-7)
    for f in ("period", "freq_hz", "amplitude", "max_multiplier", "signal_mean"):
        np.testing.assert_allclose(getattr(c, f), column(rows, header, f), rtol=1e-7, err_msg=f)
    assert_same_bits(c.stable, column(rows, header, "stable"), "stable")
    assert c.steps_per_period.tolist() == [int(r[header.index("steps_per_period")]) for r in rows]
    assert [(s["kind"], s["after"]) for s in ours["special_points"]] == [
        (s["kind"], s["after"]) for s in theirs["special_points"]
    ]


def test_cycles_start_at_the_hopf_point_and_fold(cycles_from_hopf):
    c, seen = cycles_from_hopf
    assert seen and set(seen) <= {"continuation", "cycles"} and seen[-1] == "cycles"
    h = c.hopf_point
    assert h is not None and h.onset == "hard" and h.l1 > 0
    assert c.start == "hopf" and c.start_value == h.value
    kinds = [s.kind for s in c.special_points]
    assert kinds == ["hopf", "fold"]
    # the limit amplitude -> 0 at the Hopf point: the cycle's frequency is the critical pair's
    assert c.special_points[0].amplitude == 0.0
    assert c.freq_hz[0] == pytest.approx(h.freq_hz, rel=1e-6)
    assert c.amplitude[0] < 1e-3 * c.amplitude.max()
    # hard onset: the small cycles are unstable, the large ones past the fold stable
    fold = c.special_points[1]
    assert c.stable[: fold.after].tolist().count(1.0) == 0
    assert c.stable[-1] == 1.0 and c.values[-1] == 0.4
    assert len(c.multipliers) == c.n_points == len(c.values)
    assert len(c.equilibrium_values) == 41


@pytest.mark.parametrize(
    "call, exc, needles",
    [
        (lambda m: m.continuation("P_nett", 100, 300), squeal.InputError, ["P_nett", "P_net"]),
        (lambda m: m.continuation("P_net", 100, 100), squeal.RequestError, ["param", "must differ"]),
        (lambda m: m.continuation("P_net", 100), squeal.RequestError, ["param", "stop"]),
        (lambda m: m.continuation("contact_mode", 0, 1), squeal.RequestError, ["contact_mode"]),
        (lambda m: m.continuation("P_net", 100, 300, max_points=0), squeal.RequestError,
         ["max_points"]),
        (lambda m: m.continuation("P_net", 100, 300, resolution=10**6), squeal.RequestError,
         ["resolution", "10000"]),
        (lambda m: m.continuation("P_net", 100, 300, max_points=10**30), squeal.RequestError,
         ["max_points"]),
        (lambda m: m.continuation("P_net", 100, 300, max_points=2.5), squeal.RequestError,
         ["max_points"]),
        (lambda m: m.continuation("P_net", 100, 300, output="F_rodd"), squeal.InputError,
         ["output", "F_rodd", "F_rod"]),
        (lambda m: m.boundary(x=("P_net", 100, 700), y=("P_net", 0.1, 0.7)), squeal.RequestError,
         ["x", "y", "same parameter"]),
        (lambda m: m.boundary(x=("P_net", 100), y=("mu_brk", 0.1, 0.7)), squeal.RequestError,
         ["x", "(name, start, stop)"]),
        (lambda m: m.boundary(edge_resolution=0), squeal.RequestError, ["edge_resolution"]),
        (lambda m: m.cycles("mu_brk", 0.3, 0.4, start_from="orbit"), squeal.RequestError,
         ["start_from", "orbit"]),
        (lambda m: m.cycles("mu_brk", 0.3, 0.4, segments=0), squeal.RequestError, ["segments"]),
        (lambda m: m.cycles("mu_brk", 0.3, 0.4, max_points=10**5), squeal.RequestError,
         ["max_points"]),
        (lambda m: m.cycles("mu_brk", 0.3, 0.4, start_from="simulation"), squeal.RequestError,
         ["at", "t_end", "dt"]),
        (lambda m: m.cycles("mu_brk", 0.3, 0.4, at=0.35), squeal.RequestError,
         ["at", "start_from"]),
        (lambda m: m.cycles("mu_brk", 0.3, 0.4, amplitude=-1.0), squeal.RequestError,
         ["amplitude"]),
        (lambda m: m.cycles("mu_brk", 0.1, 0.3), squeal.AnalysisError, ["no Hopf point"]),
    ],
)
def test_bad_input_names_the_argument(call, exc, needles):
    with pytest.raises(exc) as e:
        call(squeal.Model("single_wheel"))
    msg = str(e.value)
    assert "\n" not in msg
    for n in needles:
        assert n in msg, f"{n!r} in {msg!r}"


def test_cycles_hopf_index_out_of_range_lists_the_points():
    m = squeal.Model("single_wheel", params=COULOMB_OFF)
    with pytest.raises(squeal.RequestError, match=r"hopf `3`: the range has 1 Hopf point"):
        m.cycles("mu_brk", 0.3, 0.4, hopf=3)


def test_cancel_from_progress():
    m = squeal.Model("negative_damping")
    with pytest.raises(squeal.CancelledError, match="continuation"):
        m.continuation(resolution=10000, max_points=100000, progress=lambda *a: False)


def test_to_pandas_has_the_csv_columns(cli, tmp_path, cycles_from_hopf):
    pd = pytest.importorskip("pandas")
    m = squeal.Model("negative_damping")
    cli("continue", "--quiet", "--model", "negative_damping", "--out", str(tmp_path / "c"))
    cli("boundary", "--quiet", "--model", "negative_damping", "--out", str(tmp_path / "b"))
    for result, csv in [
        (m.continuation(), tmp_path / "c" / "continuation.csv"),
        (m.boundary(), tmp_path / "b" / "boundary.csv"),
    ]:
        df = result.to_pandas()
        header, rows = read_csv(csv)
        assert isinstance(df, pd.DataFrame) and list(df.columns) == header and len(df) == len(rows)
    c, _ = cycles_from_hopf
    df = c.to_pandas()
    assert list(df.columns) == [
        "mu_brk", "period", "freq_hz", "amplitude", "max_multiplier", "stable", "signal_mean",
        "steps_per_period", "rim_separation",
    ]  # fmt: skip
    assert len(df) == c.n_points
