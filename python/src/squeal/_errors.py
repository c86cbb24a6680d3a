"""The exceptions and warnings squeal raises.

Every error of an analysis is a :class:`SquealError`; its class says what kind of failure it is
(the same kinds the command line maps to its exit codes) and its message is the one the
command line prints, with the inputs named by this API's keyword arguments (``dt`` where the
command line says ``--dt``, ``params`` for ``--set``, ``params_file`` for ``--params``).
Interrupting a running analysis with Ctrl-C raises :class:`KeyboardInterrupt`, as anywhere in
Python.
"""

from __future__ import annotations

__all__ = [
    "SquealError",
    "RequestError",
    "InputError",
    "AnalysisError",
    "NoOperatingPointError",
    "OutputError",
    "CancelledError",
    "SquealWarning",
]


class SquealError(Exception):
    """Base class of every error squeal raises."""


class RequestError(SquealError, ValueError):
    """A request value outside its allowed range or of the wrong form: a time step ≤ 0, a
    grid that is too large, two map axes over the same parameter, a malformed axis."""


class InputError(SquealError, ValueError):
    """Input naming something that does not exist or cannot be used: an unknown model,
    parameter, state or output, an unreadable or invalid parameter file, parameter values
    that violate the model's constraints."""


class AnalysisError(SquealError):
    """The analysis itself failed: a solver did not converge, a result is not finite."""


class NoOperatingPointError(AnalysisError):
    """The model has no operating point at the parameters; the message says why."""


class OutputError(SquealError):
    """The results could not be kept (e.g. a time history too large for memory)."""


class CancelledError(SquealError):
    """The progress callback returned ``False``."""


class SquealWarning(UserWarning):
    """A warning about a run (e.g. a time step too long for the model's highest natural
    frequency), the one the command line prints as ``warning: ...``."""
