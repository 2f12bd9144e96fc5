"""Redundant robots (docs/redundancy.md): the Franka Panda (7 joints, 6-D pose task) and the paper's robot
with a tool free about its axis (6 joints, 5-D task). Along the path: the pose (or position and tool axis)
against an independent FK (the ElementTree reading of the URDF, the numpy D-H product) to 1e-10; g' and
g'' against finite differences of the integrated g(s); the secondary objective against the plain
pseudo-inverse flow; the joint limits; direct mode following the same g(s); and the Panda plan's torques
against the Lagrangian of the URDF's links.

The Panda tests need example-robot-data (``pip install "tetraj[robots]"``); without it they fail.
"""

from __future__ import annotations

import math

import numpy as np
import oracles as O
import pytest
import tetraj
from oracles import core
from test_urdf import ur5_path
from tetraj.config import ConfigError, urdf_file
from urdf_oracle import UrdfChainOracle

PANDA = "robots/panda_description/urdf/panda.urdf"
PANDA_READY = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
PANDA_CORNERS = np.array([[0.30, -0.15, 0.45], [0.55, -0.15, 0.45], [0.55, 0.15, 0.45], [0.30, 0.15, 0.45]])


def _panda_file():
    ur5_path()  # fails (never skips) with the install hint when example-robot-data is missing
    return urdf_file(PANDA, "example-robot-data")


@pytest.fixture(scope="module")
def panda():
    path = _panda_file()
    chain = core.robot_from_urdf_file(
        str(path), core.UrdfOptions(base_link="panda_link0", tip_link="panda_hand_tcp")
    )
    spec = chain.spec
    joints = list(spec.joints)
    for j in joints:
        j.qdd_max = 5.0
    spec.joints = joints
    model = core.RobotModel(spec)
    R = core.RobotSolver(model).fk(PANDA_READY).R
    geometry = core.Path.rounded_polygon(PANDA_CORNERS, 0.04, True, core.ConstantOrientation(R))
    oracle = UrdfChainOracle(path.read_text(), "panda_link0", "panda_hand_tcp")
    return model, geometry, oracle


def _problem(model, path, seed, **ik):
    return core.Problem(model, path, seed, core.ProblemOptions(ik=core.IkOptions(**ik)))


def _segment_fd(table, values, order):
    """Central 5-point finite differences of values (nodes x n) along s, inside each segment (nodes 2
    away from its ends): (indices, derivative)."""
    idx, out = [], []
    for k in np.unique(table.segment):
        nodes = np.flatnonzero(table.segment == k)
        h = table.s[nodes[1]] - table.s[nodes[0]]
        w = O.fd_weights((-2, -1, 0, 1, 2), order)
        for j in nodes[2:-2]:
            idx.append(j)
            out.append(sum(wi * values[j + o] for wi, o in zip(w, (-2, -1, 0, 1, 2))) / h**order)
    return np.array(idx), np.array(out)


def _check_derivatives(table):
    """g' = dg/ds, g'' = dg'/ds and g''' = dg''/ds on the grid (the flow's analytic derivatives against
    its own integrated solution), g'' and g''' also against second differences of g and g'. On the
    1 mm grid the 5-point stencils' truncation is ~1e-7 of the largest value (it falls 16-fold with
    ik.ds halved: the derivatives are exact)."""
    i1, d1 = _segment_fd(table, table.q, 1)
    err1 = np.abs(d1 - table.dq[i1]).max() / np.abs(table.dq).max()
    i2, d2 = _segment_fd(table, table.dq, 1)
    err2 = np.abs(d2 - table.ddq[i2]).max() / np.abs(table.ddq).max()
    _, dd = _segment_fd(table, table.q, 2)
    err3 = np.abs(dd - table.ddq[i1]).max() / np.abs(table.ddq).max()
    i3, d3 = _segment_fd(table, table.ddq, 1)
    err4 = np.abs(d3 - table.dddq[i3]).max() / np.abs(table.dddq).max()
    _, d3b = _segment_fd(table, table.dq, 2)
    err5 = np.abs(d3b - table.dddq[i3]).max() / np.abs(table.dddq).max()
    assert err1 < 1e-6, err1
    assert err2 < 3e-6, err2
    assert err3 < 1e-4, err3
    assert err4 < 5e-6, err4
    assert err5 < 3e-6, err5
    return err1, err2, err4


