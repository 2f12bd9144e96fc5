"""The process window (docs/modes.md): lead-in and lead-out lines tangent to the seam, mode.uniform =
"seam" (the uniform speed over the whole seam), what a plan reports of it, and the binding line on a
bound of the search box. Oracles: a numpy D-H FK of the sampled q (oracles.dh_fk), the closed form of
the seam bound c = (s_e - 2 L)/(s_e + 2 L), and the ramp length d = (s_e - v t_u)/2 from x."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import tetraj
from oracles import RobotData, dh_fk, rpy
from tetraj import _core

REPO = Path(__file__).resolve().parents[2]
WELD = REPO / "examples" / "weld_seam.toml"
SMALL = ["pso.swarm_size=20", "pso.iterations=30"]


def _weld(*overrides: str) -> tetraj.Problem:
    return tetraj.load(WELD, [*SMALL, *overrides])


def _oracle_robot(problem: tetraj.Problem) -> RobotData:
    robot = problem.config["robot"]
    return RobotData(
        robot["dh"], robot["mass"], tool_R=rpy(*robot["tool"]["rpy"]), tool_p=robot["tool"]["xyz"]
    )


def _tcp_speed(problem: tetraj.Problem, x, dt: float = 1e-3):
    """s and the TCP speed |dp/dt| of a numpy D-H FK of the sampled q (central differences)."""
    tr = problem.sample(*x, dt=dt, mode="direct")
    robot = _oracle_robot(problem)
    p = np.array([dh_fk(robot, q)[:3, 3] for q in np.asarray(tr.q)])
    t = np.asarray(tr.t)
    speed = np.linalg.norm(p[2:] - p[:-2], axis=1) / (t[2:] - t[:-2])
    return np.asarray(tr.s)[1:-1], speed


def test_leads_are_tangent_lines_with_the_orientation_held():
    plain, led = _weld(), _weld("path.lead_in=0.03", "path.lead_out=0.02")
    seam = plain.path
    path = led.path
    assert path.length == pytest.approx(seam.length + 0.05, abs=1e-12)
    assert (path.seam_begin, path.seam_end) == pytest.approx((0.03, 0.03 + seam.length), abs=1e-12)
    a, b = seam.eval(0.0), seam.eval(seam.length)
    np.testing.assert_allclose(path.eval(0.0).p, a.p - 0.03 * a.dp, atol=1e-12)
    np.testing.assert_allclose(path.eval(path.length).p, b.p + 0.02 * b.dp, atol=1e-12)
    for s in (0.0, 0.015, 0.03 + seam.length + 0.01, path.length):
        np.testing.assert_allclose(path.eval(s).R, a.R, atol=1e-12)
    np.testing.assert_allclose(path.eval(0.03 + 0.1).p, seam.eval(0.1).p, atol=1e-12)


@pytest.mark.parametrize("length", [-0.01, -1.0])
def test_a_bad_lead_length_names_the_key(length):
    with pytest.raises(tetraj.ConfigError, match=r"^path\.lead_in: expected a length >= 0"):
        _weld(f"path.lead_in={length}")


def test_seam_mode_without_leads_names_the_keys():
    with pytest.raises(tetraj.ConfigError, match=r"path\.lead_in: .*lead-in and a lead-out > 0 m"):
        _weld("mode.uniform=seam").optimize()


def test_the_seam_bound_is_the_closed_form():
    problem = _weld("path.lead_in=0.004", "path.lead_out=0.006", "mode.uniform=seam")
    s_e, L = problem.path_length, 0.004
    box = _core.TimingBox(uniform=_core.UniformMode("seam"), seam_lead=L)
    c = (s_e - 2 * L) / (s_e + 2 * L)
    lo, hi = _core.uniform_shares(box, s_e)
    assert lo == pytest.approx(c, rel=1e-15) and hi == pytest.approx(c + (1 - c) * 0.8, rel=1e-15)
    t_f = 10.0
    # on the bound the ramp covers exactly the shorter lead: d = (s_e - v t_u)/2 = L
    t_u = c * t_f
    t_a = 0.3 * (t_f - t_u) / 2
    v = 2 * s_e / (t_f + t_u)
    assert (s_e - v * t_u) / 2 == pytest.approx(L, rel=1e-12)
    w = problem.seam_dict(t_f, t_u, t_a)
    assert w["ramp"] == pytest.approx(L, rel=1e-9) and w["share"] == pytest.approx(1.0, abs=1e-9)
    assert problem.box_violation(t_f, t_u, t_a) == ""
    reason = problem.box_violation(t_f, t_u * (1 - 1e-6), t_a)
    assert "is below c t_f" in reason and "mode.uniform = seam" in reason
    assert problem.box_bound(t_f, t_u, t_a).key == "path.lead_in, path.lead_out"


@pytest.mark.parametrize("leads", [0.03, 0.008])
def test_seam_mode_holds_the_tcp_speed_over_the_whole_seam(leads):
    """FK of the sampled q: the TCP speed is 0.05 m/s within 0.1 % at every sample of the seam."""
    problem = _weld(f"path.lead_in={leads}", f"path.lead_out={leads}", "mode.uniform=seam")
    result = problem.optimize(cruise_speed=0.05)
    assert result.feasible
    w = problem.seam_dict(*result.x)
    assert w["share"] == 1.0 or w["share"] == pytest.approx(1.0, abs=1e-12)
    assert w["ramp"] <= leads * (1 + 1e-9)
    s, speed = _tcp_speed(problem, result.x)
    on = (s >= problem.path.seam_begin) & (s <= problem.path.seam_end)
    assert on.sum() > 1000
    np.testing.assert_allclose(speed[on], 0.05, rtol=1e-3)
    assert speed[~on].min() < 0.5 * 0.05  # the ramps are on the leads
    # the process-on/off instants: the profile is at the seam's ends there
    profile = problem.profile(*result.x)
    assert profile.at(w["t_on"]).s == pytest.approx(problem.path.seam_begin, abs=1e-12)
    assert profile.at(w["t_off"]).s == pytest.approx(problem.path.seam_end, abs=1e-12)


def test_shares_mode_reports_the_seam_share_at_speed(paper, paper_x):
    """The paper example (shares, no leads): the seam is the path; its share at speed is the uniform share."""
    w = paper.seam_dict(*paper_x)
    t_f, t_u, _ = paper_x
    s_e = paper.path_length
    v = 2 * s_e / (t_f + t_u)
    d = (s_e - v * t_u) / 2
    assert w["ramp"] == pytest.approx(d, rel=1e-12)
    assert w["share"] == pytest.approx((s_e - 2 * d) / s_e, rel=1e-12)
    assert (w["t_on"], w["t_off"]) == (0.0, pytest.approx(t_f, rel=1e-15))


def test_seam_mode_works_with_a_fixed_total_time_and_free():
    problem = _weld("path.lead_in=0.02", "path.lead_out=0.02", "mode.uniform=seam")
    for kwargs in ({"total_time": 12.0}, {}):
        result = problem.optimize(**kwargs)
        w = problem.seam_dict(*result.x)
        assert w["ramp"] <= 0.02 * (1 + 1e-9) and w["share"] == pytest.approx(1.0, abs=1e-12), kwargs
        assert problem.box_violation(*result.x) == ""


def test_plan_reports_the_process_window_and_the_box_bound(run_cli, tmp_path):
    out = tmp_path / "out"
    sets = [*SMALL, "path.lead_in=0.03", "path.lead_out=0.03", "mode.uniform=seam", "mode.cruise_speed=0.05"]
    r = run_cli("plan", WELD, "--out", out, "--no-plots", "--set", *sets)
    assert r.returncode == 0, r.stderr
    doc = json.loads((out / "result.json").read_text())
    seam = doc["seam"]
    assert seam["share"] == pytest.approx(1.0, abs=1e-12) and seam["leads"] == pytest.approx([0.03, 0.03])
    assert 0 < seam["t_on"] < seam["t_off"] < doc["mean"]["t_f"]
    rows = np.genfromtxt(out / "trajectory.csv", delimiter=",", names=True)
    on = rows["seam"] == 1.0
    assert rows["s"][on].min() >= 0.03 - 1e-12 and rows["s"][~on].size > 0
    np.testing.assert_allclose(rows["t"][on][[0, -1]], [seam["t_on"], seam["t_off"]], atol=1.001e-3)
    # the optimum sits on t_u = (c + (1 - c) alpha2) t_f: the binding line says so, with the key
    assert doc["box_bound"]["key"] == "pso.alpha2"
    line = next(x for x in r.stdout.splitlines() if x.startswith("Binding constraint:"))
    assert "pso.alpha2" in line and "no limit is reached" in line, line
    assert "Seam: s = 0.0300" in r.stdout


# ---- leads given as explicit segments -----------------------------------------------------------

#: A lead-in of a line and a quarter arc (radius 5 cm, clockwise about +z) ending at the weld seam's
#: start (0.25, -0.12, -0.02) tangent to it (+x), and a lead-out line from its end (0.45, 0.10, -0.02)
#: along its tangent (+y): lengths 0.05 + 0.05 pi / 2 and 0.03 m.
LEAD_LINE = {"kind": "line", "start": [0.20, -0.22, -0.02], "end": [0.20, -0.17, -0.02]}
LEAD_ARC = {
    "kind": "arc",
    "centre": [0.25, -0.17, -0.02],
    "start": [0.20, -0.17, -0.02],
    "normal": [0.0, 0.0, -1.0],
    "angle_deg": 90.0,
}
LEAD_OUT = {"kind": "line", "start": [0.45, 0.10, -0.02], "end": [0.45, 0.13, -0.02]}
L_IN, L_OUT = 0.05 + 0.05 * np.pi / 2, 0.03


def _weld_leads(**overrides) -> tetraj.Problem:
    sets = {"pso.swarm_size": 20, "pso.iterations": 30, "path.lead_in": [LEAD_LINE, LEAD_ARC]}
    return tetraj.load(WELD, {**sets, "path.lead_out": [LEAD_OUT], **overrides})


def _on_lead_segments(p: np.ndarray, s: np.ndarray, seam_end: float) -> np.ndarray:
    """Distance of each point p (at arc length s) to the given lead segment it should lie on: the
    line x = 0.20, the arc |p - centre| = 0.05 or the lead-out line x = 0.45 (all in z = -0.02)."""
    line, arc, out = s < 0.05, (s > 0.05) & (s < L_IN), s > seam_end
    d = np.full(len(s), np.nan)
    d[line] = np.hypot(p[line, 0] - 0.20, p[line, 2] + 0.02)
    d[arc] = np.hypot(np.linalg.norm(p[arc, :2] - [0.25, -0.17], axis=1) - 0.05, p[arc, 2] + 0.02)
    d[out] = np.hypot(p[out, 0] - 0.45, p[out, 2] + 0.02)
    return d[line | arc | out]


def test_explicit_lead_segments_are_the_path_before_and_after_the_seam():
    problem, seam = _weld_leads(), _weld().path
    path = problem.path
    assert (path.seam_begin, path.length - path.seam_end) == pytest.approx((L_IN, L_OUT), abs=1e-12)
    assert path.length == pytest.approx(seam.length + L_IN + L_OUT, abs=1e-12)
    s = np.linspace(0.0, path.length, 2001)
    p = np.array([path.eval(x).p for x in s])
    assert np.abs(_on_lead_segments(p, s, path.seam_end)).max() < 1e-12
    np.testing.assert_allclose(path.eval(0.0).p, LEAD_LINE["start"], atol=1e-12)
    np.testing.assert_allclose(path.eval(path.length).p, LEAD_OUT["end"], atol=1e-12)
    np.testing.assert_allclose(path.eval(L_IN + 0.1).p, seam.eval(0.1).p, atol=1e-12)
    # the tool orientation is held on the leads, at the seam's end orientations (constant here)
    for x in (0.0, 0.03, 0.1, path.seam_end + 0.01, path.length):
        np.testing.assert_allclose(path.eval(x).R, seam.eval(0.0).R, atol=1e-12)


def test_a_turning_seam_orientation_is_held_on_explicit_leads():
    """Keys at the seam's ends (at rest there): the lead-in holds the start's R, the lead-out the end's,
    and the seam keeps its own law, shifted by the lead-in's length."""
    keys = [
        {"fraction": 0.0, "rpy": [np.pi, 0.17453292519943295, 0.0]},
        {"fraction": 1.0, "rpy": [np.pi, 0.3, 0.2]},
    ]
    ori = {
        "path.orientation.kind": "interpolated",
        "path.orientation.rpy": None,
        "path.orientation.keys": keys,
    }
    path, seam = _weld_leads(**ori).path, tetraj.load(WELD, ori).path
    for x in (0.0, 0.03, 0.1, L_IN):
        np.testing.assert_allclose(path.eval(x).R, rpy(np.pi, 0.17453292519943295, 0.0), atol=1e-12)
    for x in (path.seam_end, path.seam_end + 0.02, path.length):
        np.testing.assert_allclose(path.eval(x).R, rpy(np.pi, 0.3, 0.2), atol=1e-12)
    for x in (0.05, 0.2, 0.3):
        np.testing.assert_allclose(path.eval(L_IN + x).R, seam.eval(x).R, atol=1e-12)
    assert not np.allclose(seam.eval(0.05).R, seam.eval(0.3).R)  # the seam's orientation turns


