"""Writing results: JSON documents and trajectory CSV files.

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
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import IO, Any

import numpy as np

from .results import to_plain

__all__ = [
    "atomic_write",
    "check_output_file",
    "to_jsonable",
    "write_json",
    "trajectory_columns",
    "write_trajectory_csv",
]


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


def _csv_blocks(trajectory: Any, q: np.ndarray, n: int, jerk: bool, seam: tuple | None) -> list:
    """The column blocks of :func:`write_trajectory_csv`, each checked against (samples, n)."""
    if q.ndim != 2 or q.shape[1] != n:
        raise ValueError(f"write_trajectory_csv: q has shape {q.shape}, expected (samples, {n})")
    k = q.shape[0]
    blocks = [
        np.asarray(getattr(trajectory, name), dtype=float).reshape(k, 1) for name in ("t", "s", "sd", "sdd")
    ]
    for name in ("q", "qd", "qdd", "tau"):
        a = np.asarray(getattr(trajectory, name), dtype=float)
        if a.shape != (k, n):
            raise ValueError(f"write_trajectory_csv: {name} has shape {a.shape}, expected ({k}, {n})")
        blocks.append(a)
    blocks.append(np.asarray(trajectory.tool_position, dtype=float).reshape(k, 3))
    blocks.append(np.asarray(trajectory.tool_speed, dtype=float).reshape(k, 1))
    if jerk:
        a = np.asarray(trajectory.qddd, dtype=float)
        if a.shape != (k, n):
            raise ValueError(f"write_trajectory_csv: qddd has shape {a.shape}, expected ({k}, {n})")
        blocks.append(a)
    if seam is not None:
        s = blocks[1][:, 0]
        blocks.append(((s >= seam[0] - 1e-12) & (s <= seam[1] + 1e-12)).astype(float).reshape(k, 1))
    return blocks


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
    s lies in the seam [s_seam_begin, s_seam_end] (the process on), else 0 (on the leads).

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
    q = np.asarray(trajectory.q, dtype=float)
    n = q.shape[1] if dof is None else int(dof)
    blocks = _csv_blocks(trajectory, q, n, jerk, seam)
    path = Path(path)
    with atomic_write(path) as f:
        np.savetxt(
            f,
            np.hstack(blocks),
            delimiter=",",
            fmt="%.12g",
            header=",".join(trajectory_columns(n, jerk, seam is not None)),
            comments="",
        )
    return path
