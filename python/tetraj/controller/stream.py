"""The controller-rate stream: a CSV of joint targets at the controller's period, and the tool pose.

Header: ``t [s]``, one ``NAME [rad]`` column per joint, ``x [m]``, ``y [m]``, ``z [m]`` (the tool point
in the robot's base frame) and ``qw``, ``qx``, ``qy``, ``qz`` (the tool frame's orientation, a unit
quaternion), both by the core's forward kinematics.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..export import atomic_write
from .samples import tool_quaternions


def columns(names: list) -> list:
    """The header cells."""
    return ["t [s]", *(f"{n} [rad]" for n in names), "x [m]", "y [m]", "z [m]", "qw", "qx", "qy", "qz"]


def write_stream(points: object, problem: object, path: str | Path) -> Path:
    """Write the stream CSV atomically: t to the nanosecond, the other values with 17 significant digits
    (read back exactly)."""
    quat = tool_quaternions(problem, points.q)
    table = np.hstack([points.t[:, None], points.q, points.tool_position, quat])
    path = Path(path)
    with atomic_write(path) as f:
        np.savetxt(
            f,
            table,
            delimiter=",",
            fmt=["%.9f"] + ["%.17g"] * (table.shape[1] - 1),
            header=",".join(columns(points.names)),
            comments="",
        )
    return path