def test_a_plan_follows_the_explicit_leads_and_marks_exactly_the_seam(tmp_path):
    """FK of the exported q lies on the given lead segments; the seam column switches at s = L_IN and
    s = s_e - L_OUT; the TCP speed is 0.05 m/s within 0.1 % over the seam."""
    from tetraj.export import stream_trajectory

    problem = _weld_leads(**{"mode.uniform": "seam"})
    result = problem.optimize(cruise_speed=0.05)
    assert result.feasible
    csv = stream_trajectory(problem, result.x, tmp_path / "trajectory.csv", rate=1000.0)
    rows = np.genfromtxt(csv, delimiter=",", names=True)
    robot = _oracle_robot(problem)
    q = np.column_stack([rows[f"q{j + 1}"] for j in range(6)])
    p = np.array([dh_fk(robot, qi)[:3, 3] for qi in q])
    s = rows["s"]
    s_end = problem.path_length - L_OUT
    assert np.abs(_on_lead_segments(p, s, s_end)).max() < 1e-8
    on = rows["seam"] == 1.0
    first, last = np.flatnonzero(on)[[0, -1]]
    assert s[first - 1] < L_IN <= s[first] and s[last] <= s_end < s[last + 1]
    assert np.all(on[first : last + 1])
    t = rows["t"]
    speed = np.linalg.norm(p[2:] - p[:-2], axis=1) / (t[2:] - t[:-2])
    np.testing.assert_allclose(speed[on[1:-1]], 0.05, rtol=1e-3)


