"""Segment junctions of a planned trajectory: where the path's curvature jumps, the joint accelerations
step and the joint jerk is a Dirac, which no timing of the jerk-continuous profile avoids.

At the junction of segments k and k+1 (at arc length s_j), q̈ = g''(s) ṡ² + g'(s) s̈ with g' and s̈
continuous, so q̈ steps by (g''(s_j+) - g''(s_j-)) ṡ(s_j)²; g'' on either side is the IK grid's node at
the end of segment k and at the start of k+1 (they share s and q). With a curvature-continuous path
(``path.corner_blend = "g2"``) the steps vanish (to the IK's round-off) and ``robot.jerk_max`` holds
along the whole path; see docs/smooth-corners.md.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _core

__all__ = ["junction_steps", "STEP_TOL"]

#: A q̈ step below this [rad/s²] is round-off of the IK (the grid's g'' at a G2 junction agrees to ~1e-9).
STEP_TOL = 1e-6


def junction_steps(problem: Any, t_f: float, t_u: float, t_a: float) -> list[dict]:
    """One entry per segment junction of ``problem``'s path for the timing x = (t_f, t_u, t_a).

    Returns
    -------
    list of dict
        ``index`` k (the junction of segments k and k+1, 0-based), ``s`` [m], ``kinds`` (the two segment
        kinds), ``curvature_jump`` |P''(s+) - P''(s-)| [1/m], ``sd`` (path speed there [m/s]),
        ``qdd_step`` (per joint, [rad/s²]) and ``max_qdd_step`` with its ``joint`` (0-based).
    """
    path = problem.path
    jp = problem.joint_path
    seg, ddq = np.asarray(jp.segment), np.asarray(jp.ddq)
    joints = _core.tangent_continuity(path.segments())
    profile = problem.profile(t_f, t_u, t_a)
    out = []
    for j in joints:
        k = j.index
        end = int(np.flatnonzero(seg == k)[-1])  # last node of segment k; end + 1 starts segment k + 1
        sd = float(profile.at(profile.time_at(j.s)).sd)
        step = (ddq[end + 1] - ddq[end]) * sd**2
        big = int(np.argmax(np.abs(step)))
        out.append(
            {
                "index": k,
                "s": float(j.s),
                "kinds": [path.segment(k).kind(), path.segment(k + 1).kind()],
                "curvature_jump": float(j.curvature_jump),
                "sd": sd,
                "qdd_step": np.abs(step).tolist(),
                "max_qdd_step": float(abs(step[big])),
                "joint": big,
            }
        )
    return out
