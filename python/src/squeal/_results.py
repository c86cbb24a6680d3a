"""Result types of the analyses.

Units are the paper's throughout: lb, in, s, rad (pressure psi, frequency Hz, growth rate and
real parts of eigenvalues 1/s, imaginary parts rad/s). A value that is undefined (the
frequency where no operating point was found, a growth rate that could not be fitted) is
``nan`` in arrays and ``None`` where a single optional value is expected. The numbers are the
Rust analyses' own, bit for bit the ones the command line writes.
"""

from __future__ import annotations

import importlib
import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Iterator, Mapping, Sequence

import numpy as np

if TYPE_CHECKING:  # optional dependencies, imported when a conversion asks for them
    import pandas
    import xarray

__all__ = [
    "ModelInfo",
    "Param",
    "Dof",
    "Output",
    "Axis",
    "Eigenvalues",
    "OperatingPoint",
    "SharedLoad",
    "FamilyInfo",
    "Mode",
    "ModeSet",
    "StabilityMap",
    "PointSummary",
    "Sweep",
    "LimitCycle",
    "SimSummary",
    "Spectrum",
    "Simulation",
    "EnsembleMember",
    "Ensemble",
    "ModeSensitivity",
    "Sensitivities",
]

#: The per-point columns of a map or sweep, in the order of the command line's map.csv and
#: sweep.csv (after the axis columns).
SUMMARY_FIELDS = (
    "n_operating_points",
    "max_real",
    "freq_hz",
    "damping_ratio",
    "unstable",
    "max_residual",
    "family",
)


def _optional(module: str, what: str) -> Any:
    """Import the optional dependency `module` for `what`, or say how to install it."""
    try:
        return importlib.import_module(module)
    except ImportError as e:
        raise ImportError(
            f"{what} needs the optional package `{module}`, which is not installed "
            f"(pip install {module})"
        ) from e


def _num(v: Any) -> float:
    """A JSON number (``null`` for an undefined value) as a float (``nan``)."""
    return math.nan if v is None else float(v)


def _opt(v: Any) -> float | None:
    return None if v is None else float(v)


def _f64(a: Mapping[str, bytearray], key: str) -> np.ndarray:
    return np.frombuffer(a[key], dtype=np.float64)


def _i64(a: Mapping[str, bytearray], key: str) -> np.ndarray:
    return np.frombuffer(a[key], dtype=np.int64)


def _u8(a: Mapping[str, bytearray], key: str) -> np.ndarray:
    return np.frombuffer(a[key], dtype=np.uint8)


def _families(codes: np.ndarray, labels: Sequence[str]) -> np.ndarray:
    """Family codes (0: none, k: ``labels[k - 1]``) as an object array of labels and None."""
    table = np.array([None, *labels], dtype=object)
    return table[codes]


class ModelInfo(tuple):
    """A model of the registry: ``(name, doc)``."""

    __slots__ = ()

    def __new__(cls, name: str, doc: str) -> "ModelInfo":
        return super().__new__(cls, (name, doc))

    @property
    def name(self) -> str:
        """The model's name, as ``squeal.Model(name)`` and ``squeal --model`` take it."""
        return self[0]

    @property
    def doc(self) -> str:
        """One-line description."""
        return self[1]

    def __repr__(self) -> str:
        return f"ModelInfo(name={self.name!r}, doc={self.doc!r})"


@dataclass(frozen=True)
class Param:
    """One model parameter and its value in a :class:`~squeal.Model`."""

    name: str
    #: Unit as written in the model text (``"psi"``, ``"lb/in"``, ``"-"``).
    unit: str
    #: One-line description from the model text.
    doc: str
    #: Default value from the model text (the value ``squeal params`` lists).
    default: float
    #: ``"finite"``, ``"positive"`` or ``"nonnegative"``.
    constraint: str
    #: Value in this model (defaults, then the parameter file, then the overrides).
    value: float


@dataclass(frozen=True)
class Dof:
    """A degree of freedom (second order) or first-order state of a model, in state order."""

    name: str
    unit: str
    #: ``"translation"``, ``"rotation"`` or ``"first_order"``.
    kind: str
    doc: str


@dataclass(frozen=True)
class Output:
    """A named derived quantity of a model (e.g. ``F_rod``, the brake-rod load)."""

    name: str
    unit: str
    doc: str


@dataclass(frozen=True, eq=False)
class Axis:
    """The values of one parameter along a map, sweep or ensemble axis."""

    name: str
    values: np.ndarray

    def __iter__(self) -> Iterator[Any]:
        # so that an Axis can be passed wherever ``(name, values)`` is accepted
        return iter((self.name, self.values))


