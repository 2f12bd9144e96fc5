"""Forward kinematics, Jacobians and IK of RobotSolver against the numpy modified-D-H oracle."""

import math

import numpy as np
import oracles as O
import pytest
from oracles import core

N_RANDOM = 40


def _random_qs(seed, count=N_RANDOM):
    return np.random.default_rng(seed).uniform(-math.pi, math.pi, size=(count, 6))


def _tool_robot():
    return O.paper_robot_data(tool_R=O.rpy(0.4, -0.3, 1.1), tool_p=np.array([0.02, -0.015, 0.12]))


def _offset_robot():
    """Non-zero theta offsets and d on every row, plus a tool: exercises every D-H term."""
    dh = [(alpha, a, d + 0.01 * (i + 1), 0.1 * (i - 2)) for i, (alpha, a, d, _) in enumerate(O.PAPER_DH)]
    return O.RobotData(dh, O.PAPER_MASSES, tool_R=O.rot_z(0.7) @ O.rot_x(-0.2), tool_p=[0.0, 0.03, 0.05])


ROBOTS = {
    "paper": O.paper_robot_data,
    "paper+tool": _tool_robot,
    "offsets+tool": _offset_robot,
}


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_fk_matches_modified_dh_product(name):
    data = ROBOTS[name]()
    solver = data.solver()
    for q in _random_qs(1):
        T = O.dh_fk(data, q)
        pose = solver.fk(q)
        np.testing.assert_allclose(pose.p, T[:3, 3], rtol=0, atol=1e-12)
        np.testing.assert_allclose(pose.R, T[:3, :3], rtol=0, atol=1e-12)


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_link_poses_match_modified_dh_frames(name):
    data = ROBOTS[name]()
    solver = data.solver()
    for q in _random_qs(2, 15):
        frames = O.dh_frames(data, q)
        for i in range(0, 7):
            pose = solver.link_pose(q, i)
            np.testing.assert_allclose(pose.p, frames[i][:3, 3], rtol=0, atol=1e-12, err_msg=f"link {i}")
            np.testing.assert_allclose(pose.R, frames[i][:3, :3], rtol=0, atol=1e-12, err_msg=f"link {i}")
    if np.linalg.norm(data.tool_p) > 0:  # the tool is not a link: link 6 excludes the tool offset
        q = _random_qs(9, 1)[0]
        assert np.linalg.norm(solver.link_pose(q, 6).p - solver.fk(q).p) > 1e-3


def test_link_pose_index_out_of_range_raises():
    solver = O.paper_robot_data().solver()
    with pytest.raises((ValueError, IndexError)):
        solver.link_pose(np.zeros(6), 7)
    with pytest.raises((ValueError, IndexError)):
        solver.link_pose(np.zeros(6), -1)


def test_fk_wrong_length_q_raises():
    solver = O.paper_robot_data().solver()
    with pytest.raises(ValueError):
        solver.fk(np.zeros(5))
    with pytest.raises(ValueError):
        solver.jacobian(np.zeros(7))


def test_paper_seed_is_near_the_path_start():
    """The paper's seed q0 puts the tool near P11 = (0.23, -0.1, -0.05) with the tool pointing down
    (rot_x(pi)): the kinematic conventions and the seed agree (loose: the seed is rounded to 0.1 deg)."""
    T = O.dh_fk(O.paper_robot_data(), O.PAPER_SEED)
    pose = O.paper_robot_data().solver().fk(O.PAPER_SEED)
    np.testing.assert_allclose(pose.p, T[:3, 3], atol=1e-12)
    assert np.linalg.norm(pose.p - np.array([0.23, -0.1, -0.05])) < 0.01
    assert O.rotation_angle(pose.R, O.PAPER_TOOL_R) < 0.01


def _fd_jacobian(data, q, h=1e-6):
    T0 = O.dh_fk(data, q)
    J = np.zeros((6, 6))
    for j in range(6):
        e = np.zeros(6)
        e[j] = h
        Tp, Tm = O.dh_fk(data, q + e), O.dh_fk(data, q - e)
        J[:3, j] = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
        J[3:, j] = O.unskew((Tp[:3, :3] - Tm[:3, :3]) / (2 * h) @ T0[:3, :3].T)
    return J


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_jacobian_matches_finite_differences_of_fk(name):
    data = ROBOTS[name]()
    solver = data.solver()
    for q in _random_qs(3, 20):
        J = solver.jacobian(q)
        assert J.shape == (6, 6)
        np.testing.assert_allclose(J, _fd_jacobian(data, q), rtol=0, atol=1e-7)
        # and the analytic numpy Jacobian (z_j x (p - o_j); z_j), to round-off
        np.testing.assert_allclose(J, O.geometric_jacobian(data, q), rtol=0, atol=1e-12)


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_jdot_qdot_matches_finite_difference_along_qd(name):
    data = ROBOTS[name]()
    solver = data.solver()
    rng = np.random.default_rng(4)
    h = 1e-6
    for q in _random_qs(4, 20):
        qd = rng.uniform(-1.5, 1.5, size=6)
        expected = (
            (O.geometric_jacobian(data, q + h * qd) - O.geometric_jacobian(data, q - h * qd)) @ qd / (2 * h)
        )
        got = solver.jdot_qdot(q, qd)
        assert got.shape == (6,)
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-7 * max(1.0, np.abs(expected).max()))


