"""Writing results: JSON documents and trajectory CSV files."""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["to_jsonable", "write_json", "trajectory_columns", "write_trajectory_csv"]


def to_jsonable(value: Any) -> Any:
    """Convert numpy types, tuples, paths and non-finite floats into strict-JSON values.

    Non-finite floats (an unlimited joint, an undefined statistic) become ``None`` (JSON ``null``),
    so the output is valid for every JSON parser.
    """
    if isinstance(value, np.ndarray):
        return to_jsonable(value.tolist())
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        x = float(value)
        return x if math.isfinite(x) else None
    if isinstance(value, Mapping):
        return {str(k): to_jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [to_jsonable(v) for v in value]
    if isinstance(value, Path):
        return str(value)
    return value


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
    path.write_text(text + "\n", encoding="utf-8")
    return path


def trajectory_columns(dof: int, jerk: bool = False) -> list[str]:
    """CSV column names: t, s, sd, sdd, q1..qn, qd1..qdn, qdd1..qddn, tau1..taun, x, y, z, speed,
    and with ``jerk`` then qddd1..qdddn."""
    cols = ["t", "s", "sd", "sdd"]
    for name in ("q", "qd", "qdd", "tau"):
        cols += [f"{name}{j + 1}" for j in range(dof)]
    cols += ["x", "y", "z", "speed"]
    if jerk:
        cols += [f"qddd{j + 1}" for j in range(dof)]
    return cols


def write_trajectory_csv(
    trajectory: Any, path: str | Path, dof: int | None = None, jerk: bool = False
) -> Path:
    """Write a sampled trajectory as CSV with a header row.

    Columns: t [s], s [m], sd [m/s], sdd [m/s^2], q1..qn [rad], qd1..qdn [rad/s],
    qdd1..qddn [rad/s^2], tau1..taun [N m], x, y, z (tool position by FK) [m], speed (tool
    speed) [m/s]; with ``jerk`` (the CLI sets it when a jerk limit is set) then qddd1..qdddn
    [rad/s^3], last so that the other columns keep their positions.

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

    Returns
    -------
    pathlib.Path
        The file written.
    """
    q = np.asarray(trajectory.q, dtype=float)
    n = q.shape[1] if dof is None else int(dof)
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
    path = Path(path)
    np.savetxt(
        path,
        np.hstack(blocks),
        delimiter=",",
        fmt="%.12g",
        header=",".join(trajectory_columns(n, jerk)),
        comments="",
    )
    return path