@dataclass(frozen=True, eq=False)
class Eigenvalues:
    """Eigenvalues ``λ = re + i·im`` of the linearization (paper Eq. 39), one per conjugate pair
    (``im ≥ 0``), least stable first.

    ``np.asarray(eigs)`` is the complex array of λ.
    """

    #: Real parts (1/s); > 0 means growth.
    re: np.ndarray
    #: Imaginary parts (rad/s).
    im: np.ndarray
    #: Frequencies ``|im|/2π`` (Hz).
    freq_hz: np.ndarray
    #: Damping ratios ``−re/|λ|`` (−); ``nan`` for λ = 0.
    damping_ratio: np.ndarray

    @classmethod
    def _from_json(cls, eigs: Sequence[Mapping[str, Any]]) -> "Eigenvalues":
        col = lambda k: np.array([_num(e[k]) for e in eigs], dtype=np.float64)  # noqa: E731
        return cls(col("re"), col("im"), col("freq_hz"), col("damping_ratio"))

    @property
    def values(self) -> np.ndarray:
        """The complex eigenvalues λ (1/s)."""
        return self.re + 1j * self.im

    def __len__(self) -> int:
        return len(self.re)

    def __array__(self, dtype: Any = None, copy: Any = None) -> np.ndarray:
        v = self.values
        return v if dtype is None else v.astype(dtype)

    def to_pandas(self) -> "pandas.DataFrame":
        """A DataFrame with columns ``re, im, freq_hz, damping_ratio`` (needs pandas)."""
        pd = _optional("pandas", "Eigenvalues.to_pandas()")
        return pd.DataFrame(
            {
                "re": self.re,
                "im": self.im,
                "freq_hz": self.freq_hz,
                "damping_ratio": self.damping_ratio,
            }
        )


@dataclass(frozen=True, eq=False)
class OperatingPoint:
    """A steady-state operating point (paper Eq. 35) with its linearization's eigenvalues."""

    #: State components by name in state order: the DOFs, their rates ``<dof>_dot``, the
    #: first-order states.
    state: dict[str, float]
    #: Relative residual of Eq. 35 at the solution.
    residual: float
    eigenvalues: Eigenvalues
    #: The model's named outputs at the point.
    outputs: dict[str, float]
    #: Whether the contact is compressive over the whole annulus (or the model has none).
    compressive: bool
    #: Smallest local compression ``a − R_o|b|`` over the contact patches (in), ``None``
    #: without contacts.
    min_contact_compression: float | None
    #: Whether this is the primary operating point (docs/conventions.md, "Operating points").
    primary: bool
    #: Whether no eigenvalue is growth (the analyses' stability tolerance); None when some
    #: eigenvalue is too small beside the spectral radius to classify (the reason in
    #: :attr:`stability_undetermined`).
    stable: bool | None
    #: The largest real part (1/s).
    max_real: float
    #: Why :attr:`stable` is None; None when the verdict is determined.
    stability_undetermined: str | None = None
    #: Whether the compression-only contact law is selected (a contact ``mode`` parameter
    #: such as single_wheel's ``contact_mode`` set to ``"partial"``, docs/contact.md).
    compression_only: bool = False
    #: In partial contact: the compression-only law and part of an annulus separated at the
    #: point; its linearization moves the contact boundary with the state.
    partial_contact: bool = False

    @classmethod
    def _from_json(cls, j: Mapping[str, Any]) -> "OperatingPoint":
        return cls(
            state={k: _num(v) for k, v in j["state"].items()},
            residual=_num(j["residual"]),
            eigenvalues=Eigenvalues._from_json(j["eigenvalues"]),
            outputs={k: _num(v) for k, v in j["outputs"].items()},
            compressive=bool(j["compressive"]),
            min_contact_compression=_opt(j["min_contact_compression"]),
            primary=bool(j["primary"]),
            stable=None if j["stable"] is None else bool(j["stable"]),
            max_real=_num(j["max_real"]),
            stability_undetermined=j["stability_undetermined"],
            compression_only=bool(j["compression_only"]),
            partial_contact=bool(j["partial_contact"]),
        )


@dataclass(frozen=True)
class SharedLoad:
    """The two instances' loads of a mode of a two-instance model (per unit mode amplitude)."""

    #: The load's name without the instance prefix (e.g. ``F_rod``) and its unit.
    name: str
    unit: str
    #: ``|F̂|`` of each instance.
    each: tuple[float, float]
    #: Phase of the second load relative to the first (deg).
    phase_deg: float
    #: ``|F̂_A + F̂_B|``, the load on what the instances share (the wheel pair's centre lug).
    shared: float
    #: ``shared / (|F̂_A| + |F̂_B|)``: 1 when the loads add, 0 when they cancel.
    ratio: float


@dataclass(frozen=True)
class FamilyInfo:
    """The family of a mode of a model with two instances (e.g. the wheel pair)."""

    #: ``"in-phase"``, ``"out-of-phase"`` or ``"localized"``.
    family: str
    #: ``in-phase``, ``out-of-phase`` or ``<instance>-only``.
    label: str
    #: The phase DOF (without the instance prefix) the classification compares.
    phase_dof: str
    #: Phase of the second instance's phase DOF relative to the first's (deg).
    phase_deg: float
    #: The phase DOF's amplitude in each instance (per unit mode amplitude).
    phase_amplitude: tuple[float, float]
    loads: SharedLoad | None

    @classmethod
    def _from_json(cls, j: Mapping[str, Any] | None) -> "FamilyInfo | None":
        if j is None:
            return None
        loads = j["loads"]
        return cls(
            family=j["family"],
            label=j["label"],
            phase_dof=j["phase_dof"],
            phase_deg=_num(j["phase_deg"]),
            phase_amplitude=(_num(j["phase_amplitude"][0]), _num(j["phase_amplitude"][1])),
            loads=None
            if loads is None
            else SharedLoad(
                name=loads["name"],
                unit=loads["unit"],
                each=(_num(loads["each"][0]), _num(loads["each"][1])),
                phase_deg=_num(loads["phase_deg"]),
                shared=_num(loads["shared"]),
                ratio=_num(loads["ratio"]),
            ),
        )