def test_jdot_qdot_linear_part_is_tool_acceleration():
    """Independent of any Jacobian: with qdd = 0, d^2 p/dt^2 along q + t qd equals Jdot qd (linear)."""
    data = _tool_robot()
    solver = data.solver()
    rng = np.random.default_rng(5)
    for q in _random_qs(5, 10):
        qd = rng.uniform(-1, 1, size=6)
        acc = O.fd_derivative(
            lambda t, q=q, qd=qd: O.dh_fk(data, q + t * qd)[:3, 3],
            0.0,
            1e-3,
            order=2,
            offsets=(-3, -2, -1, 0, 1, 2, 3),
        )
        np.testing.assert_allclose(solver.jdot_qdot(q, qd)[:3], acc, rtol=0, atol=1e-7)


def _pose_error(data, q, target_T):
    T = O.dh_fk(data, q)
    return np.linalg.norm(T[:3, 3] - target_T[:3, 3]), O.rotation_angle(T[:3, :3], target_T[:3, :3])


@pytest.mark.parametrize("name", ["paper", "paper+tool"])
def test_solve_ik_recovers_pose_from_perturbed_seed(name):
    data = ROBOTS[name]()
    solver = data.solver()
    rng = np.random.default_rng(6)
    count = 0
    for q_true in rng.uniform(-2.5, 2.5, size=(60, 6)):
        # stay away from singular configurations so that the perturbed seed is in the basin
        if np.linalg.svd(O.geometric_jacobian(data, q_true), compute_uv=False)[-1] < 0.05:
            continue
        T = O.dh_fk(data, q_true)
        seed = q_true + rng.uniform(-0.05, 0.05, size=6)
        res = solver_ik(solver, T, seed, tolerance=1e-12)
        assert res.converged, (q_true, res.residual, res.iterations)
        dp, dr = _pose_error(data, res.q, T)
        assert dp <= 1e-10 and dr <= 1e-10, (dp, dr)
        assert res.residual <= 1e-10
        assert res.residual == pytest.approx(dp + dr, abs=1e-12)
        count += 1
    assert count >= 20


def solver_ik(solver, T, seed, **options):
    target = core.Pose(R=T[:3, :3].copy(), p=T[:3, 3].copy())
    return core.solve_ik(solver, target, np.asarray(seed, dtype=float), core.IkOptions(**options))


def test_solve_ik_unreachable_reports_not_converged():
    data = O.paper_robot_data()
    solver = data.solver()
    T = O.homogeneous(R=O.PAPER_TOOL_R, p=[2.0, 2.0, 0.0])  # 2.8 m away, reach < 0.7 m
    res = solver_ik(solver, T, O.PAPER_SEED)
    assert not res.converged
    assert res.residual > 1.0


def test_solve_ik_wrong_length_seed_raises():
    solver = O.paper_robot_data().solver()
    with pytest.raises(ValueError, match="seed"):
        solver_ik(solver, np.eye(4), np.zeros(5))


def test_rotation_helpers_match_numpy():
    for a in np.linspace(-3, 3, 7):
        np.testing.assert_allclose(core.rot_x(a), O.rot_x(a), atol=1e-15)
        np.testing.assert_allclose(core.rot_y(a), O.rot_y(a), atol=1e-15)
        np.testing.assert_allclose(core.rot_z(a), O.rot_z(a), atol=1e-15)
        np.testing.assert_allclose(core.rpy(a, -0.5 * a, 0.3 + a), O.rpy(a, -0.5 * a, 0.3 + a), atol=1e-15)


def test_spec_round_trip_and_limits():
    data = O.paper_robot_data()
    model = data.model()
    assert model.dof == 6
    np.testing.assert_array_equal(model.qd_max(), O.PAPER_QD_MAX)
    np.testing.assert_array_equal(model.qdd_max(), O.PAPER_QDD_MAX)
    np.testing.assert_array_equal(model.tau_max(), O.PAPER_TAU_MAX)
    np.testing.assert_array_equal(model.viscous(), O.PAPER_VISCOUS)
    assert [row.a for row in model.spec.dh] == [r[1] for r in O.PAPER_DH]
    assert [link.mass for link in model.spec.links] == O.PAPER_MASSES


