"""The package's API: models, parameters, analyses, results as NumPy arrays, errors, progress,
interruption and the GIL."""

from __future__ import annotations

import _thread
import signal
import threading
import time

import numpy as np
import pytest

import squeal


def test_models_lists_the_registry():
    names = [m.name for m in squeal.models()]
    assert names[:1] == ["single_wheel"] or "single_wheel" in names
    assert {"single_wheel", "negative_damping", "wheel_pair"} <= set(names)
    assert all(m.doc for m in squeal.models())
    assert squeal.DEFAULT_MODEL in names


def test_params_have_names_units_docs_and_values():
    m = squeal.Model("single_wheel", params={"P_net": 450})
    p = m.params["P_net"]
    assert (p.name, p.unit, p.value) == ("P_net", "psi", 450.0)
    assert p.doc and p.constraint in ("finite", "positive", "nonnegative")
    assert p.default != 450.0
    assert m.params["mu_brk"].value == m.params["mu_brk"].default
    assert m.with_params(mu_brk=0.6).params["mu_brk"].value == 0.6
    assert m.params["P_net"].value == 450.0, "with_params leaves the model unchanged"
    with pytest.raises(TypeError):
        m.params["P_net"] = 1  # read-only


def test_params_file_then_overrides(tmp_path):
    f = tmp_path / "p.toml"
    f.write_text("P_net = 1234.0\nmu_brk = 0.33\n")
    m = squeal.Model("single_wheel", params={"mu_brk": 0.4}, params_file=f)
    assert m.params["P_net"].value == 1234.0
    assert m.params["mu_brk"].value == 0.4


def test_operating_points_eigenvalues_modes():
    m = squeal.Model("single_wheel", params={"P_net": 100, "mu_brk": 0.7})
    ops = m.operating_points()
    assert ops[0].primary and not any(p.primary for p in ops[1:])
    e = m.eigenvalues()
    assert isinstance(e.re, np.ndarray) and e.re.dtype == np.float64
    assert np.all(e.im >= 0)
    assert e.re[0] == e.re.max(), "least stable first"
    assert not ops[0].stable and e.re[0] > 0, "mu_brk = 0.7 at 100 psi squeals (Fig. 4)"
    assert np.asarray(e).dtype == np.complex128
    sets = m.modes()
    mode = sets[0].modes[0]
    assert mode.re == e.re[0]
    assert mode.shape.shape == (len(sets[0].dofs),)
    assert mode.dominant_dofs and set(mode.dominant_dofs) <= {n for n, _ in sets[0].dofs}


def test_map_returns_grids_shaped_y_by_x():
    m = squeal.Model("single_wheel")
    r = m.map(x=("P_net", 100, 3000, 6), y=("mu_brk", 0.1, 0.7, 4))
    assert r.max_real.shape == (4, 6) and r.max_real.dtype == np.float64
    assert r.unstable.dtype == bool
    assert (r.x, r.y, r.x_unit) == ("P_net", "mu_brk", "psi")
    np.testing.assert_array_equal(r.x_values, np.linspace(100, 3000, 6))
    # the map's Newton starts from its neighbour (continuation): the same root to round-off
    one = m.with_params(P_net=r.x_values[1], mu_brk=r.y_values[3]).eigenvalues()
    assert r.max_real[3, 1] == pytest.approx(one.re[0], rel=1e-9), "a[iy, ix] is (x[ix], y[iy])"
    assert r.n_unstable == int(r.unstable.sum())
    axes = m.default_map_axes()
    assert [a.name for a in axes] == ["P_net", "mu_brk"]


def test_map_default_axes_are_the_models_own():
    m = squeal.Model("negative_damping")
    x, y = m.default_map_axes()
    small = m.map(x=(x.name, x.values[0], x.values[-1], 3), y=(y.name, y.values[0], y.values[-1], 2))
    assert small.x == x.name and small.y == y.name
    assert small.max_real.shape == (2, 3)


def test_sweep_and_values_axis():
    s = squeal.Model("single_wheel").sweep(("mu_brk", [0.2, 0.4, 0.7]))
    np.testing.assert_array_equal(s.values, [0.2, 0.4, 0.7])
    assert s.max_real.shape == (3,)
    assert len(s.operating_points) == 3 and all(s.operating_points)
    assert s.operating_points[2][0].eigenvalues.re[0] == s.max_real[2]


def test_simulate_returns_time_and_outputs():
    m = squeal.Model("single_wheel", params={"P_net": 100, "mu_brk": 0.7})
    sim = m.simulate(t_end=0.02, dt=1e-5, outputs=["F_rod", "F_n"])
    assert sim.columns == ["F_rod", "F_n"]
    assert sim.values.shape == (len(sim.t), 2)
    assert sim.t[0] == 0.0 and abs(sim.t[-1] - 0.02) < 1e-12
    assert np.all(np.diff(sim.t) > 0)
    assert sim["F_rod"].shape == sim.t.shape
    assert sim.summary.linearly_unstable is True
    assert sim.spectrum.signal == "F_rod" and sim.spectrum.freq_hz.shape == sim.spectrum.amplitude.shape
    with pytest.raises(KeyError, match="not a column"):
        sim["nope"]
    assert m.simulate(t_end=0.002, dt=1e-5).columns == m.default_columns


