"""The :class:`Model` class: one squeal model with a parameter set, and its analyses."""

from __future__ import annotations

import json
import math
import numbers
import os
import types
import warnings
from typing import Any, Callable, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _squeal
from ._branches import Boundary, Continuation, CycleBranch
from ._errors import RequestError, SquealWarning
from ._results import (
    Axis,
    Dof,
    Eigenvalues,
    Ensemble,
    EnsembleMember,
    ModeSet,
    ModelInfo,
    OperatingPoint,
    Output,
    Param,
    MonteCarlo,
    Sensitivities,
    SimSummary,
    Simulation,
    Spectrum,
    StabilityMap,
    Sweep,
)

__all__ = ["Model", "models", "AxisLike", "IntervalLike", "Progress"]

#: A map, sweep or ensemble axis: ``(name, start, stop, count)`` — ``count`` linearly spaced
#: values from ``start`` to ``stop`` inclusive, exactly as the command line's
#: ``NAME=START:STOP:COUNT`` — or ``(name, values)``, or an :class:`~squeal.Axis`.
AxisLike = Union[Tuple[str, float, float, int], Tuple[str, Sequence[float]], Axis]

#: A parameter interval of the branch analyses: ``(name, start, stop)``, as the command line's
#: ``NAME=START:STOP``.
IntervalLike = Tuple[str, float, float]

#: A progress callback ``progress(what, done, total)``: called from the calling thread about
#: every 50 ms while an analysis runs and once when it has finished, with ``what`` one of
#: ``"map"``, ``"sweep"``, ``"simulate"``, ``"ensemble"``, ``"continuation"``, ``"boundary"``,
#: ``"cycles"`` and ``done`` of ``total`` steps (grid points, values, integration steps, runs;
#: for the branch analyses the library's own measure of their progress). Returning ``False``
#: cancels the analysis
#: (:class:`~squeal.CancelledError`); an exception it raises is raised by the analysis.
Progress = Callable[[str, int, int], Optional[bool]]

# The command line's defaults of `squeal simulate --rtol/--atol` (DOPRI only); the
# test_same_numbers_as_cli tests run both front ends with their defaults.
_RTOL = 1e-9
_ATOL = 1e-13


def models() -> list[ModelInfo]:
    """Every model squeal has: ``(name, doc)`` pairs (as ``squeal models`` lists them)."""
    return [ModelInfo(n, d) for n, d in _squeal.models()]


def _axis(arg: Any, what: str) -> tuple:
    """`arg` (an :data:`AxisLike`) as the native layer takes it."""
    if isinstance(arg, Axis):
        return (arg.name, np.asarray(arg.values, dtype=np.float64).ravel().tolist())
    if isinstance(arg, (tuple, list)) and arg and isinstance(arg[0], str):
        if len(arg) == 4:
            name, start, stop, count = arg
            if not isinstance(count, numbers.Integral) or isinstance(count, bool):
                raise RequestError(f"{what}: count `{count!r}` must be an integer ≥ 1")
            return (name, float(start), float(stop), int(count))
        if len(arg) == 2:
            values = np.asarray(arg[1], dtype=np.float64).ravel()
            return (arg[0], values.tolist())
    raise RequestError(
        f"{what}: expected (name, start, stop, count) or (name, values), got {arg!r}"
    )


def _pairs(params: Mapping[str, float | str] | None, what: str) -> list[tuple[str, Any]]:
    """`params` as `(name, value)` pairs; a value is a number or, for a parameter with named
    values, its name (``{"contact_mode": "partial"}``), checked by the native layer."""
    if params is None:
        return []
    if not isinstance(params, Mapping):
        raise TypeError(f"{what}: expected a mapping name -> value, got {type(params).__name__}")
    return [(str(k), v) for k, v in params.items()]


def _interval(arg: Any, what: str) -> tuple[str, float, float] | None:
    """`arg` (an :data:`IntervalLike` or None) as the native layer takes it."""
    if arg is None:
        return None
    if isinstance(arg, (tuple, list)) and len(arg) == 3 and isinstance(arg[0], str):
        name, start, stop = arg
        if all(isinstance(v, numbers.Real) and not isinstance(v, bool) for v in (start, stop)):
            return (name, float(start), float(stop))
    raise RequestError(f"{what}: expected (name, start, stop), got {arg!r}")


