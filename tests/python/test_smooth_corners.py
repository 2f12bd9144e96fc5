"""Curvature-continuous (G2) corner blends, the analytic g''' and a jerk limit that holds at junctions.

Oracles: the clothoid pair rebuilt from the corner's geometry with scipy's Fresnel integrals
(scipy.special.fresnel, independent of the core's Gauss-Legendre quadrature), chord sums for arc length,
central differences (with Richardson extrapolation) of g'' from IK solutions, and third differences in
time of a finely sampled q(t) of the direct mode.
"""

from __future__ import annotations

import json

import numpy as np
import oracles as O
import pytest
import tetraj
from scipy.special import fresnel
from tetraj import _core
from tetraj.config import ConfigError
from tetraj.junctions import STEP_TOL, junction_steps

CORNERS = np.array([[0.2, -0.1, -0.05], [0.5, -0.1, -0.05], [0.5, 0.1, -0.05], [0.2, 0.1, -0.05]])
#: A non-planar open polyline with corners of different turns.
POINTS = np.array([[0.30, -0.10, 0.0], [0.40, -0.10, 0.0], [0.46, -0.02, 0.0], [0.46, 0.06, -0.08]])


def _ori():
    return _core.ConstantOrientation(np.eye(3))


_oracle_corner = O.clothoid_corner  # the scipy-Fresnel pair (oracles.py)


def _corner_data(points, closed):
    k = len(points)
    out = []
    rng = range(k) if closed else range(1, k - 1)
    for i in rng:
        din = points[i] - points[i - 1]
        dout = points[(i + 1) % k] - points[i]
        out.append((points[i], din / np.linalg.norm(din), dout / np.linalg.norm(dout)))
    return out


def _check_pair(path, k, oracle, tol=1e-9):
    """Segments k, k+1 are the clothoid pair: the core agrees with the oracle inside and at the ends,
    and P, P', P'' are continuous at the three junctions (line | clothoid | clothoid | line)."""
    A, B, L, theta, first, second = oracle
    b = path.boundaries
    for seg, fn in ((k, first), (k + 1, second)):
        assert path.segment(seg).kind() == "clothoid"
        assert path.segment(seg).length() == pytest.approx(L, rel=1e-12, abs=0)
        u = np.linspace(0.0, L, 41)
        p_o, k_o = fn(u)
        for j, uj in enumerate(u):
            ps = path.eval_on(seg, b[seg] + uj)
            np.testing.assert_allclose(ps.p, p_o[j], rtol=0, atol=1e-12)
            np.testing.assert_allclose(ps.ddp, k_o[j], rtol=0, atol=tol)
    # continuity at the junctions, from both sides (one-sided eval_on)
    for left in (k - 1, k, k + 1):
        right = left + 1
        if left < 0 or right >= path.num_segments:
            continue
        a = path.eval_on(left, b[right])
        c = path.eval_on(right, b[right])
        np.testing.assert_allclose(a.p, c.p, rtol=0, atol=tol)
        np.testing.assert_allclose(a.dp, c.dp, rtol=0, atol=tol)
        np.testing.assert_allclose(a.ddp, c.ddp, rtol=0, atol=tol)
    mid = path.eval_on(k, b[k + 1])
    assert np.linalg.norm(mid.ddp) == pytest.approx(theta / L, rel=1e-9)


def test_g2_polygon_matches_the_fresnel_oracle():
    r = 0.03
    path = _core.Path.rounded_polygon(CORNERS, r, True, _ori(), corner_blend="g2")
    assert path.num_segments == 12  # 4 lines, 4 pairs of clothoids
    kinds = [path.segment(k).kind() for k in range(path.num_segments)]
    corners = _corner_data(CORNERS, True)
    order = [1, 2, 3, 0]  # a closed path starts after corners[0]: its corner comes last
    for c, i in enumerate(order):
        V, din, dout = corners[i]
        oracle = _oracle_corner(V, din, dout, tangent=r * np.tan(0.5 * np.pi / 2))
        k = 1 + 3 * c
        assert kinds[k - 1] == "line"
        _check_pair(path, k, oracle)
    for j in _core.tangent_continuity(path.segments()):
        assert j.gap < 1e-12 and j.angle < 1e-9 and j.curvature_jump < 1e-9


