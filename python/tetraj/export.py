"""Writing results: JSON documents and trajectory files (CSV, or .npz for long programs).

Every file is written atomically (:func:`atomic_write`): into a temporary file in the same directory,
then renamed over the target, so an error or a Ctrl-C during the write leaves either the previous
file or none, never a half-written one, and no temporary file behind.
"""

from __future__ import annotations

import contextlib
import errno
import json
import os
import tempfile
import zipfile
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import IO, Any

import numpy as np

from . import _core
from .results import to_plain

__all__ = [
    "atomic_write",
    "check_output_file",
    "to_jsonable",
    "write_json",
    "trajectory_columns",
    "trajectory_table",
    "write_trajectory_csv",
    "write_trajectory_blocks",
    "stream_trajectory",
    "TRAJECTORY_BLOCK",
    "PLOT_SAMPLES",
    "plot_step",
]

#: Samples per block of :func:`stream_trajectory` (~3 MB of values for 6 joints).
TRAJECTORY_BLOCK = 10000

#: Samples of a trajectory that is drawn (the figures, the HTML report): a longer plan is drawn at
#: t_f / PLOT_SAMPLES (the trajectory file keeps ``output.rate``).
PLOT_SAMPLES = 200_000


def plot_step(problem: Any, t_f: float) -> float:
    """The time step [s] of a drawn trajectory: 1 / ``output.rate``, or t_f / PLOT_SAMPLES if larger."""
    return max(1.0 / problem.output_rate, float(t_f) / PLOT_SAMPLES)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def check_output_file(path: str | Path) -> Path:
    """``path`` as a Path, or ``IsADirectoryError`` naming it when it is a directory (not the
    temporary file the write would have renamed onto it). The CLI calls it before any work."""
    path = Path(path)
    if path.is_dir():
        raise IsADirectoryError(
            errno.EISDIR, "is a directory; expected a file name (e.g. DIR/result.json)", str(path)
        )
    return path


@contextlib.contextmanager
def atomic_write(path: str | Path, mode: str = "w") -> Iterator[IO[Any]]:
    """Open a temporary file next to ``path``; on success it replaces ``path`` (``os.replace``).

    Parameters
    ----------
    path : str or pathlib.Path
        The target file; its directory must exist.
    mode : {"w", "wb"}
        Text (UTF-8) or binary.

    Yields
    ------
    file object
        Write the whole content into it. If the ``with`` body raises (any exception, including
        KeyboardInterrupt), the temporary file is removed and ``path`` is left untouched.
    """
    if mode not in ("w", "wb"):
        raise ValueError(f"atomic_write: mode expected 'w' or 'wb', got {mode!r}")
    path = check_output_file(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, mode, **({"encoding": "utf-8", "newline": ""} if mode == "w" else {})) as f:
            yield f
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp creates 0600; give the file the usual permissions
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def to_jsonable(value: Any) -> Any:
    """Strict-JSON values of ``value`` (:func:`tetraj.results.to_plain` with ``strict=True``):
    non-finite floats (an unlimited joint, an undefined statistic) become ``None`` (JSON ``null``)."""
    return to_plain(value, strict=True)