@dataclass(frozen=True, eq=False)
class Mode:
    """One mode of the linearization (paper Eqs. 39–42)."""

    #: Real part of the eigenvalue (1/s).
    re: float
    #: Imaginary part (rad/s).
    im: float
    freq_hz: float
    damping_ratio: float
    #: Complex mode-shape component per DOF of :attr:`ModeSet.dofs`, normalized per DOF kind
    #: (:attr:`ModeSet.normalization`).
    shape: np.ndarray
    #: ``|shape|`` per DOF.
    amplitude: np.ndarray
    #: Phase of each component (deg, in (−180, 180]).
    phase_deg: np.ndarray
    #: Share of the mode's kinetic energy per DOF (0 for first-order states).
    energy: np.ndarray
    #: The DOFs that dominate the mode (by kinetic-energy share), largest first.
    dominant_dofs: list[str]
    #: Family of the mode of a model with two instances, else None.
    family: FamilyInfo | None

    @property
    def eigenvalue(self) -> complex:
        """λ = re + i·im (1/s)."""
        return complex(self.re, self.im)

    @classmethod
    def _from_json(cls, j: Mapping[str, Any]) -> "Mode":
        e = j["eigen"]
        shape = np.array([complex(_num(a), _num(b)) for a, b in j["shape"]], dtype=np.complex128)
        arr = lambda v: np.array(  # noqa: E731
            [math.nan] * len(shape) if v is None else [_num(x) for x in v], dtype=np.float64
        )
        return cls(
            re=_num(e["re"]),
            im=_num(e["im"]),
            freq_hz=_num(e["freq_hz"]),
            damping_ratio=_num(e["damping_ratio"]),
            shape=shape,
            amplitude=arr(j["amplitude"]),
            phase_deg=arr(j["phase_deg"]),
            energy=arr(j["energy"]),
            dominant_dofs=list(j["dominant_dofs"]),
            family=FamilyInfo._from_json(j["family"]),
        )


@dataclass(frozen=True, eq=False)
class ModeSet:
    """The modes at one operating point, in the order of its eigenvalues (least stable first)."""

    #: ``(name, unit)`` of each DOF, in the order of :attr:`Mode.shape`.
    dofs: list[tuple[str, str]]
    point: OperatingPoint
    modes: list[Mode]
    #: How the shapes are normalized.
    normalization: str

    @classmethod
    def _from_json(cls, j: Mapping[str, Any]) -> "ModeSet":
        return cls(
            dofs=[(n, u) for n, u in j["dofs"]],
            point=OperatingPoint._from_json(j["point"]),
            modes=[Mode._from_json(m) for m in j["modes"]],
            normalization=j["normalization"],
        )


def _summary_frame(index: Mapping[str, np.ndarray], s: Any) -> "pandas.DataFrame":
    pd = _optional("pandas", f"{type(s).__name__}.to_pandas()")
    cols: dict[str, Any] = dict(index)
    for f in SUMMARY_FIELDS:
        cols[f] = np.ravel(getattr(s, f))
    return pd.DataFrame(cols)