@pytest.mark.parametrize(
    ("key", "lead", "message"),
    [
        (
            "path.lead_in",
            [{"kind": "line", "start": [0.2, -0.12, -0.02], "end": [0.25, -0.12, -0.019]}],
            "path.lead_in: expected the lead-in to end at the seam's start [0.25, -0.12, -0.02] m "
            "(gap <= 1e-9 m), got an end at [0.25, -0.12, -0.019] m (gap 0.001 m)",
        ),
        (
            "path.lead_in",
            [{"kind": "line", "start": [0.25, -0.15, -0.02], "end": [0.25, -0.12, -0.02]}],
            "path.lead_in: expected the lead-in to end at the seam's start [0.25, -0.12, -0.02] m "
            "tangent to the seam (angle <= 1e-6 rad: a kink needs infinite joint acceleration), got a "
            "turn of 1.5708 rad (90 deg) from the lead's tangent [0, 1, 0] to the seam's [1, 0, 0]",
        ),
        (
            "path.lead_out",
            [{"kind": "line", "start": [0.45, 0.101, -0.02], "end": [0.45, 0.13, -0.02]}],
            "path.lead_out: expected the lead-out to start at the seam's end [0.45, 0.1, -0.02] m "
            "(gap <= 1e-9 m), got a start at [0.45, 0.101, -0.02] m (gap 0.001 m)",
        ),
    ],
)
def test_a_lead_that_does_not_meet_the_seam_is_refused(key, lead, message):
    with pytest.raises(tetraj.ConfigError) as e:
        tetraj.load(WELD, {key: lead})
    assert str(e.value) == message


