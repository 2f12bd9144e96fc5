"""Arc against G2 corners: the figures of one plan that a process engineer compares
(``tetraj plan CONFIG --compare-corners``; docs/smooth-corners.md).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .junctions import junction_steps

__all__ = ["corner_summary", "summary_lines", "SUMMARY_COLUMNS"]

#: The comparison's columns, in order (and their units).
SUMMARY_COLUMNS = (
    ("corner_blend", ""),
    ("t_f", "s"),
    ("J", ""),
    ("binding", ""),
    ("max_jerk_in_segments", "rad/s^3"),
    ("max_jerk_from_q", "rad/s^3"),
    ("max_qdd_step", "rad/s^2"),
    ("max_deviation", "m"),
)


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


def summary_lines(rows: list[dict]) -> list[str]:
    """The comparison as a text table (one row per plan)."""
    head = "  ".join(f"{name + (' [' + u + ']' if u else ''):>22}" for name, u in SUMMARY_COLUMNS)
    lines = [head]
    for r in rows:
        cells = []
        for name, _ in SUMMARY_COLUMNS:
            v = r[name]
            cells.append(f"{v:>22}" if isinstance(v, str) else f"{v:>22.5g}")
        lines.append("  ".join(cells))
    return lines
