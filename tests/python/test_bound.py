"""The lower bound on J (tetraj.bound, the cone program of cpp/src/bound*.cpp solved by Clarabel).

Clarabel and COPP are imported at module level on purpose: without them these tests fail at collection
(the extras compare and copp); they never skip. Small grids (ik.ds = 4 mm) keep them fast.
"""

from __future__ import annotations

import json
import sys

import clarabel  # noqa: F401  (a missing extra fails here, loudly)
import copp_py  # noqa: F401
import numpy as np
import pytest
import tetraj
from tetraj import _core
from tetraj.bound import lower_bound, plan_bound, uniform_interval
from tetraj.copp_side import copp_runs

COARSE = ["ik.ds=0.004"]
#: Limits so large that only the joint speed binds (the closed-form case).
SPEED_ONLY = ["robot.qdd_max=1e4", "robot.tau_max=1e6", "robot.viscous=0", "cost.w2=0"]


@pytest.fixture(scope="module")
def coarse(paper_toml):
    return tetraj.load(paper_toml, COARSE)


def _speed_bound(problem, s):
    """min_j (qd_max_j / |g'_j(s)|)^2 from the path's g' (the oracle's own formula)."""
    dq = np.asarray(_core.path_coefficients(problem.core, s).dq)
    with np.errstate(divide="ignore"):
        return np.min((problem.limits["qd"][None, :] / np.abs(dq)) ** 2, axis=1)


def test_discretised_time_optimum_under_a_speed_limit_is_the_closed_form(paper_toml):
    # Only |qd| <= qd_max binds: the discretised optimum is b_k = the speed bound at every inner
    # gridpoint (time falls in each b_k), b_0 = b_N = 0, time sum 2 delta / (sqrt b_k + sqrt b_k+1).
    p = tetraj.load(paper_toml, COARSE + SPEED_ONLY)
    lb = lower_bound(p, friction=False, certified=False, intervals=300)
    x = _speed_bound(p, lb.s)
    x[0] = x[-1] = 0.0
    t = np.sum(2.0 * np.diff(lb.s) / (np.sqrt(x[:-1]) + np.sqrt(x[1:])))
    assert lb.J == pytest.approx(t, rel=1e-4)
    assert lb.J_t == pytest.approx(t, rel=1e-4)


#: An arc of radius 0.35 m about the base z axis, the tool pointing down: only joints 1 and 6 turn,
#: both at |g'| = 1/r, so the joint speed bound is the constant (qd_max r)^2 and g'' = 0.
ARC = """[path]
type = "segments"
[[path.segments]]
kind = "arc"
centre = [0.0, 0.0, -0.05]
start = [0.35, 0.0, -0.05]
normal = [0.0, 0.0, 1.0]
angle = 1.0
[path.orientation]
rpy = [3.141592653589793, 0.0, 0.0]
"""


def _arc_problem(paper_toml, tmp_path, overrides):
    """The paper's robot and settings on :data:`ARC` (the paper file's [path] and orientation replaced)."""
    text = paper_toml.read_text()
    head, rest = text.split("[path]", 1)
    toml = tmp_path / "arc.toml"
    toml.write_text(head + ARC + rest[rest.index("[ik]") :])
    return tetraj.load(toml, ["ik.seed_deg=[0, -75, 70.6, 0, 4.4, 0]", *overrides])


def test_certified_time_bound_on_a_constant_speed_bound_is_the_closed_form(paper_toml, tmp_path):
    # Speed and acceleration limits only, both constant along s (|g'| = 1/r, g'' = 0): the time optimum
    # is the trapezoid, t = s_e / v + v / a with v = qd_max r, a = qdd_max r (v / a = 1e-5 s). The
    # certified bound is below it (it is a bound) and equal to it to 1e-4 (measured 8.6e-6 below: the
    # tent of |s''| <= a in the two end cells).
    p = _arc_problem(paper_toml, tmp_path, ["ik.ds=0.01", *SPEED_ONLY, "robot.qdd_max=1e5"])
    dq = np.abs(np.asarray(_core.path_coefficients(p.core, np.linspace(0.0, p.path_length, 9)).dq))
    assert dq[:, [0, 5]] == pytest.approx(1.0 / 0.35, rel=1e-6)  # the premise: joints 1 and 6 only
    assert dq[:, 1:5].max() < 1e-6
    v, a = 0.35 * 1.0, 0.35 * 1e5
    t = p.path_length / v + v / a
    lb = lower_bound(p, friction=False)
    assert lb.certified and lb.J <= t * (1 + 1e-9)
    assert lb.J == pytest.approx(t, rel=1e-4)
    assert lb.J_t == pytest.approx(t, rel=1e-4)


