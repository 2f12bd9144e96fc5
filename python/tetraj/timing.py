"""Any timing of the problem's path, evaluated by the core with the cost and limits of the plan.

:meth:`tetraj.Problem.evaluate_timing` wraps ``tetraj._core.evaluate_timing``: a timing given as path
speeds on an s-grid with constant path acceleration between gridpoints (the form TOPP-RA returns),
evaluated on the structured dynamics of the problem's joint path (friction included). Its result type,
:class:`TimingEvaluation`, lives with the other result types in :mod:`tetraj.results`.
"""

from .results import TimingEvaluation

__all__ = ["TimingEvaluation"]