def _real(v: Any, what: str) -> float | None:
    if v is None:
        return None
    if not isinstance(v, numbers.Real) or isinstance(v, bool):
        raise RequestError(f"{what} `{v!r}`: expected a number")
    return float(v)


def _count(v: Any, what: str) -> int | None:
    if v is None:
        return None
    if not isinstance(v, numbers.Integral) or isinstance(v, bool) or v < 1:
        raise RequestError(f"{what} `{v!r}`: expected an integer ≥ 1")
    if v >= 2**63:  # beyond every bound the analyses set, and beyond the native integers
        raise RequestError(f"{what} `{v!r}`: too large")
    return int(v)


def _seed(v: Any) -> int:
    if not isinstance(v, numbers.Integral) or isinstance(v, bool) or not 0 <= v < 2**64:
        raise RequestError(f"seed `{v!r}`: expected an integer from 0 to 2**64 - 1")
    return int(v)


class Model:
    """A squeal model with a resolved, validated parameter set.

    ``Model(name, params=None, params_file=None)``: the model's embedded default parameters,
    then the TOML parameter file ``params_file`` (as ``squeal --params``), then the overrides
    ``params`` in order (as ``squeal --set name=value``), each in the parameter's own unit
    (:attr:`params` lists them) — a number, or for a parameter with named values its name
    (``params={"contact_mode": "partial"}``). Raises :class:`~squeal.InputError` for an unknown model or
    parameter, an unreadable file or values that violate the model's constraints.

    A model is immutable: :meth:`with_params` makes a changed copy. Every analysis runs in
    Rust without holding the GIL and can be interrupted with Ctrl-C.

    >>> m = squeal.Model("single_wheel", params={"P_net": 300})
    >>> m.map(x=("P_net", 100, 3000, 59), y=("mu_brk", 0.1, 0.7, 49)).n_unstable
    """

    __slots__ = ("_study", "_params")

    def __init__(
        self,
        name: str = _squeal.DEFAULT_MODEL,
        params: Mapping[str, float | str] | None = None,
        params_file: str | os.PathLike[str] | None = None,
    ) -> None:
        self._study = _squeal.Study(
            str(name),
            _pairs(params, "params"),
            None if params_file is None else os.fspath(params_file),
        )
        self._params: types.MappingProxyType[str, Param] | None = None

    @classmethod
    def _wrap(cls, study: Any) -> "Model":
        m = cls.__new__(cls)
        m._study = study
        m._params = None
        return m

    def __repr__(self) -> str:
        return f"squeal.Model({self.name!r})"

    @property
    def name(self) -> str:
        """The model's name."""
        return self._study.model

    @property
    def doc(self) -> str:
        """The model's one-line description."""
        return self._study.doc

    @property
    def params(self) -> Mapping[str, Param]:
        """Every parameter by name, in declaration order, with unit, description, the model
        text's default and the value in this model (read-only)."""
        if self._params is None:
            self._params = types.MappingProxyType(
                {p[0]: Param(*p) for p in self._study.params()}
            )
        return self._params

    @property
    def dofs(self) -> list[Dof]:
        """The DOFs, then the first-order states, in state order."""
        return [Dof(*d) for d in self._study.dofs()]

    @property
    def outputs(self) -> list[Output]:
        """The model's named derived quantities (e.g. the brake-rod load ``F_rod``)."""
        return [Output(*o) for o in self._study.outputs()]

    @property
    def columns(self) -> list[str]:
        """Every quantity a time history can record (``simulate(outputs=...)``)."""
        return self._study.valid_columns()

    @property
    def default_columns(self) -> list[str]:
        """The time-history columns recorded when ``outputs`` is not given."""
        return self._study.default_columns()

    @property
    def signal(self) -> tuple[str, str]:
        """Name and unit of the signal a time history analyses (the model declares it)."""
        return self._study.signal()

    def default_map_axes(self) -> tuple[Axis, Axis] | None:
        """The map axes the model declares (used by :meth:`map` when none are given)."""
        axes = self._study.default_map_axes()
        if axes is None:
            return None
        (xn, xv), (yn, yv) = axes
        return Axis(xn, np.array(xv)), Axis(yn, np.array(yv))

    def default_sweep_axis(self) -> Axis | None:
        """The sweep axis the model declares (used by :meth:`sweep` when none is given)."""
        a = self._study.default_sweep_axis()
        return None if a is None else Axis(a[0], np.array(a[1]))

    def with_params(
        self, params: Mapping[str, float | str] | None = None, /, **overrides: float | str
    ) -> "Model":
        """A copy with the overrides ``params`` (then ``overrides``) applied on top of this
        model's parameters: ``m.with_params(P_net=1500)``."""
        pairs = _pairs(params, "params") + _pairs(overrides, "params")
        return Model._wrap(self._study.with_params(pairs))

    def _units(self) -> dict[str, str]:
        units = {n: p.unit for n, p in self.params.items()}
        # a per-instance parameter of a composite model is also set by its plain name
        for n, p in self.params.items():
            if "." in n:
                units.setdefault(n.split(".", 1)[1], p.unit)
        return units

    def operating_points(self) -> list[OperatingPoint]:
        """All operating points (paper Eq. 35) in the physical range with their eigenvalues,
        the primary first (as ``squeal point``). Raises
        :class:`~squeal.NoOperatingPointError` where there is none, saying why."""
        return [OperatingPoint._from_json(p) for p in json.loads(self._study.operating_points())]

    def eigenvalues(self) -> Eigenvalues:
        """The eigenvalues of the linearization at the primary operating point (Eq. 39), one
        per conjugate pair, least stable first."""
        return self.operating_points()[0].eigenvalues

    def modes(self) -> list[ModeSet]:
        """Modes (eigenvalues, normalized shapes, energy shares, dominant DOFs, families) at
        the primary operating point, then at the further ones (as ``squeal modes``)."""
        return [ModeSet._from_json(s) for s in json.loads(self._study.modes())]

    def sensitivities(self, modes: int | None = None) -> Sensitivities:
        """Eigenvalue sensitivities of the primary operating point's modes in every parameter
        with a derivative (docs/analyses-sensitivity.md), as ``squeal sensitivity``: ``dRe λ/dp``,
        ``dIm λ/dp / 2π`` and ``p·dRe λ/dp`` per lever, ranked by ``|p·dRe λ/dp|``, with the
        operating point's shift ``dx*/dp``.

        ``modes``: differentiate the ``modes`` least stable modes (one per conjugate pair), as
        ``--modes K``; default every unstable mode, or the least stable one when none is
        unstable. A nearly defective or nearly repeated mode is reported with the reason
        instead of derivatives (:attr:`ModeSensitivity.not_differentiated`).
        """
        j = json.loads(self._study.sensitivities(_count(modes, "modes")))
        return Sensitivities._from_json(self.name, j)

    def montecarlo(
        self,
        scatter: str | os.PathLike[str],
        *,
        samples: int = 1000,
        seed: int = 1,
        sampler: str = "random",
        threads: int | None = None,
        progress: Progress | None = None,
    ) -> MonteCarlo:
        """Squeal propensity under scatter (docs/montecarlo.md), as ``squeal montecarlo``:
        ``samples`` parameter sets drawn from the scatter file's distributions around this
        model's values, each a pure function of ``seed`` and its index; per sample the
        primary operating point's stability verdict, its unstable modes' frequencies and
        families. ``sampler`` is ``"random"`` (counter-based pseudo-random) or ``"sobol"``
        (Owen-scrambled Sobol' points). ``threads`` bounds the worker threads; the result does
        not depend on it.
        """
        j = json.loads(
            self._study.montecarlo(
                os.fspath(scatter),
                _count(samples, "samples"),
                _seed(seed),
                sampler,
                threads,
                progress,
            )
        )
        return MonteCarlo._from_json(j)

    def map(
        self,
        x: AxisLike | None = None,
        y: AxisLike | None = None,
        *,
        count: str = "reduced",
        threads: int | None = None,
        progress: Progress | None = None,
    ) -> StabilityMap:
        """Stability map over ``x × y`` (paper Fig. 4), as ``squeal map``.

        ``x`` and ``y`` default to the axes the model declares (for ``single_wheel``
        ``("P_net", 100, 3000, 59)`` and ``("mu_brk", 0.1, 0.7, 49)``). ``count`` is how much
        each point computes: ``"reduced"`` (the command line's: the primary operating point
        plus further roots found by a scan of the rates), ``"primary"`` (the primary point
        only, fastest) or ``"full"`` (the full search everywhere). ``threads`` bounds the
        worker threads (default: all cores, as ``--jobs``); the result does not depend on it.
        """
        if x is None or y is None:
            d = self.default_map_axes()
            if d is None:
                raise RequestError(
                    f"model `{self.name}` declares no default map axes; give x and y as "
                    "(name, start, stop, count)"
                )
            x = d[0] if x is None else x
            y = d[1] if y is None else y
        meta, arrays = self._study.map(
            _axis(x, "x"), _axis(y, "y"), count, _count(threads, "threads"), progress
        )
        return StabilityMap._from_native(self.name, self._units(), json.loads(meta), arrays)

    def sweep(
        self, param: AxisLike | None = None, *, progress: Progress | None = None
    ) -> Sweep:
        """One-parameter sweep (root locus) over ``param`` (default: the axis the model
        declares), as ``squeal sweep``: every operating point at every value, by
        continuation from the previous value."""
        if param is None:
            param = self.default_sweep_axis()
            if param is None:
                raise RequestError(
                    f"model `{self.name}` declares no default sweep; give param as "
                    "(name, start, stop, count)"
                )
        meta, arrays = self._study.sweep(_axis(param, "param"), progress)
        return Sweep._from_native(self.name, self._units(), json.loads(meta), arrays)

    @staticmethod
    def _start(
        mode_amplitude: float | None,
        perturb: tuple[str, float] | None,
        initial_state: Mapping[str, float] | None,
    ) -> tuple:
        if perturb is not None:
            if not (isinstance(perturb, (tuple, list)) and len(perturb) == 2):
                raise RequestError(f"perturb: expected (state name, size), got {perturb!r}")
            perturb = (str(perturb[0]), float(perturb[1]))
        state = None if initial_state is None else _pairs(initial_state, "initial_state")
        amp = None if mode_amplitude is None else float(mode_amplitude)
        return amp, perturb, state

    def simulate(
        self,
        t_end: float,
        dt: float | None = None,
        *,
        method: str = "rk4",
        rtol: float = _RTOL,
        atol: float = _ATOL,
        mode_amplitude: float | None = None,
        perturb: tuple[str, float] | None = None,
        initial_state: Mapping[str, float] | None = None,
        outputs: Sequence[str] | str | None = None,
        every: int | None = None,
        fit_window: tuple[float, float] | None = None,
        progress: Progress | None = None,
    ) -> Simulation:
        """Integrate the nonlinear equations from the primary operating point for ``t_end``
        seconds (as ``squeal simulate``) and analyse the signal the model declares. Without
        ``dt`` the step is the library's automatic one, as the command line's without ``--dt``.

        ``method``: ``"rk4"`` (fixed step ``dt``, the paper's) or ``"dopri"`` (adaptive
        Dormand–Prince 5(4) with ``rtol``/``atol``, sampled every ``dt``). The start is the
        operating point plus at most one of: the most unstable mode shape scaled to
        ``mode_amplitude`` (in or rad; the default, with the library's default amplitude),
        ``perturb=(state, size)``, or the explicit state ``initial_state`` (name → value, the
        rest from the operating point). ``outputs``: the recorded columns (default
        :attr:`default_columns`); ``every``: keep every ``every``-th step (default: at most
        20 000 rows); ``fit_window``: ``(t0, t1)`` of the growth-rate fit (default
        automatic). Warnings about the run are issued as :class:`~squeal.SquealWarning`.
        """
        amp, pert, state = self._start(mode_amplitude, perturb, initial_state)
        if isinstance(outputs, str):
            outputs = [outputs]
        meta, a = self._study.simulate(
            float(t_end),
            None if dt is None else float(dt),
            method,
            float(rtol),
            float(atol),
            amp,
            pert,
            state,
            None if outputs is None else [str(o) for o in outputs],
            _count(every, "every"),
            None if fit_window is None else (float(fit_window[0]), float(fit_window[1])),
            progress,
        )
        j = json.loads(meta)
        columns = [c for c, _ in j["columns"]]
        t = np.frombuffer(a["t"], dtype=np.float64)
        values = np.frombuffer(a["values"], dtype=np.float64).reshape(len(t), len(columns))
        for w in j["warnings"]:
            warnings.warn(w, SquealWarning, stacklevel=2)
        signal, unit = j["signal"]
        return Simulation(
            model=self.name,
            t=t,
            columns=columns,
            units={c: u for c, u in j["columns"]},
            values=values,
            summary=SimSummary._from_json(j["summary"]),
            spectrum=Spectrum(
                signal,
                unit,
                np.frombuffer(a["spectrum_freq_hz"], dtype=np.float64),
                np.frombuffer(a["spectrum_amplitude"], dtype=np.float64),
            ),
            method=j["method"],
            start=j["start"],
            initial_state={k: (math.nan if v is None else v) for k, v in j["initial_state"]},
            warnings=list(j["warnings"]),
        )

    def ensemble(
        self,
        param: AxisLike,
        t_end: float,
        dt: float | None = None,
        *,
        method: str = "rk4",
        rtol: float = _RTOL,
        atol: float = _ATOL,
        mode_amplitude: float | None = None,
        perturb: tuple[str, float] | None = None,
        initial_state: Mapping[str, float] | None = None,
        fit_window: tuple[float, float] | None = None,
        threads: int | None = None,
        progress: Progress | None = None,
    ) -> Ensemble:
        """One time history per value of ``param`` (summaries only, in parallel), as
        ``squeal simulate --ensemble``; the other arguments as :meth:`simulate`. A run that
        fails (no operating point, a blow-up) is reported in its member's ``error``."""
        amp, pert, state = self._start(mode_amplitude, perturb, initial_state)
        j = json.loads(
            self._study.ensemble(
                _axis(param, "param"),
                float(t_end),
                None if dt is None else float(dt),
                method,
                float(rtol),
                float(atol),
                amp,
                pert,
                state,
                None if fit_window is None else (float(fit_window[0]), float(fit_window[1])),
                _count(threads, "threads"),
                progress,
            )
        )
        name = j["param"]["name"]
        return Ensemble(
            model=self.name,
            param=name,
            unit=self._units().get(name, ""),
            values=np.array(j["param"]["values"], dtype=np.float64),
            members=[
                EnsembleMember(
                    value=float(m["value"]),
                    summary=None if m["summary"] is None else SimSummary._from_json(m["summary"]),
                    error=m["error"],
                )
                for m in j["members"]
            ],
        )

    def continuation(
        self,
        param: str | None = None,
        start: float | None = None,
        stop: float | None = None,
        *,
        output: str | None = None,
        max_points: int | None = None,
        resolution: int | None = None,
        progress: Progress | None = None,
    ) -> Continuation:
        """The branch of operating points (Eq. 35) along ``param`` from the primary operating
        point at ``start`` to ``stop``, by pseudo-arclength continuation through folds, with
        its folds and Hopf points (frequency, first Lyapunov coefficient l1, onset), as
        ``squeal continue --param NAME=START:STOP``.

        Without ``param`` (and ``start``, ``stop``) the ends of the sweep the model declares
        (single_wheel: P_net from 100 to 3000). ``output``: the quantity the branch is drawn in
        (:attr:`Continuation.quantity_values`; a model output, DOF or first-order state,
        default the model's signal), as ``--output``. ``max_points``: the branch ends after
        that many steps; ``resolution``: the parameter moves by at most 1/resolution of
        ``|stop − start|`` per step (``--max-points``, ``--resolution``; the defaults are the
        library's, :class:`Continuation` does not depend on who calls it).
        """
        if param is None:
            if start is not None or stop is not None:
                raise RequestError("param: give the parameter's name with start and stop")
            interval = None
        else:
            if start is None or stop is None:
                raise RequestError(
                    f"param `{param}`: give start and stop, the interval to continue over"
                )
            interval = _interval((param, start, stop), "param")
        meta, arrays = self._study.continuation(
            interval,
            None if output is None else str(output),
            _count(max_points, "max_points"),
            _count(resolution, "resolution"),
            progress,
        )
        return Continuation._from_native(self.name, json.loads(meta), arrays)

    def boundary(
        self,
        x: IntervalLike | None = None,
        y: IntervalLike | None = None,
        *,
        max_points: int | None = None,
        resolution: int | None = None,
        edge_resolution: int | None = None,
        progress: Progress | None = None,
    ) -> Boundary:
        """The stability boundary in the box ``x × y`` (each ``(name, start, stop)``) traced
        directly as curves of Hopf points from the crossings of the box's edges, with the
        frequency, l1 and onset along them and the codimension-2 points on them, as
        ``squeal boundary --x NAME=START:STOP --y NAME=START:STOP``.

        ``x`` and ``y`` default to the ends of the map axes the model declares (single_wheel:
        P_net 100–3000 × mu_brk 0.1–0.7). ``max_points``: points of one curve at most;
        ``resolution``: a curve step covers at most 1/resolution of the box;
        ``edge_resolution``: the edge scans move by at most 1/edge_resolution of an edge
        (``--max-points``, ``--resolution``, ``--edge-resolution``; defaults the library's).
        """
        meta, arrays = self._study.boundary(
            _interval(x, "x"),
            _interval(y, "y"),
            _count(max_points, "max_points"),
            _count(resolution, "resolution"),
            _count(edge_resolution, "edge_resolution"),
            progress,
        )
        return Boundary._from_native(self.name, json.loads(meta), arrays)

    def cycles(
        self,
        param: str | None = None,
        start: float | None = None,
        stop: float | None = None,
        *,
        start_from: str = "hopf",
        hopf: int | None = 1,
        at: float | None = None,
        amplitude: float | None = None,
        t_end: float | None = None,
        dt: float | None = None,
        segments: int | None = None,
        steps_per_period: int | None = None,
        max_steps_per_period: int | None = None,
        max_points: int | None = None,
        progress: Progress | None = None,
    ) -> CycleBranch:
        """The branch of limit cycles of the nonlinear equations along ``param`` in
        ``[start, stop]``, by multiple shooting and pseudo-arclength continuation, with their
        Floquet stability, folds and period doublings, as ``squeal cycles --param
        NAME=START:STOP``.

        Without ``param`` (and ``start``, ``stop``) the range of the sweep the model declares.
        ``start_from`` is where the branch starts (the command line's ``--start``): ``"hopf"`` — the cycle born at the
        ``hopf``-th Hopf point met from ``start`` of the operating points' continuation (a
        small orbit of the critical mode of ``amplitude``) — or ``"simulation"`` — the limit
        cycle a time history at ``param = at`` reaches (RK4 for ``t_end`` s with the step
        ``dt``, from the most unstable mode shape of ``amplitude``), followed both ways.
        ``amplitude`` defaults to the library's for the start (in or rad). ``segments``,
        ``steps_per_period``, ``max_steps_per_period``, ``max_points``: the shooting segments
        per period, the fewest and most RK4 steps per period, the most branch points (as the
        command line's flags of the same names; defaults the library's
        ``CycleRequest``'s).
        """
        if param is None:
            if start is not None or stop is not None:
                raise RequestError("param: give the parameter's name with start and stop")
            interval = None
        else:
            if start is None or stop is None:
                raise RequestError(
                    f"param `{param}`: give start and stop, the range to follow the branch in"
                )
            interval = _interval((param, start, stop), "param")
        if not isinstance(start_from, str):
            raise RequestError(
                f"start_from `{start_from!r}`: expected \"hopf\" or \"simulation\""
            )
        j = json.loads(
            self._study.cycles(
                interval,
                start_from,
                _count(1 if hopf is None else hopf, "hopf"),
                _real(at, "at"),
                _real(amplitude, "amplitude"),
                _real(t_end, "t_end"),
                _real(dt, "dt"),
                _count(segments, "segments"),
                _count(steps_per_period, "steps_per_period"),
                _count(max_steps_per_period, "max_steps_per_period"),
                _count(max_points, "max_points"),
                progress,
            )
        )
        return CycleBranch._from_native(self.name, j)