def test_contact_laws_are_reported():
    # the paper's full-contact law (default): the rim separates, the stack never opens
    full = squeal.Model("single_wheel").simulate(t_end=0.1, dt=1e-5, mode_amplitude=1e-2)
    assert full.summary.compression_only is False
    assert full.summary.rim_separation is not None and full.summary.full_separation is None
    # compression only (contact_mode = 1, "partial" on the command line): the stack opens
    # completely ≈ 0.092 s into the default limit cycle (docs/contact.md)
    m = squeal.Model("single_wheel", params={"contact_mode": 1})
    s = m.simulate(t_end=0.1, dt=1e-5, mode_amplitude=1e-2, outputs=["contact_fraction"]).summary
    assert s.compression_only is True
    assert 0.0 < s.rim_separation < s.full_separation < 0.1
    # the default operating point is in full contact under either law
    p = m.operating_points()[0]
    assert p.compression_only is True and p.partial_contact is False and p.compressive
    assert p.stable is False and p.stability_undetermined is None
    q = squeal.Model("single_wheel").operating_points()[0]
    assert q.compression_only is False and q.partial_contact is False


def test_named_values_are_taken_by_name():
    # as `--set contact_mode=partial` on the command line
    by_name = squeal.Model("single_wheel", params={"contact_mode": "partial"})
    assert by_name.params["contact_mode"].value == 1.0
    assert squeal.Model().with_params(contact_mode="partial").params["contact_mode"].value == 1.0
    assert squeal.Model(params={"P_net": "1500"}).params["P_net"].value == 1500.0


def test_ensemble():
    e = squeal.Model("single_wheel", params={"P_net": 100}).ensemble(
        ("mu_brk", [0.3, 0.7]), t_end=0.01, dt=1e-5, threads=2
    )
    assert [m.value for m in e.members] == [0.3, 0.7]
    assert all(m.error is None and m.summary is not None for m in e.members)


@pytest.mark.parametrize(
    "call, exc, message",
    [
        (lambda: squeal.Model("single_whel"), squeal.InputError, r"model `single_whel`: no such model.*did you mean `single_wheel`"),
        (lambda: squeal.Model("single_wheel", params={"P_nett": 1}), squeal.InputError, r"P_nett"),
        (lambda: squeal.Model("single_wheel", params_file="/nonexistent/p.toml"), squeal.InputError, r"/nonexistent/p.toml"),
        (lambda: squeal.Model().map(x=("P_net", 100, 3000, 0), y=("mu_brk", 0.1, 0.7, 3)), squeal.RequestError, r"count"),
        (lambda: squeal.Model().map(x=("P_net", 100, 3000, 10**9), y=("mu_brk", 0.1, 0.7, 3)), squeal.RequestError, r"too many"),
        (lambda: squeal.Model().map(x=("nope", 1, 2, 3), y=("mu_brk", 0.1, 0.7, 3)), squeal.SquealError, r"nope"),
        (lambda: squeal.Model().map(x="P_net", y=("mu_brk", 0.1, 0.7, 3)), squeal.RequestError, r"expected \(name, start, stop, count\)"),
        (lambda: squeal.Model().simulate(t_end=0.1, dt=-1e-5), squeal.RequestError, r"\bdt\b"),
        (lambda: squeal.Model().simulate(t_end=0.1, dt=1e-5, method="euler"), squeal.RequestError, r"euler"),
        (lambda: squeal.Model().simulate(t_end=0.01, dt=1e-5, outputs=["F_rdo"]), squeal.InputError, r"F_rdo.*did you mean `F_rod`"),
        (lambda: squeal.Model().map(x=("P_net", 1, 2, 2), y=("mu_brk", 0.1, 0.7, 2), threads=0), squeal.RequestError, r"threads"),
        (lambda: squeal.Model(params={"contact_mode": "partal"}), squeal.InputError, r"params: `contact_mode` = \"partal\": .*full \(= 0\), partial \(= 1\)"),
        (lambda: squeal.Model(params={"P_net": "lots"}), squeal.InputError, r"params: `P_net` = \"lots\": expected a number"),
        (lambda: squeal.Model(params={"P_net": [1]}), squeal.InputError, r"params: `P_net`: expected a number or a named value, got list"),
        (lambda: squeal.Model().with_params(contact_mode="half"), squeal.InputError, r"`contact_mode`"),
    ],
)
def test_errors_are_exceptions_with_the_cli_messages(call, exc, message):
    with pytest.raises(exc, match=message) as e:
        call()
    assert "\n" not in str(e.value).strip(), "one-line message"
    assert isinstance(e.value, squeal.SquealError)