def test_certified_time_bound_under_an_acceleration_limit_rises_towards_the_closed_form(paper_toml, tmp_path):
    # The same arc with qdd_max binding on the ramps (t = s_e / v + v / a, a = 1.5 r): the relaxation
    # of a ramp converges at O(delta s) from below (measured 7.1 % and 3.5 % below at 1 and 4
    # intervals per 1 cm IK cell; docs/compare.md), and stays below.
    p = _arc_problem(paper_toml, tmp_path, ["ik.ds=0.01", *SPEED_ONLY, "robot.qdd_max=1.5"])
    v, a = 0.35 * 1.0, 0.35 * 1.5
    t = p.path_length / v + v / a
    coarse, fine = lower_bound(p, friction=False).J, lower_bound(p, friction=False, refine=4).J
    assert coarse < fine <= t
    assert fine >= 0.95 * t


def test_certified_bound_under_a_speed_limit_is_below_and_near_the_continuous_optimum(paper_toml):
    # The continuous optimum with (almost) unbounded acceleration: the integral of the speed bound's
    # b^(-1/2), here by the trapezoid on a 20x finer grid.
    p = tetraj.load(paper_toml, COARSE + SPEED_ONLY)
    lb = lower_bound(p, friction=False)
    s = np.linspace(0.0, p.path_length, 20 * lb.gridpoints)
    t = np.trapezoid(1.0 / np.sqrt(_speed_bound(p, s)), s)
    assert lb.J <= t
    assert lb.J >= 0.98 * t  # measured 0.991: B_k <= the speed bound's maximum on the 4 mm cell


def test_certified_bound_never_exceeds_the_plan_nor_random_feasible_timings(coarse):
    plan = coarse.optimize(seed=3, swarm_size=16, iterations=20)
    assert plan.feasible
    lb = plan_bound(coarse, plan)
    assert lb.certified and lb.friction
    assert lb.J <= plan.J and lb.J <= plan.verification.J
    assert 0.0 < lb.gap(plan.J) < 30.0  # the paper example: ~10 % (docs/compare.md)
    rng = np.random.default_rng(7)
    checked = 0
    while checked < 3:
        t_f = rng.uniform(9.0, 20.0)
        t_u = rng.uniform(0.3, 0.8) * t_f
        t_a = rng.uniform(0.0, 0.45) * (t_f - t_u)
        ev = coarse.evaluate(t_f, t_u, t_a)
        if not ev.feasible:
            continue
        checked += 1
        bound = lower_bound(coarse, uniform=uniform_interval(coarse, t_f, t_u, t_a))
        assert bound.J <= ev.J, (t_f, t_u, t_a)


@pytest.mark.parametrize("example", ["ur5_surface.toml", "panda_cell.toml"])
def test_certified_bound_never_exceeds_the_plans_of_the_real_robot_examples(repo_root, example):
    # The examples as they are (their IK grids, friction, modes); a short PSO run is still a feasible plan.
    p = tetraj.load(repo_root / "examples" / example)
    plan = p.optimize(seed=3, swarm_size=16, iterations=20)
    assert plan.feasible
    lb = plan_bound(p, plan)
    assert lb.certified and lb.friction
    assert lb.J <= plan.J and lb.J <= plan.verification.J
    assert 0.0 < lb.gap(plan.verification.J) < 30.0  # measured 12.4 % (UR5), 8.6 % (Panda)


def test_bound_brackets_from_both_sides(coarse):
    # The certified relaxation rises and the discretisation falls as the grids refine.
    c1 = lower_bound(coarse).J
    c2 = lower_bound(coarse, refine=2).J
    d1 = lower_bound(coarse, certified=False, intervals=200).J
    d2 = lower_bound(coarse, certified=False, intervals=400).J
    assert c1 < c2 < d2 < d1


def test_fixed_cruise_speed_and_fixed_time_modes(coarse):
    section = (0.1, 0.8)
    free = lower_bound(coarse, uniform=section, certified=False, intervals=200)
    b = free.sd[(free.s >= 0.1) & (free.s <= 0.8)] ** 2
    assert np.ptp(b) <= 1e-7 * b.max()  # b constant on the section
    fixed = lower_bound(coarse, uniform=section, cruise_speed=0.1, certified=False, intervals=200)
    assert fixed.sd[(fixed.s >= 0.1) & (fixed.s <= 0.8)] == pytest.approx(0.1, rel=1e-5)
    assert fixed.J >= free.J
    slow = lower_bound(coarse, total_time=0.95 * free.J_t, certified=False, intervals=200)
    assert slow.J_t <= 0.95 * free.J_t * (1 + 1e-6)


