"""Result types of the branch analyses: the continuation of operating points
(:class:`Continuation`, as ``squeal continue``), the traced stability boundary
(:class:`Boundary`, as ``squeal boundary``) and limit-cycle branches (:class:`CycleBranch`, as
``squeal cycles``).

Per-point quantities are NumPy arrays (the rows of the command line's CSV file of the same
analysis); the special points are lists of small frozen objects; ``to_dict()`` is the command
line's JSON file of the same analysis without its provenance stamp (``model``, ``version``,
``params``, ``grid``, ...), with the same keys and the same numbers (``None`` where the file
has ``null``). Units are the paper's (lb, in, s, rad; psi, Hz; growth rates 1/s).
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Mapping

import numpy as np

from ._results import _f64, _i64, _num, _optional, _u8

if TYPE_CHECKING:
    import pandas

__all__ = [
    "HopfPoint",
    "FoldPoint",
    "Continuation",
    "EdgeCrossing",
    "BoundaryCurve",
    "Codim2Point",
    "Boundary",
    "CycleSpecialPoint",
    "CycleBranch",
]


def _tri(v: bool | None) -> float:
    """A stability verdict as a number: 1.0 stable, 0.0 unstable, nan undetermined."""
    return math.nan if v is None else float(v)


@dataclass(frozen=True, eq=False)
class HopfPoint:
    """A Hopf point: a complex pair of eigenvalues λ = ±iω crosses the imaginary axis, with
    the first Lyapunov coefficient l1 that decides the onset."""

    #: The continued parameter and its value at the point.
    param: str
    value: float
    #: Index of the branch point after which it lies (``None`` for a point not on a branch).
    after: int | None
    #: Frequency of the critical pair (Hz) and ω (rad/s).
    freq_hz: float
    omega: float
    #: First Lyapunov coefficient (< 0: soft onset, a small stable cycle; > 0: hard onset).
    l1: float
    #: ``"soft"``, ``"hard"`` or ``"degenerate"`` (l1 = 0).
    onset: str
    #: d Re λ / d(param) of the critical pair (1/s per unit of the parameter).
    re_lambda_slope: float
    #: Relative residual of the augmented Hopf system.
    residual: float
    #: The parameters the point was solved in, with their values there.
    params: dict[str, float]
    #: The operating point's state by name.
    state: dict[str, float]
    #: The critical right eigenvector q (complex, in state order).
    eigenvector: np.ndarray

    @classmethod
    def _from_json(cls, j: Mapping[str, Any], after: int | None = None) -> "HopfPoint":
        params = j["params"]
        if params and isinstance(params[0], Mapping):  # continuation.json's {name, value}
            pairs = [(p["name"], p["value"]) for p in params]
        else:  # the serialized analysis type's [name, value]
            pairs = [(n, v) for n, v in params]
        if "eigenvector" in j:
            ev = np.array([complex(_num(a), _num(b)) for a, b in j["eigenvector"]])
            state = {k: _num(v) for k, v in j["state"].items()}
        else:
            ev = np.array(
                [complex(_num(a), _num(b)) for a, b in zip(j["eigenvector_re"], j["eigenvector_im"])]
            )
            state = {n: _num(v) for n, v in zip(j["state_names"], j["state"])}
        return cls(
            param=pairs[0][0],
            value=_num(pairs[0][1]),
            after=j.get("after", after),
            freq_hz=_num(j["freq_hz"]),
            omega=_num(j["omega"]),
            l1=_num(j["l1"]),
            onset=j["onset"],
            re_lambda_slope=_num(j["re_lambda_slope"]),
            residual=_num(j["residual"]),
            params={n: _num(v) for n, v in pairs},
            state=state,
            eigenvector=ev,
        )


@dataclass(frozen=True, eq=False)
class FoldPoint:
    """A fold (limit point) of the branch of operating points: two operating points merge and
    the branch turns back in the parameter."""

    param: str
    value: float
    #: Index of the branch point after which it lies.
    after: int
    #: Relative residual of the fold system.
    residual: float
    #: The operating point's state by name.
    state: dict[str, float]
    #: The null vector of the Jacobian there.
    null_vector: np.ndarray

    @classmethod
    def _from_json(cls, j: Mapping[str, Any]) -> "FoldPoint":
        return cls(
            param=j["param"],
            value=_num(j["value"]),
            after=int(j["after"]),
            residual=_num(j["residual"]),
            state={k: _num(v) for k, v in j["state"].items()},
            null_vector=np.array([_num(v) for v in j["null_vector"]], dtype=np.float64),
        )


@dataclass(frozen=True, eq=False)
class Continuation:
    """The branch of operating points along one parameter (pseudo-arclength continuation of
    Eq. 35) with its folds and Hopf points, as ``squeal continue``.

    Every per-point array has one entry per branch point, in branch order (the rows of the
    command line's continuation.csv); ``x[i, j]`` is unknown ``unknowns[j]`` at point ``i``.
    """

    model: str
    #: The continued parameter, its unit and the interval it was continued over.
    param: str
    unit: str
    start: float
    stop: float
    #: Names of the operating point's unknowns (DOFs, first-order states).
    unknowns: list[str]
    #: The parameter's value at each point.
    values: np.ndarray
    #: The unknowns, shape ``(n_points, len(unknowns))``.
    x: np.ndarray
    #: Name, unit and values of the quantity the branch is drawn in (``output=``; default the
    #: signal the model declares).
    quantity: str
    quantity_unit: str
    quantity_values: np.ndarray
    #: Largest real part of the eigenvalues (1/s) and the frequency of that eigenvalue (Hz).
    max_real: np.ndarray
    freq_hz: np.ndarray
    #: ``"stable"``, ``"unstable"`` or ``"undetermined"`` per point, and the same as a number
    #: (1.0, 0.0, nan).
    stability: np.ndarray
    stable: np.ndarray
    #: Eigenvalues with a real part above the stability tolerance (each of a pair counted).
    n_unstable_eigenvalues: np.ndarray
    #: Whether the contact is compressive everywhere (or the model has none).
    compressive: np.ndarray
    #: Relative residual of Eq. 35.
    residual: np.ndarray
    #: The special points in branch order (Hopf points and folds), and each kind alone.
    special_points: list[HopfPoint | FoldPoint]
    hopf_points: list[HopfPoint]
    folds: list[FoldPoint]
    #: Why the branch ended: ``"stop"``, ``"start"``, ``"physical_range"``, ``"max_steps"`` or
    #: ``"corrector"``, and a one-line explanation.
    end_reason: str
    end_message: str
    notes: list[str]
    #: Branch points, stable points, unstable points.
    n_points: int
    n_stable: int
    n_unstable: int
    _json: dict = field(repr=False)

    @classmethod
    def _from_native(
        cls, model: str, meta: Mapping[str, Any], a: Mapping[str, Any]
    ) -> "Continuation":
        body = meta["body"]
        unknowns = list(meta["unknowns"])
        values = _f64(a, "values")
        stable = _f64(a, "stable")
        special: list[HopfPoint | FoldPoint] = [
            HopfPoint._from_json(s) if s["kind"] == "hopf" else FoldPoint._from_json(s)
            for s in body["special_points"]
        ]
        return cls(
            model=model,
            param=body["param"]["name"],
            unit=body["param"]["unit"],
            start=_num(body["param"]["start"]),
            stop=_num(body["param"]["stop"]),
            unknowns=unknowns,
            values=values,
            x=_f64(a, "x").reshape(len(values), len(unknowns)),
            quantity=body["quantity"]["name"],
            quantity_unit=body["quantity"]["unit"],
            quantity_values=_f64(a, "quantity"),
            max_real=_f64(a, "max_real"),
            freq_hz=_f64(a, "freq_hz"),
            stability=np.array(
                ["undetermined" if np.isnan(s) else ("stable" if s else "unstable") for s in stable],
                dtype=str,
            ),
            stable=stable,
            n_unstable_eigenvalues=_i64(a, "n_unstable"),
            compressive=_u8(a, "compressive").astype(bool),
            residual=_f64(a, "residual"),
            special_points=special,
            hopf_points=[s for s in special if isinstance(s, HopfPoint)],
            folds=[s for s in special if isinstance(s, FoldPoint)],
            end_reason=body["end"]["reason"],
            end_message=body["end"]["message"],
            notes=list(body["notes"]),
            n_points=int(body["n_points"]),
            n_stable=int(body["n_stable"]),
            n_unstable=int(body["n_unstable"]),
            _json=body,
        )

    def to_dict(self) -> dict[str, Any]:
        """The keys of the command line's continuation.json after its stamp: ``param`` (name,
        unit, start, stop), ``quantity``, ``n_points``, ``n_stable``, ``n_unstable``, ``end``,
        ``special_points``, ``notes`` (a new copy each call)."""
        return copy.deepcopy(self._json)

    def to_pandas(self) -> "pandas.DataFrame":
        """One row per branch point with the columns of the command line's continuation.csv:
        ``<param>``, the unknowns, the quantity (when it is not an unknown), ``max_real``,
        ``freq_hz``, ``stability``, ``n_unstable``, ``compressive``, ``residual`` (needs
        pandas)."""
        pd = _optional("pandas", "Continuation.to_pandas()")
        cols: dict[str, Any] = {self.param: self.values}
        for j, u in enumerate(self.unknowns):
            cols[u] = self.x[:, j]
        if self.quantity not in self.unknowns:
            cols[self.quantity] = self.quantity_values
        cols.update(
            max_real=self.max_real,
            freq_hz=self.freq_hz,
            stability=self.stability,
            n_unstable=self.n_unstable_eigenvalues,
            compressive=self.compressive,
            residual=self.residual,
        )
        return pd.DataFrame(cols)


@dataclass(frozen=True)
class EdgeCrossing:
    """Where the stability boundary crosses an edge of the box: a Hopf point there."""

    #: ``"y_start"``, ``"x_stop"``, ``"y_stop"`` or ``"x_start"``.
    edge: str
    x: float
    y: float
    freq_hz: float
    l1: float
    onset: str
    #: Found where a traced curve left the box rather than by the edge scan.
    found_by_trace: bool


@dataclass(frozen=True, eq=False)
class BoundaryCurve:
    """One traced Hopf curve, from an edge crossing into the box; its points in order."""

    #: Index into :attr:`Boundary.edge_crossings` of the crossing it starts from, and of the
    #: one it ends on (None when it did not leave the box).
    start_crossing: int
    end_crossing: int | None
    #: ``"edge"``, ``"max_points"``, ``"corrector"`` or ``"bogdanov_takens"``, and one line
    #: on how it ended.
    end: str
    message: str
    x_values: np.ndarray
    y_values: np.ndarray
    freq_hz: np.ndarray
    omega: np.ndarray
    l1: np.ndarray
    onset: np.ndarray


@dataclass(frozen=True)
class Codim2Point:
    """A codimension-2 point on a Hopf curve."""

    #: ``"generalized_hopf"``, ``"double_hopf"``, ``"fold_hopf"`` or ``"bogdanov_takens"``,
    #: and its short label GH, DH, ZH, BT.
    kind: str
    label: str
    #: Index of the curve it lies on.
    curve: int
    x: float
    y: float
    freq_hz: float
    #: The second pair's frequency (double Hopf), else nan.
    second_freq_hz: float


@dataclass(frozen=True, eq=False)
class Boundary:
    """The stability boundary (Hopf curves) in a box of two parameters, traced directly, with
    the onset (soft/hard) and frequency along it and its codimension-2 points, as
    ``squeal boundary``.

    The flat arrays have one entry per curve point, curves in order (the rows of the command
    line's boundary.csv); :attr:`curves` has the same points curve by curve.
    """

    model: str
    #: The box: names, units and intervals of the two parameters.
    x: str
    x_unit: str
    x_range: tuple[float, float]
    y: str
    y_unit: str
    y_range: tuple[float, float]
    #: Index of the curve of each point.
    curve: np.ndarray
    x_values: np.ndarray
    y_values: np.ndarray
    freq_hz: np.ndarray
    omega: np.ndarray
    l1: np.ndarray
    #: ``"soft"``, ``"hard"`` or ``"degenerate"`` per point.
    onset: np.ndarray
    curves: list[BoundaryCurve]
    edge_crossings: list[EdgeCrossing]
    codim2_points: list[Codim2Point]
    notes: list[str]
    _json: dict = field(repr=False)

    @classmethod
    def _from_native(cls, model: str, meta: Mapping[str, Any], a: Mapping[str, Any]) -> "Boundary":
        body = meta["body"]
        curve = _i64(a, "curve")
        xs, ys = _f64(a, "x"), _f64(a, "y")
        freq, omega, l1 = _f64(a, "freq_hz"), _f64(a, "omega"), _f64(a, "l1")
        onset = np.array(meta["onset"], dtype=str)
        curves = []
        for i, c in enumerate(body["curves"]):
            k = curve == i
            curves.append(
                BoundaryCurve(
                    start_crossing=int(c["start_crossing"]),
                    end_crossing=c["end_crossing"],
                    end=c["end"],
                    message=c["message"],
                    x_values=xs[k],
                    y_values=ys[k],
                    freq_hz=freq[k],
                    omega=omega[k],
                    l1=l1[k],
                    onset=onset[k],
                )
            )
        return cls(
            model=model,
            x=body["x"]["name"],
            x_unit=body["x"]["unit"],
            x_range=(_num(body["x"]["start"]), _num(body["x"]["stop"])),
            y=body["y"]["name"],
            y_unit=body["y"]["unit"],
            y_range=(_num(body["y"]["start"]), _num(body["y"]["stop"])),
            curve=curve,
            x_values=xs,
            y_values=ys,
            freq_hz=freq,
            omega=omega,
            l1=l1,
            onset=onset,
            curves=curves,
            edge_crossings=[
                EdgeCrossing(
                    edge=e["edge"],
                    x=_num(e["x"]),
                    y=_num(e["y"]),
                    freq_hz=_num(e["freq_hz"]),
                    l1=_num(e["l1"]),
                    onset=e["onset"],
                    found_by_trace=bool(e["found_by_trace"]),
                )
                for e in body["edge_crossings"]
            ],
            codim2_points=[
                Codim2Point(
                    kind=c["kind"],
                    label=c["label"],
                    curve=int(c["curve"]),
                    x=_num(c["x"]),
                    y=_num(c["y"]),
                    freq_hz=_num(c["freq_hz"]),
                    second_freq_hz=_num(c["second_freq_hz"]),
                )
                for c in body["codim2_points"]
            ],
            notes=list(body["notes"]),
            _json=body,
        )

    def to_dict(self) -> dict[str, Any]:
        """The keys of the command line's boundary.json after its stamp: ``x``, ``y`` (name,
        unit, start, stop), ``edge_crossings``, ``curves`` (without their points),
        ``codim2_points``, ``notes``, ``map_from`` (None: nothing is drawn here)."""
        return copy.deepcopy(self._json)

    def to_pandas(self) -> "pandas.DataFrame":
        """One row per curve point with the columns of the command line's boundary.csv:
        ``curve``, ``<x>``, ``<y>``, ``freq_hz``, ``omega``, ``l1``, ``onset`` (needs pandas)."""
        pd = _optional("pandas", "Boundary.to_pandas()")
        return pd.DataFrame(
            {
                "curve": self.curve,
                self.x: self.x_values,
                self.y: self.y_values,
                "freq_hz": self.freq_hz,
                "omega": self.omega,
                "l1": self.l1,
                "onset": self.onset,
            }
        )


@dataclass(frozen=True)
class CycleSpecialPoint:
    """A located bifurcation of a limit-cycle branch."""

    #: ``"hopf"`` (the branch meets the operating points, amplitude 0), ``"fold"``,
    #: ``"period_doubling"``, ``"neimark_sacker"`` or ``"branch_point"``.
    kind: str
    value: float
    #: The cycle there: amplitude of the signal, frequency (Hz), period (s).
    amplitude: float
    freq_hz: float
    period: float
    #: Index of the branch point after which it lies.
    after: int
    #: How it was located.
    located: str


#: The per-point fields of a cycle branch given as arrays (cycles.json's point keys).
_CYCLE_FLOATS = (
    "period",
    "freq_hz",
    "amplitude",
    "signal_max",
    "signal_min",
    "signal_mean",
    "max_multiplier",
    "stiffness",
    "condition",
    "defect",
)


@dataclass(frozen=True, eq=False)
class CycleBranch:
    """A branch of limit cycles (periodic orbits) of the nonlinear equations along one
    parameter, with their Floquet stability and bifurcations, as ``squeal cycles``.

    Every per-point array has one entry per branch point in continuation order (the rows of
    the command line's cycles.csv, and more of cycles.json's point fields).
    """

    model: str
    #: The continued parameter, its unit and the range it was followed in.
    param: str
    unit: str
    range: tuple[float, float]
    #: The analysed signal (the model's) and its unit: ``amplitude`` is of it.
    signal: str
    signal_unit: str
    #: ``"hopf"`` or ``"orbit"`` (a time history's limit cycle), and the parameter value there.
    start: str
    start_value: float
    #: Shooting segments per period.
    segments: int
    values: np.ndarray
    period: np.ndarray
    freq_hz: np.ndarray
    #: Half the peak-to-peak range of the signal over the orbit, its extremes and mean.
    amplitude: np.ndarray
    signal_max: np.ndarray
    signal_min: np.ndarray
    signal_mean: np.ndarray
    #: Largest |μ| of the nontrivial Floquet multipliers.
    max_multiplier: np.ndarray
    #: 1.0 orbitally stable, 0.0 unstable, nan within the tolerance of the unit circle.
    stable: np.ndarray
    #: The nontrivial multipliers of each point (complex, largest |μ| first).
    multipliers: list[np.ndarray]
    steps_per_period: np.ndarray
    stiffness: np.ndarray
    newton_iterations: np.ndarray
    condition: np.ndarray
    defect: np.ndarray
    rim_separation: np.ndarray
    full_separation: np.ndarray
    special_points: list[CycleSpecialPoint]
    #: The primary operating points beside the branch: parameter value, signal, stability in
    #: the equations the cycles solve and in the linearization (1.0, 0.0, nan).
    equilibrium_values: np.ndarray
    equilibrium_signal: np.ndarray
    equilibrium_stable: np.ndarray
    equilibrium_linearized_stable: np.ndarray
    #: The Hopf point the branch started from (``start="hopf"``), else None.
    hopf_point: HopfPoint | None
    #: Why the branch ended.
    stop: str
    notes: list[str]
    n_points: int
    n_stable: int
    n_unstable: int
    _json: dict = field(repr=False)

    @classmethod
    def _from_native(cls, model: str, meta: Mapping[str, Any]) -> "CycleBranch":
        j = meta["body"]
        pts = j["points"]
        ops = j["operating_points"]

        def col(key: str) -> np.ndarray:
            return np.array([_num(p[key]) for p in pts], dtype=np.float64)

        floats = {k: col(k) for k in _CYCLE_FLOATS}
        h = j["hopf_point"]
        return cls(
            model=model,
            param=j["param"],
            unit=j["param_unit"],
            range=(_num(j["range"][0]), _num(j["range"][1])),
            signal=j["signal"],
            signal_unit=j["signal_unit"],
            start=j["start"],
            start_value=_num(j["start_value"]),
            segments=int(j["segments"]),
            values=col("value"),
            stable=np.array([_tri(p["stable"]) for p in pts], dtype=np.float64),
            multipliers=[
                np.array([complex(_num(m["re"]), _num(m["im"])) for m in p["multipliers"]])
                for p in pts
            ],
            steps_per_period=np.array([p["steps_per_period"] for p in pts], dtype=np.int64),
            newton_iterations=np.array([p["newton_iterations"] for p in pts], dtype=np.int64),
            rim_separation=np.array([p["rim_separation"] for p in pts], dtype=bool),
            full_separation=np.array([p["full_separation"] for p in pts], dtype=bool),
            special_points=[
                CycleSpecialPoint(
                    kind=s["kind"],
                    value=_num(s["point"]["value"]),
                    amplitude=_num(s["point"]["amplitude"]),
                    freq_hz=_num(s["point"]["freq_hz"]),
                    period=_num(s["point"]["period"]),
                    after=int(s["after"]),
                    located=s["located"],
                )
                for s in j["special_points"]
            ],
            equilibrium_values=np.array([_num(e["value"]) for e in ops], dtype=np.float64),
            equilibrium_signal=np.array([_num(e["signal"]) for e in ops], dtype=np.float64),
            equilibrium_stable=np.array([_tri(e["stable"]) for e in ops], dtype=np.float64),
            equilibrium_linearized_stable=np.array(
                [_tri(e["linearized_stable"]) for e in ops], dtype=np.float64
            ),
            hopf_point=None if h is None else HopfPoint._from_json(h),
            stop=j["stop"],
            notes=list(j["notes"]),
            n_points=int(j["n_points"]),
            n_stable=int(j["n_stable"]),
            n_unstable=int(j["n_unstable"]),
            _json=j,
            **floats,
        )

    def to_dict(self) -> dict[str, Any]:
        """The keys of the command line's cycles.json after its stamp: the branch (``param``,
        ``range``, ``signal``, ``signal_unit``, ``start``, ``start_value``, ``segments``,
        ``points``, ``special_points``, ``operating_points``, ``stop``, ``notes``),
        ``param_unit``, ``n_points``, ``n_stable``, ``n_unstable``, ``hopf_point``."""
        return copy.deepcopy(self._json)

    def to_pandas(self) -> "pandas.DataFrame":
        """One row per branch point with the columns of the command line's cycles.csv:
        ``<param>``, ``period``, ``freq_hz``, ``amplitude``, ``max_multiplier``, ``stable``
        (1.0, 0.0, nan), ``signal_mean``, ``steps_per_period``, ``rim_separation`` (needs
        pandas)."""
        pd = _optional("pandas", "CycleBranch.to_pandas()")
        return pd.DataFrame(
            {
                self.param: self.values,
                "period": self.period,
                "freq_hz": self.freq_hz,
                "amplitude": self.amplitude,
                "max_multiplier": self.max_multiplier,
                "stable": self.stable,
                "signal_mean": self.signal_mean,
                "steps_per_period": self.steps_per_period,
                "rim_separation": self.rim_separation,
            }
        )
