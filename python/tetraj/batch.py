"""Many plans from Python: a thread pool over the core (which releases the GIL during a PSO run).

:func:`plan_many` runs :meth:`tetraj.Problem.optimize` for many problems on a
``concurrent.futures.ThreadPoolExecutor``; :func:`plan_config` is the unit of work for process pools
and cluster engines (Ray, Dask: see the README), a plain module-level function that takes a
configuration (file or dict) and returns a picklable :class:`tetraj.Result`.

A seed gives the same result whatever the thread count (the PSO's guarantee), so a batch gives
exactly the results of the same plans run one after the other.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any, Union

from .config import ConfigError
from .problem import Problem, Result, load

__all__ = ["plan_many", "plan_config"]

#: What a batch item may be: a Problem, a TOML file, or a configuration dict.
Item = Union[Problem, str, os.PathLike, Mapping]


def _problem_of(item: Any, index: int) -> Problem:
    if isinstance(item, Problem):
        return item
    if isinstance(item, (str, os.PathLike)):
        return load(Path(item))
    if isinstance(item, Mapping):
        return Problem.from_config(item)
    raise ConfigError(
        f"problems[{index}]: expected a tetraj.Problem, a TOML file path or a configuration dict, "
        f"got {type(item).__name__}"
    )


def plan_config(
    config: str | os.PathLike | Mapping,
    overrides: Sequence[str] | Mapping[str, Any] = (),
    seed: int | None = None,
    threads: int | None = 1,
    **optimize_kwargs: Any,
) -> Result:
    """Load a configuration and optimise it: one task of a process pool or cluster batch.

    Parameters
    ----------
    config : str, os.PathLike or Mapping
        A TOML file or a configuration dict.
    overrides : sequence of str or Mapping, optional
        ``"KEY=VALUE"`` overrides (as ``--set``).
    seed : int, optional
        PSO seed (default ``pso.seed``).
    threads : int, optional
        PSO threads of this task (default 1: the pool provides the parallelism).
    **optimize_kwargs
        Passed to :meth:`Problem.optimize` (e.g. ``cruise_speed=0.08``, ``swarm_size=20``).

    Returns
    -------
    Result
        Picklable (numpy arrays and dataclasses only).
    """
    if isinstance(config, Mapping):
        problem = Problem.from_config(config, overrides)
    else:
        problem = load(Path(config), overrides)
    return problem.optimize(seed=seed, threads=threads, **optimize_kwargs)


def plan_many(
    problems: Sequence[Item],
    workers: int | None = None,
    threads_per_plan: int = 1,
    seeds: Sequence[int | None] | None = None,
    **optimize_kwargs: Any,
) -> list[Result]:
    """Plan many problems in parallel on a thread pool.

    Parameters
    ----------
    problems : sequence of Problem, str / os.PathLike (TOML file) or Mapping (configuration)
        The plans; files and dicts are loaded inside the pool.
    workers : int, optional
        Concurrent plans (default: ``os.cpu_count() // threads_per_plan``, at least 1).
    threads_per_plan : int
        PSO threads of each plan (default 1). ``workers * threads_per_plan`` should not exceed
        the number of cores.
    seeds : sequence of int or None, optional
        One seed per problem (default: each problem's ``pso.seed``).
    **optimize_kwargs
        Passed to every :meth:`Problem.optimize` call (e.g. ``iterations=50``).

    Returns
    -------
    list of Result
        In the order of ``problems``; identical to running the same plans one after the other.

    Raises
    ------
    ValueError
        For bad ``workers``, ``threads_per_plan`` or ``seeds``.
    Exception
        The first failing plan's exception (ConfigError, PathError, ...), in input order, after
        every plan has finished.
    """
    items = list(problems)
    if not isinstance(threads_per_plan, int) or isinstance(threads_per_plan, bool) or threads_per_plan < 1:
        raise ValueError(f"threads_per_plan = {threads_per_plan!r}: expected an integer >= 1")
    if workers is None:
        workers = max(1, (os.cpu_count() or 1) // threads_per_plan)
    if not isinstance(workers, int) or isinstance(workers, bool) or workers < 1:
        raise ValueError(f"workers = {workers!r}: expected an integer >= 1")
    if seeds is None:
        seed_list: list[int | None] = [None] * len(items)
    else:
        seed_list = list(seeds)
        if len(seed_list) != len(items):
            raise ValueError(f"seeds: {len(seed_list)} given, expected one per problem ({len(items)})")

    def task(i: int) -> Result:
        problem = _problem_of(items[i], i)
        return problem.optimize(seed=seed_list[i], threads=threads_per_plan, **optimize_kwargs)

    if not items:
        return []
    with ThreadPoolExecutor(max_workers=min(workers, len(items))) as pool:
        futures = [pool.submit(task, i) for i in range(len(items))]
        return [f.result() for f in futures]
