"""The automatic IK branch (no ``ik.seed``): the core's choice as JSON and as the CLI's lines.

The core (``tetraj._core.Problem.ik_branch``, docs/robots.md) finds the IK branches at the path's
start, follows each along the path and keeps one; here it is only formatted.
"""

from __future__ import annotations

import math
from typing import Any

__all__ = ["branch_dict", "branch_lines"]


def _candidate(c: Any) -> dict:
    return {
        "q_start": [float(x) for x in c.q_start],
        "elbow": "up" if c.elbow_up else "down",
        "wrist": "positive" if c.wrist_positive else "negative",
        "feasible": bool(c.feasible),
        "margin": None if math.isnan(c.margin) else float(c.margin),
        "margin_joint": int(c.margin_joint),
        "min_sigma": None if math.isnan(c.min_sigma) else float(c.min_sigma),
        "rejected": str(c.rejected),
        "joint": int(c.joint),
        "s": float(c.s),
        "segment": int(c.segment),
    }


def branch_dict(choice: Any) -> dict | None:
    """The choice as plain values (None when ik.seed was given): ``preference``, ``starts``,
    ``chosen`` (index) and ``candidates`` (q_start [rad], elbow, wrist, feasible, margin [rad],
    margin_joint, min_sigma, rejected: why, joint / s / segment of a failure)."""
    if choice is None:
        return None
    return {
        "preference": str(choice.preference),
        "starts": int(choice.starts),
        "chosen": int(choice.chosen),
        "candidates": [_candidate(c) for c in choice.candidates],
    }


def _degrees(q: Any) -> str:
    return "(" + ", ".join(f"{math.degrees(x):.1f}" for x in q) + ")"


def branch_lines(d: dict | None) -> list[str]:
    """The CLI's lines of a :func:`branch_dict`: the chosen branch and each rejected one with why (none
    when ik.seed was given)."""
    if d is None:
        return []
    win = d["candidates"][d["chosen"]]
    margin = (
        "no position limits"
        if math.isinf(win["margin"])
        else (f"joint-limit margin {math.degrees(win['margin']):.1f} deg (joint {win['margin_joint'] + 1})")
    )
    lines = [
        f"IK branch ({d['preference']}, no ik.seed): {len(d['candidates'])} branch(es) at the start from "
        f"{d['starts']} IK starts; chosen {d['chosen'] + 1}: elbow {win['elbow']}, wrist {win['wrist']}, "
        f"q0 = {_degrees(win['q_start'])} deg, {margin}"
    ]
    for i, c in enumerate(d["candidates"]):
        if i != d["chosen"]:
            lines.append(
                f"  rejected {i + 1}: elbow {c['elbow']}, wrist {c['wrist']}, q0 = "
                f"{_degrees(c['q_start'])} deg: {c['rejected']}"
            )
    return lines