@dataclass(frozen=True, eq=False)
class StabilityMap:
    """A stability map over two parameters (paper Fig. 4): at every grid point the primary
    operating point's least stable eigenvalue and the number of operating points found.

    Every grid array has shape ``(len(y_values), len(x_values))``: ``a[iy, ix]`` is the point
    ``(x_values[ix], y_values[iy])``.
    """

    model: str
    #: Name and unit of the horizontal axis' parameter.
    x: str
    x_unit: str
    x_values: np.ndarray
    #: Name and unit of the vertical axis' parameter.
    y: str
    y_unit: str
    y_values: np.ndarray
    #: Operating points found (0: none).
    n_operating_points: np.ndarray
    #: Largest real part of the primary point's eigenvalues (1/s), nan without one.
    max_real: np.ndarray
    #: Frequency of that eigenvalue (Hz).
    freq_hz: np.ndarray
    #: Its damping ratio (−).
    damping_ratio: np.ndarray
    #: Whether the primary point is unstable.
    unstable: np.ndarray
    #: Largest Eq. 35 residual among the operating points.
    max_residual: np.ndarray
    #: Family of the most unstable mode at unstable points of a two-instance model, else None.
    family: np.ndarray
    #: Grid points, points with an operating point, unstable points.
    n_points: int
    n_with_operating_point: int
    n_unstable: int

    @classmethod
    def _from_native(
        cls, model: str, units: Mapping[str, str], meta: Mapping[str, Any], a: Mapping[str, Any]
    ) -> "StabilityMap":
        xs, ys = _f64(a, "x_values"), _f64(a, "y_values")
        shape = (len(ys), len(xs))
        grid = lambda v: v.reshape(shape)  # noqa: E731
        n, found, unstable = meta["counts"]
        return cls(
            model=model,
            x=meta["x"],
            x_unit=units.get(meta["x"], ""),
            x_values=xs,
            y=meta["y"],
            y_unit=units.get(meta["y"], ""),
            y_values=ys,
            n_operating_points=grid(_i64(a, "n_operating_points")),
            max_real=grid(_f64(a, "max_real")),
            freq_hz=grid(_f64(a, "freq_hz")),
            damping_ratio=grid(_f64(a, "damping_ratio")),
            unstable=grid(_u8(a, "unstable").astype(bool)),
            max_residual=grid(_f64(a, "max_residual")),
            family=grid(_families(_u8(a, "family"), meta["family_labels"])),
            n_points=int(n),
            n_with_operating_point=int(found),
            n_unstable=int(unstable),
        )

    def to_pandas(self) -> "pandas.DataFrame":
        """One row per grid point, x fastest, with the columns of the command line's map.csv:
        ``<x>, <y>, n_operating_points, max_real, freq_hz, damping_ratio, unstable,
        max_residual, family`` (needs pandas)."""
        gx, gy = np.meshgrid(self.x_values, self.y_values)
        return _summary_frame({self.x: gx.ravel(), self.y: gy.ravel()}, self)

    def to_xarray(self) -> "xarray.Dataset":
        """A Dataset with one variable per grid array over the dimensions ``(<y>, <x>)``,
        named after the parameters, with their units as attributes (needs xarray)."""
        xr = _optional("xarray", "StabilityMap.to_xarray()")
        dims = (self.y, self.x)
        data = {f: (dims, getattr(self, f)) for f in SUMMARY_FIELDS}
        ds = xr.Dataset(
            data,
            coords={
                self.x: (self.x, self.x_values, {"units": self.x_unit}),
                self.y: (self.y, self.y_values, {"units": self.y_unit}),
            },
            attrs={"model": self.model},
        )
        for f, unit in (("max_real", "1/s"), ("freq_hz", "Hz"), ("damping_ratio", "-")):
            ds[f].attrs["units"] = unit
        return ds


@dataclass(frozen=True, eq=False)
class PointSummary:
    """One operating point found at a value of a sweep."""

    #: Relative residual of Eq. 35.
    residual: float
    eigenvalues: Eigenvalues
    #: Whether it is the primary operating point of its value.
    primary: bool
    #: Family of its most unstable mode (two-instance models, unstable points), else None.
    family: str | None


@dataclass(frozen=True, eq=False)
class Sweep:
    """A one-parameter sweep (root locus): at every value all operating points with their
    eigenvalues, and the same per-value summary as a map."""

    model: str
    #: Name and unit of the swept parameter.
    param: str
    unit: str
    values: np.ndarray
    n_operating_points: np.ndarray
    max_real: np.ndarray
    freq_hz: np.ndarray
    damping_ratio: np.ndarray
    unstable: np.ndarray
    max_residual: np.ndarray
    family: np.ndarray
    #: Per value, every operating point found there.
    operating_points: list[list[PointSummary]]
    #: Values, values with an operating point, unstable values.
    n_points: int
    n_with_operating_point: int
    n_unstable: int

    @classmethod
    def _from_native(
        cls, model: str, units: Mapping[str, str], meta: Mapping[str, Any], a: Mapping[str, Any]
    ) -> "Sweep":
        values = _f64(a, "values")
        labels = meta["family_labels"]
        op_index = _i64(a, "op_index")
        op_res, op_prim = _f64(a, "op_residual"), _u8(a, "op_primary")
        op_fam = _families(_u8(a, "op_family"), labels)
        eig_op = _i64(a, "eig_op")
        cuts = np.searchsorted(eig_op, np.arange(1, len(op_index)))
        eig = [
            np.split(_f64(a, k), cuts)
            for k in ("eig_re", "eig_im", "eig_freq_hz", "eig_damping_ratio")
        ]
        points: list[list[PointSummary]] = [[] for _ in values]
        for k, i in enumerate(op_index):
            points[i].append(
                PointSummary(
                    residual=float(op_res[k]),
                    eigenvalues=Eigenvalues(eig[0][k], eig[1][k], eig[2][k], eig[3][k]),
                    primary=bool(op_prim[k]),
                    family=op_fam[k],
                )
            )
        n, found, unstable = meta["counts"]
        return cls(
            model=model,
            param=meta["param"],
            unit=units.get(meta["param"], ""),
            values=values,
            n_operating_points=_i64(a, "n_operating_points"),
            max_real=_f64(a, "max_real"),
            freq_hz=_f64(a, "freq_hz"),
            damping_ratio=_f64(a, "damping_ratio"),
            unstable=_u8(a, "unstable").astype(bool),
            max_residual=_f64(a, "max_residual"),
            family=_families(_u8(a, "family"), labels),
            operating_points=points,
            n_points=int(n),
            n_with_operating_point=int(found),
            n_unstable=int(unstable),
        )

    def to_pandas(self) -> "pandas.DataFrame":
        """One row per value with the columns of the command line's sweep.csv (needs pandas)."""
        return _summary_frame({self.param: self.values}, self)

    def eigenvalues_to_pandas(self) -> "pandas.DataFrame":
        """One row per eigenvalue with the columns of the command line's eigenvalues.csv:
        ``<param>, operating_point, re, im, freq_hz, damping_ratio`` (needs pandas)."""
        pd = _optional("pandas", "Sweep.eigenvalues_to_pandas()")
        rows: dict[str, list[Any]] = {
            k: [] for k in (self.param, "operating_point", "re", "im", "freq_hz", "damping_ratio")
        }
        for v, ops in zip(self.values, self.operating_points):
            for j, op in enumerate(ops):
                e = op.eigenvalues
                rows[self.param].extend([v] * len(e))
                rows["operating_point"].extend([j] * len(e))
                for k in ("re", "im", "freq_hz", "damping_ratio"):
                    rows[k].extend(getattr(e, k))
        return pd.DataFrame(rows)

    def to_xarray(self) -> "xarray.Dataset":
        """A Dataset of the per-value summary over the dimension ``<param>`` (needs xarray)."""
        xr = _optional("xarray", "Sweep.to_xarray()")
        data = {f: (self.param, getattr(self, f)) for f in SUMMARY_FIELDS}
        return xr.Dataset(
            data,
            coords={self.param: (self.param, self.values, {"units": self.unit})},
            attrs={"model": self.model},
        )


