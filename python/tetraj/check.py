"""Path checks before planning: geometry, tangent continuity and reachability (``tetraj check``).

:func:`check_path` gathers, for a configuration, what the core reports about its path: each
segment (kind, arc length, size), how consecutive segments meet (:func:`tetraj._core.tangent_continuity`:
gap, tangent angle, curvature jump), the orientation keys, and whether the robot can follow the path
(the IK along the path, :class:`tetraj._core.JointPath`: the first unreachable, singular or
out-of-limits point with its s, segment and pose, or the conditioning of the whole path).
:func:`format_report` turns the report into the lines that ``tetraj check`` prints. Nothing here
computes geometry or kinematics: the numbers come from :mod:`tetraj._core`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path as _FsPath
from typing import Any

import numpy as np

from . import _core
from .config import anchor_paths, apply_overrides, build_path, build_segments, load_toml, resolve_loaded
from .problem import Problem

__all__ = ["check_path", "format_report"]


#: A curvature jump above this [1/m] counts as a jump (G2 blends meet to round-off, ~1e-12).
CURVATURE_TOL = 1e-9


def _segment_info(k: int, seg: Any, s0: float) -> dict:
    info: dict[str, Any] = {"index": k, "kind": seg.kind(), "s": s0, "length": float(seg.length())}
    start, end = seg.eval(0.0), seg.eval(seg.length())
    info["start"] = np.asarray(start.p, dtype=float).tolist()
    info["end"] = np.asarray(end.p, dtype=float).tolist()
    if isinstance(seg, _core.ArcSegment):
        info["radius"] = float(seg.radius)
        info["angle"] = float(seg.angle)
        info["centre"] = np.asarray(seg.centre, dtype=float).tolist()
    if isinstance(seg, _core.ClothoidSegment):
        info["curvature"] = [float(seg.curvature(0.0)), float(seg.curvature(seg.length()))]
    return info


def _geometry_report(cfg: Mapping) -> dict:
    """The part of check_path's report that needs only the segments (not the built path or the IK)."""
    segments = build_segments(cfg["path"])
    report: dict[str, Any] = {"type": cfg["path"]["type"], "length": None}
    s0 = 0.0
    infos = []
    for k, seg in enumerate(segments):
        infos.append(_segment_info(k, seg, s0))
        s0 += float(seg.length())
    report["segments"] = infos
    report["joints"] = _joints(segments)
    report["tangent_continuous"] = all(j["ok"] for j in report["joints"])
    report["curvature_continuous"] = all(j["curvature_jump"] <= CURVATURE_TOL for j in report["joints"])
    report.update(corners=None, reachable=None, failure=None, ik=None)
    report["orientation"] = {"kind": cfg["path"]["orientation"].get("kind", "constant")}
    report["payload"] = dict(cfg["robot"]["payload"])
    report["task"] = {k: cfg["ik"][k] for k in ("task", "redundancy", "redundancy_gain")}
    return report