def test_wrong_length_dh_list_raises_naming_the_field():
    spec = O.paper_robot_data().spec()
    spec.dh = list(spec.dh)[:5]  # 5 rows, 6 links, 6 joints
    with pytest.raises(ValueError, match=r"(?i)dh|links|joints"):
        core.RobotModel(spec)


def test_bad_robot_fields_raise_value_error():
    for field, value in [("mass", -1.0), ("qd_max", 0.0), ("tau_max", -5.0), ("viscous", -1.0)]:
        data = O.paper_robot_data()
        spec = data.spec()
        if field == "mass":
            links = list(spec.links)
            links[2] = core.LinkInertia(mass=value)
            spec.links = links
        else:
            joints = list(spec.joints)
            j = joints[2]
            kwargs = dict(qd_max=j.qd_max, qdd_max=j.qdd_max, tau_max=j.tau_max, viscous=j.viscous)
            kwargs[field] = value
            joints[2] = core.JointLimits(**kwargs)
            spec.joints = joints
        with pytest.raises(ValueError, match=field):
            core.RobotModel(spec)


# ---- g'(s), g''(s) along the paper path vs finite differences of a tightly converged IK ---------

H_S = 1e-3  # arc-length step of the differences [m]
CENTRAL = (-3, -2, -1, 0, 1, 2, 3)  # O(h^6): the arcs (r = 0.03 m) have large high derivatives


class _TightIk:
    """q(s) by solve_ik on the oracle path point P(s) (not the code's path), seeded from the
    nearest node of the joint path, converged to ~1e-13."""

    def __init__(self):
        self.problem = O.paper_problem()
        self.jp = self.problem.joint_path
        self.solver = O.paper_robot_data().solver()
        self.path = O.paper_path_oracle()
        self.options = core.IkOptions(tolerance=1e-13, max_iterations=200)
        self.worst_residual = 0.0

    def q(self, s, segment):
        p, _, _ = self.path.eval_on(segment, s)
        idx = int(np.argmin(np.abs(np.asarray(self.jp.s) - s)))
        target = core.Pose(R=O.PAPER_TOOL_R.copy(), p=p)
        res = core.solve_ik(self.solver, target, np.asarray(self.jp.q[idx]), self.options)
        self.worst_residual = max(self.worst_residual, res.residual)
        assert res.residual <= 1e-12, (s, res.residual, res.iterations)
        return np.asarray(res.q)


@pytest.fixture(scope="module")
def tight_ik():
    return _TightIk()


def _node_index(jp, s, segment):
    seg, ss = np.asarray(jp.segment), np.asarray(jp.s)
    cand = np.flatnonzero(seg == segment)
    return int(cand[np.argmin(np.abs(ss[cand] - s))])


def test_joint_path_nodes_solve_the_ik(tight_ik):
    jp, data = tight_ik.jp, O.paper_robot_data()
    oracle = tight_ik.path
    ss, seg = np.asarray(jp.s), np.asarray(jp.segment)
    assert ss[0] == 0.0 and ss[-1] == pytest.approx(oracle.length, abs=1e-14)
    assert np.all(np.diff(ss) >= 0)
    assert set(seg.tolist()) == set(range(8))
    # g(0) is the branch of the paper's seed
    assert np.abs(np.asarray(jp.q[0]) - O.PAPER_SEED).max() < np.deg2rad(1.0)
    for i in range(0, len(ss), 23):
        T = O.dh_fk(data, jp.q[i])
        np.testing.assert_allclose(T[:3, 3], oracle.eval_on(int(seg[i]), ss[i])[0], atol=1e-9)
        assert O.rotation_angle(T[:3, :3], O.PAPER_TOOL_R) <= 1e-9
        assert jp.residual[i] <= 1e-9
        sigma = np.linalg.svd(O.geometric_jacobian(data, jp.q[i]), compute_uv=False)[-1]
        assert jp.sigma_min[i] == pytest.approx(sigma, rel=1e-9)
    diag = jp.diagnostics
    assert diag["min_sigma"] == pytest.approx(float(np.min(jp.sigma_min)), rel=1e-12)
    assert diag["max_residual"] == pytest.approx(float(np.max(jp.residual)), rel=1e-12, abs=1e-300)
    np.testing.assert_allclose(diag["q_min"], np.min(jp.q, axis=0), atol=1e-12)
    np.testing.assert_allclose(diag["q_max"], np.max(jp.q, axis=0), atol=1e-12)


def _interior_points():
    path = O.paper_path_oracle()
    pts = []
    for k in range(8):
        a, b = path.boundaries[k], path.boundaries[k + 1]
        for f in (0.2, 0.5, 0.8):
            pts.append((k, a + f * (b - a)))
    return pts