@dataclass(frozen=True)
class LimitCycle:
    """A settled periodic oscillation of the analysed signal."""

    #: Half the peak-to-peak range (the signal's unit).
    amplitude: float
    #: Fundamental frequency (Hz).
    freq_hz: float
    #: Centre: the mean over the last half of the record.
    mean: float
    #: Time (s) from which every cycle's amplitude stays within 1 % of ``amplitude``.
    t_settled: float


@dataclass(frozen=True)
class SimSummary:
    """Summary of one time history: growth, frequency and limit cycle of the signal the model
    declares (the brake-rod load of the paper's models). The fields of the command line's
    simulate.json (``signal_amplitude`` also as ``rod_load_amplitude`` where the signal is the
    rod load)."""

    #: Exponential growth rate of the signal's envelope (1/s); < 0 decays.
    growth_rate: float
    #: R² of the log-linear envelope fit.
    growth_r_squared: float
    #: Window (s) of the envelope fit.
    growth_fit_window: tuple[float, float] | None
    #: Dominant frequency of the signal's spectrum (Hz).
    dominant_freq_hz: float
    #: Half the peak-to-peak range of the signal over the final part of the run.
    signal_amplitude: float
    limit_cycle: LimitCycle | None
    #: First time (s) part of a contact annulus left contact (the rim separated), or None.
    #: Under the full-contact law the stress is tensile there; under the compression-only law
    #: that part carries no stress.
    rim_separation: float | None
    #: Why the integration stopped early (a non-finite state), or None.
    stopped: str | None
    #: Time reached (s).
    t_reached: float
    #: Integration steps taken (accepted steps of DOPRI).
    steps: int
    #: Rows of the time history.
    rows: int
    #: Decimation of the time history (every ``every``-th step).
    every: int
    #: Sample interval (s) and number of samples of the analysed signal.
    signal_dt: float
    signal_samples: int
    #: Re λ (1/s) and |Im λ|/2π (Hz) of the most unstable eigenvalue at the operating point.
    linear_growth_rate: float
    linear_freq_hz: float
    #: Highest natural frequency of the linearization (Hz).
    max_natural_freq_hz: float
    #: Whether the operating point is linearly unstable (None without one).
    linearly_unstable: bool | None
    #: Post-processing steps that could not be done, and why.
    notes: list[str] = field(default_factory=list)
    #: Why :attr:`growth_rate` is undefined (nan), e.g. too few cycles to fit; None when defined.
    growth_rate_reason: str | None = None
    #: First time (s) a contact patch separated completely (no point compressed, the forces
    #: exactly zero), or None.
    full_separation: float | None = None
    #: Whether the run used the compression-only contact law (docs/contact.md).
    compression_only: bool = False

    @classmethod
    def _from_json(cls, j: Mapping[str, Any]) -> "SimSummary":
        lc = j["limit_cycle"]
        w = j["growth_fit_window"]
        return cls(
            growth_rate=_num(j["growth_rate"]),
            growth_r_squared=_num(j["growth_r_squared"]),
            growth_fit_window=None if w is None else (_num(w[0]), _num(w[1])),
            dominant_freq_hz=_num(j["dominant_freq_hz"]),
            signal_amplitude=_num(j["signal_amplitude"]),
            limit_cycle=None
            if lc is None
            else LimitCycle(
                amplitude=_num(lc["amplitude"]),
                freq_hz=_num(lc["freq_hz"]),
                mean=_num(lc["mean"]),
                t_settled=_num(lc["t_settled"]),
            ),
            rim_separation=_opt(j["rim_separation"]),
            stopped=j["stopped"],
            t_reached=_num(j["t_reached"]),
            steps=int(j["steps"]),
            rows=int(j["rows"]),
            every=int(j["every"]),
            signal_dt=_num(j["signal_dt"]),
            signal_samples=int(j["signal_samples"]),
            linear_growth_rate=_num(j["linear_growth_rate"]),
            linear_freq_hz=_num(j["linear_freq_hz"]),
            max_natural_freq_hz=_num(j["max_natural_freq_hz"]),
            linearly_unstable=j["linearly_unstable"],
            notes=list(j["notes"]),
            growth_rate_reason=j.get("growth_rate_reason"),
            full_separation=_opt(j["full_separation"]),
            compression_only=bool(j["compression_only"]),
        )