def test_a_kink_inside_a_lead_names_its_segment():
    kinked = [
        {"kind": "line", "start": [0.20, -0.25, -0.02], "end": [0.20, -0.17, -0.02]},
        {"kind": "line", "start": [0.20, -0.17, -0.02], "end": [0.25, -0.12, -0.02]},
    ]
    with pytest.raises(
        tetraj.ConfigError, match=r"^path\.lead_in\[1\]: the tangent turns by 0\.7853981634 rad"
    ):
        tetraj.load(WELD, {"path.lead_in": kinked})


def test_an_unreachable_lead_reports_where():
    """The leads are checked for reachability like the seam: the IK error gives s and the segment."""
    far = {"kind": "line", "start": [-1.5, -0.12, -0.02], "end": [0.25, -0.12, -0.02]}
    with pytest.raises(tetraj.PathError, match=r"^IK failed at s=0 m \(segment 1, line\)") as e:
        tetraj.load(WELD, {"path.lead_in": [far]}).optimize()
    assert e.value.s == 0.0 and e.value.segment == 0
    away = {"kind": "line", "start": [0.45, 0.10, -0.02], "end": [0.45, 1.5, -0.02]}
    with pytest.raises(tetraj.PathError) as e:
        tetraj.load(WELD, {"path.lead_out": [away]}).optimize()
    assert e.value.s > _weld().path_length and e.value.segment == 3


