"""squeal — aircraft brake-squeal analysis (Liu, Gordon & Özbek, J. Aircraft 35(4), 1998) from
Python.

The analyses of the ``squeal`` command line as a library, on the same compiled models and the
same Rust code, so the numbers are bit for bit the command line's::

    import squeal

    squeal.models()                                   # the compiled models
    m = squeal.Model("single_wheel", params={"P_net": 300})
    m.params["mu_brk"]                                # name, unit, doc, default, value
    m.operating_points(), m.eigenvalues(), m.modes()
    fig4 = m.map(x=("P_net", 100, 3000, 59), y=("mu_brk", 0.1, 0.7, 49))
    fig4.max_real                                     # NumPy array, shape (49, 59)
    fig4.to_pandas(), fig4.to_xarray()                # if pandas / xarray are installed
    sim = m.with_params(mu_brk=0.7).simulate(t_end=0.5, dt=1e-5)
    sim["F_rod"], sim.summary.limit_cycle
    br = m.continuation("P_net", 100, 3000)          # operating points, folds, Hopf points
    br.hopf_points[0].freq_hz, br.hopf_points[0].l1
    b = m.boundary(x=("P_net", 100, 700), y=("mu_brk", 0.1, 0.7))   # Hopf curves
    cyc = m.cycles("mu_brk", 0.3, 0.4)               # limit-cycle branch from a Hopf point

Units are the paper's: lb, in, s, rad (pressure psi, frequency Hz). Errors are
:class:`SquealError` subclasses carrying the command line's messages; Ctrl-C interrupts a
running analysis.
"""

from __future__ import annotations

from . import _squeal
from ._errors import (
    AnalysisError,
    CancelledError,
    InputError,
    NoOperatingPointError,
    OutputError,
    RequestError,
    SquealError,
    SquealWarning,
)
from ._branches import (
    Boundary,
    BoundaryCurve,
    Codim2Point,
    Continuation,
    CycleBranch,
    CycleSpecialPoint,
    EdgeCrossing,
    FoldPoint,
    HopfPoint,
)
from ._model import AxisLike, IntervalLike, Model, Progress, models
from ._results import (
    Axis,
    Dof,
    Eigenvalues,
    Ensemble,
    EnsembleMember,
    FamilyInfo,
    LimitCycle,
    Mode,
    ModelInfo,
    ModeSensitivity,
    ModeSet,
    OperatingPoint,
    Output,
    Param,
    PointSummary,
    MonteCarlo,
    Proportion,
    Sensitivities,
    SharedLoad,
    SimSummary,
    Simulation,
    Spectrum,
    StabilityMap,
    Sweep,
)

#: The version of squeal this package was built from.
__version__: str = _squeal.VERSION
#: The model ``Model()`` analyses when no name is given.
DEFAULT_MODEL: str = _squeal.DEFAULT_MODEL
#: Largest number of grid points of a map, values of a sweep or runs of an ensemble.
MAX_GRID_POINTS: int = _squeal.MAX_GRID_POINTS
#: Largest number of values (rows × (1 + columns)) of a time history held in memory.
MAX_HISTORY_VALUES: int = _squeal.MAX_HISTORY_VALUES

__all__ = [
    "__version__",
    "DEFAULT_MODEL",
    "MAX_GRID_POINTS",
    "MAX_HISTORY_VALUES",
    "models",
    "Model",
    "AxisLike",
    "IntervalLike",
    "Progress",
    "SquealError",
    "RequestError",
    "InputError",
    "AnalysisError",
    "NoOperatingPointError",
    "OutputError",
    "CancelledError",
    "SquealWarning",
    "Axis",
    "Dof",
    "Eigenvalues",
    "Ensemble",
    "EnsembleMember",
    "FamilyInfo",
    "LimitCycle",
    "Mode",
    "ModelInfo",
    "ModeSensitivity",
    "ModeSet",
    "OperatingPoint",
    "Output",
    "Param",
    "PointSummary",
    "MonteCarlo",
    "Proportion",
    "Sensitivities",
    "SharedLoad",
    "SimSummary",
    "Simulation",
    "Spectrum",
    "StabilityMap",
    "Sweep",
    "Continuation",
    "HopfPoint",
    "FoldPoint",
    "Boundary",
    "BoundaryCurve",
    "EdgeCrossing",
    "Codim2Point",
    "CycleBranch",
    "CycleSpecialPoint",
]
