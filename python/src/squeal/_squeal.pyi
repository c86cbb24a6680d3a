"""Type stubs of ``squeal._squeal``, the native (Rust) half of the package. Use the public API
in :mod:`squeal` instead: this module's results are JSON text and ``bytearray``s of
native-endian numbers that :mod:`squeal` turns into result classes and NumPy arrays."""

from typing import Callable, Optional, Sequence, Tuple, Union

_Interval = Optional[Tuple[str, float, float]]
_Axis = Union[Tuple[str, float, float, int], Tuple[str, Sequence[float]]]
_Progress = Optional[Callable[[str, int, int], Optional[bool]]]
_Arrays = dict[str, bytearray]

VERSION: str
DEFAULT_MODEL: str
DEFAULT_MODE_AMPLITUDE: float
MAX_GRID_POINTS: int
MAX_HISTORY_VALUES: int

def models() -> list[tuple[str, str]]:
    """Every model: ``(name, one-line description)``."""

def _bench_map(
    study: Study, x: _Axis, y: _Axis, count: str, threads: int, repeat: int
) -> list[float]:
    """The map of ``study.map(x, y, count, threads)`` computed ``repeat`` times in Rust alone;
    the seconds each took."""

class Study:
    """A model with a resolved, validated parameter set."""

    def __init__(
        self, model: str, params: list[tuple[str, float | str]], params_file: Optional[str] = None
    ) -> None: ...
    @property
    def model(self) -> str: ...
    @property
    def doc(self) -> str: ...
    def params(self) -> list[tuple[str, str, str, float, str, float]]:
        """``(name, unit, doc, default, constraint, value)`` per parameter."""
    def with_params(self, params: list[tuple[str, float | str]]) -> Study: ...
    def dofs(self) -> list[tuple[str, str, str, str]]:
        """``(name, unit, kind, doc)`` per DOF and first-order state."""
    def outputs(self) -> list[tuple[str, str, str]]:
        """``(name, unit, doc)`` per output."""
    def default_map_axes(
        self,
    ) -> Optional[Tuple[Tuple[str, list[float]], Tuple[str, list[float]]]]: ...
    def default_sweep_axis(self) -> Optional[Tuple[str, list[float]]]: ...
    def default_columns(self) -> list[str]: ...
    def valid_columns(self) -> list[str]: ...
    def signal(self) -> Tuple[str, str]: ...
    def operating_points(self) -> str:
        """JSON list of operating points."""
    def modes(self) -> str:
        """JSON list of mode sets."""
    def sensitivities(self, modes: Optional[int]) -> str:
        """JSON of the eigenvalue sensitivities."""
    def montecarlo(
        self,
        scatter: str,
        samples: Optional[int],
        seed: int,
        sampler: str,
        threads: Optional[int],
        progress: _Progress,
    ) -> str:
        """JSON of the Monte Carlo study, its per-sample rows included."""
    def map(
        self, x: _Axis, y: _Axis, count: str, threads: Optional[int], progress: _Progress
    ) -> Tuple[str, _Arrays]: ...
    def sweep(self, param: _Axis, progress: _Progress) -> Tuple[str, _Arrays]: ...
    def simulate(
        self,
        t_end: float,
        dt: float | None,
        method: str,
        rtol: float,
        atol: float,
        mode_amplitude: Optional[float],
        perturb: Optional[Tuple[str, float]],
        initial_state: Optional[list[tuple[str, float]]],
        outputs: Optional[list[str]],
        every: Optional[int],
        fit_window: Optional[Tuple[float, float]],
        progress: _Progress,
    ) -> Tuple[str, _Arrays]: ...
    def ensemble(
        self,
        param: _Axis,
        t_end: float,
        dt: float | None,
        method: str,
        rtol: float,
        atol: float,
        mode_amplitude: Optional[float],
        perturb: Optional[Tuple[str, float]],
        initial_state: Optional[list[tuple[str, float]]],
        fit_window: Optional[Tuple[float, float]],
        threads: Optional[int],
        progress: _Progress,
    ) -> str: ...
    def continuation(
        self,
        param: _Interval,
        output: Optional[str],
        max_points: Optional[int],
        resolution: Optional[int],
        progress: _Progress,
    ) -> Tuple[str, _Arrays]:
        """``(meta JSON, arrays)``: the meta's ``body`` is continuation.json's keys after the
        stamp, ``unknowns`` the names of the columns of ``x``; the arrays are continuation.csv's
        rows (``values``, ``x``, ``quantity``, ``max_real``, ``freq_hz``, ``stable``,
        ``n_unstable``, ``compressive``, ``residual``). ``None`` options: the library's
        defaults."""
    def boundary(
        self,
        x: _Interval,
        y: _Interval,
        max_points: Optional[int],
        resolution: Optional[int],
        edge_resolution: Optional[int],
        progress: _Progress,
    ) -> Tuple[str, _Arrays]:
        """``(meta JSON, arrays)``: the meta's ``body`` is boundary.json's keys after the stamp,
        ``onset`` the onset per curve point; the arrays are boundary.csv's rows (``curve``,
        ``x``, ``y``, ``freq_hz``, ``omega``, ``l1``)."""
    def cycles(
        self,
        param: _Interval,
        start_from: str,
        hopf: int,
        at: Optional[float],
        amplitude: Optional[float],
        t_end: Optional[float],
        dt: Optional[float],
        segments: Optional[int],
        steps_per_period: Optional[int],
        max_steps_per_period: Optional[int],
        max_points: Optional[int],
        progress: _Progress,
    ) -> str:
        """Meta JSON: ``body`` is cycles.json's keys after the stamp, ``request`` the settings
        used."""
