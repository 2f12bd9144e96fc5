"""``tetraj fk`` and ``tetraj check --robot``: a robot's tool pose and its drawing at a configuration.

What a robot written from a datasheet needs checked before planning (docs/robots.md): the tool pose at
a configuration, to compare with the datasheet's figures (``fk``), and the arm drawn with its link
frames at a configuration (the zero pose by default), to compare with its drawing (``check --robot``).
Poses are the core's (``RobotSolver.link_pose``, ``fk``); only the configuration's units are converted.
"""

from __future__ import annotations

import argparse
import contextlib
import math
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from . import _core
from .config import ConfigError, anchor_paths, apply_overrides, build_robot, load_toml
from .config.resolve import _resolve_robot

__all__ = ["add_fk", "add_robot_args", "cmd_check_robot", "cmd_fk", "draw_robot", "load_robot", "tool_pose"]

#: Colours of the drawn frame axes x, y, z.
AXIS_COLOURS = ("red", "green", "blue")


def load_robot(config: str | Path, overrides: Sequence[str] = ()) -> _core.RobotModel:
    """The core robot of a configuration file's ``[robot]`` section (the rest of the file is not used)."""
    cfg = anchor_paths(load_toml(config), Path(config).parent)
    cfg = apply_overrides(cfg, overrides) if overrides else cfg
    robot, chain = _resolve_robot(cfg.get("robot", {}), {})
    return build_robot(robot, chain)


def _q(values: Sequence[float] | None, n: int, deg: bool) -> np.ndarray:
    """The configuration [rad]: the given values (degrees with deg), or the zero pose."""
    q = np.zeros(n) if not values else np.asarray(values, dtype=float)
    return np.radians(q) if deg else q


@contextlib.contextmanager
def _named(argument: str) -> Iterator[None]:
    """The core's check of q (``RobotSolver.q``) reported under the command's argument."""
    try:
        yield
    except _core.InputError as e:
        if getattr(e, "field", None) != "RobotSolver.q":
            raise
        raise ConfigError(f"{argument}: {e.detail}") from e


def quaternion(R: np.ndarray) -> np.ndarray:
    """The unit quaternion (w, x, y, z), w >= 0, of a rotation matrix (Shepperd's method)."""
    t = np.trace(R)
    cases = [t, R[0, 0], R[1, 1], R[2, 2]]
    k = int(np.argmax(cases))
    if k == 0:
        w = math.sqrt(1.0 + t) / 2.0
        q = [w, (R[2, 1] - R[1, 2]) / (4 * w), (R[0, 2] - R[2, 0]) / (4 * w), (R[1, 0] - R[0, 1]) / (4 * w)]
    else:
        i, j, m = (k - 1, k % 3, (k + 1) % 3)
        r = math.sqrt(1.0 + R[i, i] - R[j, j] - R[m, m]) / 2.0
        v = [0.0, 0.0, 0.0]
        v[i], v[j], v[m] = r, (R[j, i] + R[i, j]) / (4 * r), (R[m, i] + R[i, m]) / (4 * r)
        q = [(R[m, j] - R[j, m]) / (4 * r), *v]
    out = np.asarray(q)
    return -out if out[0] < 0 else out


def tool_pose(robot: _core.RobotModel, q: np.ndarray) -> dict:
    """The tool pose at q [rad]: ``position`` [m], ``matrix`` (base frame), ``rpy`` [rad] (R = Rz(yaw)
    Ry(pitch) Rx(roll)) and ``quaternion`` (w, x, y, z)."""
    pose = _core.RobotSolver(robot).fk(q)
    R = np.asarray(pose.R, dtype=float)
    return {
        "position": np.asarray(pose.p, dtype=float),
        "matrix": R,
        "rpy": np.asarray(_core.rpy_angles(R), dtype=float),
        "quaternion": quaternion(R),
    }


def fk_lines(robot: _core.RobotModel, q: np.ndarray) -> list[str]:
    """``tetraj fk``'s lines: q, then the tool pose (position in m and mm, matrix, rpy, quaternion)."""
    pose = tool_pose(robot, q)
    p, rpy = pose["position"], pose["rpy"]
    lines = [
        "q = ("
        + ", ".join(f"{x:.6f}" for x in q)
        + ") rad = ("
        + ", ".join(f"{math.degrees(x):.4f}" for x in q)
        + ") deg",
        f"tool position p = ({p[0]:.6f}, {p[1]:.6f}, {p[2]:.6f}) m = ({1e3 * p[0]:.3f}, {1e3 * p[1]:.3f}, "
        f"{1e3 * p[2]:.3f}) mm",
        "tool rotation R (base frame; columns: the tool's x, y, z axes) =",
    ]
    lines += ["  [" + ", ".join(f"{x:+.6f}" for x in row) + "]" for row in pose["matrix"]]
    lines.append(
        "rpy = ("
        + ", ".join(f"{x:.6f}" for x in rpy)
        + ") rad = ("
        + ", ".join(f"{math.degrees(x):.4f}" for x in rpy)
        + ") deg  (R = Rz(yaw) Ry(pitch) Rx(roll))"
    )
    lines.append("quaternion (w, x, y, z) = (" + ", ".join(f"{x:.6f}" for x in pose["quaternion"]) + ")")
    return lines