def test_g2_waypoints_non_planar_and_tolerance_respected():
    tol = 0.004
    path = _core.Path.from_waypoints(POINTS, [], False, _ori(), corner_blend="g2", corner_tolerance=tol)
    info = path.corner_blends
    assert [c.waypoint for c in info] == [1, 2]
    k = 1
    for (V, din, dout), c in zip(_corner_data(POINTS, False), info):
        oracle = _oracle_corner(V, din, dout, deviation=tol)
        _check_pair(path, k, oracle)
        assert c.kind == "g2" and c.deviation == pytest.approx(tol, rel=1e-12)
        # the deviation bound: the closest point of the blend to the corner is at distance tol
        u = np.linspace(0.0, oracle[2], 4001)
        pts = np.vstack([oracle[4](u)[0], oracle[5](u)[0]])
        dist = np.linalg.norm(pts - V, axis=1).min()
        assert tol - 1e-9 <= dist <= tol + 1e-12
        assert c.max_curvature == pytest.approx(oracle[3] / oracle[2], rel=1e-12)
        k += 3
    assert path.waypoint_s[1] == pytest.approx(path.boundaries[2], abs=1e-12)  # middle of the pair


def test_g2_arc_length_is_exact():
    """The length of each clothoid from a dense chord sum of the oracle curve equals the core's."""
    path = _core.Path.rounded_polygon(CORNERS, 0.03, True, _ori(), corner_blend="g2")
    V, din, dout = _corner_data(CORNERS, True)[1]
    A, B, L, theta, first, second = _oracle_corner(V, din, dout, tangent=0.03)
    for fn in (first, second):
        u = np.linspace(0.0, L, 200001)
        p = fn(u)[0]
        chord = np.linalg.norm(np.diff(p, axis=0), axis=1).sum()
        assert chord == pytest.approx(L, abs=1e-9)
    # and the core's P' is a unit vector along the parameter (u is arc length)
    b = path.boundaries
    for x in np.linspace(b[1], b[3], 57):
        assert np.linalg.norm(path.eval_on(path.segment_index(x), x).dp) == pytest.approx(1.0, abs=1e-14)


def test_arc_tolerance_sizes_the_radius():
    tol = 0.004
    path = _core.Path.rounded_polygon(CORNERS, 0.0, True, _ori(), corner_tolerance=tol)
    theta = np.pi / 2
    r = tol * np.cos(theta / 2) / (1 - np.cos(theta / 2))
    arcs = [path.segment(k) for k in range(path.num_segments) if path.segment(k).kind() == "arc"]
    assert len(arcs) == 4
    for a in arcs:
        assert a.radius == pytest.approx(r, rel=1e-12)
        V = CORNERS[np.argmin(np.linalg.norm(CORNERS - a.centre, axis=1))]
        assert np.linalg.norm(V - a.centre) - a.radius == pytest.approx(tol, abs=1e-12)
    assert all(c.deviation == pytest.approx(tol, rel=1e-12) for c in path.corner_blends)


def test_bad_corner_blend_names_the_key(paper_config):
    paper_config["path"]["corner_blend"] = "spline"
    with pytest.raises(ConfigError, match=r"^path\.corner_blend: expected one of arc, g2, got 'spline'$"):
        tetraj.Problem(paper_config)
    paper_config["path"]["corner_blend"] = "g2"
    del paper_config["path"]["corner_radius"]  # a radius or a tolerance
    paper_config["path"]["corner_tolerance"] = -1.0
    with pytest.raises(ConfigError, match=r"path\.corner_tolerance.*expected a finite deviation >= 0"):
        tetraj.Problem(paper_config)
    paper_config["path"]["corner_tolerance"] = 0.2
    with pytest.raises(
        ConfigError,
        match=r"path\.corner_tolerance: 0\.2 m does not fit on the edge .* largest tolerance that fits",
    ):
        tetraj.Problem(paper_config)


# ---- analytic g''' -----------------------------------------------------------------------------


@pytest.fixture(scope="module")
def g2_paper(paper_toml):
    return tetraj.load(paper_toml, ["path.corner_blend=g2"])