def _rotation_angle(Ra, Rb):
    return O.rotation_angle(Ra, Rb)


# ---- the Panda: 7 joints, the full pose ---------------------------------------------------------


def test_panda_follows_the_pose_to_1e_10(panda):
    model, path, oracle = panda
    table = _problem(model, path, PANDA_READY).joint_path.table
    assert table.q.shape[1] == 7
    worst = 0.0
    for s, q in zip(table.s[::7], table.q[::7]):
        T = oracle.fk(q)
        ps = path.eval(s)
        worst = max(worst, np.linalg.norm(T[:3, 3] - ps.p) + _rotation_angle(T[:3, :3], ps.R))
    assert worst <= 1e-10, worst


def _phi_rest(table, rest):
    return 0.5 * np.sum((table.q - rest) ** 2, axis=1)


def test_panda_rest_posture_beats_the_plain_pseudo_inverse(panda):
    model, path, _ = panda
    rest = _problem(model, path, PANDA_READY).joint_path.q_start  # the default rest posture: the start
    with_z = _problem(model, path, PANDA_READY, redundancy="rest_posture", redundancy_gain=10.0).joint_path
    plain = _problem(model, path, PANDA_READY, redundancy="none").joint_path
    a, b = _phi_rest(with_z.table, rest), _phi_rest(plain.table, rest)
    # the same start, then a posture closer to the rest posture on average, and back at it when the
    # closed path ends (the plain pseudo-inverse flow is not repeatable: it drifts round the loop)
    assert np.allclose(with_z.q_start, plain.q_start, atol=1e-12)
    assert a.mean() < 0.97 * b.mean(), (a.mean(), b.mean())
    assert a[-1] < 0.01 * b[-1], (a[-1], b[-1])


def test_panda_joint_limit_objective_and_limits(panda):
    model, path, oracle = panda
    lo = np.array([j.limit["lower"] for j in oracle.moving])
    hi = np.array([j.limit["upper"] for j in oracle.moving])

    def distance(table):  # the normalised distance from the middle of the limits
        return np.sum(((table.q - 0.5 * (lo + hi)) / (0.5 * (hi - lo))) ** 2, axis=1)

    limits = _problem(model, path, PANDA_READY, redundancy="joint_limits", redundancy_gain=10.0).joint_path
    plain = _problem(model, path, PANDA_READY, redundancy="none").joint_path
    for jp in (limits, plain):
        assert np.all(jp.table.q >= lo) and np.all(jp.table.q <= hi)
    d_limits, d_plain = distance(limits.table), distance(plain.table)
    assert d_limits.mean() < 0.98 * d_plain.mean(), (d_limits.mean(), d_plain.mean())
    assert d_limits[-1] < d_plain[-1] - 0.03, (d_limits[-1], d_plain[-1])


def test_panda_joint_limit_objective_keeps_a_tight_limit_the_plain_flow_breaks(panda):
    model, path, _ = panda
    spec = model.spec
    joints = list(spec.joints)
    joints[2].q_min = -0.35  # joint 3: the plain flow reaches -0.3508 rad on this loop
    spec.joints = joints
    tight = core.RobotModel(spec)
    with pytest.raises(tetraj.PathError) as err:
        _problem(tight, path, PANDA_READY, redundancy="none")
    assert err.value.joint == 2 and "joint 3 position" in str(err.value)
    jp = _problem(tight, path, PANDA_READY, redundancy="joint_limits", redundancy_gain=10.0).joint_path
    assert np.asarray(jp.table.q)[:, 2].min() > -0.35 + 0.05


