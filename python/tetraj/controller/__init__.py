"""From plan to controller: ROS 2 trajectories, URScript programs and controller-rate streams, each
re-verified at the controller's own rate (docs/export.md).

>>> from tetraj import controller
>>> report = controller.export(problem, x, "urscript", "out/trajectory.script")   # doctest: +SKIP
>>> report.reverification.ok, report.reverification.worst["qdd"].ratio             # doctest: +SKIP
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .. import _core
from ..config import apply_overrides
from ..problem import Problem
from . import ros2, stream, urscript
from .options import DEFAULT_RATE, FILE_NAMES, FORMATS, ExportOptions, parse_formats, resolve_options
from .reverify import Reverification, reverify, summary_line, warning_lines
from .samples import Points, joint_names, sample_points

__all__ = [
    "FORMATS",
    "FILE_NAMES",
    "DEFAULT_RATE",
    "ExportOptions",
    "ExportReport",
    "Points",
    "Reverification",
    "export",
    "export_points",
    "joint_names",
    "load_result",
    "parse_formats",
    "resolve_options",
    "reverify",
    "summary_line",
    "warning_lines",
]


@dataclass
class ExportReport:
    """One export: its file, options and the re-verification of the controller's motion."""

    path: Path
    options: ExportOptions
    reverification: Reverification

    def to_dict(self) -> dict:
        return {
            "format": self.options.fmt,
            "file": str(self.path),
            "rate": self.options.rate,
            **self.reverification.to_dict(),
        }


def export_points(problem: Any, x: Any, options: ExportOptions) -> Points:
    """The points of an export: the plan sampled at the export's period (uniform for URScript and
    streams, with t_f last for ROS 2)."""
    return sample_points(
        problem, np.asarray(x, dtype=float), options.period, options.fmt in ("urscript", "stream")
    )


def _write(problem: Any, x: Any, points: Points, options: ExportOptions, path: Path) -> Path:
    if options.fmt == "ros2":
        return ros2.write_goal_yaml(points, path)
    if options.fmt == "ros2-bag":
        return ros2.write_bag(points, path)
    if options.fmt == "stream":
        return stream.write_stream(points, problem, path)
    seam = problem.seam_dict(*x)  # the process window: on at t(s_seam_begin), off at t(s_seam_end)
    header = f"tetraj {_core.__version__}: x = [{x[0]:.10g}, {x[1]:.10g}, {x[2]:.10g}] s"
    return urscript.write_program(points, options, path, uniform=(seam["t_on"], seam["t_off"]), header=header)


def export(
    problem: Any, x: Any, fmt: str, path: str | Path, strict: bool = False, **options: Any
) -> ExportReport:
    """Write one export of the plan ``x`` = [t_f, t_u, t_a] and re-verify it at the controller's rate.

    Parameters
    ----------
    problem : tetraj.Problem
    x : array (3,)
        The timing [s].
    fmt : {"ros2", "ros2-bag", "urscript", "stream"}
    path : str or pathlib.Path
        The file (a folder for ``ros2-bag``); its directory must exist. Written atomically.
    strict : bool
        Refuse (``tetraj.InputError``, nothing written) when the controller's motion exceeds a limit.
    **options
        ``rate``, ``controller_rate`` [Hz], and for URScript ``lookahead_time``, ``gain``,
        ``digital_output``, ``movej_speed``, ``movej_acceleration`` (:func:`resolve_options`).

    Returns
    -------
    ExportReport
        With the worst ratio per quantity of the rebuilt controller motion and, when one exceeds 1 and
        a finer rate would keep them <= 1, that rate.
    """
    opts = resolve_options(fmt, **options)
    x = [float(v) for v in x]
    points = export_points(problem, x, opts)
    rv = reverify(points, opts, problem.limits)
    if not rv.ok:
        rv.suggested_rate, rv.note = suggest_rate(problem, x, opts)
        if strict:
            lines = warning_lines(fmt, rv)
            raise _core.InputError(
                f"--strict: {fmt} not written ({Path(path)}): " + "; ".join(ln[9:] for ln in lines)
            )
    written = _write(problem, x, points, opts, Path(path))
    return ExportReport(written, opts, rv)


def _candidates(opts: ExportOptions) -> list:
    """Finer export rates to try, coarsest first: controller_rate / m for the m between (linear), or
    doubling up to the controller's rate (quintic)."""
    if opts.fmt in ("urscript", "stream"):
        m = round(opts.controller_rate / opts.rate)
        return [opts.controller_rate / k for k in range(m - 1, 0, -1)]
    out, r = [], opts.rate * 2
    while r < opts.controller_rate:
        out.append(r)
        r *= 2
    return [*out, max(opts.controller_rate, opts.rate * 2)]


def _passes(problem: Any, x: Any, opts: ExportOptions, rate: float) -> bool:
    trial = resolve_options(**{**vars(opts), "rate": rate})
    return reverify(export_points(problem, x, trial), trial, problem.limits).ok


def suggest_rate(problem: Any, x: Any, opts: ExportOptions) -> tuple:
    """(the coarsest finer rate whose controller motion keeps every ratio <= 1, "") or (None, why not).
    The finest candidate is tried first, then the coarsest passing one is found by bisection."""
    cands = _candidates(opts)
    if not cands or not _passes(problem, x, opts, cands[-1]):
        return None, (
            "no finer rate helps: the planned motion itself exceeds the limit (a slower timing; a jerk "
            "step at a path junction: G2 corners, docs/smooth-corners.md)"
        )
    lo, hi = -1, len(cands) - 1  # cands[hi] passes; the export's own rate (lo) fails
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if _passes(problem, x, opts, cands[mid]):
            hi = mid
        else:
            lo = mid
    return cands[hi], ""


def load_result(path: str | Path, overrides: Any = ()) -> tuple:
    """The problem and the plan x of a ``tetraj plan --out DIR`` result (DIR/result.json): the
    resolved configuration (``config``) and the mean plan's x (``mean.x``), without planning again.

    Relative file paths in the configuration (robot.urdf, path.file) are taken from the working
    directory, as ``tetraj plan`` had them. ``overrides`` (``"KEY=VALUE"`` strings or a mapping, as
    ``--set``) change the saved configuration, e.g. ``robot.joint_names``.
    """
    path = Path(path)
    with open(path, encoding="utf-8") as f:
        try:
            doc = json.load(f)
        except json.JSONDecodeError as e:
            raise _core.InputError(f"{path}: not a tetraj result (invalid JSON: {e})") from e
    if not isinstance(doc, dict) or "config" not in doc or "x" not in doc.get("mean", {}):
        raise _core.InputError(
            f"{path}: not a tetraj plan result (expected the keys config and mean.x of `tetraj plan --out`)"
        )
    config = _restore_inf(doc["config"])
    problem = Problem(apply_overrides(config, overrides) if overrides else config)
    return problem, [float(v) for v in doc["mean"]["x"]]


def _restore_inf(value: Any, key: str = "") -> Any:
    """JSON null back to +-inf in the configuration's limit vectors (strict JSON wrote inf as null)."""
    if isinstance(value, dict):
        return {k: _restore_inf(v, k) for k, v in value.items()}
    if key in _INF_KEYS and isinstance(value, list):
        fill = -np.inf if key == "q_min" else np.inf
        return [fill if e is None else e for e in value]
    return value


_INF_KEYS = ("qd_max", "qdd_max", "tau_max", "jerk_max", "q_min", "q_max")
