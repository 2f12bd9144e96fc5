"""ROS 2: a trajectory_msgs/msg/JointTrajectory as a FollowJointTrajectory goal (YAML) and as a
rosbag2 bag in MCAP storage (the optional ``rosbags`` package: ``pip install "tetraj[ros2]"``)."""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from pathlib import Path

import numpy as np

from ..export import atomic_write
from .options import require_rosbags

#: The bag's topic: the joint_trajectory_controller's own subscription (``ros2 bag play`` feeds it).
TOPIC = "/joint_trajectory_controller/joint_trajectory"
MSGTYPE = "trajectory_msgs/msg/JointTrajectory"


def stamp(t: float) -> tuple[int, int]:
    """``t`` [s] >= 0 as builtin_interfaces/Duration (sec, nanosec), nanosec < 1e9, to the nearest ns."""
    ns = int(round(float(t) * 1e9))
    return ns // 1_000_000_000, ns % 1_000_000_000


def yaml_float(v: float) -> str:
    """A float that YAML 1.1 readers (PyYAML, the ``ros2`` CLI) read back exactly: the shortest
    round-trip digits, with a '.' in the mantissa and a signed exponent (PyYAML reads 1e-05 as text)."""
    s = repr(float(v))
    if "e" in s:
        mantissa, exponent = s.split("e")
        if "." not in mantissa:
            mantissa += ".0"
        if exponent[0] not in "+-":
            exponent = "+" + exponent
        s = f"{mantissa}e{exponent}"
    return s


def _flow(values: np.ndarray) -> str:
    return "[" + ", ".join(yaml_float(v) for v in values) + "]"


def goal_yaml(points: object) -> str:
    """The FollowJointTrajectory goal text (``ros2 action send_goal ... "$(cat FILE)"``)."""
    lines = [
        "# control_msgs/action/FollowJointTrajectory goal written by tetraj (docs/export.md)",
        "# ros2 action send_goal /joint_trajectory_controller/follow_joint_trajectory \\",
        '#   control_msgs/action/FollowJointTrajectory "$(cat THIS_FILE)"',
        "# units: positions rad, velocities rad/s, accelerations rad/s^2, time_from_start s + ns",
        "trajectory:",
        "  joint_names: [" + ", ".join(f'"{n}"' for n in points.names) + "]",
        "  points:",
    ]
    for k, t in enumerate(points.t):
        sec, nsec = stamp(t)
        lines += [
            f"    - positions: {_flow(points.q[k])}",
            f"      velocities: {_flow(points.qd[k])}",
            f"      accelerations: {_flow(points.qdd[k])}",
            f"      time_from_start: {{sec: {sec}, nanosec: {nsec}}}",
        ]
    return "\n".join(lines) + "\n"


def write_goal_yaml(points: object, path: str | Path) -> Path:
    """Write :func:`goal_yaml` atomically."""
    path = Path(path)
    with atomic_write(path) as f:
        f.write(goal_yaml(points))
    return path


def _message(points: object, typestore: object) -> object:
    types = typestore.types
    Msg = types["trajectory_msgs/msg/JointTrajectory"]
    Point = types["trajectory_msgs/msg/JointTrajectoryPoint"]
    Header = types["std_msgs/msg/Header"]
    Time = types["builtin_interfaces/msg/Time"]
    Duration = types["builtin_interfaces/msg/Duration"]
    pts = [
        Point(
            positions=np.ascontiguousarray(points.q[k], dtype=np.float64),
            velocities=np.ascontiguousarray(points.qd[k], dtype=np.float64),
            accelerations=np.ascontiguousarray(points.qdd[k], dtype=np.float64),
            effort=np.zeros(0, dtype=np.float64),
            time_from_start=Duration(*stamp(t)),
        )
        for k, t in enumerate(points.t)
    ]
    # header.stamp 0: the controller starts the trajectory when it receives it
    return Msg(
        header=Header(stamp=Time(sec=0, nanosec=0), frame_id=""), joint_names=list(points.names), points=pts
    )


def write_bag(points: object, path: str | Path) -> Path:
    """Write a rosbag2 folder (metadata.yaml + one .mcap file) holding one JointTrajectory message on
    :data:`TOPIC`, logged at time 0. Atomic: written into a temporary folder beside ``path``, then
    renamed onto it (a previous bag at ``path`` is replaced)."""
    require_rosbags()
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore

    path = Path(path)
    if path.exists() and not path.is_dir():
        raise FileExistsError(17, "exists and is not a folder; expected a rosbag2 folder name", str(path))
    typestore = get_typestore(Stores.ROS2_HUMBLE)
    parent = tempfile.mkdtemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        tmp = Path(parent) / path.name
        with Writer(tmp, version=8, storage_plugin=StoragePlugin.MCAP) as writer:
            conn = writer.add_connection(TOPIC, MSGTYPE, typestore=typestore)
            data = typestore.serialize_cdr(_message(points, typestore), MSGTYPE)
            writer.write(conn, 0, data)
        _replace_dir(tmp, path)
    finally:
        with contextlib.suppress(OSError):
            shutil.rmtree(parent)
    return path


def _replace_dir(new: Path, path: Path) -> None:
    """Move folder ``new`` onto ``path``; an old ``path`` is moved aside first and removed after."""
    if not path.exists():
        os.replace(new, path)
        return
    old = Path(tempfile.mkdtemp(dir=path.parent, prefix=f".{path.name}.", suffix=".old"))
    os.replace(path, old / path.name)
    os.replace(new, path)
    shutil.rmtree(old, ignore_errors=True)
