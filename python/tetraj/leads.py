"""The lead lengths a seam-mode plan needs (docs/modes.md, "The process window"): when a plan with
``mode.uniform = "seam"`` is infeasible, the ramps may need longer leads than ``path.lead_in`` /
``path.lead_out``; :func:`leads_needed` finds by how much, by planning."""

from __future__ import annotations

import copy
import math
from typing import Any

from . import _core
from .problem import Problem

#: The most doublings of the leads tried before giving up (x 256).
MAX_DOUBLINGS = 8


def _plans_feasibly(cfg: dict, leads: tuple[float, float], factor: float) -> bool | None:
    """Whether the configuration plans feasibly with both leads scaled by ``factor`` (None: the longer
    leads leave the robot's reach)."""
    scaled = copy.deepcopy(cfg)
    scaled["path"]["lead_in"], scaled["path"]["lead_out"] = leads[0] * factor, leads[1] * factor
    try:
        return Problem._from_resolved(scaled, None).optimize().feasible
    except _core.PathError:
        return None


def leads_needed(problem: Any, rel_tol: float = 0.02) -> dict | None:
    """The shortest leads (both scaled by one factor, to ``rel_tol``) with which the problem's own
    configuration plans feasibly in mode seam: ``{"lead_in", "lead_out", "plans"}`` [m], with
    ``"reachable": False`` when longer leads leave the reach first; None when the mode is not seam, a
    lead is given as explicit segments (their shape is the user's: not scaled) or even 256 times the
    leads do not plan feasibly."""
    cfg = problem.config
    leads = (cfg["path"]["lead_in"], cfg["path"]["lead_out"])
    if cfg["mode"]["uniform"] != "seam" or not all(isinstance(x, float) for x in leads):
        return None
    if min(leads) <= 0.0:
        return None
    plans, bad, good = 0, 1.0, 2.0
    for _ in range(MAX_DOUBLINGS):
        plans += 1
        ok = _plans_feasibly(cfg, leads, good)
        if ok is None:
            return {
                "lead_in": leads[0] * good,
                "lead_out": leads[1] * good,
                "plans": plans,
                "reachable": False,
            }
        if ok:
            break
        bad, good = good, 2.0 * good
    else:
        return None
    while good / bad > 1.0 + rel_tol:
        mid = math.sqrt(good * bad)
        plans += 1
        if _plans_feasibly(cfg, leads, mid):
            good = mid
        else:
            bad = mid
    return {"lead_in": leads[0] * good, "lead_out": leads[1] * good, "plans": plans, "reachable": True}
