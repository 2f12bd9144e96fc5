"""Many plans, grouped by feature: :mod:`~tetraj.batch.run` (:func:`plan_batch`, :func:`plan_many`,
:func:`plan_config`, one :class:`Outcome` per problem), :mod:`~tetraj.batch.spec` (spec files and sweeps
expanded into plain-dict jobs), :mod:`~tetraj.batch.engines` (threads, processes, Dask, Ray),
:mod:`~tetraj.batch.table` (the resumable results table) and :mod:`~tetraj.batch.cli` (``tetraj batch``
and ``tetraj front``). See docs/batch.md.
"""

from .run import Batch, BatchItemError, Outcome, plan_batch, plan_config, plan_many, run_job

__all__ = ["Outcome", "Batch", "BatchItemError", "plan_batch", "plan_many", "plan_config", "run_job"]
