"""Dynamics of RobotSolver and of sampled trajectories against energy-based numpy oracles:
G = dV/dq, T = 1/2 qd^T M qd, the Lagrangian torque, and the power identity along the path."""

import numpy as np
import oracles as O
import pytest
from oracles import core

ROBOTS = {
    "paper-point-masses": lambda: O.paper_robot_data(tool_R=O.rot_x(0.3), tool_p=[0.0, 0.01, 0.1]),
    "random-rigid-bodies": lambda: O.random_rigid_robot_data(seed=7),
    "random-rigid-bodies-2": lambda: O.random_rigid_robot_data(seed=21),
}


def _random_states(seed, count):
    rng = np.random.default_rng(seed)
    return (
        rng.uniform(-np.pi, np.pi, size=(count, 6)),
        rng.uniform(-1.5, 1.5, size=(count, 6)),
        rng.uniform(-2.0, 2.0, size=(count, 6)),
    )


def test_random_inertias_are_physical():
    data = O.random_rigid_robot_data(seed=7)
    for inertia in data.inertias:
        np.testing.assert_allclose(inertia, inertia.T, atol=0)
        ev = np.linalg.eigvalsh(inertia)
        assert ev.min() > 0
        assert ev[0] + ev[1] >= ev[2] - 1e-15
    assert np.abs(data.coms).max() > 0.01


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_gravity_torque_is_gradient_of_potential_energy(name):
    data = ROBOTS[name]()
    solver = data.solver()
    qs, _, _ = _random_states(1, 25)
    for q in qs:
        G = solver.gravity_torque(q)
        expected = O.gravity_torque_fd(data, q)
        np.testing.assert_allclose(G, expected, rtol=0, atol=1e-6)


def test_gravity_direction_and_magnitude_follow_spec():
    data = O.random_rigid_robot_data(seed=7)
    q = np.array([0.3, -0.7, 0.4, 1.0, -0.5, 0.2])
    data.gravity = np.array([1.5, -2.0, 0.5])
    np.testing.assert_allclose(data.solver().gravity_torque(q), O.gravity_torque_fd(data, q), atol=1e-7)
    data.gravity = np.zeros(3)
    np.testing.assert_allclose(data.solver().gravity_torque(q), np.zeros(6), atol=1e-14)


def test_paper_gravity_torque_at_zero_by_hand():
    """q = 0 for the paper robot: only joints 2 and 3 (horizontal axes) hold weight. Frame origins at
    q = 0 (modified D-H): o2 = (0.051, 0, 0), o3 = (0.346, 0, 0), o4..o6 = (0.4433, 0, -0.3435)."""
    solver = O.paper_robot_data().solver()
    G = solver.gravity_torque(np.zeros(6))
    g = 9.81
    # V = sum m g z; turning about the +y axis z2 (or z3) through o2 (o3) by dq moves a point at
    # relative position (x, 0, z) by dq (z, 0, -x): dV/dq = -g sum m (x - x_axis).
    m = np.array(O.PAPER_MASSES)
    x = np.array([0.0, 0.051, 0.346, 0.4433, 0.4433, 0.4433])
    tau2 = -g * np.sum(m[1:] * (x[1:] - 0.051))
    tau3 = -g * np.sum(m[2:] * (x[2:] - 0.346))
    np.testing.assert_allclose(G, [0.0, tau2, tau3, 0.0, 0.0, 0.0], atol=1e-12)


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_mass_matrix_symmetric_positive_definite_and_matches_oracle(name):
    data = ROBOTS[name]()
    solver = data.solver()
    qs, _, _ = _random_states(2, 25)
    for q in qs:
        M = solver.mass_matrix(q)
        assert M.shape == (6, 6)
        np.testing.assert_allclose(M, M.T, rtol=0, atol=1e-12)
        expected = O.mass_matrix(data, q)
        np.testing.assert_allclose(M, expected, rtol=0, atol=1e-10)
        if name != "paper-point-masses":  # point masses: joint 6 moves no mass (M singular)
            assert np.linalg.eigvalsh(0.5 * (M + M.T)).min() > 0
        else:
            assert np.linalg.eigvalsh(0.5 * (M + M.T)).min() > -1e-12


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_kinetic_energy_from_fk_finite_differences(name):
    data = ROBOTS[name]()
    solver = data.solver()
    qs, qds, _ = _random_states(3, 25)
    for q, qd in zip(qs, qds):
        T = 0.5 * qd @ solver.mass_matrix(q) @ qd
        expected = O.kinetic_energy_fd(data, q, qd)
        assert T == pytest.approx(expected, rel=1e-8, abs=1e-12)


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_rnea_matches_lagrangian_torque(name):
    data = ROBOTS[name]()
    solver = data.solver()
    for q, qd, qdd in zip(*_random_states(4, 8)):
        tau = solver.rnea(q, qd, qdd)
        expected = O.lagrange_torque(data, q, qd, qdd)
        np.testing.assert_allclose(tau, expected, rtol=0, atol=1e-6 * max(1.0, np.abs(expected).max()))


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_inverse_dynamics_adds_viscous_friction(name):
    data = ROBOTS[name]()
    solver = data.solver()
    for q, qd, qdd in zip(*_random_states(5, 8)):
        expected = O.lagrange_torque(data, q, qd, qdd) + data.viscous * qd
        np.testing.assert_allclose(
            solver.inverse_dynamics(q, qd, qdd),
            expected,
            rtol=0,
            atol=1e-6 * max(1.0, np.abs(expected).max()),
        )
        np.testing.assert_allclose(
            solver.rnea(q, np.zeros(6), np.zeros(6)), solver.gravity_torque(q), atol=1e-12
        )