def test_panda_plan_dynamics_against_the_lagrangian(panda):
    model, path, oracle = panda
    problem = _problem(model, path, PANDA_READY)
    x = (6.0, 4.5, 0.5)
    structured = problem.evaluate(*x)
    direct = problem.evaluate(*x, mode="direct")
    assert abs(structured.J_e - direct.J_e) <= 1e-6 * direct.J_e
    tr = problem.sample(*x, dt=0.05, mode="direct")
    q, qd, qdd, tau = (np.asarray(a) for a in (tr.q, tr.qd, tr.qdd, tr.tau))
    # direct mode follows the grid's g(s): the same q at the same s, on the pose
    grid = problem.sample(*x, dt=0.05, mode="structured")
    assert np.abs(np.asarray(grid.q) - q).max() < 1e-7
    for k in range(0, len(tr.t), max(1, len(tr.t) // 6)):
        T = oracle.fk(q[k])
        ps = path.eval(tr.s[k])
        assert np.linalg.norm(T[:3, 3] - ps.p) + _rotation_angle(T[:3, :3], ps.R) < 1e-10
        want = (
            oracle.lagrange_torque(q[k], qd[k], qdd[k]) + np.array([j.damping for j in oracle.moving]) * qd[k]
        )
        assert np.allclose(tau[k], want, rtol=1e-6, atol=1e-6), (tau[k], want)
    # q-dot against central differences of q in time (direct mode at 1 kHz)
    fine = problem.sample(*x, dt=1e-3, mode="direct")
    qf, qdf, t = np.asarray(fine.q), np.asarray(fine.qd), np.asarray(fine.t)
    fd = (qf[2:] - qf[:-2]) / (t[2:] - t[:-2])[:, None]
    seg = np.array([path.segment_index(s) for s in fine.s])
    smooth = (seg[2:] == seg[:-2]) & (t[2:] - t[:-2] > 1.5e-3)  # q-ddot jumps where segments meet
    assert smooth.sum() > 0.9 * len(smooth)
    assert np.abs(fd - qdf[1:-1])[smooth].max() < 1e-5 * np.abs(qdf).max()


# ---- a symmetric tool on the paper's robot: the 5-D task ----------------------------------------


@pytest.fixture(scope="module")
def paper_axis():
    # a torch 5 cm out, tilted by 0.3 rad from the flange axis: turning about it moves every joint
    robot = O.paper_robot_data(tool_R=O.rot_y(0.3), tool_p=np.array([0.0, 0.0, 0.05]))
    path = O.paper_path()
    return robot, path


def test_tool_axis_task_to_1e_10_with_the_rotation_about_it_free(paper_axis):
    robot, path = paper_axis
    jp = _problem(robot.model(), path, O.PAPER_SEED, task="tool_axis", redundancy_gain=3.0).joint_path
    table = jp.table
    worst, spin = 0.0, 0.0
    for s, q in zip(table.s[::5], table.q[::5]):
        T = O.dh_fk(robot, q)
        ps = path.eval(s)
        a, a_d = T[:3, 2], ps.R[:, 2]
        worst = max(
            worst, np.linalg.norm(T[:3, 3] - ps.p) + math.atan2(np.linalg.norm(np.cross(a, a_d)), a @ a_d)
        )
        spin = max(spin, _rotation_angle(T[:3, :3], ps.R))
    assert worst <= 1e-10, worst
    assert spin > 1e-3  # the tool did use its free rotation (the full pose is not held)
    _check_derivatives(table)


def test_tool_axis_rest_posture_beats_the_plain_pseudo_inverse(paper_axis):
    robot, path = paper_axis
    with_z = _problem(robot.model(), path, O.PAPER_SEED, task="tool_axis", redundancy_gain=3.0).joint_path
    plain = _problem(robot.model(), path, O.PAPER_SEED, task="tool_axis", redundancy="none").joint_path
    a, b = _phi_rest(with_z.table, with_z.q_start), _phi_rest(plain.table, with_z.q_start)
    # measured: the mean 0.99959 of the plain flow's (ik.ds 0.5, 1, 2 mm: 0.999595, 0.999594, 0.999593; the
    # gain halved 0.99974; no null-space step: 1 exactly), so the bound 0.9998 is 200x the spread from
    # the value and half the effect from a flow without the step; at the loop's end 0.195 (gain halved:
    # 0.439, none: 1) against the bound 0.3
    assert a.mean() < 0.9998 * b.mean() and a[-1] < 0.3 * b[-1], (a.mean(), b.mean(), a[-1], b[-1])


# ---- g', g'', g''' of the flow for every task and objective; the 7-joint arm with two spare DOF ----


GAINS = {"rest_posture": 10.0, "joint_limits": 30.0, "manipulability": 1000.0, "none": 0.0}


def _with_limits(model, lo, hi):
    spec = model.spec
    joints = list(spec.joints)
    for j in joints:
        j.q_min, j.q_max = lo, hi
    spec.joints = joints
    return core.RobotModel(spec)


@pytest.fixture(scope="module")
def flow_cases(panda, paper_axis):
    """(model, path, seed, task, independent FK, independent Jacobian) of the three redundant cases: the
    Panda with the pose (one spare joint) and with the tool axis (two), the paper's robot with the tool
    axis (one; limits of +-pi so that "joint_limits" has something to keep away from) on the paper's
    rectangle with the tool turning by 0.43 rad and back (so that the tool-axis rows' rates
    b.omega', (b.omega')', (b.omega')'' are not zero: with a constant orientation an error in the
    turning of b1, b2 hides below the tolerance)."""
    model, path, oracle = panda
    robot, paper_path = paper_axis
    L = paper_path.length
    tilted = O.rot_x(0.35) @ O.rot_y(0.25) @ O.PAPER_TOOL_R
    turning = core.InterpolatedOrientation([0.0, 0.5 * L, L], [O.PAPER_TOOL_R, tilted, O.PAPER_TOOL_R])
    turning_path = core.Path.rounded_polygon(O.PAPER_CORNERS.copy(), O.PAPER_RADIUS, True, turning)
    return {
        "panda-pose": (model, path, PANDA_READY, "pose", oracle.fk, lambda q: _urdf_jacobian(oracle, q)),
        "panda-tool_axis": (
            model,
            path,
            PANDA_READY,
            "tool_axis",
            oracle.fk,
            lambda q: _urdf_jacobian(oracle, q),
        ),
        "paper-tool_axis": (
            _with_limits(robot.model(), -math.pi, math.pi),
            turning_path,
            O.PAPER_SEED,
            "tool_axis",
            lambda q: O.dh_fk(robot, q),
            lambda q: O.geometric_jacobian(robot, q),
        ),
    }


@pytest.fixture(scope="module")
def flows(flow_cases):
    """The grid of every case for every objective (built once)."""
    out = {}
    for name, (model, path, seed, task, _, _) in flow_cases.items():
        for obj, gain in GAINS.items():
            jp = _problem(model, path, seed, task=task, redundancy=obj, redundancy_gain=gain).joint_path
            out[name, obj] = jp.table
    return out


@pytest.mark.parametrize("objective", list(GAINS))
@pytest.mark.parametrize("case", ["panda-pose", "panda-tool_axis", "paper-tool_axis"])
def test_flow_derivatives_against_finite_differences(flows, case, objective):
    _check_derivatives(flows[case, objective])


def _task_residual(fk, table, path, task):
    worst = 0.0
    for s, q in zip(table.s[::5], table.q[::5]):
        T = fk(q)
        ps = path.eval(s)
        if task == "pose":
            angle = _rotation_angle(T[:3, :3], ps.R)
        else:
            a, a_d = T[:3, 2], ps.R[:, 2]
            angle = math.atan2(np.linalg.norm(np.cross(a, a_d)), a @ a_d)
        worst = max(worst, np.linalg.norm(T[:3, 3] - ps.p) + angle)
    return worst


@pytest.mark.parametrize("objective", list(GAINS))
def test_panda_tool_axis_follows_the_task_to_1e_10(flows, flow_cases, objective):
    _, path, _, _, fk, _ = flow_cases["panda-tool_axis"]
    table = flows["panda-tool_axis", objective]
    assert table.q.shape[1] == 7
    assert _task_residual(fk, table, path, "tool_axis") <= 1e-10


def test_panda_tool_axis_objectives_beat_the_plain_pseudo_inverse(flows, panda):
    _, _, oracle = panda
    rest = flows["panda-tool_axis", "none"].q[0]
    a = _phi_rest(flows["panda-tool_axis", "rest_posture"], rest)
    b = _phi_rest(flows["panda-tool_axis", "none"], rest)
    # measured: mean 0.1926 against 0.1944 (0.99041 of it; ik.ds 0.5, 1, 2 mm: 0.990408, 0.990408,
    # 0.990405; the gain halved 0.99102; no null-space step: 1 exactly), at the loop's end 3.1e-5
    # against 6.2e-3 (the plain flow drifts): the bound 0.995 is 0.0046 from the value (1500x the spread)
    # and as far from a flow without the step
    assert a.mean() < 0.995 * b.mean() and a[-1] < 0.01 * b[-1], (a.mean(), b.mean(), a[-1], b[-1])
    lo = np.array([j.limit["lower"] for j in oracle.moving])
    hi = np.array([j.limit["upper"] for j in oracle.moving])

    def distance(table):
        return np.sum(((table.q - 0.5 * (lo + hi)) / (0.5 * (hi - lo))) ** 2, axis=1)

    d_limits, d_plain = (
        distance(flows["panda-tool_axis", "joint_limits"]),
        distance(flows["panda-tool_axis", "none"]),
    )
    # measured: 0.265 against 0.329
    assert d_limits.mean() < 0.9 * d_plain.mean(), (d_limits.mean(), d_plain.mean())


# ---- manipulability ------------------------------------------------------------------------------


def _urdf_jacobian(oracle, q):
    """[v; w] Jacobian of the tool point from the ElementTree reading of the URDF: joint i turns about
    its axis through the origin of its child link's frame."""
    p = oracle.fk(q)[:3, 3]
    J = np.zeros((6, len(q)))
    for i, (j, T) in enumerate(zip(oracle.moving, oracle.joint_frames(q))):
        z = T[:3, :3] @ (j.axis / np.linalg.norm(j.axis))
        J[:3, i] = np.cross(z, p - T[:3, 3])
        J[3:, i] = z
    return J


def _manipulability(fk, jac, q, task):
    J = jac(q)
    if task == "tool_axis":
        R = fk(q)[:3, :3]
        J = np.vstack([J[:3], R[:, :2].T @ J[3:]])
    return math.sqrt(np.linalg.det(J @ J.T))


# the mean of w along the path over the plain flow's: these paths keep w near its best over the spare
# motion, and the paper's torch changes w little by turning about its axis. Measured (ik.ds 1 mm; 0.5 and
# 2 mm; the gain halved; no null-space step gives 1 exactly, and w of the paper's torch cannot rise by
# more than 3.7e-4 whatever the gain: 1.000374 at 1e5):
#   panda-pose       1.0102   (1.01033, 1.01022; halved 1.0089)
#   panda-tool_axis  1.00604  (1.00612, 1.00607; halved 1.00505)
#   paper-tool_axis  1.000219 (1.0002191, 1.0002174; halved 1.000168)
# The Panda's bounds sit at half the rise (100x the ik.ds spread below the value); the torch's at 0.91 of
# it (11x its spread of 1.7e-6 below the value, above the halved gain's), where 1.0001 let a flow with
# half its step pass.
RAISE = {"panda-pose": 1.005, "panda-tool_axis": 1.003, "paper-tool_axis": 1.0002}


@pytest.mark.parametrize("case", ["panda-pose", "panda-tool_axis", "paper-tool_axis"])
def test_manipulability_gradient_against_numpy(flows, flow_cases, case):
    """At the start (the same q for both flows) g'(manipulability) - g'(none) = k N grad w, N the
    null-space projector of the task matrix: grad w by central differences of w from the independent
    Jacobian (numpy D-H, ElementTree URDF)."""
    _, _, _, task, fk, jac = flow_cases[case]
    q = flows[case, "none"].q[0]
    n, h = len(q), 1e-4  # central differences: error ~h^2 (2e-8 measured)
    grad = np.array(
        [
            (_manipulability(fk, jac, q + h * e, task) - _manipulability(fk, jac, q - h * e, task)) / (2 * h)
            for e in np.eye(n)
        ]
    )
    J = jac(q)
    A = J if task == "pose" else np.vstack([J[:3], fk(q)[:3, :2].T @ J[3:]])
    want = GAINS["manipulability"] * (np.eye(n) - np.linalg.pinv(A) @ A) @ grad
    got = flows[case, "manipulability"].dq[0] - flows[case, "none"].dq[0]
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-6 * np.abs(want).max())
    assert np.abs(want).max() > 0.1 if case != "paper-tool_axis" else np.abs(want).max() > 1e-3


@pytest.mark.parametrize("case", ["panda-pose", "panda-tool_axis", "paper-tool_axis"])
def test_manipulability_objective_raises_w_over_the_plain_flow(flows, flow_cases, case):
    _, path, _, task, fk, jac = flow_cases[case]
    up, plain = flows[case, "manipulability"], flows[case, "none"]
    assert _task_residual(fk, up, path, task) <= 1e-10
    idx = np.arange(0, len(up.s), 10)
    w_up = np.array([_manipulability(fk, jac, up.q[k], task) for k in idx])
    w_plain = np.array([_manipulability(fk, jac, plain.q[k], task) for k in idx])
    assert w_up[0] == pytest.approx(w_plain[0], rel=1e-8)  # the same start
    assert w_up.mean() > RAISE[case] * w_plain.mean(), (w_up.mean(), w_plain.mean())


# ---- the Panda's plans: the jerk limit, and TOPP-RA on the same g(s) ------------------------------


def _third_differences(problem, x, dt):
    """Joint jerk by third differences of q(t) sampled by the direct mode (the flow's g(s) projected
    onto the pose at every sample)."""
    q = np.asarray(problem.sample(*x, dt=dt, mode="direct").q)
    return (q[3:] - 3 * q[2:-1] + 3 * q[1:-2] - q[:-3]) / dt**3


def test_jerk_limited_panda_plan_holds_the_jerk_everywhere():
    # curvature-continuous corners: q-ddot does not step at the junctions, so the limit can hold
    # everywhere; the free plan reaches 45.8 rad/s^3 (joint 4)
    over = ["path.corner_blend=g2", "pso.swarm_size=24", "pso.iterations=30", "robot.jerk_max=20"]
    problem = tetraj.load("examples/panda_cell.toml", over)
    res = problem.optimize(seed=1)
    assert res.feasible and res.verification.feasible
    assert res.verification.binding.quantity == "qddd"
    fd = _third_differences(problem, res.x, 2e-3)
    assert np.abs(fd).max() <= 20.0 * 1.01  # 1 %: the differences' truncation and the IK's round-off
    assert np.abs(fd).max() > 0.95 * 20.0  # and the limit is active
    # the plan's own q-dddot (g''' of the flow) against time differences of its direct-mode q-ddot
    dt = 1e-3
    tr = problem.sample(*res.x, dt=dt, mode="direct")
    T = np.asarray(problem.profile(*res.x).switching_times)
    qdd, t = np.asarray(tr.qdd), np.asarray(tr.t)
    fd2 = (qdd[2:] - qdd[:-2]) / (t[2:] - t[:-2])[:, None]
    seg = np.asarray(tr.segment)
    straddles = np.any((T[None, :] > t[:-2, None]) & (T[None, :] < t[2:, None]), axis=1)
    ok = (seg[:-2] == seg[2:]) & ~straddles & (t[2:] - t[:-2] > 1.5e-3)
    assert ok.mean() > 0.9
    scale = np.abs(tr.qddd).max()
    np.testing.assert_allclose(np.asarray(tr.qddd)[1:-1][ok], fd2[ok], rtol=0, atol=1e-4 * scale)


def test_compare_on_the_panda_matches_the_speed_bound_oracle():
    """TOPP-RA on the Panda's flow g(s) (the same grid as the planner's). With q-ddot and torque limits
    out of reach only the joint speeds bind: the time-optimal t_f is the integral of
    max_j |dg_j/ds| / qd_max_j over s (dg/ds by numpy differences of the grid's q), plus, on TOPP-RA's
    grid, one more interval's time at each end (it starts and stops at rest in one interval: 2 D / sd
    instead of D / sd)."""
    from tetraj.compare import time_optimal

    problem = tetraj.load("examples/panda_cell.toml", ["robot.qdd_max=1e4", "robot.tau_max=1e6"])
    topp = time_optimal(problem)
    t = problem.joint_path.table
    s, q, seg = np.asarray(t.s), np.asarray(t.q), np.asarray(t.segment)
    margin = problem.config["pso"]["limit_margin"]
    qd = np.asarray(problem.limits["qd"]) * (1 - margin)
    total, rates = 0.0, []
    for k in np.unique(seg):
        m = seg == k
        rate = np.max(np.abs(np.gradient(q[m], s[m], axis=0, edge_order=2)) / qd, axis=1)
        total += np.trapezoid(rate, s[m])
        rates.append(rate)
    grid = np.asarray(topp.evaluation.s)
    total += (grid[1] - grid[0]) * rates[0][0] + (grid[-1] - grid[-2]) * rates[-1][-1]
    assert topp.t_f == pytest.approx(total, rel=1e-4)  # measured 3e-5
    assert topp.evaluation.feasible
    assert max(topp.evaluation.ratio["qd"]) == pytest.approx(1 - margin, rel=1e-4)


# ---- the configuration ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("key", "value", "message"),
    [
        ("ik.task", "axis", "ik.task: expected one of pose, tool_axis, got 'axis'"),
        (
            "ik.redundancy",
            "manip",
            "ik.redundancy: expected one of rest_posture, joint_limits, manipulability, none, got 'manip'",
        ),
        (
            "ik.redundancy_gain",
            -1.0,
            "ik.redundancy_gain: expected a finite gain >= 0 [1/m; 1/m^4 for manipulability], got -1",
        ),
        ("ik.rest_posture", [0.0, 1.0], "ik.rest_posture: expected 6 finite numbers"),
        ("ik.redundancy", "joint_limits", 'ik.redundancy: "joint_limits" needs finite position limits'),
    ],
)
def test_bad_redundancy_options_name_the_key(key, value, message):
    with pytest.raises(ConfigError) as err:
        tetraj.load("examples/paper.toml", overrides={"ik.task": "tool_axis", key: value})
    assert str(err.value).startswith(message), str(err.value)


def test_check_shows_the_task():
    from tetraj.check import check_path
    from tetraj.report import check_lines

    report = check_path("examples/weld_cam.toml")
    want = {"task": "tool_axis", "redundancy": "rest_posture", "redundancy_gain": 1.0, "joints": 6}
    assert report["task"] == want
    assert (
        "Task: position and tool z axis (5-D); 6 joints, 1 spare, resolved by the flow towards "
        "rest_posture (gain 1 /m, docs/redundancy.md)"
    ) in check_lines(report)
    report["task"] = {"task": "pose", "redundancy": "manipulability", "redundancy_gain": 1000.0, "joints": 7}
    assert (
        "Task: pose (6-D); 7 joints, 1 spare, resolved by the flow towards manipulability "
        "(gain 1000 /m^4, docs/redundancy.md)"
    ) in check_lines(report)
    report["task"] = {"task": "pose", "redundancy": "manipulability", "redundancy_gain": 1000.0, "joints": 6}
    assert "Task: pose (6-D); 6 joints: not redundant" in check_lines(report)
