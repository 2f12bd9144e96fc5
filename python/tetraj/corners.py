"""Arc against G2 corners: the figures of one plan that a process engineer compares
(``tetraj plan CONFIG --compare-corners``; docs/smooth-corners.md).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .junctions import junction_steps

__all__ = ["corner_summary", "corner_rows", "corner_dict"]


def corner_summary(problem: Any, x: Any, dt: float = 1e-3) -> tuple[dict, Any]:
    """What the comparison shows of one plan x = (t_f, t_u, t_a), and its direct-mode trajectory at dt.

    ``max_jerk_in_segments``: the largest |q⃛| of the trajectory (g''' ṡ³ + 3 g'' ṡ s̈ + g' s⃛, one-sided
    at junctions); ``max_jerk_from_q``: the largest third difference in time of the sampled q(t), which
    sees the Dirac at a curvature jump as a spike of about step / dt; ``max_qdd_step``: the largest q̈
    step at a junction (junctions.junction_steps); ``max_deviation``: the largest corner deviation.
    """
    ev = problem.verify(*x)
    tr = problem.sample(*x, dt=dt, mode="direct")
    q = np.asarray(tr.q)
    fd = (q[3:] - 3 * q[2:-1] + 3 * q[1:-2] - q[:-3]) / dt**3
    steps = junction_steps(problem, *x)
    row = {
        "corner_blend": problem.config["path"].get("corner_blend", "arc"),
        "t_f": float(x[0]),
        "J": float(ev.J),
        "binding": ev.binding.label,
        "max_jerk_in_segments": float(np.abs(np.asarray(tr.qddd)).max()),
        "max_jerk_from_q": float(np.abs(fd).max()),
        "max_qdd_step": max((j["max_qdd_step"] for j in steps), default=0.0),
        "max_deviation": max((c.deviation for c in problem.path.corner_blends), default=0.0),
        "binding_joint": int(ev.binding.joint),
    }
    return row, tr


def corner_rows(plans: list[tuple[Any, Any]], dt: float) -> tuple[list[dict], list[tuple[str, Any]]]:
    """The comparison's row of each plan (problem, x) and its curve: (label, direct-mode trajectory)."""
    rows, curves = [], []
    for problem, x in plans:
        row, tr = corner_summary(problem, x, dt=dt)
        rows.append(row)
        curves.append((f"corner_blend = {row['corner_blend']}", tr))
    return rows, curves


def corner_dict(c: Any) -> dict:
    """A corner blend of the path (``Path.corner_blends``) as a JSON-ready dict."""
    keys = ("waypoint", "kind", "turn", "tangent_length", "deviation", "max_curvature", "length")
    return {k: getattr(c, k) for k in keys}