@pytest.mark.parametrize("which", ["g2", "general"])
def test_analytic_third_derivative_matches_differences_of_ik(which, g2_paper, repo_root):
    """g''' on the grid against a Richardson-extrapolated central difference of g'' from IK solutions at
    s +- h, s +- 2h (4th order); `general` has an interpolated orientation (omega''' != 0)."""
    problem = g2_paper if which == "g2" else tetraj.load(repo_root / "examples" / "general_path.toml")
    jp, path = problem.joint_path, problem.path
    s, seg, q, d3 = (np.asarray(a) for a in (jp.s, jp.segment, jp.q, jp.dddq))
    bounds = list(path.boundaries)
    solver = _core.RobotSolver(problem.robot)
    scale = np.abs(d3).max()
    assert scale > 1.0

    def ddq(k, x, seed):
        ps = path.eval_on(int(k), float(x))
        ik = _core.solve_ik(solver, _core.Pose(R=ps.R, p=ps.p), seed)
        assert ik.converged
        return np.asarray(_core.joint_derivatives(solver, ik.q, ps)[1])

    h, checked, worst = 5e-4, 0, 0.0
    for i in range(0, len(s), 7):
        k = seg[i]
        if s[i] - 2 * h < bounds[k] or s[i] + 2 * h > bounds[k + 1]:
            continue
        f = {m: ddq(k, s[i] + m * h, q[i]) for m in (-2, -1, 1, 2)}
        fd = (f[-2] - 8 * f[-1] + 8 * f[1] - f[2]) / (12 * h)
        worst = max(worst, np.abs(d3[i] - fd).max() / scale)
        ps = path.eval_on(int(k), float(s[i]))
        np.testing.assert_allclose(
            _core.joint_third_derivative(solver, q[i], ps), d3[i], rtol=0, atol=1e-12 * scale
        )
        checked += 1
    assert checked > 40
    assert worst < 1e-6


# ---- the jerk limit at junctions -----------------------------------------------------------------


def _fd_jerk(problem, x, dt):
    """Joint jerk by third differences of q(t) sampled by the direct mode (IK at every sample)."""
    tr = problem.sample(*x, dt=dt, mode="direct")
    q = np.asarray(tr.q)
    return (q[3:] - 3 * q[2:-1] + 3 * q[1:-2] - q[:-3]) / dt**3


@pytest.fixture(scope="module")
def jerk_plans(paper_toml):
    over = ["robot.jerk_max=6", "pso.swarm_size=30", "pso.iterations=40", "ik.tolerance=1e-13"]
    out = {}
    for blend in ("g2", "arc"):
        problem = tetraj.load(paper_toml, [*over, f"path.corner_blend={blend}"])
        res = problem.optimize(seed=1)
        out[blend] = (problem, res)
    return out


def test_jerk_limited_g2_plan_holds_the_jerk_everywhere(jerk_plans):
    problem, res = jerk_plans["g2"]
    assert res.feasible and res.verification.feasible
    fd = _fd_jerk(problem, res.x, 2e-3)
    # within the limit everywhere, junctions included (the differences average a jerk step, never
    # exceed its sides; 1 % covers their truncation and the IK's round-off)
    assert np.abs(fd).max() <= 6.0 * 1.01
    assert np.abs(fd).max() > 5.0  # and the limit is active
    steps = junction_steps(problem, *res.x)
    assert len(steps) == 11
    assert max(j["max_qdd_step"] for j in steps) < STEP_TOL


def test_arc_plan_reports_where_the_jerk_limit_cannot_hold(jerk_plans):
    problem, res = jerk_plans["arc"]
    fd = _fd_jerk(problem, res.x, 2e-3)
    assert np.abs(fd).max() > 20 * 6.0  # the Dirac at the curvature jumps, seen by the differences
    steps = junction_steps(problem, *res.x)
    assert len(steps) == 7 and all(j["max_qdd_step"] > 0.05 for j in steps)
    # the step equals the jump of the direct mode's q̈ across the junction
    j = steps[0]
    tr = problem.sample(*res.x, dt=1e-4, mode="direct")
    i = int(np.searchsorted(np.asarray(tr.s), j["s"]))
    jump = np.abs(np.asarray(tr.qdd)[i] - np.asarray(tr.qdd)[i - 1])
    np.testing.assert_allclose(jump, j["qdd_step"], rtol=0.02, atol=2e-3)


# ---- the CLI -------------------------------------------------------------------------------------

FAST = ["--threads", "2", "--set", "pso.swarm_size=20", "pso.iterations=20"]  # more values may follow