def write_json(result: Mapping, path: str | Path) -> Path:
    """Write a result dict as indented, strict JSON.

    Parameters
    ----------
    result : Mapping
        E.g. ``Result.to_dict()`` or the ``tetraj plan`` document.
    path : str or pathlib.Path
        Output file; its directory must exist.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    path = Path(path)
    text = json.dumps(to_jsonable(result), indent=2, allow_nan=False)
    with atomic_write(path) as f:
        f.write(text + "\n")
    return path


def trajectory_columns(dof: int, jerk: bool = False, seam: bool = False) -> list[str]:
    """CSV column names: t, s, sd, sdd, q1..qn, qd1..qdn, qdd1..qddn, tau1..taun, x, y, z, speed,
    with ``jerk`` then qddd1..qdddn, with ``seam`` then seam."""
    cols = ["t", "s", "sd", "sdd"]
    for name in ("q", "qd", "qdd", "tau"):
        cols += [f"{name}{j + 1}" for j in range(dof)]
    cols += ["x", "y", "z", "speed"]
    if jerk:
        cols += [f"qddd{j + 1}" for j in range(dof)]
    if seam:
        cols.append("seam")
    return cols


def trajectory_table(
    trajectory: Any, dof: int | None = None, jerk: bool = False, seam: tuple[float, float] | None = None
) -> np.ndarray:
    """The (samples, columns) float64 array of :func:`trajectory_columns` of a sampled trajectory.

    Parameters
    ----------
    trajectory : Trajectory
        A :class:`tetraj.Trajectory`, a ``tetraj._core.Trajectory`` or any object with the same arrays.
    dof : int, optional
        Number of joints; checked against the trajectory's arrays (default: taken from them).
    jerk : bool
        Also the joint jerk ``trajectory.qddd``.
    seam : (float, float), optional
        The seam interval (``Path.seam_begin``, ``Path.seam_end``) [m]: then the ``seam`` column, 1
        where s lies in it (the process on), else 0 (on the leads), last.
    """
    q = np.asarray(trajectory.q, dtype=float)
    n = q.shape[1] if dof is None else int(dof)
    if q.ndim != 2 or q.shape[1] != n:
        raise ValueError(f"write_trajectory_csv: q has shape {q.shape}, expected (samples, {n})")
    k = q.shape[0]
    blocks = [
        np.asarray(getattr(trajectory, name), dtype=float).reshape(k, 1) for name in ("t", "s", "sd", "sdd")
    ]
    for name in ("q", "qd", "qdd", "tau") + (("qddd",) if jerk else ()):
        a = np.asarray(getattr(trajectory, name), dtype=float)
        if a.shape != (k, n):
            raise ValueError(f"write_trajectory_csv: {name} has shape {a.shape}, expected ({k}, {n})")
        blocks.append(a)
        if name == "tau":
            blocks.append(np.asarray(trajectory.tool_position, dtype=float).reshape(k, 3))
            blocks.append(np.asarray(trajectory.tool_speed, dtype=float).reshape(k, 1))
    if seam is not None:
        s = blocks[1][:, 0]
        blocks.append(((s >= seam[0] - 1e-12) & (s <= seam[1] + 1e-12)).astype(float).reshape(k, 1))
    return np.hstack(blocks)


def write_trajectory_csv(
    trajectory: Any,
    path: str | Path,
    dof: int | None = None,
    jerk: bool = False,
    seam: tuple[float, float] | None = None,
) -> Path:
    """Write a sampled trajectory as CSV with a header row.

    Columns: t [s], s [m], sd [m/s], sdd [m/s^2], q1..qn [rad], qd1..qdn [rad/s],
    qdd1..qddn [rad/s^2], tau1..taun [N m], x, y, z (tool position by FK) [m], speed (tool
    speed) [m/s]; with ``jerk`` (the CLI sets it when a jerk limit is set) then qddd1..qdddn
    [rad/s^3], last so that the other columns keep their positions; with ``seam`` then seam: 1 where
    s lies in the seam [s_seam_begin, s_seam_end] (the process on), else 0 (on the leads). Every value
    as ``%.12g``.

    Parameters
    ----------
    trajectory : Trajectory
        A :class:`tetraj.Trajectory` (or any object with the same array attributes).
    path : str or pathlib.Path
        Output file.
    dof : int, optional
        Number of joints; checked against the trajectory's arrays (default: taken from them).
    jerk : bool
        Also write the joint jerk ``trajectory.qddd`` (default False).
    seam : (float, float), optional
        The seam interval (``Path.seam_begin``, ``Path.seam_end``) [m]: adds the ``seam`` column.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    table = trajectory_table(trajectory, dof, jerk, seam)
    n = np.asarray(trajectory.q).shape[1] if dof is None else int(dof)
    return write_trajectory_blocks(path, trajectory_columns(n, jerk, seam is not None), [table], fmt="csv")