def test_power_identity_with_random_qd():
    """d/dt (T + V) = qd^T (tau_rnea) along q(t) = q + t qd + t^2/2 qdd (no friction)."""
    data = O.random_rigid_robot_data(seed=7)
    solver = data.solver()
    for q, qd, qdd in zip(*_random_states(6, 8)):

        def energy(t, q=q, qd=qd, qdd=qdd):
            qq, vv = q + t * qd + 0.5 * t * t * qdd, qd + t * qdd
            return 0.5 * vv @ solver.mass_matrix(qq) @ vv + O.potential_energy(data, qq)

        dE = O.fd_derivative(energy, 0.0, 1e-4, order=1)
        power = qd @ solver.rnea(q, qd, qdd)
        assert dE == pytest.approx(power, abs=1e-7 * max(1.0, abs(power)))


# ---- along the planned trajectory ------------------------------------------------------------

PROBLEMS = {"paper": O.paper_problem, "random-rigid-bodies": O.rigid_problem}
DT = 1e-3


@pytest.fixture(scope="module", params=sorted(PROBLEMS))
def sampled(request):
    problem = PROBLEMS[request.param]()
    traj = problem.sample(*O.PAPER_X, DT, "direct")
    data = O.paper_robot_data() if request.param == "paper" else O.random_rigid_robot_data(tool=False)
    return request.param, problem, traj, data


def _smooth_indices(traj, half_width, stride):
    """Sample indices k whose neighbours k-w..k+w are on one segment, uniformly spaced, and not
    around a switching time of the profile (where the snap of s(t) jumps)."""
    t, seg = np.asarray(traj.t), np.asarray(traj.segment)
    switching = O.ProfileOracle(*O.PAPER_X, O.paper_path_oracle().length).T
    out = []
    for k in range(half_width, len(t) - half_width, stride):
        window = slice(k - half_width, k + half_width + 1)
        if not np.all(seg[window] == seg[k]):
            continue
        if not np.allclose(np.diff(t[window]), DT, rtol=0, atol=1e-12):
            continue
        if np.min(np.abs(switching - t[k])) < (half_width + 1) * DT:
            continue
        out.append(k)
    return out


def test_trajectory_shapes_and_time_grid(sampled):
    _, problem, traj, _ = sampled
    t = np.asarray(traj.t)
    K = len(t)
    assert K == int(np.floor(O.PAPER_X[0] / DT)) + 1 or K == int(np.floor(O.PAPER_X[0] / DT)) + 2
    assert t[0] == 0.0 and t[-1] == pytest.approx(O.PAPER_X[0], abs=1e-12)
    np.testing.assert_allclose(t[: K - 1], DT * np.arange(K - 1), atol=1e-12)
    for name in ("q", "qd", "qdd", "tau"):
        assert getattr(traj, name).shape == (K, 6)
    assert traj.tool_position.shape == (K, 3) and traj.path_position.shape == (K, 3)


def test_trajectory_follows_profile_and_path(sampled):
    _, problem, traj, data = sampled
    orc = O.ProfileOracle(*O.PAPER_X, O.paper_path_oracle().length)
    path = O.paper_path_oracle()
    for k in range(0, len(traj.t), 97):
        s, sd, sdd, _ = orc.state(traj.t[k])
        assert traj.s[k] == pytest.approx(s, abs=1e-12)
        assert traj.sd[k] == pytest.approx(sd, abs=1e-12)
        assert traj.sdd[k] == pytest.approx(sdd, abs=1e-12)
        np.testing.assert_allclose(traj.path_position[k], path.eval(traj.s[k])[0], atol=1e-12)
        T = O.dh_fk(data, traj.q[k])
        np.testing.assert_allclose(traj.tool_position[k], T[:3, 3], atol=1e-12)
        # direct mode: the IK holds the tool on the path, with the tool pointing down
        np.testing.assert_allclose(T[:3, 3], path.eval(traj.s[k])[0], atol=1e-9)
        assert O.rotation_angle(T[:3, :3], O.PAPER_TOOL_R) < 1e-9
        # |P'| = 1: the tool speed is the path speed
        v = O.geometric_jacobian(data, traj.q[k])[:3] @ traj.qd[k]
        assert np.linalg.norm(v) == pytest.approx(sd, abs=1e-9)
        assert traj.tool_speed[k] == pytest.approx(sd, abs=1e-9)