def cmd_fk(args: argparse.Namespace) -> int:
    """``tetraj fk CONFIG Q... [--deg]``: the tool pose at q."""
    robot = load_robot(args.config, args.set or ())
    with _named("Q"):
        lines = fk_lines(robot, _q(args.q, robot.dof, args.deg))
    for line in lines:
        print(line)
    return 0


def add_fk(sub: Any) -> argparse.ArgumentParser:
    fk = sub.add_parser("fk", help="print the tool pose at a joint configuration (docs/robots.md)")
    fk.add_argument("config", metavar="CONFIG", help="TOML configuration file (its [robot] is used)")
    fk.add_argument("q", type=float, nargs="*", metavar="Q", help="joint values [rad] (none: the zero pose)")
    fk.add_argument("--deg", action="store_true", help="Q in degrees")
    fk.set_defaults(func=cmd_fk)
    return fk


def add_robot_args(chk: argparse.ArgumentParser) -> None:
    """``check --robot [--q Q...] [--deg] [--png FILE]``."""
    chk.add_argument("--robot", action="store_true", help="draw the arm with its link frames (robot.png)")
    chk.add_argument("--q", type=float, nargs="+", default=None, metavar="Q", help="with --robot: q [rad]")
    chk.add_argument("--deg", action="store_true", help="with --robot: --q in degrees")
    chk.add_argument("--png", default="robot.png", metavar="FILE", help="with --robot: the figure's file")


def link_frames(robot: _core.RobotModel, q: np.ndarray) -> list[np.ndarray]:
    """The 4x4 poses of the base (frame 0), the link frames 1..n and the tool, at q [rad]."""
    solver = _core.RobotSolver(robot)
    poses = [solver.link_pose(q, i) for i in range(robot.dof + 1)] + [solver.fk(q)]
    out = []
    for pose in poses:
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = np.asarray(pose.R), np.asarray(pose.p)
        out.append(T)
    return out


def draw_robot(robot: _core.RobotModel, q: np.ndarray, title: str = "") -> Any:
    """The arm at q as a matplotlib Figure: the links (black, gid "links") joining the frame origins,
    each frame's x, y, z axes in red, green, blue (gid "frame i", the tool's "tool"), labelled."""
    from matplotlib.figure import Figure

    frames = link_frames(robot, q)
    origins = np.array([T[:3, 3] for T in frames])
    span = float(np.ptp(origins, axis=0).max()) or 1.0
    fig = Figure(figsize=(8, 8))
    ax = fig.add_subplot(projection="3d")
    (links,) = ax.plot(*origins.T, color="black", marker="o", lw=2)
    links.set_gid("links")
    for i, T in enumerate(frames):
        name = "tool" if i == len(frames) - 1 else f"{i}"
        for axis, colour in enumerate(AXIS_COLOURS):
            tip = T[:3, 3] + 0.12 * span * T[:3, axis]
            (line,) = ax.plot(*np.stack([T[:3, 3], tip]).T, color=colour, lw=1.5)
            line.set_gid(f"frame {name}")
        ax.text(*(T[:3, 3] + 0.02 * span), name, fontsize=9)
    centre = origins.mean(axis=0)
    for setter, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), centre):
        setter(c - 0.6 * span, c + 0.6 * span)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title(title + "\nframes: x red, y green, z blue; 0 = base, tool = tool frame", fontsize=10)
    return fig


def cmd_check_robot(args: argparse.Namespace) -> int:
    """``tetraj check CONFIG --robot``: draw the arm at --q (the zero pose by default) into --png."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    robot = load_robot(args.config, args.set or ())
    q = _q(args.q, robot.dof, args.deg)
    qdeg = ", ".join(f"{math.degrees(x):.1f}" for x in q)
    with _named("--q"):
        fig = draw_robot(robot, q, f"{robot.spec.name} at q = ({qdeg}) deg")
    FigureCanvasAgg(fig)
    fig.savefig(args.png, dpi=100)
    for line in fk_lines(robot, q):
        print(line)
    print(f"wrote {args.png}")
    return 0
