"""tetraj: time-energy optimal timing of robot tool paths with a uniform-speed section.

The numerical core (kinematics, dynamics, the jerk-continuous path profile and the parallel PSO)
is the C++ extension :mod:`tetraj._core`; this package builds it from configuration files and
formats its results.

Examples
--------
>>> import tetraj
>>> problem = tetraj.load("examples/paper.toml")            # doctest: +SKIP
>>> ev = problem.evaluate(10.498, 8.394, 0.568)              # doctest: +SKIP
>>> ev.J, ev.feasible, ev.binding.label                      # doctest: +SKIP
"""

import time as _time

_import_started = _time.perf_counter()

try:
    from . import _core
except ImportError as e:  # no fallback: the package is unusable without its extension
    raise ImportError(
        "tetraj._core (the compiled extension) cannot be imported: build it with "
        "`pip install .` or, for development, cmake -DTETRAJ_PYTHON_INPLACE=ON "
        f"(original error: {e})"
    ) from e

from .batch import Batch, BatchItemError, Outcome, plan_batch, plan_config, plan_many  # noqa: E402 (after timing the import of _core)
from .config import ConfigError  # noqa: E402 (after timing the import of _core)
from .problem import Problem, load  # noqa: E402 (after timing the import of _core)
from .results import Binding, Evaluation, Result, TimingEvaluation, Trajectory  # noqa: E402 (after timing the import of _core)

__version__: str = _core.__version__

# One hierarchy (docs/errors.md): TetrajError(RuntimeError) is the base of every tetraj error;
# InputError(TetrajError, ValueError) is bad input (the core's std::invalid_argument), ConfigError
# (InputError) a bad configuration, PathError(TetrajError, ValueError) a path the robot cannot follow.
TetrajError = _core.Error
InputError = _core.InputError
PathError = _core.PathError

__all__ = [
    "__version__",
    "TetrajError",
    "InputError",
    "PathError",
    "ConfigError",
    "load",
    "Problem",
    "Evaluation",
    "Binding",
    "Result",
    "Trajectory",
    "TimingEvaluation",
    "plan_many",
    "plan_batch",
    "plan_config",
    "Outcome",
    "Batch",
    "BatchItemError",
]

#: Seconds spent importing tetraj (the extension, numpy and the package), for ``tetraj plan``'s
#: time-by-phase line.
_import_seconds: float = _time.perf_counter() - _import_started