@dataclass(frozen=True, eq=False)
class Spectrum:
    """One-sided amplitude spectrum of the analysed signal (Hann window, coherent-gain
    corrected), every bin."""

    signal: str
    unit: str
    freq_hz: np.ndarray
    amplitude: np.ndarray


@dataclass(frozen=True, eq=False)
class Simulation:
    """A time history of the nonlinear equations (paper Sec. IV.C).

    ``sim["F_rod"]`` is one column, ``sim["t"]`` the times; ``sim.values[i, j]`` is column
    ``columns[j]`` at ``t[i]``. The columns are those of the command line's
    time_history.csv (after ``t``), with the same names.
    """

    model: str
    #: Times (s) of the rows.
    t: np.ndarray
    #: Column names (states, ``<dof>_dot`` rates, ``<dof>_ddot`` accelerations, outputs).
    columns: list[str]
    #: Unit of each column.
    units: dict[str, str]
    #: The rows, shape ``(len(t), len(columns))``.
    values: np.ndarray
    summary: SimSummary
    spectrum: Spectrum
    #: ``"rk4"`` or ``"dopri"``.
    method: str
    #: How the initial state was formed (``{"mode_amplitude": a}``, ``{"perturb": ...}``, ...).
    start: dict[str, Any]
    #: The initial state, name → value.
    initial_state: dict[str, float]
    #: Warnings about the run (also issued as :class:`squeal.SquealWarning`).
    warnings: list[str]

    def __getitem__(self, name: str) -> np.ndarray:
        """The column `name` (``"t"``: the times)."""
        if name == "t":
            return self.t
        try:
            return self.values[:, self.columns.index(name)]
        except ValueError:
            raise KeyError(
                f"{name!r} is not a column of this time history (columns: t, "
                f"{', '.join(self.columns)})"
            ) from None

    def to_pandas(self) -> "pandas.DataFrame":
        """The rows as a DataFrame with the columns of time_history.csv: ``t`` then
        :attr:`columns` (needs pandas)."""
        pd = _optional("pandas", "Simulation.to_pandas()")
        df = pd.DataFrame(self.values, columns=self.columns)
        df.insert(0, "t", self.t)
        return df

    def to_xarray(self) -> "xarray.Dataset":
        """A Dataset with one variable per column over the dimension ``t``, units as
        attributes (needs xarray)."""
        xr = _optional("xarray", "Simulation.to_xarray()")
        data = {
            c: ("t", self.values[:, j], {"units": self.units[c]})
            for j, c in enumerate(self.columns)
        }
        return xr.Dataset(
            data, coords={"t": ("t", self.t, {"units": "s"})}, attrs={"model": self.model}
        )


@dataclass(frozen=True)
class EnsembleMember:
    """One run of an ensemble."""

    #: Value of the ensemble parameter.
    value: float
    #: Summary of the run, None if it could not start.
    summary: SimSummary | None
    #: Why the run failed or stopped early, else None.
    error: str | None


@dataclass(frozen=True, eq=False)
class Ensemble:
    """One time history (summary only) per value of a parameter."""

    model: str
    param: str
    unit: str
    values: np.ndarray
    members: list[EnsembleMember]

    def to_pandas(self) -> "pandas.DataFrame":
        """One row per member with the columns of the command line's ensemble.csv
        (``signal_amplitude`` is its ``rod_load_amplitude``) (needs pandas)."""
        pd = _optional("pandas", "Ensemble.to_pandas()")
        nan = math.nan
        rows = []
        for m in self.members:
            s = m.summary
            lc = s.limit_cycle if s else None
            rows.append(
                {
                    self.param: m.value,
                    "growth_rate": s.growth_rate if s else nan,
                    "dominant_freq_hz": s.dominant_freq_hz if s else nan,
                    "signal_amplitude": s.signal_amplitude if s else nan,
                    "limit_cycle_amplitude": lc.amplitude if lc else nan,
                    "limit_cycle_freq_hz": lc.freq_hz if lc else nan,
                    "limit_cycle_mean": lc.mean if lc else nan,
                    "rim_separation": (s.rim_separation if s and s.rim_separation is not None else nan),
                    "linear_growth_rate": s.linear_growth_rate if s else nan,
                    "linear_freq_hz": s.linear_freq_hz if s else nan,
                    "error": m.error,
                }
            )
        return pd.DataFrame(rows)