def check_path(config: str | _FsPath | Mapping, overrides: Sequence[str] | Mapping[str, Any] = ()) -> dict:
    """Check the path of a configuration before planning.

    Parameters
    ----------
    config : str, pathlib.Path or Mapping
        A TOML file or a configuration dict.
    overrides : sequence of str or Mapping, optional
        ``"KEY=VALUE"`` overrides, as for :func:`tetraj.load`.

    Returns
    -------
    dict
        JSON-ready: ``type``, ``length`` [m] (None when the segments do not form a path),
        ``segments`` (per segment: ``index`` (0-based), ``kind``, ``s`` at its start and ``length``
        [m], ``start``/``end`` points, ``radius``, ``angle``, ``centre`` for arcs and ``curvature`` (at
        both ends) for clothoids), ``joints``
        (per pair k, k+1: ``index`` k, ``s``, ``gap`` [m], ``angle`` [rad], ``curvature_jump`` [1/m],
        ``ok``), ``tangent_continuous``, ``curvature_continuous`` (every curvature jump <=
        ``CURVATURE_TOL``), ``corners`` (waypoint / rounded_polygon paths: per blended corner ``waypoint``,
        ``kind``, ``turn`` [rad], ``deviation`` [m], ``max_curvature`` [1/m], ``length`` [m]; None when
        the path is not built), ``payload`` (``robot.payload``: ``mass``, ``com``,
        ``inertia``), ``task`` (``ik.task``, ``ik.redundancy``, ``ik.redundancy_gain``),
        ``orientation`` (``kind``, and for an interpolated one
        ``key_s`` [m] and ``key_angles`` [rad]), ``reachable`` (None if not checked because the path
        is not tangent-continuous), ``failure`` (None, or ``s``, ``segment``, ``kind``, ``joint``,
        ``p``, ``rpy`` of the pose, ``message``) and ``ik`` (when reachable: ``nodes``,
        ``min_sigma``, ``min_sigma_s``, ``min_sigma_segment``, ``ill_conditioned_nodes``,
        ``max_residual``, per-segment ``segment_min_sigma``, ``q_min``, ``q_max`` [rad]).

    Raises
    ------
    ConfigError
        For an invalid configuration (also a path the core refuses for another reason than its
        continuity, e.g. a blend radius that does not fit).
    """
    if isinstance(config, Mapping):
        cfg_in = dict(config)
    else:
        cfg_in = anchor_paths(load_toml(config), _FsPath(config).parent)
    if overrides:
        cfg_in = apply_overrides(cfg_in, overrides)
    cfg, chain = resolve_loaded(cfg_in)
    report = _geometry_report(cfg)
    if not report["tangent_continuous"]:
        return report

    path = build_path(cfg["path"])
    report["length"] = float(path.length)
    report["corners"] = [
        {k: getattr(c, k) for k in ("waypoint", "kind", "turn", "deviation", "max_curvature", "length")}
        for c in path.corner_blends
    ]
    if report["orientation"]["kind"] == "interpolated":
        report["orientation"]["key_s"] = [float(x) for x in path.orientation.key_s]
        report["orientation"]["key_angles"] = [float(x) for x in path.orientation.key_angles]
    try:
        problem = Problem._from_resolved(cfg, chain)
    except _core.PathError as e:
        report["reachable"] = False
        report["failure"] = _failure(path, e)
        return report
    report["reachable"] = True
    report["ik"] = _ik_report(problem.joint_path, path.num_segments)
    return report


def _joint_lines(report: dict) -> list[str]:
    """The table of how consecutive segments meet: gap, tangent angle and curvature jump."""
    lines = []
    lines.append(
        f"Tangent continuity (limits: gap <= {_core.PATH_MAX_GAP:g} m, angle <= {_core.PATH_MAX_TURN:g} rad)"
    )
    jump = "dP'' [1/m]"
    lines.append(f"  {'joint':>7} {'s [m]':>9} {'gap [m]':>10} {'angle [rad]':>12} {jump:>11}")
    for j in report["joints"]:
        mark = "" if j["ok"] else "   <-- NOT TANGENT-CONTINUOUS"
        lines.append(
            f"  {str(j['index'] + 1) + '->' + str(j['index'] + 2):>7} {j['s']:>9.5f} {j['gap']:>10.2e} "
            f"{j['angle']:>12.3e} {j['curvature_jump']:>11.3f}{mark}"
        )
    if not report["joints"]:
        lines.append("  (a single segment)")
    elif report["tangent_continuous"]:
        jumps = [j for j in report["joints"] if j["curvature_jump"] > CURVATURE_TOL]
        lines.append(
            "  curvature-continuous (G2) at every joint"
            if not jumps
            else f"  the curvature jumps at {len(jumps)} joint(s) (dP'' > {CURVATURE_TOL:g} 1/m): the joint "
            'accelerations step there and a jerk limit cannot hold (path.corner_blend = "g2" avoids it)'
        )
    return lines