def test_plan_warns_where_the_jerk_limit_cannot_hold(run_cli, paper_toml, tmp_path):
    out = tmp_path / "arc.json"
    run = run_cli("plan", paper_toml, "--json", out, *FAST, "robot.jerk_max=6")
    assert (
        "WARNING: robot.jerk_max cannot hold at 7 segment junction(s) where the path's curvature jumps"
        in (run.stderr)
    )
    doc = json.loads(out.read_text())
    assert [j["kinds"] for j in doc["junctions"][:2]] == [["line", "arc"], ["arc", "line"]]
    assert all(j["curvature_jump"] == pytest.approx(1 / 0.03, rel=1e-9) for j in doc["junctions"])
    assert [c["kind"] for c in doc["corner_blends"]] == ["arc"] * 4
    # with G2 corners: no warning, no step
    out = tmp_path / "g2.json"
    run = run_cli("plan", paper_toml, "--json", out, *FAST, "robot.jerk_max=6", "path.corner_blend=g2")
    assert "cannot hold" not in run.stderr + run.stdout
    doc = json.loads(out.read_text())
    assert len(doc["junctions"]) == 11 and max(j["max_qdd_step"] for j in doc["junctions"]) < STEP_TOL


def test_plan_compare_corners_prints_the_table_and_draws_the_figure(run_cli, repo_root, tmp_path):
    run = run_cli(
        "plan", repo_root / "examples" / "smooth_corners.toml", "--compare-corners", "--out", tmp_path, *FAST
    )
    assert run.returncode == 0, run.stdout + run.stderr
    lines = run.stdout.splitlines()
    i = lines.index("Corner blends compared (docs/smooth-corners.md)")
    table = lines[i + 1 : i + 9]  # a row per quantity, a column per plan: narrow
    assert [ln.split()[0] for ln in table] == [
        "corner_blend",
        "t_f",
        "J",
        "binding",
        "max_jerk_in_segments",
        "max_jerk_from_q",
        "max_qdd_step",
        "max_deviation",
    ]
    assert table[0].split()[1:] == ["g2", "arc"] and max(len(ln) for ln in table) <= 100
    assert table[5].split()[:2] == ["max_jerk_from_q", "[rad/s^3]"]
    g2_jerk_from_q, arc_jerk_from_q = map(float, table[5].split()[2:])
    assert g2_jerk_from_q <= 6.0 * 1.01 < 20 * 6.0 < arc_jerk_from_q
    assert (tmp_path / "corner_comparison.png").stat().st_size > 10_000
    doc = json.loads((tmp_path / "result.json").read_text())
    assert [r["corner_blend"] for r in doc["corner_comparison"]] == ["g2", "arc"]
    assert [r["max_deviation"] for r in doc["corner_comparison"]] == pytest.approx([0.01, 0.01], rel=1e-12)


def test_check_reports_curvature_continuity_and_the_blends(run_cli, paper_toml):
    run = run_cli("check", paper_toml)
    assert "  the curvature jumps at 7 junction(s) (dP'' > 1e-09 1/m)" in run.stdout
    assert (
        "  corner  1 (point  2): arc  turn   90.00 deg, deviation 0.012426 m, largest curvature 33.3333 1/m"
        in run.stdout
    )
    run = run_cli("check", paper_toml, "--set", "path.corner_blend=g2")
    assert "  curvature-continuous (G2) at every junction" in run.stdout
    assert run.stdout.count(" clothoid ") == 8


# ---- line/arc junctions (type = "segments") -------------------------------------------------------


def _general_clothoid(start, t, n, k0, rate, u):
    """Oracle point of a clothoid of curvature k0 + rate u (rate != 0) by scipy's Fresnel integrals:
    phi = k0 u + rate u^2/2 = sgn (pi/2) ((u + k0/rate)/a)^2 - phi0, a = sqrt(pi/|rate|)."""
    a, sgn = np.sqrt(np.pi / abs(rate)), np.sign(rate)
    phi0 = k0 * k0 / (2 * rate)
    S0, C0 = fresnel(k0 / rate / a)
    S1, C1 = fresnel((np.asarray(u) + k0 / rate) / a)
    z = np.exp(-1j * phi0) * a * ((C1 - C0) + 1j * sgn * (S1 - S0))
    return start[None, :] + z.real[:, None] * t[None, :] + z.imag[:, None] * n[None, :]