@dataclass(frozen=True, eq=False)
class ModeSensitivity:
    """The eigenvalue sensitivities of one mode of the primary operating point
    (docs/analyses-sensitivity.md): its levers, every parameter with a derivative, ranked by
    ``|p·dRe λ/dp|`` (largest first). The lever arrays are empty when the mode is not
    differentiated (:attr:`not_differentiated` says why)."""

    #: The eigenvalue: real part (1/s), imaginary part (rad/s), frequency (Hz), damping ratio.
    re: float
    im: float
    freq_hz: float
    damping_ratio: float
    #: Whether the mode grows (the analyses' stability tolerance).
    unstable: bool
    #: Eigenvalue condition number ``‖y‖ ‖v‖ / |yᵀ v|`` (balanced coordinates).
    condition: float
    #: Distance to the nearest other eigenvalue relative to ``|λ|``.
    relative_gap: float
    #: Why the mode is not differentiated (nearly defective or nearly repeated), else None.
    not_differentiated: str | None
    #: The levers' parameter names and units, ranked.
    names: list[str]
    units: list[str]
    #: Each lever's value in this model.
    value: np.ndarray
    #: ``dRe λ/dp`` (1/s per unit of p).
    d_re: np.ndarray
    #: ``dIm λ/dp / 2π``, the frequency's change (Hz per unit of p).
    d_freq_hz: np.ndarray
    #: ``p·dRe λ/dp`` (1/s): 1 % more of p moves Re λ by a hundredth of it.
    p_d_re: np.ndarray
    #: ``p·dIm λ/dp / 2π`` (Hz): 1 % more of p moves the frequency by a hundredth of it.
    p_d_freq_hz: np.ndarray

    @property
    def eigenvalue(self) -> complex:
        """λ = re + i·im (1/s)."""
        return complex(self.re, self.im)

    def __len__(self) -> int:
        return len(self.names)

    @classmethod
    def _from_json(cls, j: Mapping[str, Any]) -> "ModeSensitivity":
        e = j["eigen"]
        levers = j["levers"]
        col = lambda k: np.array([_num(x[k]) for x in levers], dtype=np.float64)  # noqa: E731
        return cls(
            re=_num(e["re"]),
            im=_num(e["im"]),
            freq_hz=_num(e["freq_hz"]),
            damping_ratio=_num(e["damping_ratio"]),
            unstable=bool(j["unstable"]),
            condition=_num(j["condition"]),
            relative_gap=_num(j["relative_gap"]),
            not_differentiated=j["not_differentiated"],
            names=[x["name"] for x in levers],
            units=[x["unit"] for x in levers],
            value=col("value"),
            d_re=col("d_re"),
            d_freq_hz=col("d_freq_hz"),
            p_d_re=col("p_d_re"),
            p_d_freq_hz=col("p_d_freq_hz"),
        )

    def to_pandas(self) -> "pandas.DataFrame":
        """One row per lever, ranked, with the lever columns of the command line's
        sensitivity.csv (``parameter, unit, value, d_re, d_freq_hz, p_d_re, p_d_freq_hz``)
        (needs pandas)."""
        pd = _optional("pandas", "ModeSensitivity.to_pandas()")
        return pd.DataFrame(
            {
                "parameter": self.names,
                "unit": self.units,
                "value": self.value,
                "d_re": self.d_re,
                "d_freq_hz": self.d_freq_hz,
                "p_d_re": self.p_d_re,
                "p_d_freq_hz": self.p_d_freq_hz,
            }
        )


@dataclass(frozen=True, eq=False)
class Sensitivities:
    """Eigenvalue sensitivities at the primary operating point (as ``squeal sensitivity``):
    per differentiated mode the derivative of its eigenvalue in every parameter with one,
    including the operating point's own shift ``dx*/dp``."""

    model: str
    #: The primary operating point.
    point: OperatingPoint
    #: The modes differentiated, least stable first.
    modes: list[ModeSensitivity]
    #: ``(name, unit)`` of the operating point's unknowns, the columns of :attr:`shift`.
    unknowns: list[tuple[str, str]]
    #: The parameters with a derivative, in declaration order: the rows of :attr:`shift`.
    params: list[str]
    #: ``dx*/dp``: ``shift[i, k]`` is the derivative of unknown ``k`` in parameter ``params[i]``
    #: (unit of the unknown per unit of the parameter).
    shift: np.ndarray
    #: Parameters without a derivative (discrete selectors), not levers.
    not_differentiable: list[str]
    #: How the derivatives were computed (one line).
    method: str

    @classmethod
    def _from_json(cls, model: str, j: Mapping[str, Any]) -> "Sensitivities":
        unknowns = [(n, u) for n, u in j["unknowns"]]
        shifts = j["shifts"]
        shift = np.array(
            [[_num(x) for x in s["d"]] for s in shifts], dtype=np.float64
        ).reshape(len(shifts), len(unknowns))
        return cls(
            model=model,
            point=OperatingPoint._from_json(j["point"]),
            modes=[ModeSensitivity._from_json(m) for m in j["modes"]],
            unknowns=unknowns,
            params=[s["name"] for s in shifts],
            shift=shift,
            not_differentiable=list(j["not_differentiable"]),
            method=j["method"],
        )