def test_explicit_leads_are_not_scaled_by_the_lead_search():
    from tetraj.leads import leads_needed

    assert leads_needed(_weld_leads(**{"mode.uniform": "seam"})) is None


# ---- defaults that fit processes (pso.t_max follows the path and the speed) ---------------------


@pytest.mark.parametrize("v", [0.001, 0.01, 0.1, 1.0])
def test_the_default_t_max_admits_any_required_speed_on_a_5_m_seam(v):
    """default_t_max = max(20 s, 2 s_e / (v (1 + alpha1))): the largest t_f of v is in the box."""
    box = _core.TimingBox(cruise_speed=v)
    t_max = _core.default_t_max(box, 5.0)
    assert t_max == pytest.approx(max(20.0, 2 * 5.0 / (v * 1.1)), rel=1e-15)
    lo, hi = _core.cruise_speed_range(_core.TimingBox(t_max=t_max), 5.0)
    assert lo <= v <= hi


def test_a_slow_required_speed_plans_with_the_default_box():
    problem = _weld("mode.cruise_speed=0.001")
    s_e = problem.path_length
    assert problem.pso_settings()["t_max"] == pytest.approx(2 * s_e / (0.001 * 1.1), rel=1e-15)
    result = problem.optimize()
    assert result.verification.sd_max == pytest.approx(0.001, rel=1e-12)
    # a given pso.t_max is kept, and a speed it cannot reach is refused naming the key
    with pytest.raises(tetraj.ConfigError, match=r"^mode\.cruise_speed: .*larger pso\.t_max"):
        _weld("mode.cruise_speed=0.001", "pso.t_max=20").optimize()
    assert tetraj.load(REPO / "examples" / "paper.toml").pso_settings()["t_max"] == 20.0


def test_a_long_total_time_raises_the_default_t_max():
    result = _weld().optimize(total_time=60.0)
    assert result.t_f == 60.0


# ---- infeasible answers come with what would work ------------------------------------------------


def test_the_suggestions_round_trip():
    """Planning at the suggested speed / time is feasible; 1 % beyond it is not (same [pso] settings)."""
    problem = _weld("robot.qdd_max=0.3")
    found = problem.feasible_limits(rel_tol=1e-3)
    v, T = found["cruise_speed"], found["total_time"]
    assert v > 0 and T > 0 and found["plans"] > 4
    assert problem.optimize(cruise_speed=v).feasible
    assert not problem.optimize(cruise_speed=1.01 * v).feasible
    assert problem.optimize(total_time=T).feasible
    assert not problem.optimize(total_time=T / 1.01).feasible