def test_trajectory_velocities_are_time_derivatives(sampled):
    _, _, traj, _ = sampled
    q, qd, qdd = np.asarray(traj.q), np.asarray(traj.qd), np.asarray(traj.qdd)
    for k in _smooth_indices(traj, 2, 37):
        d_q = O.fd_derivative(lambda x: q[int(round(x))], k, 1.0, order=1) / DT
        d_qd = O.fd_derivative(lambda x: qd[int(round(x))], k, 1.0, order=1) / DT
        np.testing.assert_allclose(qd[k], d_q, atol=1e-7)
        np.testing.assert_allclose(qdd[k], d_qd, atol=2e-5)


def test_trajectory_torque_matches_lagrangian_oracle(sampled):
    _, _, traj, data = sampled
    for k in range(3, len(traj.t) - 3, 211):
        q, qd, qdd = traj.q[k], traj.qd[k], traj.qdd[k]
        expected = O.lagrange_torque(data, q, qd, qdd) + data.viscous * qd
        np.testing.assert_allclose(
            traj.tau[k], expected, rtol=0, atol=1e-6 * max(1.0, np.abs(expected).max())
        )


def test_power_identity_along_sampled_trajectory(sampled):
    """qd^T (tau - G(q) - mu qd) = dT/dt with T = 1/2 qd^T M(q) qd (code's M and G), and
    qd^T (tau - mu qd) = d(T + V)/dt with the numpy T and V; dT/dt by differences in time."""
    _, problem, traj, data = sampled
    solver = core.RobotSolver(problem.robot)
    mu = data.viscous
    q, qd, tau = np.asarray(traj.q), np.asarray(traj.qd), np.asarray(traj.tau)

    def T_code(k):
        return 0.5 * qd[k] @ solver.mass_matrix(q[k]) @ qd[k]

    def E_oracle(k):
        return 0.5 * qd[k] @ O.mass_matrix(data, q[k]) @ qd[k] + O.potential_energy(data, q[k])

    indices = _smooth_indices(traj, 2, 53)
    assert len(indices) > 100
    lhs_code, rhs_code, lhs_orc, rhs_orc = [], [], [], []
    for k in indices:
        lhs_code.append(qd[k] @ (tau[k] - solver.gravity_torque(q[k]) - mu * qd[k]))
        rhs_code.append(O.fd_derivative(lambda x: T_code(int(round(x))), k, 1.0, order=1) / DT)
        lhs_orc.append(qd[k] @ (tau[k] - mu * qd[k]))
        rhs_orc.append(O.fd_derivative(lambda x: E_oracle(int(round(x))), k, 1.0, order=1) / DT)
    lhs_code, rhs_code, lhs_orc, rhs_orc = map(np.array, (lhs_code, rhs_code, lhs_orc, rhs_orc))
    scale = max(1e-3, np.abs(lhs_orc).max())
    np.testing.assert_allclose(lhs_code, rhs_code, rtol=0, atol=1e-6 * scale)
    np.testing.assert_allclose(lhs_orc, rhs_orc, rtol=0, atol=1e-6 * scale)
    # the identity is not vacuous: kinetic and potential power are both present
    assert np.abs(rhs_code).max() > 1e-4
    assert np.abs(lhs_orc - lhs_code).max() > 1e-3


def test_structured_coefficients_match_oracle(sampled):
    """a = M g', b = M g'' + C(q, g') g', c = G(q) at the nodes of the joint path."""
    _, problem, _, data = sampled
    jp = problem.joint_path
    K = len(jp.s)
    for i in list(range(0, K, max(1, K // 12))) + [K - 1]:
        q, dq, ddq = jp.q[i], jp.dq[i], jp.ddq[i]
        M = O.mass_matrix(data, q)
        G = O.lagrange_torque(data, q, np.zeros(6), np.zeros(6))
        np.testing.assert_allclose(jp.a[i], M @ dq, atol=1e-9 * max(1, np.abs(M @ dq).max()))
        b = O.lagrange_torque(data, q, dq, ddq) - G
        np.testing.assert_allclose(jp.b[i], b, atol=1e-6 * max(1, np.abs(b).max()))
        np.testing.assert_allclose(jp.c[i], G, atol=1e-9 * max(1, np.abs(G).max()))
