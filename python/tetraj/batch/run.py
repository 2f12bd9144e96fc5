"""Many plans: :func:`plan_batch` (folders, lists, sweeps; any engine; a resumable results table) and
:func:`plan_many` (a list of problems), one implementation.

Every problem is planned alone by :func:`run_job` (load its configuration, optimise it), a module-level
function that an engine (:mod:`tetraj.batch.engines`: threads, processes, Dask, Ray) runs on a worker with a
plain-dict job as payload. Each problem gets its own :class:`Outcome`: the :class:`tetraj.Result`, or the
error (type and message) that stopped it, with its index and file; one bad problem never ends the batch.
A seed gives the same result whatever the engine and the worker count (the PSO's guarantee), so a
batch gives exactly the results of the same plans run one by one.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import threading
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Union

from ..config import ConfigError, apply_overrides
from ..config.urdf import urdf_file
from ..interrupts import settle
from ..problem import Problem, Result, load
from ..results import to_plain
from . import stops
from .engines import DEFAULT_CONNECT_TIMEOUT, check_engine, default_workers, run
from .spec import expand, load_spec
from .table import append_row, read_rows, start_table, write_problem_files, write_table

__all__ = ["Outcome", "Batch", "BatchItemError", "plan_batch", "plan_many", "plan_config", "run_job"]

#: What a batch item may be: a Problem, a TOML file, or a configuration dict.
Item = Union[Problem, str, os.PathLike, Mapping]


class BatchItemError(RuntimeError):
    """Raised by :meth:`Outcome.unwrap` for a problem that failed: names its index and file."""


@dataclass
class Outcome:
    """One problem of a batch: its :class:`Result` or its error.

    Attributes
    ----------
    index : int
        Position in the batch (0-based).
    name : str
        The problem's name in the results table: the file's stem, then the swept ``KEY=VALUE``s.
    file : str or None
        The configuration file, if the problem came from one.
    keys : dict
        The swept values (dotted key -> value).
    result : Result or None
        The plan; None when it failed (``error``) or was read back from a results table.
    error : str
        Why the problem failed (the exception's message), ``""`` when it was planned.
    error_type : str
        The exception's class (``ConfigError``, ``PathError``, ...), ``""`` when planned.
    wall_time : float
        Load and plan time on the worker [s].
    digest : str
        Hash of the configuration, overrides, seed and optimiser settings (resume compares it).
    row : dict
        The results-table row (:mod:`tetraj.batch.table`).
    """

    index: int
    name: str
    file: str | None
    keys: dict
    result: Result | None = None
    error: str = ""
    error_type: str = ""
    wall_time: float = math.nan
    digest: str = ""
    row: dict = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        """Planned (feasible or not), no error."""
        return not self.error_type

    @property
    def status(self) -> str:
        """``"feasible"``, ``"INFEASIBLE"`` or ``"error"``."""
        return self.row.get("status", "error")

    def unwrap(self) -> Result:
        """The result, or :class:`BatchItemError` naming the index, file and error."""
        if self.result is None:
            where = f" ({self.file})" if self.file else ""
            what = f"{self.error_type}: {self.error}" if self.error_type else "no result in memory"
            raise BatchItemError(f"problems[{self.index}]{where}: {what}")
        return self.result


def _infeasible_text(result: Result, t_max: float | None) -> str:
    """One line: the worst violated constraint of an infeasible plan, where, and the t_max hint."""
    worst = result.violations()[0]
    text = (
        f"INFEASIBLE: worst constraint {worst.label} at {worst.ratio:.6g} x its limit "
        f"(t = {worst.t:.4f} s, s = {worst.s:.4f} m, segment {worst.segment + 1})"
    )
    if t_max is not None and result.t_f >= t_max * (1.0 - 1e-9):
        text += f"; t_f is at its upper bound pso.t_max = {t_max:g} s"
    return text


def _problem_of(job: dict) -> Problem:
    config, overrides = job["config"], job["overrides"]
    if isinstance(config, Problem):
        return Problem.from_config(config.config, overrides) if overrides else config
    return Problem(apply_overrides(config, overrides) if overrides else config, source=job["file"])


def run_job(job: dict, stop: threading.Event | None = None, token: str | None = None) -> Outcome | None:
    """Plan one job (a plain dict, see :mod:`tetraj.batch.spec`): the unit of work of every engine.

    Any error (a bad configuration, a path the robot cannot follow, ...) is caught into the
    outcome. ``stop`` (threads engine): when set, the PSO stops at its next iteration and the job
    returns None (not planned). ``token`` (Dask engine): the batch's; the plan is registered in this
    worker process under it (:mod:`tetraj.batch.stops`) and stops the same way when the batch or the
    process is stopped.
    """
    if token is not None and stop is None:
        with stops.running(token) as event:
            return run_job(job, event)
    if stop is not None and stop.is_set():
        return None
    out = Outcome(job["index"], job["name"], job["file"], dict(job["keys"]), digest=job.get("digest", ""))
    start = time.perf_counter()
    t_max = None
    if "error" in job:
        out.error_type, out.error = job["error"]
    else:
        try:
            problem = _problem_of(job)
            t_max = problem.pso_settings()["t_max"]
            progress = None if stop is None else (lambda i, n, best: not stop.is_set())
            out.result = problem.optimize(
                seed=job.get("seed"),
                threads=job.get("threads", 1),
                progress=progress,
                **job.get("options", {}),
            )
        except Exception as e:  # noqa: BLE001 - every failure is this problem's row, not the batch's end
            out.error_type, out.error = type(e).__name__, str(e)
    if stop is not None and stop.is_set():
        return None
    out.wall_time = time.perf_counter() - start
    if out.result is not None and not out.result.feasible:
        out.error = _infeasible_text(out.result, t_max)
    return out


#: The override keys that name a file whose content the digest covers.
_FILE_KEYS = ("path.file", "robot.urdf", "robot.urdf_package")


class _Digests:
    """Each job's digest: what its result depends on, hashed: the configuration, its overrides, seed
    and optimiser settings, and the content of the files it names (``robot.urdf``, ``path.file``).
    The text of a configuration and the hash of a file are computed once per batch (the jobs of one
    source share them), so that 1e5 jobs take seconds."""

    def __init__(self) -> None:
        self.configs: dict[int, tuple[Any, str]] = {}
        self.files: dict[str, str] = {}

    def __call__(self, job: dict) -> str:
        config = job["config"].config if isinstance(job["config"], Problem) else job["config"]
        overrides = job.get("overrides") or {}
        text = json.dumps(to_plain({k: job.get(k) for k in ("overrides", "seed", "options")}), sort_keys=True)
        files = self._files(config, overrides) if any(k in overrides for k in _FILE_KEYS) else None
        if files is None:  # the files of the configuration as given: the same for every job of it
            files = self._files(config, {})
        parts = (text, self._config_text(config), json.dumps(files, sort_keys=True))
        return hashlib.sha256("\n".join(parts).encode()).hexdigest()[:16]

    def _config_text(self, config: Any) -> str:
        kept = self.configs.get(id(config))
        if kept is None or kept[0] is not config:
            kept = (config, json.dumps(to_plain(config), sort_keys=True, default=repr))
            self.configs[id(config)] = kept
        return kept[1]

    def _files(self, config: Any, overrides: Mapping) -> dict[str, str]:
        """Key -> SHA-256 of each file the configuration names (one that cannot be read: the job's error)."""
        if not isinstance(config, Mapping):
            return {}
        try:
            cfg = apply_overrides(config, overrides) if overrides else config
            robot, path = cfg.get("robot") or {}, cfg.get("path") or {}
            names = {"path.file": path.get("file")}
            if isinstance(robot.get("urdf"), str):
                names["robot.urdf"] = str(urdf_file(robot["urdf"], robot.get("urdf_package")))
        except (ConfigError, ValueError, AttributeError):
            return {}
        return {k: self._hash(n) for k, n in names.items() if isinstance(n, str) and os.path.isfile(n)}

    def _hash(self, name: str) -> str:
        if name not in self.files:
            with open(name, "rb") as f:
                self.files[name] = hashlib.sha256(f.read()).hexdigest()
        return self.files[name]


@dataclass
class Batch:
    """What :func:`plan_batch` returns.

    Attributes
    ----------
    outcomes : list of Outcome
        One per problem, in index order (also those read back from the results table on resume,
        with ``result=None`` and their ``row``); a problem a Ctrl-C stopped is missing.
    keys : list of str
        The swept keys (the key columns of the table).
    interrupted : bool
        A Ctrl-C stopped the batch (what finished is kept).
    resumed : int
        Problems skipped because the results table already had them.
    total : int
        Problems in the batch.
    """

    outcomes: list[Outcome]
    keys: list[str]
    interrupted: bool = False
    resumed: int = 0
    total: int = 0

    @property
    def rows(self) -> list[dict]:
        """The results-table rows, in index order."""
        return [o.row for o in self.outcomes]

    def write(self, out: str | os.PathLike) -> list[Path]:
        """Write ``results.csv`` and ``results.json`` into the folder ``out``."""
        return write_table(self.rows, self.keys, Path(out), self.interrupted)


def _normalise_spec(
    spec: Any, grid: Mapping | None, cases: Sequence | None, overrides: Sequence[str]
) -> dict:
    """A spec dict of what :func:`plan_batch` accepts, with the keyword sweep added."""
    if isinstance(spec, (str, os.PathLike)):
        doc = load_spec(spec)
    elif isinstance(spec, Mapping):
        doc = dict(spec) if any(k in spec for k in ("base", "configs", "folder")) else {"base": spec}
    elif isinstance(spec, (list, tuple, Problem)):
        doc = {"configs": [spec] if isinstance(spec, Problem) else list(spec)}
    else:
        raise ConfigError(f"spec: expected a file, folder, list or dict, got {type(spec).__name__}")
    if grid:
        doc["grid"] = dict(doc.get("grid", {}), **grid)
    if cases:
        doc["cases"] = list(doc.get("cases", [])) + list(cases)
    if overrides:
        doc["set"] = list(doc.get("set", [])) + list(overrides)
    return doc


def _positive(value: Any, name: str) -> int:
    if not isinstance(value, int) or isinstance(value, bool) or value < 1:
        raise ValueError(f"{name} = {value!r}: expected an integer >= 1")
    return value


def _prepare(jobs: list[dict], engine: str, seeds: Sequence | None, tpp: int, options: dict) -> None:
    """Add seed, threads, optimiser settings and digest to each job; Problems become configs
    off the threads engine (only plain dicts travel)."""
    if seeds is not None and len(seeds) != len(jobs):
        raise ValueError(f"seeds: {len(seeds)} given, expected one per problem ({len(jobs)})")
    digest = _Digests()
    for i, job in enumerate(jobs):
        job.update(seed=None if seeds is None else seeds[i], threads=tpp, options=dict(options))
        if engine != "threads" and isinstance(job["config"], Problem):
            job["config"] = job["config"].config
        job["digest"] = digest(job)


def plan_batch(
    spec: Any,
    *,
    grid: Mapping[str, Sequence] | None = None,
    cases: Sequence[Mapping] | None = None,
    overrides: Sequence[str] = (),
    engine: str = "threads",
    workers: int | None = None,
    address: str | None = None,
    connect_timeout: float = DEFAULT_CONNECT_TIMEOUT,
    threads_per_plan: int = 1,
    seeds: Sequence[int | None] | None = None,
    out: str | os.PathLike | None = None,
    resume: bool = True,
    problem_files: bool = False,
    on_outcome: Callable[[Outcome, int, int], Any] | None = None,
    **optimize_kwargs: Any,
) -> Batch:
    """Plan a batch: a folder of TOML files, a list of configurations, or one configuration with a sweep.

    Parameters
    ----------
    spec : str / os.PathLike, Mapping or sequence
        A spec file (docs/batch.md), a folder of ``*.toml``, a configuration file or dict (swept by
        ``grid``/``cases``), a spec dict (``base``/``configs``/``folder``, ``set``, ``cases``,
        ``grid``), or a list of Problems, TOML files and configuration dicts.
    grid, cases, overrides : Mapping, sequence of Mapping and sequence of str, optional
        Dotted key -> values, every combination a problem (added to the spec's grid); explicit cases,
        dotted-key dicts (times the grid); ``KEY=VALUE`` overrides of every problem (as ``--set``).
    engine : {"threads", "processes", "dask", "ray"}
        Where the plans run (:mod:`tetraj.batch.engines`).
    workers, address, connect_timeout : int, str and float, optional
        Concurrent plans (default: cores // threads_per_plan); the Dask scheduler or Ray cluster
        (default: a local one); the seconds it has to answer (default 10, <= 600: else a ConfigError
        naming it, before any planning).
    threads_per_plan, seeds : int and sequence, optional
        PSO threads of each plan (results do not depend on it); one seed per problem (default:
        each problem's ``pso.seed``).
    out, resume : str or os.PathLike, and bool, optional
        Folder of the results table (:mod:`tetraj.batch.table`: ``results.csv`` row by row,
        ``results.json`` at the end); with ``resume``, the rows already there (same index, name and
        digest) are skipped.
    problem_files, on_outcome : bool and callable, optional
        With ``out``: also ``problems/NNNN-NAME/`` files per plan; ``on_outcome(outcome, finished,
        total)`` as each problem finishes (e.g. a progress bar).
    **optimize_kwargs
        Passed to every :meth:`Problem.optimize` (e.g. ``iterations=20``).
    Returns
    -------
    Batch
        Also when a Ctrl-C stopped it (``interrupted``): what finished is in it and in ``out``."""
    tpp = _positive(threads_per_plan, "threads_per_plan")
    workers = default_workers(tpp) if workers is None else _positive(workers, "workers")
    check_engine(engine, address, connect_timeout)
    jobs = expand(_normalise_spec(spec, grid, cases, overrides))
    _prepare(jobs, engine, None if seeds is None else list(seeds), tpp, optimize_kwargs)
    where = dict(
        engine=engine, workers=workers, threads_per_plan=tpp, address=address, timeout=connect_timeout
    )
    return _run_jobs(jobs, where, None if out is None else Path(out), resume, problem_files, on_outcome)


def _run_jobs(
    jobs: list[dict], where: dict, out_dir: Path | None, resume: bool, problem_files: bool, on_outcome: Any
) -> Batch:
    """The jobs not yet in the results table (with ``resume``; those are read back) planned on the
    engine (``where``: :func:`tetraj.batch.engines.run`'s arguments), each row appended as it finishes;
    the batch in job order, its table written whole last."""
    keys = list(dict.fromkeys(k for job in jobs for k in job["keys"]))
    kept = _kept_rows(jobs, out_dir) if resume else {}
    collect = _Collector(jobs, keys, out_dir, problem_files, on_outcome)
    collect.outcomes.update({i: _resumed(jobs[i], row) for i, row in kept.items()})
    if out_dir is not None:
        start_table([collect.outcomes[i].row for i in sorted(kept)], keys, out_dir)
    todo = [job for job in jobs if job["index"] not in kept]
    engine = where["engine"]
    batch = Batch([], keys, True, len(kept), len(jobs))  # interrupted until the engine returns
    try:
        batch.interrupted = run(
            engine, todo, run_job, collect, **{k: v for k, v in where.items() if k != "engine"}
        )
    except KeyboardInterrupt:
        pass  # a Ctrl-C before the engine ran its jobs: as any other, what finished is kept
    finally:  # the table whole, also on an engine's error or a second signal while this runs
        settle(lambda: _finish_table(batch, collect, out_dir))
    return batch


def _finish_table(batch: Batch, collect: _Collector, out_dir: Path | None) -> None:
    batch.outcomes = [collect.outcomes[i] for i in sorted(collect.outcomes)]
    if out_dir is not None:
        batch.write(out_dir)


class _Collector:
    """What happens as each problem finishes (on the engine's calling thread): its row, appended to
    the table, its files, the caller's ``on_outcome``."""

    def __init__(self, jobs: list[dict], keys: list[str], out_dir: Path | None, files: bool, on_outcome: Any):
        self.jobs, self.keys, self.out_dir, self.files = jobs, keys, out_dir, files
        self.on_outcome = on_outcome
        self.outcomes: dict[int, Outcome] = {}
        self.lock = threading.Lock()

    def __call__(self, outcome: Outcome) -> None:
        outcome.row = _row_of(outcome)
        with self.lock:
            if self.out_dir is not None:
                if self.files and outcome.result is not None:
                    write_problem_files(outcome, _problem_of(self.jobs[outcome.index]), self.out_dir)
                append_row(outcome.row, self.keys, self.out_dir)
            self.outcomes[outcome.index] = outcome
        if self.on_outcome is not None:
            self.on_outcome(outcome, len(self.outcomes), len(self.jobs))


def _kept_rows(jobs: list[dict], out_dir: Path | None) -> dict[int, dict]:
    """Rows of the existing results table that match a job (index, name and digest)."""
    if out_dir is None:
        return {}
    kept = {}
    by_index = {job["index"]: job for job in jobs}
    for row in read_rows(out_dir):
        job = by_index.get(row.get("index"))
        if job is not None and row.get("problem") == job["name"] and row.get("digest") == job["digest"]:
            kept[job["index"]] = row
    return kept


def _resumed(job: dict, row: dict) -> Outcome:
    """The outcome of a row read back (its swept values are the job's, as the row was written)."""
    row = {"index": row["index"], "problem": row["problem"], "file": row["file"], **job["keys"], **row}
    out = Outcome(job["index"], job["name"], job["file"], dict(job["keys"]), digest=job["digest"], row=row)
    out.error, out.wall_time = row.get("error") or "", row.get("wall_time") or math.nan
    out.error_type = row.get("error_type") or ""
    return out


def _row_of(o: Outcome) -> dict:
    """The results-table row of an outcome (:func:`tetraj.batch.table.header`)."""
    r = o.result
    binding = None if r is None else r.verification.binding
    status = "error" if r is None else ("feasible" if r.feasible else "INFEASIBLE")
    row = {"index": o.index, "problem": o.name, "file": o.file, **o.keys}
    row.update(
        seed=None if r is None else r.seed,
        t_f=None if r is None else r.t_f,
        t_u=None if r is None else r.t_u,
        t_a=None if r is None else r.t_a,
        J=None if r is None else r.J,
        J_e=None if r is None else r.J_e,
        feasible=None if r is None else r.feasible,
        binding=None if binding is None else binding.label,
        binding_ratio=None if binding is None else binding.ratio,
        wall_time=o.wall_time,
        status=status,
        error_type=o.error_type,
        error=o.error,
        digest=o.digest,
    )
    return row


def plan_many(
    problems: Sequence[Item],
    workers: int | None = None,
    threads_per_plan: int = 1,
    seeds: Sequence[int | None] | None = None,
    engine: str = "threads",
    address: str | None = None,
    **optimize_kwargs: Any,
) -> list[Outcome]:
    """Plan many problems in parallel (:func:`plan_batch` of a list, without a results table).

    Parameters
    ----------
    problems : sequence of Problem, str / os.PathLike (TOML file) or Mapping (configuration)
        The plans; files and dicts are loaded by the workers.
    workers, threads_per_plan, seeds, engine, address, **optimize_kwargs
        As :func:`plan_batch`.

    Returns
    -------
    list of Outcome
        In the order of ``problems``, one per item: ``.result`` (identical to planning it alone) or
        ``.error`` / ``.error_type``, with ``.index`` and ``.file``; ``.unwrap()`` gives the result or
        raises naming the item.

    Raises
    ------
    ValueError
        For bad ``workers``, ``threads_per_plan`` or ``seeds``, or ``problems`` not a sequence.
    KeyboardInterrupt
        After a Ctrl-C stopped the batch.
    """
    if isinstance(problems, (str, bytes, os.PathLike, Mapping, Problem)) or not isinstance(
        problems, Sequence
    ):
        raise ConfigError(
            f"problems: expected a list of Problems, TOML files or configuration dicts, got "
            f"{type(problems).__name__} (for one problem, pass [problem])"
        )
    if not problems:
        return []
    batch = plan_batch(
        list(problems),
        engine=engine,
        workers=workers,
        address=address,
        threads_per_plan=threads_per_plan,
        seeds=seeds,
        **optimize_kwargs,
    )
    if batch.interrupted:
        raise KeyboardInterrupt
    return batch.outcomes


def plan_config(
    config: str | os.PathLike | Mapping,
    overrides: Sequence[str] | Mapping[str, Any] = (),
    seed: int | None = None,
    threads: int | None = 1,
    **optimize_kwargs: Any,
) -> Result:
    """Load a configuration and optimise it: one plan, for a pool or engine of your own.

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
