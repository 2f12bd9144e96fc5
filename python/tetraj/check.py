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

from collections.abc import Mapping, Sequence
from pathlib import Path as _FsPath
from typing import Any

import numpy as np

from . import _core
from .config import anchor_paths, apply_overrides, build_path, build_segments, load_toml, resolve_loaded
from .problem import Problem

__all__ = ["check_path", "CURVATURE_TOL"]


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
    report["task"]["joints"] = len(cfg["robot"]["qd_max"])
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
        ``inertia``), ``task`` (``ik.task``, ``ik.redundancy``, ``ik.redundancy_gain``, and the
        robot's ``joints``),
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
    cfg, chain = resolve_loaded(_loaded(config, overrides))
    report = _geometry_report(cfg)
    if report["tangent_continuous"]:
        _path_report(report, cfg, chain)
    return report


def _loaded(config: str | _FsPath | Mapping, overrides: Sequence[str] | Mapping[str, Any]) -> dict:
    """The configuration as a dict (a TOML file read, its paths anchored at its folder), overridden."""
    if isinstance(config, Mapping):
        cfg_in = dict(config)
    else:
        cfg_in = anchor_paths(load_toml(config), _FsPath(config).parent)
    return apply_overrides(cfg_in, overrides) if overrides else cfg_in


def _path_report(report: dict, cfg: dict, chain: Any) -> None:
    """Fill in what needs the built path: its length, corner blends and orientation keys, and whether
    the robot can follow it (the IK's conditioning, or where it fails)."""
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
        return
    report["reachable"] = True
    report["ik"] = _ik_report(problem.joint_path, path.num_segments)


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