def _corner_lines(corners: list | None) -> list[str]:
    """The corner blends of a waypoint / rounded_polygon path: deviation and largest curvature."""
    if not corners:
        return []
    lines = ["", f"Corner blends ({len(corners)})"]
    for c in corners:
        lines.append(
            f"  point {c['waypoint']:>3}: {c['kind']:<4} turn {math.degrees(c['turn']):7.2f} deg, deviation "
            f"{c['deviation']:.6f} m, largest curvature {c['max_curvature']:.4f} 1/m, "
            f"length {c['length']:.6f} m"
        )
    return lines


def _joints(segments: list) -> list[dict]:
    """How consecutive segments meet, and whether Path accepts the joint."""
    joints = []
    for j in _core.tangent_continuity(segments):
        joints.append(
            {
                "index": int(j.index),
                "s": float(j.s),
                "gap": float(j.gap),
                "angle": float(j.angle),
                "curvature_jump": float(j.curvature_jump),
                "ok": bool(j.ok),
            }
        )
    return joints


def _failure(path: Any, e: Any) -> dict:
    """Where the robot cannot follow the path: s, segment, the pose there and the core's message."""
    sample = path.eval_on(int(e.segment), float(e.s))
    return {
        "s": float(e.s),
        "segment": int(e.segment),
        "kind": path.segment(int(e.segment)).kind(),
        "joint": int(e.joint),
        "p": np.asarray(sample.p, dtype=float).tolist(),
        "rpy": np.asarray(_core.rpy_angles(sample.R), dtype=float).tolist(),
        "message": str(e),
    }


def _ik_report(jp: Any, num_segments: int) -> dict:
    """The conditioning of a followed path: per node, per segment and the joint ranges."""
    d = jp.diagnostics
    seg_of_node = np.asarray(jp.segment)
    sigma = np.asarray(jp.sigma_min, dtype=float)
    return {
        "nodes": int(len(seg_of_node)),
        "min_sigma": float(d["min_sigma"]),
        "min_sigma_s": float(d["min_sigma_s"]),
        "min_sigma_segment": int(d["min_sigma_segment"]),
        "ill_conditioned_nodes": int(d["ill_conditioned_nodes"]),
        "max_residual": float(d["max_residual"]),
        "segment_min_sigma": [float(sigma[seg_of_node == k].min()) for k in range(num_segments)],
        "q_min": np.asarray(d["q_min"], dtype=float).tolist(),
        "q_max": np.asarray(d["q_max"], dtype=float).tolist(),
    }


def _point(p: Sequence[float]) -> str:
    return "(" + ", ".join(f"{x:.4f}" for x in p) + ")"


def _task_line(task: Mapping) -> str:
    """What the IK follows (ik.task) and the secondary objective of a redundant robot."""
    what = "position and tool z axis (5-D)" if task["task"] == "tool_axis" else "pose (6-D)"
    gain_unit = "/m^4" if task["redundancy"] == "manipulability" else "/m"  # z = k grad w, w in m^3
    return (
        f"Task: {what}; a redundant robot resolves its spare joints by the flow towards "
        f"{task['redundancy']} (gain {task['redundancy_gain']:g} {gain_unit}, docs/redundancy.md)"
    )


def _payload_line(payload: Mapping) -> str:
    """The tool's payload (robot.payload), as `tetraj check` prints it."""
    if not payload["mass"] > 0:
        return "Payload: none (robot.payload.mass = 0)"
    inertia = np.asarray(payload["inertia"], dtype=float)
    return (
        f"Payload: {payload['mass']:.4g} kg, centre of mass {_point(payload['com'])} m (tool frame), "
        f"inertia diagonal ({', '.join(f'{x:.4g}' for x in np.diag(inertia))}) kg m^2"
        + ("" if np.count_nonzero(inertia - np.diag(np.diag(inertia))) == 0 else " (with products)")
    )