@dataclass(frozen=True)
class Proportion:
    """A fraction ``successes / trials`` with its Wilson 95 % interval ``[low, high]``."""

    successes: int
    trials: int
    value: float
    low: float
    high: float

    @classmethod
    def _from_json(cls, j: Mapping[str, Any] | None) -> "Proportion | None":
        if j is None:
            return None
        return cls(
            successes=int(j["successes"]),
            trials=int(j["trials"]),
            value=_num(j["value"]),
            low=_num(j["low"]),
            high=_num(j["high"]),
        )


@dataclass(frozen=True, eq=False)
class MonteCarlo:
    """A Monte Carlo squeal-propensity study (as ``squeal montecarlo``, docs/montecarlo.md):
    per sample of the scatter file's distributions the primary operating point's stability
    verdict and unstable modes; the propensity with its interval, the unstable frequencies
    per mode family, the rank correlations of the scattered parameters with squeal."""

    model: str
    #: The scatter file.
    scatter: str
    #: The scatter file's keys, in file order: the columns of :attr:`values`.
    keys: list[str]
    #: Each key's distribution, as the library describes it.
    distributions: list[str]
    #: ``random`` or ``sobol``.
    sampler: str
    seed: int
    #: How many samples ended how: ``samples``, ``stable``, ``unstable``, ``undetermined``,
    #: ``no_operating_point``, ``failed``, ``invalid``.
    counts: dict[str, int]
    #: Unstable / (stable + unstable) with its Wilson 95 % interval; ``None`` without verdicts.
    propensity: Proportion | None
    #: Per sample: its index (a pure function of seed and index gives its values).
    index: np.ndarray
    #: Per sample and key: the sampled value.
    values: np.ndarray
    #: Per sample: ``stable``, ``unstable``, ``undetermined``, ``no_operating_point``,
    #: ``failed`` or ``invalid``.
    outcome: list[str]
    #: Per sample: largest real part of the eigenvalues (1/s), nan without an operating point.
    max_real: np.ndarray
    #: Per sample: the frequency of that eigenvalue (Hz).
    max_real_freq_hz: np.ndarray
    #: Per sample: the most unstable oscillatory mode's frequency (Hz), nan if none.
    dominant_freq_hz: np.ndarray
    #: Per sample: that mode's family (``in-phase``, ``out-of-phase``, ``localized``) or ``None``.
    dominant_family: list[str | None]
    #: Histogram bin edges (Hz) of the unstable modes' frequencies.
    edges_hz: np.ndarray
    #: Per family, the count of unstable modes per bin.
    histogram: dict[str, np.ndarray]
    #: Per key: Spearman rank correlation with max Re λ and with the unstable indicator.
    drivers: dict[str, tuple[float, float]]
    #: ``(samples, propensity, low, high)`` after 1/8, 1/4, 1/2 and all of the samples.
    convergence: np.ndarray
    method: str

    @classmethod
    def _from_json(cls, j: Mapping[str, Any]) -> "MonteCarlo":
        rows = j["rows"]
        k = len(j["parameters"])

        def dominant(r: Mapping[str, Any]) -> Mapping[str, Any] | None:
            return r["unstable_modes"][0] if r["unstable_modes"] else None

        conv = []
        for c in j["convergence"]:
            p = Proportion._from_json(c["propensity"])
            conv.append(
                (c["samples"],) + ((p.value, p.low, p.high) if p else (math.nan,) * 3)
            )
        return cls(
            model=j["model"],
            scatter=j["scatter"],
            keys=[p["key"] for p in j["parameters"]],
            distributions=[p["distribution"] for p in j["parameters"]],
            sampler=j["sampler"],
            seed=int(j["seed"]),
            counts={n: int(v) for n, v in j["counts"].items()},
            propensity=Proportion._from_json(j["propensity"]),
            index=np.array([r["index"] for r in rows], dtype=np.int64),
            values=np.array(
                [[_num(v) for v in r["values"]] for r in rows], dtype=np.float64
            ).reshape(len(rows), k),
            outcome=[r["outcome"] for r in rows],
            max_real=np.array([_num(r["max_real"]) for r in rows], dtype=np.float64),
            max_real_freq_hz=np.array(
                [_num(r["max_real_freq_hz"]) for r in rows], dtype=np.float64
            ),
            dominant_freq_hz=np.array(
                [_num(d["freq_hz"]) if (d := dominant(r)) else math.nan for r in rows],
                dtype=np.float64,
            ),
            dominant_family=[
                d["family"] if (d := dominant(r)) else None for r in rows
            ],
            edges_hz=np.array([_num(e) for e in j["histogram"]["edges_hz"]]),
            histogram={
                f: np.array(c, dtype=np.int64) for f, c in j["histogram"]["families"]
            },
            drivers={
                d["key"]: (_num(d["with_max_real"]), _num(d["with_unstable"]))
                for d in j["drivers"]
            },
            convergence=np.array(conv, dtype=np.float64).reshape(len(conv), 4),
            method=j["method"],
        )

    def __repr__(self) -> str:
        p = self.propensity
        prop = (
            f"{p.value:.3f} [{p.low:.3f}, {p.high:.3f}]" if p else "no verdict"
        )
        return (
            f"MonteCarlo({self.model}, {self.counts['samples']} samples, "
            f"propensity {prop})"
        )
