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
from tetraj.copp_side import copp_grid, copp_runs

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


def _time_and_energies(problem, s, sd):
    """Oracle: t = sum 2 delta / (sd_k + sd_k+1) and the two quadratures of int tau^T tau dt, tau from the
    RNEA at each end of an interval with that interval's s-double-dot: COPP2's (the near end alone)
    and tetraj's (the mean of both ends)."""
    dyn = _core.RobotSolver(problem.robot)
    pc = _core.path_coefficients(problem.core, s)
    q, g1, g2 = np.asarray(pc.q), np.asarray(pc.dq), np.asarray(pc.ddq)
    b = sd**2
    u = np.diff(b) / (2.0 * np.diff(s))

    def tau2(k, uk):
        return float(np.sum(np.asarray(dyn.rnea(q[k], sd[k] * g1[k], g2[k] * b[k] + g1[k] * uk)) ** 2))

    dt = 2.0 * np.diff(s) / (sd[:-1] + sd[1:])
    near = np.array([tau2(k, u[k]) for k in range(len(u))])
    far = np.array([tau2(k + 1, u[k]) for k in range(len(u))])
    return float(dt.sum()), float(dt @ near), float(dt @ (0.5 * (near + far)))


@pytest.mark.parametrize("example", ["paper.toml", "ur5_surface.toml"])
def test_discretised_optimum_agrees_with_copp(repo_root, example):
    # The same joint path, limits and gridpoints (copp_grid: none on a segment boundary, so COPP's one
    # g', g'' per gridpoint is tetraj's one-sided pair on both sides), no friction, no section.
    # Measured at 400 intervals (paper, UR5): time only, COPP2 3e-9, 3e-10 from tetraj; TOPP2 4.5e-4,
    # 8.5e-4 slower (a greedy pass, not optimal here: docs/compare.md); J of COPP2 2.6e-5, 1.9e-5 from
    # tetraj's, all of it the energy quadrature: scored by one rule the two optima agree to 4e-11 and
    # 1e-7. Before (the segment boundaries among the gridpoints, COPP given the right-side g'' there on
    # both sides) J differed by 9.8e-4 and t_f by 1.0e-3 (paper). ~7 s for both.
    path = repo_root / "examples" / example
    p, time_only = tetraj.load(path), tetraj.load(path, ["cost.w2=0"])
    grid = copp_grid(p, 400)
    lt = lower_bound(time_only, friction=False, certified=False, grid=grid)
    lb = lower_bound(p, friction=False, certified=False, grid=grid)
    runs = copp_runs(p, grid)
    assert runs["COPP2_time"].t_f == pytest.approx(lt.J_t, rel=1e-7)
    assert lt.J_t * (1 - 1e-7) <= runs["TOPP2"].t_f <= lt.J_t * 1.002
    assert runs["COPP2"].objective == pytest.approx(lb.J, rel=1e-4)
    w1, w2 = p.config["cost"]["w1"], p.config["cost"]["w2"]
    t, near, _ = _time_and_energies(p, grid, lb.sd)  # tetraj's optimum by COPP2's rule
    assert w1 * t + w2 * near == pytest.approx(runs["COPP2"].objective, rel=1e-6)
    t, _, mean = _time_and_energies(p, grid, runs["COPP2"].sd)  # COPP2's optimum by tetraj's rule
    assert w1 * t + w2 * mean == pytest.approx(lb.J, rel=1e-6)


def test_copp_grid_keeps_off_the_segment_boundaries(paper):
    grid = copp_grid(paper, 400)  # 400 uniform intervals would put gridpoint 200 on a boundary
    quarter = paper.path_length / 1600
    inner = np.asarray(paper.path.boundaries[1:-1])
    assert np.min(np.abs(grid[1:-1, None] - inner[None, :])) == pytest.approx(quarter, rel=1e-9)
    assert grid[0] == 0.0 and grid[-1] == paper.path_length and np.all(np.diff(grid) > 0)
    uniform = np.linspace(0.0, paper.path_length, 401)
    near = np.abs(uniform[:, None] - inner[None, :]) < quarter  # each of the 7 inner boundaries here
    moved = near.any(axis=1)
    assert np.count_nonzero(moved) == 7
    assert grid[~moved] == pytest.approx(uniform[~moved], abs=1e-15)
    at = inner[near.argmax(axis=1)[moved]]  # a point on the boundary (gridpoint 200) moves up
    side = np.where(uniform[moved] >= at, 1.0, -1.0)
    assert grid[moved] == pytest.approx(at + side * quarter, abs=1e-15)


def test_copp_runs_refuses_gridpoints_on_a_segment_boundary(paper):
    grid = np.asarray(_core.bound_grid(paper.core, _core.BoundOptions(certified=False, intervals=50)))
    with pytest.raises(
        ValueError, match=r"copp_runs.grid: expected gridpoints where g' and g'' are one-valued"
    ):
        copp_runs(paper, grid)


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