def test_discretised_optimum_agrees_with_copp2_time_energy(paper):
    # The same joint path, limits and cost J = w1 t + w2 int tau^T tau dt, no friction (COPP has none),
    # no uniform section: tetraj's discretisation against COPP2's SOCP (measured 9.8e-4 at 400
    # intervals; the two discretisations differ at O(delta)).
    lb = lower_bound(paper, friction=False, certified=False, intervals=400)
    runs = copp_runs(paper, lb.s)
    assert runs["COPP2"].objective == pytest.approx(lb.J, rel=1e-3)
    assert runs["COPP2"].t_f == pytest.approx(lb.J_t, rel=2e-3)  # measured 1.0e-3


def test_bad_arguments_name_them(coarse):
    grid = np.linspace(0.0, coarse.path_length, 7)  # cells of 4 mm cut by 16 cm intervals
    with pytest.raises(ValueError, match="bound_problem.grid: expected gridpoints that refine the IK nodes"):
        _core.bound_problem(coarse.core, grid, _core.BoundOptions())
    with pytest.raises(ValueError, match=r"BoundOptions.cruise_speed: expected a finite cruise speed >= 0"):
        _core.bound_problem(coarse.core, grid, _core.BoundOptions(cruise_speed=-1.0, certified=False))
    with pytest.raises(ValueError, match="BoundOptions.uniform_begin: expected one of the gridpoints"):
        _core.bound_problem(
            coarse.core, grid, _core.BoundOptions(uniform_begin=0.1, uniform_end=0.2, certified=False)
        )
    with pytest.raises(ValueError, match="BoundOptions.refine: expected 1 <= refine <= 64, got 0"):
        lower_bound(coarse, refine=0)
    with pytest.raises(ValueError, match="BoundOptions.intervals: expected 2 <= intervals <= 100000, got 1"):
        lower_bound(coarse, certified=False, intervals=1)


def _thin(points):
    """The points sorted, those within 1e-9 m of the one before dropped."""
    x = np.sort(points)
    return x[np.concatenate(([True], np.diff(x) > 1e-9))]


def test_bound_grid_refines_the_ik_nodes_and_holds_the_section_ends(coarse):
    nodes = np.unique(np.asarray(coarse.joint_path.table.s))
    section = (0.1234, 0.5678)
    options = _core.BoundOptions(uniform_begin=section[0], uniform_end=section[1], refine=3)
    grid = np.asarray(_core.bound_grid(coarse.core, options))
    thirds = np.concatenate([nodes[:-1] + (nodes[1:] - nodes[:-1]) * f for f in (0.0, 1 / 3, 2 / 3)])
    assert _thin(np.concatenate([thirds, nodes[-1:], section])) == pytest.approx(grid, abs=1e-12)
    options.certified, options.intervals = False, 10
    uniform = np.asarray(_core.bound_grid(coarse.core, options))
    expected = np.concatenate([np.linspace(0.0, coarse.path_length, 11), coarse.path.boundaries])
    assert _thin(np.concatenate([expected, section])) == pytest.approx(uniform, abs=1e-12)


@pytest.mark.parametrize(
    ("module", "extra", "call"),
    [("clarabel", "compare", "lower_bound"), ("copp_py", "copp", "copp_runs")],
)
def test_a_missing_extra_is_one_line_naming_it(monkeypatch, coarse, module, extra, call):
    from tetraj.compare import MissingDependencyError

    monkeypatch.setitem(sys.modules, module, None)  # import -> ImportError
    functions = {
        "lower_bound": lambda: lower_bound(coarse),
        "copp_runs": lambda: copp_runs(coarse, [0.0, 1.0]),
    }
    with pytest.raises(MissingDependencyError, match=rf"pip install tetraj\[{extra}\]") as info:
        functions[call]()
    assert len(str(info.value).splitlines()) == 1


def test_cli_without_clarabel_says_so_in_one_line(monkeypatch, paper_toml, capsys):
    from tetraj import cli

    monkeypatch.setitem(sys.modules, "clarabel", None)
    assert cli.main(["compare", str(paper_toml), "--bound"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert err.startswith("tetraj: error:") and "pip install tetraj[compare]" in err


def test_cli_compare_bound(run_cli, tmp_path):
    out = tmp_path / "cmp.json"
    r = run_cli("compare", "examples/paper.toml", "--bound", "--json", str(out), "--set", "pso.iterations=20")
    assert r.returncode == 0, r.stderr
    assert "Lower bound, same path, limits and uniform section (certified" in r.stdout
    doc = json.loads(out.read_text())
    assert doc["bound"]["certified"] and doc["bound"]["friction"]
    assert 0.0 < doc["bound"]["J"] < doc["ours"]["verification"]["J"]