def format_report(report: Mapping) -> list[str]:
    """The lines ``tetraj check`` prints for a :func:`check_path` report (segments 1-based)."""
    lines = []
    segs = report["segments"]
    total = sum(s["length"] for s in segs)
    lines.append(f"Path ({report['type']}): {len(segs)} segments, length {total:.6f} m")
    head = f"  {'seg':>4} {'kind':<8} {'s [m]':>9} {'length [m]':>11}  details"
    lines += [head, "  " + "-" * (len(head) + 30)]
    for s in segs:
        if "radius" in s:
            detail = (
                f"radius {s['radius']:.4f} m, angle {math.degrees(s['angle']):.2f} deg, "
                f"centre {_point(s['centre'])}"
            )
        elif "curvature" in s:
            k0, k1 = s["curvature"]
            detail = f"curvature {k0:.4f} -> {k1:.4f} 1/m, {_point(s['start'])} -> {_point(s['end'])}"
        else:
            detail = f"{_point(s['start'])} -> {_point(s['end'])}"
        lines.append(f"  {s['index'] + 1:>4} {s['kind']:<8} {s['s']:>9.5f} {s['length']:>11.6f}  {detail}")
    lines.append("")
    lines += _joint_lines(report)
    lines += _corner_lines(report.get("corners"))
    if not report["tangent_continuous"]:
        bad = [j for j in report["joints"] if not j["ok"]]
        j = bad[0]
        lines.append("")
        lines.append(
            f"NOT TANGENT-CONTINUOUS: segments {j['index'] + 1} -> {j['index'] + 2} at s = {j['s']:.6f} m: "
            f"tangent angle {j['angle']:.6g} rad ({math.degrees(j['angle']):.4g} deg), gap {j['gap']:.3g} m"
            + (f"; {len(bad) - 1} more joint(s)" if len(bad) > 1 else "")
            + " (reachability not checked)"
        )
        return lines
    o = report["orientation"]
    lines.append("")
    lines += [_payload_line(report["payload"]), _task_line(report["task"])]
    if o["kind"] == "interpolated":
        keys = ", ".join(f"{x:.4f}" for x in o["key_s"])
        angles = ", ".join(f"{math.degrees(a):.2f}" for a in o["key_angles"])
        lines.append(
            f"Orientation: interpolated, keys at s = [{keys}] m, turning [{angles}] deg between them"
        )
    else:
        lines.append("Orientation: constant")
    lines.append("")
    if report["reachable"]:
        ik = report["ik"]
        lines.append(
            f"Reachable: IK converged at all {ik['nodes']} nodes (largest residual {ik['max_residual']:.2e})"
        )
        lines.append(
            f"  smallest singular value of J {ik['min_sigma']:.4g} at s = {ik['min_sigma_s']:.4f} m "
            f"(segment {ik['min_sigma_segment'] + 1}); {ik['ill_conditioned_nodes']} ill-conditioned node(s)"
        )
        lines.append(
            "  per segment: " + ", ".join(f"{k + 1}: {v:.3g}" for k, v in enumerate(ik["segment_min_sigma"]))
        )
        lo = ", ".join(f"{math.degrees(x):.1f}" for x in ik["q_min"])
        hi = ", ".join(f"{math.degrees(x):.1f}" for x in ik["q_max"])
        lines.append(f"  joint ranges [deg]: min [{lo}], max [{hi}]")
    else:
        f = report["failure"]
        rpy = ", ".join(f"{x:.4f}" for x in f["rpy"])
        lines.append(
            f"UNREACHABLE: segment {f['segment'] + 1} ({f['kind']}) at s = {f['s']:.6f} m, pose p = "
            f"{_point(f['p'])} m, rpy = ({rpy}) rad"
            + ("; the path before it was followed" if f["s"] > 0 else " (the start: check ik.seed)")
        )
        lines.append(f"  {f['message']}")
    return lines