def write_trajectory_blocks(
    path: str | Path,
    columns: list[str],
    blocks: Any,
    samples: int | None = None,
    fmt: str | None = None,
) -> Path:
    """Write trajectory tables (each samples x ``columns``, in order) as one file: ``fmt`` "npz"
    (``trajectory`` and ``columns``, see :func:`stream_trajectory`; ``samples``: the rows of all blocks,
    which the .npy header needs up front, default: a list's total) or "csv" (a header row, every value
    as ``%.12g``); default by the extension (``.npz``, else CSV). ``blocks`` may be an iterator: one
    block is held at a time."""
    path = Path(path)
    fmt = fmt or ("npz" if path.suffix.lower() == ".npz" else "csv")
    with atomic_write(path, "wb") as f:
        if fmt == "npz":
            rows = sum(len(b) for b in blocks) if samples is None else int(samples)
            _write_npz(f, columns, rows, iter(blocks))
        else:
            f.write((",".join(columns) + "\n").encode())
            for table in blocks:
                f.write(_core.csv_text(table))
    return path


def stream_trajectory(
    problem: Any,
    x: Any,
    path: str | Path,
    rate: float | None = None,
    block: int = TRAJECTORY_BLOCK,
) -> Path:
    """Sample the plan at ``rate`` and write it block by block, never holding it whole.

    The samples are ``Problem.sample(*x, dt=1/rate, mode="direct")``'s, bit for bit
    (``tetraj._core.TrajectorySampler``: one IK warm start carried from block to block), in the
    columns of :func:`trajectory_columns` (with the ``seam`` column). By the file's extension:
    ``.npz`` writes one float64 array ``trajectory`` (samples x columns, the exact doubles) and
    ``columns`` (their names), read back by ``numpy.load``; any other name a CSV with a header row,
    every value as ``%.12g`` (the same text as :func:`write_trajectory_csv`). Memory is one block
    whatever the length; the file holds at most ``_core.MAX_EXPORT_SAMPLES`` samples (InputError
    naming ``output.rate`` beyond).

    Parameters
    ----------
    problem : tetraj.Problem
        The planned problem (its ``output.rate`` unless ``rate`` is given, its joint jerk column when it
        has a jerk limit).
    x : array (3,)
        The timing [t_f, t_u, t_a] [s].
    path : str or pathlib.Path
        Output file (``.npz`` or CSV).
    rate : float, optional
        Sample rate [Hz] (default ``problem.output_rate``).
    block : int
        Samples per block (default :data:`TRAJECTORY_BLOCK`).

    Returns
    -------
    pathlib.Path
        The file written (atomically, :func:`atomic_write`).
    """
    rate = problem.output_rate if rate is None else float(rate)
    t_f, t_u, t_a = (float(v) for v in x)
    _core.trajectory_samples(t_f, 1.0 / rate, "output.rate", _core.MAX_EXPORT_SAMPLES)
    sampler = _core.TrajectorySampler(problem._core, t_f, t_u, t_a, 1.0 / rate, "direct")
    seam = (problem.path.seam_begin, problem.path.seam_end)
    columns = trajectory_columns(problem.dof, problem.has_jerk_limit, seam=True)
    blocks = (
        trajectory_table(sampler.next(block), problem.dof, problem.has_jerk_limit, seam)
        for _ in range(-(-sampler.samples // block))
    )
    return write_trajectory_blocks(path, columns, blocks, sampler.samples)


def _write_npz(f: IO[bytes], columns: list[str], samples: int, blocks: Iterator[np.ndarray]) -> None:
    """An .npz (a zip of .npy files, stored) of ``trajectory`` (samples x columns, float64, C order:
    written one block of rows at a time) and ``columns``."""
    with zipfile.ZipFile(f, "w", compression=zipfile.ZIP_STORED, allowZip64=True) as z:
        with z.open("trajectory.npy", "w", force_zip64=True) as m:
            header = {"descr": "<f8", "fortran_order": False, "shape": (samples, len(columns))}
            np.lib.format.write_array_header_2_0(m, header)
            for table in blocks:
                m.write(np.ascontiguousarray(table, dtype="<f8").tobytes())
        with z.open("columns.npy", "w") as m:
            np.lib.format.write_array(m, np.array(columns))