def _velocity_only(*overrides: str) -> tetraj.Problem:
    """The weld seam in mode seam with 3 cm leads where only the joint speeds limit (qd_max = 1 rad/s;
    qdd_max and tau_max out of reach)."""
    sets = ("robot.qdd_max=1e6", "robot.tau_max=1e6", "mode.uniform=seam")
    return _weld("path.lead_in=0.03", "path.lead_out=0.03", *sets, *overrides)


def test_the_cruise_speed_cap_is_the_analytic_velocity_bound():
    """With one active limit, qd_max = 1 rad/s, the closed form is v_max = qd_max / max |g'(s)| over
    the seam (the part every seam-mode plan cruises), g' from central differences of IK solutions."""
    problem = _velocity_only()
    core, path = problem._core, problem.path
    box = problem._pso_options.box
    lo, hi = _core.always_cruising(box, problem.path_length)
    assert (lo, hi) == pytest.approx((path.seam_begin, path.seam_end), abs=1e-12)
    jp = core.joint_path
    s, seg, q = (np.asarray(a) for a in (jp.s, jp.segment, jp.q))
    solver = _core.RobotSolver(core.robot)
    bounds = list(path.boundaries)

    def ik(k, x, seed):
        ps = path.eval_on(int(k), float(x))
        res = _core.solve_ik(solver, _core.Pose(R=ps.R, p=ps.p), seed)
        assert res.converged
        return np.asarray(res.q)

    delta, g1 = 1e-4, []  # second order: central, or one-sided three-point at a segment's ends
    for i in np.flatnonzero((s >= lo) & (s <= hi)):
        k, x = seg[i], s[i]
        if x - delta >= bounds[k] and x + delta <= bounds[k + 1]:
            g1.append((ik(k, x + delta, q[i]) - ik(k, x - delta, q[i])) / (2 * delta))
        else:
            h = delta if x + 2 * delta <= bounds[k + 1] else -delta
            g1.append((-3 * ik(k, x, q[i]) + 4 * ik(k, x + h, q[i]) - ik(k, x + 2 * h, q[i])) / (2 * h))
    v_max = 1.0 / np.abs(g1).max()
    assert _core.cruise_speed_cap(core, lo, hi) == pytest.approx(v_max, rel=1e-5)


def test_the_speed_suggestion_starts_at_the_cap_and_round_trips():
    problem = _velocity_only()
    found = problem.feasible_limits(rel_tol=1e-3)
    v = found["cruise_speed"]
    lo, hi = _core.always_cruising(problem._pso_options.box, problem.path_length)
    assert v <= _core.cruise_speed_cap(problem._core, lo, hi)
    assert problem.optimize(cruise_speed=v).feasible
    assert not problem.optimize(cruise_speed=1.01 * v).feasible


def test_an_infeasible_plan_prints_what_would_work(run_cli, tmp_path):
    out = tmp_path / "out"
    r = run_cli("plan", WELD, "--out", out, "--no-plots", "--set", *SMALL, "mode.cruise_speed=0.5")
    assert r.returncode == 3, r.stderr
    doc = json.loads((out / "result.json").read_text())
    found = doc["suggestion"]
    assert 0 < found["cruise_speed"] < 0.5 and found["total_time"] > 0
    assert f"mode.cruise_speed <= {found['cruise_speed']:.6g} m/s" in r.stderr


def test_leads_too_short_for_the_ramps_say_the_length_needed():
    """Mode seam at 0.05 m/s with 3 mm leads overshoots qdd; leads_needed plans its way to the length:
    feasible there, not 2 % (its tolerance) shorter."""
    from tetraj.leads import leads_needed

    sets = ("path.lead_in=0.003", "path.lead_out=0.003", "mode.uniform=seam", "mode.cruise_speed=0.05")
    problem = _weld(*sets)
    assert not problem.optimize().feasible
    found = leads_needed(problem)
    assert found["reachable"] and found["lead_in"] == found["lead_out"] > 0.003
    L = found["lead_in"]
    assert _weld(*sets, f"path.lead_in={L!r}", f"path.lead_out={L!r}").optimize().feasible
    short = L / 1.02
    assert not _weld(*sets, f"path.lead_in={short!r}", f"path.lead_out={short!r}").optimize().feasible