def test_error_message_is_the_cli_one(cli):
    import subprocess

    with pytest.raises(squeal.InputError) as e:
        squeal.Model("single_wheel", params={"P_nett": 1.0})
    # the command line's message names the flag; ours names the keyword argument
    p = subprocess.run(
        [*__import__("conftest")._cli_command(), "point", "--set", "P_nett=1"],
        capture_output=True,
        text=True,
    )
    assert p.returncode != 0
    cli_msg = p.stderr.strip().splitlines()[-1]
    assert cli_msg.replace("--set", "params").removeprefix("error: ") == str(e.value)


def test_no_operating_point_is_its_own_error():
    with pytest.raises(squeal.NoOperatingPointError) as e:
        squeal.Model("single_wheel", params={"P_net": 0}).operating_points()
    assert str(e.value)


def test_progress_callback_reports_and_cancels():
    m = squeal.Model("single_wheel")
    calls = []
    m.map(x=("P_net", 100, 3000, 5), y=("mu_brk", 0.1, 0.7, 4), progress=lambda *a: calls.append(a))
    assert calls and calls[-1] == ("map", 20, 20)
    with pytest.raises(squeal.CancelledError, match="cancelled"):
        m.map(x=("P_net", 100, 3000, 40), y=("mu_brk", 0.1, 0.7, 40), count="full",
              progress=lambda what, done, total: False)  # fmt: skip

    def boom(what, done, total):
        raise ZeroDivisionError("from the callback")

    with pytest.raises(ZeroDivisionError, match="from the callback"):
        m.map(x=("P_net", 100, 3000, 5), y=("mu_brk", 0.1, 0.7, 4), progress=boom)


def _slow_map(m):
    return m.map(x=("P_net", 100, 3000, 80), y=("mu_brk", 0.1, 0.7, 80), count="full", threads=1)


@pytest.fixture
def sigint_raises_keyboard_interrupt():
    """Python's own SIGINT handler for the test's duration. A process started in the background
    by a non-interactive shell (as CI may start it) inherits SIGINT ignored; Python then installs
    no handler and `_thread.interrupt_main` does nothing, so the test would not test Ctrl-C."""
    before = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, before)


def test_ctrl_c_interrupts_a_running_analysis(sigint_raises_keyboard_interrupt):
    m = squeal.Model("single_wheel")
    timer = threading.Timer(0.2, _thread.interrupt_main)
    t0 = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        _slow_map(m)
    interrupted = time.perf_counter() - t0
    t0 = time.perf_counter()
    _slow_map(m)
    full = time.perf_counter() - t0
    assert interrupted < full / 2, (interrupted, full)


def test_the_gil_is_released_while_computing():
    m = squeal.Model("single_wheel")
    span = {}

    def work():
        span["t0"] = time.perf_counter()
        _slow_map(m)
        span["t1"] = time.perf_counter()

    worker = threading.Thread(target=work)
    ticks = []
    worker.start()
    while worker.is_alive():
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    worker.join()
    inside = [t for t in ticks if span["t0"] < t < span["t1"]]
    # the calling thread waits without the GIL, so this thread keeps running throughout
    assert len(inside) > 0.3 * (span["t1"] - span["t0"]) / 0.002, (len(inside), span)


def test_threads_do_not_change_the_numbers():
    m = squeal.Model("single_wheel")
    a = m.map(x=("P_net", 100, 3000, 7), y=("mu_brk", 0.1, 0.7, 5), threads=1)
    b = m.map(x=("P_net", 100, 3000, 7), y=("mu_brk", 0.1, 0.7, 5), threads=3)
    np.testing.assert_array_equal(a.max_real, b.max_real)


def test_pandas_and_xarray_helpers():
    pd = pytest.importorskip("pandas")
    m = squeal.Model("single_wheel").map(x=("P_net", 100, 3000, 3), y=("mu_brk", 0.1, 0.7, 2))
    df = m.to_pandas()
    assert isinstance(df, pd.DataFrame) and len(df) == 6
    assert list(df.columns[:3]) == ["P_net", "mu_brk", "n_operating_points"]
    xr = pytest.importorskip("xarray")
    ds = m.to_xarray()
    assert isinstance(ds, xr.Dataset) and ds["max_real"].shape == (2, 3)


def test_missing_pandas_says_how_to_install(monkeypatch):
    import builtins

    real = builtins.__import__

    def no_pandas(name, *a, **k):
        if name == "pandas" or name.startswith("pandas."):
            raise ImportError("No module named 'pandas'")
        return real(name, *a, **k)

    monkeypatch.setattr(builtins, "__import__", no_pandas)
    import importlib

    monkeypatch.setattr(importlib, "import_module", lambda n, *a: no_pandas(n))
    m = squeal.Model("single_wheel").map(x=("P_net", 100, 3000, 2), y=("mu_brk", 0.1, 0.7, 2))
    with pytest.raises(ImportError, match="pip install pandas"):
        m.to_pandas()
