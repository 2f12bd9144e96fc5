"""Text rendering: every line the command line prints about a plan, an evaluation, a comparison, a
path check, the corner blends and the segment junctions. Only formatting: the numbers come from the
result types (:mod:`tetraj.results`) and the reports of :mod:`tetraj.check`, :mod:`tetraj.corners`
and :mod:`tetraj.junctions`; nothing here prints (the progress bar
writes to the stream it is given).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any, TextIO

import numpy as np

from . import __version__, _core
from .branch import branch_dict, branch_lines
from .check import CURVATURE_TOL
from .junctions import STEP_TOL
from .problem import Problem
from .results import QUANTITIES, UNITS, Evaluation, Result

__all__ = [
    "ratio_text",
    "where",
    "conditioning_line",
    "binding_line",
    "seam_line",
    "suggestion_lines",
    "infeasible_line",
    "ratio_table",
    "evaluation_summary",
    "runs_table",
    "plan_header",
    "mean_report",
    "ProgressBar",
    "plan_warnings",
    "evaluation_report",
    "mode_line",
    "compare_header",
    "compare_table",
    "compare_report",
    "bound_lines",
    "check_lines",
    "CORNER_COLUMNS",
    "corner_table",
    "jerk_warning",
]


# ----------------------------------------------------------------------------------------------
# Plans and evaluations (tetraj plan, tetraj evaluate)
# ----------------------------------------------------------------------------------------------


def _number(x: float, width: int = 10, digits: int = 4) -> str:
    if x is None or not np.isfinite(x):
        return f"{'-':>{width}}"
    if x != 0 and (abs(x) >= 1e6 or abs(x) < 1e-3):
        return f"{x:>{width}.{digits - 1}e}"
    return f"{x:>{width}.{digits}f}"


def ratio_text(r: float) -> str:
    """A ratio to its limit, with enough digits to show a violation that rounds to 1.0000."""
    if r > 1.0 and round(r, 4) <= 1.0:
        return f"{r:.8f}"
    return f"{r:.4f}"


def where(b: Any) -> str:
    return f"t = {b.t:.4f} s, s = {b.s:.4f} m, segment {b.segment + 1}"


def conditioning_line(ev: Evaluation) -> str:
    """A note when the path comes close to a singularity (reported, not refused), else ''."""
    c = ev.conditioning
    if not c or c.get("ill_conditioned_nodes", 0) == 0:
        return ""
    return (
        f"Note: the path passes near a singularity: smallest singular value of J {c['min_sigma']:.4g} "
        f"at s = {c['s']:.4f} m (segment {c['segment'] + 1}); {c['ill_conditioned_nodes']} IK node(s) "
        "below ik.ill_conditioned_tol"
    )


def binding_line(ev: Evaluation, bound: Any = None) -> str:
    """The binding constraint: the largest ratio to a limit, or, when x sits on a bound of the search
    box (``bound``: the core's ``ActiveBound`` of ``Problem.box_bound``) with every limit below 0.999 of
    its value, that bound and its key (the largest ratio after it); with both, the two."""
    b = ev.binding
    joint = f"{b.label}: {ratio_text(b.ratio)} of its limit ({where(b)})"
    if bound is None or not bound.key:
        return joint
    box = f"the search box's bound {bound.bound} = {bound.value:.6g} s ({bound.key})"
    if b.ratio < 0.999:
        return f"{box}; no limit is reached (largest: {joint})"
    return f"{joint}; also on {box}"


def seam_line(seam: dict) -> str:
    """The process window of a plan (``Problem.seam_dict``): the seam at speed, the ramps, on/off."""
    if seam["s_begin"] == 0.0 and seam["leads"][1] == 0.0:
        return ""
    return (
        f"Seam: s = {seam['s_begin']:.4f} ... {seam['s_end']:.4f} m, {100 * seam['share']:.2f} % of it at "
        f"{seam['speed']:.5g} m/s (mode.uniform = {seam['uniform']}); ramps of {seam['ramp']:.4f} m use "
        f"{seam['lead_in']:.4f} m of the lead-in ({seam['leads'][0]:.4f} m) and {seam['lead_out']:.4f} m "
        f"of the lead-out ({seam['leads'][1]:.4f} m); process on at t = {seam['t_on']:.4f} s, off at "
        f"t = {seam['t_off']:.4f} s"
    )


def infeasible_line(what: str, ev: Evaluation, t_max: float | None = None) -> str:
    """One line: the x, the worst violated constraint (value, limit, ratio, excess), where, and a hint
    when the best t_f sits at the box's upper bound pso.t_max."""
    bad = ev.violations()
    worst = bad[0] if bad else ev.binding
    more = f"; {len(bad) - 1} more constraint(s) violated" if len(bad) > 1 else ""
    unit = UNITS[worst.quantity]
    value = float(ev.max_abs[worst.quantity][worst.joint])
    limit = float(ev.limits[worst.quantity][worst.joint])
    excess = f", {100.0 * (worst.ratio - 1.0):.4g} % over" if worst.ratio > 1.0 else ""
    hint = ""
    if t_max is not None and ev.t_f >= t_max * (1.0 - 1e-9):
        hint = (
            f"; t_f is at its upper bound pso.t_max = {t_max:g} s: no timing up to pso.t_max meets the "
            "limits (raise pso.t_max)"
        )
    return (
        f"INFEASIBLE: {what}, x = [{ev.t_f:.6g}, {ev.t_u:.6g}, {ev.t_a:.6g}] s: worst constraint "
        f"{worst.label} reaches {value:.6g} {unit} = {ratio_text(worst.ratio)} x its limit {limit:.6g} {unit}"
        f"{excess} ({where(worst)}){more}{hint}"
    )


def suggestion_lines(doc: dict) -> list[str]:
    """What would work, for an infeasible plan (``doc["suggestion"]``: Problem.feasible_limits)."""
    found = doc.get("suggestion")
    if not found:
        return []
    lines = []
    if (leads := found.get("leads")) is not None:
        length = f"path.lead_in = {leads['lead_in']:.4g} m, path.lead_out = {leads['lead_out']:.4g} m"
        lines.append(
            f"The leads are too short for the ramps under the limits: {length} plan feasibly "
            f"({leads['plans']} plans)"
            if leads["reachable"]
            else f"The leads are too short for the ramps, and {length} leave the robot's reach"
        )
    v, T = found["cruise_speed"], found["total_time"]
    if v == 0.0 and T == 0.0:
        return [*lines, "No cruise speed and no total time plans feasibly on this path under these limits"]
    t_max = doc["config"]["pso"]["t_max"]

    def need(key: str) -> str:  # the t_max the suggestion was planned with, when above pso.t_max
        return f" with pso.t_max = {found[key]:.6g} s" if found[key] > t_max else ""

    what = [
        f"mode.cruise_speed <= {v:.6g} m/s{need('speed_t_max')}" if v > 0 else "",
        f"mode.total_time >= {T:.6g} s{need('time_t_max')}" if T > 0 else "",
    ]
    return [
        *lines,
        f"Feasible on this path and limits ({found['plans']} plans): {' or '.join(w for w in what if w)}",
    ]


def ratio_table(ev: Evaluation, title: str) -> list[str]:
    """The ratios max |value| / limit per quantity and joint ('!' above 1), then the values max |value|
    in the quantities' units, each block under its own heading of joint columns."""
    n = len(ev.ratio["tau"])
    columns = "".join(f"{'joint ' + str(j + 1):>10}" for j in range(n))
    lines = [title, f"  {'quantity':<16}" + columns]
    quantities = ev.quantities  # plus the jerk with a jerk limit
    for q in quantities:
        cells = ""
        for j in range(n):
            r = float(ev.ratio[q][j])
            mark = "!" if r > 1.0 else " "
            cells += f"{r:>9.4f}{mark}"
        lines.append(f"  {q + ' [' + UNITS[q] + ']':<16}{cells}")
    lines.append(f"  {'max |value|':<16}" + columns)
    for q in quantities:
        lines.append(
            f"  {q + ' [' + UNITS[q] + ']':<16}" + "".join(_number(float(v), 10, 3) for v in ev.max_abs[q])
        )
    return lines


def evaluation_summary(ev: Evaluation) -> list[str]:
    share = getattr(ev, "uniform_share", float("nan"))
    share_text = f"   uniform speed over {100 * share:.2f} % of the path" if np.isfinite(share) else ""
    return [
        f"  t_f = {ev.t_f:.4f} s   t_u = {ev.t_u:.4f} s   t_a = {ev.t_a:.4f} s   t_b = {ev.t_b:.4f} s",
        f"  J_t = {ev.J_t:.4f} s   J_e = {ev.J_e:.4f} N^2 m^2 s   J = {ev.J:.4f}   penalty = {ev.penalty:.6g}"
        f"   fitness = {ev.fitness:.4f}",
        f"  t_u/t_f = {ev.t_u / ev.t_f:.4f}   cruise speed = {ev.sd_max:.5f} m/s   "
        f"peak path acceleration = {ev.sdd_max:.5f} m/s^2" + share_text,
        f"  feasible = {'yes' if ev.feasible else 'NO'}   ({ev.mode} mode, {ev.samples} samples)",
    ]


#: The paper's robot (its Table I: modified D-H rows and link masses); the runs' table cites the
#: paper's Table IV only for this robot.
PAPER_DH = (
    (0.0, 0.0, 0.0, 0.0),
    (-math.pi / 2, 0.051, 0.0, 0.0),
    (0.0, 0.295, 0.0, 0.0),
    (-math.pi / 2, 0.0973, 0.3435, 0.0),
    (math.pi / 2, 0.0, 0.0, 0.0),
    (-math.pi / 2, 0.0, 0.0, 0.0),
)
PAPER_MASS = (1.5, 3.5, 1.5, 3.0, 2.5, 0.5)


def runs_title(config: Mapping) -> str:
    """The title of the runs' table; it cites the paper's Table IV for the paper's robot only."""
    robot = config["robot"]
    dh, mass = (np.asarray(robot.get(k, ()), dtype=float) for k in ("dh", "mass"))
    paper = dh.shape == (6, 4) and np.allclose(dh, PAPER_DH, rtol=0, atol=1e-12)
    paper = paper and mass.shape == (6,) and np.allclose(mass, PAPER_MASS, rtol=0, atol=1e-12)
    cite = "cf. the paper's Table IV; " if paper else ""
    return f"Runs ({cite}structured evaluation on the optimiser's grid)"


def runs_table(runs: list[Result]) -> list[str]:
    head = (
        f"{'run':>4} {'seed':>6} {'t_f [s]':>10} {'t_u [s]':>10} {'t_a [s]':>10} {'fitness':>10} "
        f"{'penalty':>10} {'feasible':>9} {'time [s]':>9}"
    )
    lines = [head, "-" * len(head)]
    for i, r in enumerate(runs):
        lines.append(
            f"{i + 1:>4} {r.seed:>6} {r.t_f:>10.4f} {r.t_u:>10.4f} {r.t_a:>10.4f} {r.fitness:>10.4f} "
            f"{r.penalty:>10.4g} {'yes' if r.feasible else 'NO':>9} {r.wall_time:>9.2f}"
        )
    return lines


def plan_header(problem: Problem, settings: dict, runs: int) -> list[str]:
    """What ``tetraj plan`` is about to do: the file, robot, path, PSO settings and mode."""
    cfg = problem.config
    return [
        f"tetraj {__version__}: {problem.source}",
        f"robot {cfg['robot']['name']!r} ({problem.dof} joints), path {cfg['path']['type']} of "
        f"{problem.path.num_segments} segments, length {problem.path_length:.4f} m",
        f"PSO: {settings['swarm_size']} particles x {settings['iterations']} iterations, "
        f"constraints {settings['constraints']}, bounds {settings['bounds']}, "
        f"{runs} run(s) from seed {settings['seed']}",
        mode_line(problem.mode_settings()),
        *branch_lines(branch_dict(problem.ik_branch)),
        "",
    ]


def mean_report(
    count: int, mean: Evaluation, verification: Evaluation, problem: Any = None, x: Any = None
) -> list[str]:
    """The mean solution's summary, its ratio tables and its binding constraint; with ``problem``
    and the mean ``x``, the box bound x sits on (in the binding line) and the seam's process window."""
    lines = ["", f"Mean solution of {count} run(s), re-evaluated", *evaluation_summary(mean), ""]
    lines += ratio_table(mean, f"Max |value| / limit per joint ({mean.mode}, {mean.samples} samples)")
    lines.append("")
    lines += ratio_table(
        verification,
        f"Verification: max |value| / limit ({verification.mode}, {verification.samples} samples)",
    )
    lines += [f"  feasible = {'yes' if verification.feasible else 'NO'}", ""]
    bound = None if problem is None else problem.box_bound(*x)
    lines.append(f"Binding constraint: {binding_line(verification, bound)}")
    if problem is not None and (seam := seam_line(problem.seam_dict(*x))):
        lines.append(seam)
    note = conditioning_line(verification)
    if note:
        lines.append(note)
    return lines


class ProgressBar:
    """A one-line progress bar on a TTY stream; the core calls it after every PSO iteration."""

    def __init__(self, label: str, stream: TextIO, width: int = 30):
        self.label, self.stream, self.width = label, stream, width

    def __call__(self, iteration: int, iterations: int, best: float) -> bool:
        frac = iteration / iterations if iterations else 1.0
        filled = int(round(frac * self.width))
        bar = "#" * filled + "." * (self.width - filled)
        self.stream.write(f"\r{self.label} [{bar}] {iteration}/{iterations}  best fitness {best:.5g}   ")
        self.stream.flush()
        return True

    def close(self) -> None:
        self.stream.write("\r" + " " * (len(self.label) + self.width + 48) + "\r")
        self.stream.flush()


def plan_warnings(runs: list[Result], mean: Evaluation, verification: Evaluation, t_max: float) -> list[str]:
    """An INFEASIBLE line per run whose best x (or its dense verification) violates a limit, then one
    for the mean plan and one for its dense verification when they do."""
    loud: list[str] = []
    for i, r in enumerate(runs):
        if not r.feasible:
            loud.append(infeasible_line(f"run {i + 1} (seed {r.seed})", r.best, t_max))
        elif not r.verification.feasible:
            what = f"run {i + 1} (seed {r.seed}), dense direct verification"
            loud.append(infeasible_line(what, r.verification, t_max))
    if not mean.feasible:
        loud.append(infeasible_line("mean plan", mean, t_max))
    if not verification.feasible:
        loud.append(infeasible_line("mean plan, dense direct verification", verification, t_max))
    return loud


def evaluation_report(ev: Evaluation, x: Sequence[float], problem: Any) -> list[str]:
    """What ``tetraj evaluate`` prints of one timing x (as given on the command line) on ``problem``
    (the binding line names the box bound x sits on, if any)."""
    lines = [f"Evaluation of x = [{x[0]}, {x[1]}, {x[2]}] s ({problem.source})", *evaluation_summary(ev), ""]
    lines += [*ratio_table(ev, "Max |value| / limit per joint"), ""]
    bound = None if ev.outside_box else problem.box_bound(ev.t_f, ev.t_u, ev.t_a)
    lines.append(f"Binding constraint: {binding_line(ev, bound)}")
    note = conditioning_line(ev)
    if note:
        lines.append(note)
    if ev.outside_box:
        lines.append(f"Note: x is outside the optimiser's box ([pso]): {ev.outside_box}")
    return lines


# ----------------------------------------------------------------------------------------------
# TOPP-RA beside our plan (tetraj compare)
# ----------------------------------------------------------------------------------------------


def compare_header(problem: Problem) -> list[str]:
    """What ``tetraj compare`` prints before it plans: the file, robot, path, limit margin and mode."""
    cfg = problem.config
    return [
        f"tetraj {__version__}: {problem.source}",
        f"robot {cfg['robot']['name']!r} ({problem.dof} joints), path of {problem.path.num_segments} "
        f"segments, length {problem.path_length:.4f} m; "
        f"limits x (1 - {cfg['pso']['limit_margin']:g}) on both sides",
        mode_line(problem.mode_settings()),
    ]


def mode_line(mode: dict) -> str:
    seam = "; uniform speed over the whole seam" if mode.get("uniform") == "seam" else ""
    if mode["cruise_speed"] > 0:
        return (
            f"Mode: required cruise speed {mode['cruise_speed']:.6g} m/s "
            f"(t_u = 2 s_e / v - t_f; the search runs over t_f, t_a){seam}"
        )
    if mode["total_time"] > 0:
        return (
            f"Mode: fixed total time t_f = {mode['total_time']:.6g} s (the search runs over t_u, t_a){seam}"
        )
    return f"Mode: free (t_f, t_u, t_a all searched){seam}"


def compare_table(cmp: Any) -> list[str]:
    head = (
        f"{'':<34}{'t_f [s]':>9}{'J_e':>11}{'J':>9}{'tau/lim':>9}{'qd/lim':>9}{'qdd/lim':>9}"
        f"{'uniform':>9}{'feasible':>9}"
    )
    lines = [head, "-" * len(head)]

    def row(label: str, t_f: float, J_e: float, J: float, ratio: dict, share: float, ok: bool) -> str:
        cells = "".join(f"{float(np.max(ratio[q])):>9.4f}" for q in QUANTITIES)
        share_text = f"{100 * share:>8.2f}%" if np.isfinite(share) else f"{'-':>9}"
        return f"{label:<34}{t_f:>9.4f}{J_e:>11.2f}{J:>9.4f}{cells}{share_text}{'yes' if ok else 'NO':>9}"

    v = cmp.ours.verification
    lines.append(
        row("ours: PSO, 7-phase profile", v.t_f, v.J_e, v.J, v.ratio, cmp.ours.uniform_share, v.feasible)
    )
    t = cmp.toppra.evaluation
    lines.append(row("TOPP-RA time-optimal", t.t_f, t.J_e, t.J, t.ratio, math.nan, t.max_ratio() <= 1.0))
    if cmp.toppra_no_friction is not None:
        f = cmp.toppra_no_friction.evaluation
        lines.append(
            row("TOPP-RA, friction left out", f.t_f, f.J_e, f.J, f.ratio, math.nan, f.max_ratio() <= 1.0)
        )
    return lines


def compare_report(cmp: Any) -> list[str]:
    """Both plans with our cost, their ratios, and what the friction bound costs TOPP-RA."""
    topp = cmp.toppra
    lines = [
        "",
        "Our plan beside TOPP-RA's time-optimal timing of the same joint path, under the same limits,",
        "both scored by tetraj's core (J_e [N^2 m^2 s] = integral of tau^T tau dt, friction included;",
        "ratios are max |value| / limit; ours: dense direct verification)",
        *compare_table(cmp),
        "",
    ]
    ours = cmp.ours.verification
    lines.append(
        f"t_f(ours) / t_f(TOPP-RA) = {cmp.time_ratio:.4f}   J_e(ours) / J_e(TOPP-RA) = "
        f"{ours.J_e / topp.evaluation.J_e:.4f}   J(ours) / J(TOPP-RA) = {ours.J / topp.evaluation.J:.4f}"
    )
    lines.append(
        f"  what the uniform-speed section ({100 * cmp.ours.uniform_share:.1f} % of the path at "
        f"{ours.sd_max:.5f} m/s) and the jerk-continuous 7-phase profile cost in time"
    )
    b = topp.evaluation.binding
    lines.append(
        f"TOPP-RA: {topp.gridpoints} gridpoints, limits at both ends and the middle of every interval; "
        f"elsewhere our evaluation finds at most {b.ratio:.5f} x a limit ({b.label}, s = {b.s:.4f} m)"
    )
    if cmp.toppra_no_friction is not None:
        f = cmp.toppra_no_friction.evaluation
        lines.append(
            f"Friction mu g' sd (not of TOPP-RA's form) is bounded conservatively ({topp.passes} passes, t_f "
            + " -> ".join(f"{x:.6f}" for x in topp.t_f_passes)
            + " s)."
        )
        lines.append(
            f"  Left out of TOPP-RA's constraints: t_f = {f.t_f:.6f} s (the bound costs "
            f"{100 * (topp.t_f / f.t_f - 1):.4f} % in time), but then tau reaches {f.max_ratio('tau'):.4f} x "
            "its limit"
        )
    return lines


def bound_lines(lb: Any, J: float) -> list[str]:
    """``tetraj compare --bound``: the lower bound ``lb`` (:class:`tetraj.results.LowerBound`) and how
    far the plan's J is above it."""
    kind = "certified" if lb.certified else "discretised optimum, not a bound"
    friction = "viscous friction relaxed" if lb.friction else "without friction"
    return [
        "",
        f"Lower bound, same path, limits and uniform section ({kind}, {friction}, jerk limits left out, "
        f"{lb.gridpoints} gridpoints, Clarabel {1e3 * lb.solve_time:.0f} ms):",
        f"  J >= {lb.J:.4f} (its J_t {lb.J_t:.4f} s, J_e {lb.J_e:.2f}): ours is {lb.gap(J):.2f} % above",
    ]


# ----------------------------------------------------------------------------------------------
# The path check (tetraj check)
# ----------------------------------------------------------------------------------------------


def _joint_lines(report: dict) -> list[str]:
    """The table of the segment junctions (where consecutive segments meet): gap, tangent angle and
    curvature jump."""
    lines = []
    lines.append(
        f"Tangent continuity (limits: gap <= {_core.PATH_MAX_GAP:g} m, angle <= {_core.PATH_MAX_TURN:g} rad)"
    )
    jump = "dP'' [1/m]"
    lines.append(f"  {'junction':>8} {'s [m]':>9} {'gap [m]':>10} {'angle [rad]':>12} {jump:>11}")
    for j in report["joints"]:
        mark = "" if j["ok"] else "   <-- NOT TANGENT-CONTINUOUS"
        lines.append(
            f"  {str(j['index'] + 1) + '->' + str(j['index'] + 2):>8} {j['s']:>9.5f} {j['gap']:>10.2e} "
            f"{j['angle']:>12.3e} {j['curvature_jump']:>11.3f}{mark}"
        )
    if not report["joints"]:
        lines.append("  (a single segment)")
    elif report["tangent_continuous"]:
        jumps = [j for j in report["joints"] if j["curvature_jump"] > CURVATURE_TOL]
        lines.append(
            "  curvature-continuous (G2) at every junction"
            if not jumps
            else f"  the curvature jumps at {len(jumps)} junction(s) (dP'' > {CURVATURE_TOL:g} 1/m): the "
            'joint accelerations step there and a jerk limit cannot hold (path.corner_blend = "g2" avoids it)'
        )
    return lines


def _corner_lines(corners: list | None) -> list[str]:
    """The corner blends of a waypoint / rounded_polygon path, numbered 1..n along the path, each with
    its point (1-based), deviation and largest curvature."""
    if not corners:
        return []
    lines = ["", f"Corner blends ({len(corners)})"]
    for i, c in enumerate(corners):
        lines.append(
            f"  corner {i + 1:>2} (point {c['waypoint'] + 1:>2}): {c['kind']:<4} turn "
            f"{math.degrees(c['turn']):7.2f} deg, deviation {c['deviation']:.6f} m, largest curvature "
            f"{c['max_curvature']:.4f} 1/m, length {c['length']:.6f} m"
        )
    return lines


def _point(p: Sequence[float]) -> str:
    return "(" + ", ".join(f"{x:.4f}" for x in p) + ")"


def _task_line(task: Mapping) -> str:
    """What the IK follows (ik.task) and, for a redundant robot (more joints than the task's
    dimensions), the secondary objective that resolves its spare joints."""
    dims = 5 if task["task"] == "tool_axis" else 6
    what = "position and tool z axis (5-D)" if dims == 5 else "pose (6-D)"
    spare = task["joints"] - dims
    if spare <= 0:
        return f"Task: {what}; {task['joints']} joints: not redundant"
    gain_unit = "/m^4" if task["redundancy"] == "manipulability" else "/m"  # z = k grad w, w in m^3
    return (
        f"Task: {what}; {task['joints']} joints, {spare} spare, resolved by the flow towards "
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


def check_lines(report: Mapping) -> list[str]:
    """The lines ``tetraj check`` prints for a :func:`check_path` report (segments 1-based)."""
    lines = [*_segment_lines(report["type"], report["segments"]), ""]
    lines += _joint_lines(report)
    lines += _corner_lines(report.get("corners"))
    if not report["tangent_continuous"]:
        return [*lines, "", _not_tangent_line(report["joints"])]
    lines.append("")
    lines += [_payload_line(report["payload"]), _task_line(report["task"])]
    lines += [_orientation_line(report["orientation"]), ""]
    return lines + (
        _reachable_lines(report["ik"]) + branch_lines(report.get("ik_branch"))
        if report["reachable"]
        else _unreachable_lines(report["failure"])
    )


def _segment_lines(kind: str, segs: list) -> list[str]:
    """The table of the path's segments: kind, s at the start, length and the kind's details."""
    total = sum(s["length"] for s in segs)
    head = f"  {'seg':>4} {'kind':<8} {'s [m]':>9} {'length [m]':>11}  details"
    lines = [
        f"Path ({kind}): {len(segs)} segments, length {total:.6f} m",
        head,
        "  " + "-" * (len(head) + 30),
    ]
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
    return lines


def _not_tangent_line(joints: list) -> str:
    """The verdict on a path whose segments do not meet tangentially: the first such junction."""
    bad = [j for j in joints if not j["ok"]]
    j = bad[0]
    return (
        f"NOT TANGENT-CONTINUOUS: segments {j['index'] + 1} -> {j['index'] + 2} at s = {j['s']:.6f} m: "
        f"tangent angle {j['angle']:.6g} rad ({math.degrees(j['angle']):.4g} deg), gap {j['gap']:.3g} m"
        + (f"; {len(bad) - 1} more junction(s)" if len(bad) > 1 else "")
        + " (reachability not checked)"
    )


def _orientation_line(o: Mapping) -> str:
    """The tool orientation along the path: constant, or interpolated between keys."""
    if o["kind"] != "interpolated":
        return "Orientation: constant"
    keys = ", ".join(f"{x:.4f}" for x in o["key_s"])
    angles = ", ".join(f"{math.degrees(a):.2f}" for a in o["key_angles"])
    return f"Orientation: interpolated, keys at s = [{keys}] m, turning [{angles}] deg between them"


def _reachable_lines(ik: Mapping) -> list[str]:
    """The IK of a followed path: residual, conditioning (overall and per segment), joint ranges."""
    lo = ", ".join(f"{math.degrees(x):.1f}" for x in ik["q_min"])
    hi = ", ".join(f"{math.degrees(x):.1f}" for x in ik["q_max"])
    return [
        f"Reachable: IK converged at all {ik['nodes']} nodes (largest residual {ik['max_residual']:.2e})",
        f"  smallest singular value of J {ik['min_sigma']:.4g} at s = {ik['min_sigma_s']:.4f} m "
        f"(segment {ik['min_sigma_segment'] + 1}); {ik['ill_conditioned_nodes']} ill-conditioned node(s)",
        "  per segment: " + ", ".join(f"{k + 1}: {v:.3g}" for k, v in enumerate(ik["segment_min_sigma"])),
        f"  joint ranges [deg]: min [{lo}], max [{hi}]",
    ]


def _unreachable_lines(f: Mapping) -> list[str]:
    """The verdict on a path the robot cannot follow: where (segment, s, pose) and the core's message."""
    rpy = ", ".join(f"{x:.4f}" for x in f["rpy"])
    if f["joint"] >= 0:  # a position limit: reachable, but not inside the joint's range
        return [
            f"JOINT LIMIT: joint {f['joint'] + 1} at segment {f['segment'] + 1} ({f['kind']}), s = "
            f"{f['s']:.6f} m, pose p = {_point(f['p'])} m, rpy = ({rpy}) rad",
            f"  {f['message']}",
        ]
    return [
        f"UNREACHABLE: segment {f['segment'] + 1} ({f['kind']}) at s = {f['s']:.6f} m, pose p = "
        f"{_point(f['p'])} m, rpy = ({rpy}) rad"
        + ("; the path before it was followed" if f["s"] > 0 else " (the start: check ik.seed)"),
        f"  {f['message']}",
    ]


# ----------------------------------------------------------------------------------------------
# Corner blends (tetraj plan --compare-corners) and segment junctions
# ----------------------------------------------------------------------------------------------


#: The comparison's columns, in order (and their units).
CORNER_COLUMNS = (
    ("corner_blend", ""),
    ("t_f", "s"),
    ("J", ""),
    ("binding", ""),
    ("max_jerk_in_segments", "rad/s^3"),
    ("max_jerk_from_q", "rad/s^3"),
    ("max_qdd_step", "rad/s^2"),
    ("max_deviation", "m"),
)


def corner_table(rows: list[dict]) -> list[str]:
    """The comparison as a narrow text table: a row per quantity, a column per plan (headed by its
    corner blend)."""
    names = [name + (f" [{u}]" if u else "") for name, u in CORNER_COLUMNS]
    cells = [
        [v if isinstance(v, str) else f"{v:.5g}" for v in (r[n] for n, _ in CORNER_COLUMNS)] for r in rows
    ]
    first = max(len(n) for n in names)
    widths = [max(len(c) for c in col) for col in cells]
    return [
        f"{name:<{first}}" + "".join(f"  {col[k]:>{w}}" for col, w in zip(cells, widths))
        for k, name in enumerate(names)
    ]


def jerk_warning(steps: list[dict]) -> str | None:
    """The line the CLI prints when a jerk limit is set and q̈ steps at some junction (else None)."""
    bad = [j for j in steps if j["max_qdd_step"] > STEP_TOL]
    if not bad:
        return None
    worst = max(bad, key=lambda j: j["max_qdd_step"])
    return (
        f"WARNING: robot.jerk_max cannot hold at {len(bad)} segment junction(s) where the path's curvature "
        f"jumps: the joint accelerations step there (the jerk is a Dirac), by up to "
        f"{worst['max_qdd_step']:.4g} rad/s^2 (joint {worst['joint'] + 1}) at s = {worst['s']:.4f} m "
        f"between segments {worst['index'] + 1} ({worst['kinds'][0]}) and {worst['index'] + 2} "
        f"({worst['kinds'][1]}, curvature jump {worst['curvature_jump']:.4g} 1/m); the limit is met inside "
        'the segments only. A curvature-continuous path (path.corner_blend = "g2") removes the steps.'
    )