def test_line_arc_junctions_get_g2_transitions():
    R, a = 0.03, 0.004
    segs = [
        _core.LineSegment([0.0, 0.0, 0.0], [0.1, 0.0, 0.0]),
        _core.ArcSegment([0.1, R, 0.0], [0.1, 0.0, 0.0], [0.0, 0.0, 1.0], np.pi / 2),
        _core.LineSegment([0.1 + R, R, 0.0], [0.1 + R, 0.2, 0.0]),
    ]
    out, info = _core.blend_line_arc_junctions(segs, a)
    assert [s.kind() for s in out] == ["line", "clothoid", "clothoid", "arc", "clothoid", "clothoid", "line"]
    for j in _core.tangent_continuity(out):
        assert j.gap < 1e-12 and j.angle < 1e-9 and j.curvature_jump < 1e-9, j.index
    assert len(info) == 2
    # the oracle: the same two clothoids from the first transition's (L, kappa_m), by Fresnel integrals,
    # starting a before the junction on the line; they end on the circle with its tangent and curvature
    L, km, beta = out[1].length(), info[0].kappa_min, info[0].beta
    assert L == pytest.approx(out[2].length(), rel=1e-14)
    t, n = np.array([1.0, 0, 0]), np.array([0, 1.0, 0])
    A = np.array([0.1 - a, 0, 0])
    u = np.linspace(0.0, L, 33)
    p1 = _general_clothoid(A, t, n, 0.0, km / L, u)
    phi1 = 0.5 * km * L
    t1 = np.cos(phi1) * t + np.sin(phi1) * n
    n1 = -np.sin(phi1) * t + np.cos(phi1) * n
    p2 = _general_clothoid(p1[-1], t1, n1, km, (1 / R - km) / L, u)
    for seg, pts in ((out[1], p1), (out[2], p2)):
        for uj, pj in zip(u, pts):
            np.testing.assert_allclose(seg.eval(uj).p, pj, rtol=0, atol=1e-12)
    centre = np.array([0.1, R, 0.0])
    end = p2[-1]
    assert np.linalg.norm(end - centre) == pytest.approx(R, abs=1e-12)  # on the circle
    phi_end = phi1 + km * L + 0.5 * (1 / R - km) * L
    assert phi_end == pytest.approx(beta, abs=1e-12)  # with the circle's heading there
    np.testing.assert_allclose(end, centre + R * np.array([np.sin(beta), -np.cos(beta), 0]), atol=1e-12)
    assert km < 0
    # the deviation from the line and circle (dense oracle samples): ~0.07 a^3 / R^2, as reported
    uu = np.linspace(0.0, L, 2001)
    q1 = _general_clothoid(A, t, n, 0.0, km / L, uu)
    q2 = _general_clothoid(p1[-1], t1, n1, km, (1 / R - km) / L, uu)
    pts = np.vstack([q1, q2])
    dist = np.minimum(np.abs(pts[:, 1]), np.abs(np.linalg.norm(pts - centre, axis=1) - R))
    assert info[0].deviation == pytest.approx(dist.max(), rel=0.01)
    assert 0.05 * a**3 / R**2 < info[0].deviation < 0.1 * a**3 / R**2
    # the trimmed arc keeps its centre and radius
    assert out[3].radius == pytest.approx(R, rel=1e-12)
    np.testing.assert_allclose(out[3].centre, centre, atol=1e-15)


def test_junction_blend_key_makes_the_general_path_g2(run_cli, repo_root):
    run = run_cli("check", repo_root / "examples" / "general_path.toml", "--set", "path.junction_blend=0.002")
    assert run.returncode == 0, run.stdout + run.stderr
    assert "  curvature-continuous (G2) at every junction" in run.stdout
    run = run_cli("check", repo_root / "examples" / "general_path.toml", "--set", "path.junction_blend=0.5")
    assert run.returncode == 2
    assert "path.junction_blend" in run.stderr


def test_evaluate_warns_too(run_cli, paper_toml, paper_x):
    run = run_cli("evaluate", paper_toml, *map(str, paper_x), "--set", "robot.jerk_max=6")
    assert "WARNING: robot.jerk_max cannot hold at 7 segment junction(s)" in run.stderr
    run = run_cli("evaluate", paper_toml, *map(str, paper_x))  # no jerk limit: nothing to say
    assert "WARNING" not in run.stdout + run.stderr