def test_g_prime_and_g_second_match_ik_differences_inside_segments(tight_ik):
    jp, solver, problem = tight_ik.jp, tight_ik.solver, tight_ik.problem
    for k, s_target in _interior_points():
        i = _node_index(jp, s_target, k)
        s = float(jp.s[i])
        b = tight_ik.path.boundaries
        assert b[k] + 3 * H_S < s < b[k + 1] - 3 * H_S
        g1 = O.fd_derivative(lambda x, k=k: tight_ik.q(x, k), s, H_S, order=1, offsets=CENTRAL)
        g2 = O.fd_derivative(lambda x, k=k: tight_ik.q(x, k), s, H_S, order=2, offsets=CENTRAL)
        scale1, scale2 = max(1.0, np.abs(g1).max()), max(1.0, np.abs(g2).max())
        np.testing.assert_allclose(jp.dq[i], g1, rtol=0, atol=1e-7 * scale1, err_msg=f"g' seg {k} s={s}")
        np.testing.assert_allclose(jp.ddq[i], g2, rtol=0, atol=1e-5 * scale2, err_msg=f"g'' seg {k} s={s}")
        dq, ddq, sigma = core.joint_derivatives(solver, np.asarray(jp.q[i]), problem.path.eval_on(k, s))
        np.testing.assert_allclose(dq, g1, rtol=0, atol=1e-7 * scale1)
        np.testing.assert_allclose(ddq, g2, rtol=0, atol=1e-5 * scale2)
        assert sigma == pytest.approx(float(jp.sigma_min[i]), rel=1e-9)


ONE_SIDED = (0, 1, 2, 3, 4, 5)  # O(h^4) for g''
H_ONE_SIDED = 5e-4  # smaller than H_S: the one-sided stencil has a larger error constant


def test_g_second_is_one_sided_at_boundaries(tight_ik):
    """At a line/arc boundary g' is shared and g'' takes the value of each side's geometry."""
    jp, solver, problem = tight_ik.jp, tight_ik.solver, tight_ik.problem
    seg, ss = np.asarray(jp.segment), np.asarray(jp.s)
    b = tight_ik.path.boundaries
    jumps = []
    for k in range(1, 8):
        right = int(np.flatnonzero(seg == k)[0])  # first node of segment k
        left = int(np.flatnonzero(seg == k - 1)[-1])  # last node of segment k-1
        assert ss[right] == pytest.approx(b[k], abs=1e-12) and ss[left] == pytest.approx(b[k], abs=1e-12)
        np.testing.assert_allclose(jp.q[left], jp.q[right], atol=1e-12)
        np.testing.assert_allclose(jp.dq[left], jp.dq[right], atol=1e-9)
        g2_right = O.fd_derivative(
            lambda x, k=k: tight_ik.q(x, k), b[k], H_ONE_SIDED, order=2, offsets=ONE_SIDED
        )
        g2_left = O.fd_derivative(
            lambda x, k=k: tight_ik.q(x, k - 1), b[k], -H_ONE_SIDED, order=2, offsets=ONE_SIDED
        )
        g1_right = O.fd_derivative(
            lambda x, k=k: tight_ik.q(x, k), b[k], H_ONE_SIDED, order=1, offsets=ONE_SIDED
        )
        scale = max(1.0, np.abs(g2_right).max(), np.abs(g2_left).max())
        np.testing.assert_allclose(
            jp.dq[right], g1_right, rtol=0, atol=1e-7 * max(1.0, np.abs(g1_right).max())
        )
        np.testing.assert_allclose(
            jp.ddq[right], g2_right, rtol=0, atol=1e-5 * scale, err_msg=f"right of {k}"
        )
        np.testing.assert_allclose(jp.ddq[left], g2_left, rtol=0, atol=1e-5 * scale, err_msg=f"left of {k}")
        dq_r, ddq_r, _ = core.joint_derivatives(
            solver, np.asarray(jp.q[right]), problem.path.eval_on(k, b[k])
        )
        dq_l, ddq_l, _ = core.joint_derivatives(
            solver, np.asarray(jp.q[left]), problem.path.eval_on(k - 1, b[k])
        )
        np.testing.assert_allclose(ddq_r, g2_right, rtol=0, atol=1e-5 * scale)
        np.testing.assert_allclose(ddq_l, g2_left, rtol=0, atol=1e-5 * scale)
        np.testing.assert_allclose(dq_r, dq_l, atol=1e-9)
        jumps.append(np.abs(g2_right - g2_left).max() / scale)
    # the one-sided values really differ (P'' jumps from 0 to 1/r)
    assert min(jumps) > 1e-2
