"""A payload on the tool (robot.payload): the model's dynamics against an independent Lagrangian of the
same robot with the payload as one more rigid body (numpy, for the D-H robot; the ElementTree reading of
the URDF with the payload appended as a fixed link, for arm3 and the UR5), the refusals naming the key,
and `tetraj check` showing it.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import oracles as O
import pytest
import tetraj
from oracles import core
from test_urdf import ARM3, ur5_path
from tetraj.check import check_path
from tetraj.config import ConfigError
from tetraj.report import check_lines
from urdf_oracle import UrdfChainOracle

ROOT = Path(__file__).resolve().parents[2]
MASS = 2.3
COM = np.array([0.012, -0.02, 0.07])  # tool frame [m]
INERTIA = O.random_inertia(np.random.default_rng(3), scale=0.01)  # about the com, tool frame


def _payload(mass=MASS, com=COM, inertia=INERTIA):
    return core.LinkInertia(mass=mass, com=np.array(com, dtype=float), inertia=np.array(inertia, dtype=float))


def _payload_mass_matrix(robot: O.RobotData, q):
    """The payload's share of M(q): m Jv_c^T Jv_c + Jw^T R I R^T Jw at its centre of mass c."""
    frames = O.dh_frames(robot, q)
    T = O.dh_fk(robot, q)
    c = T[:3, :3] @ COM + T[:3, 3]
    Jv, Jw = np.zeros((3, robot.n)), np.zeros((3, robot.n))
    for j in range(robot.n):
        z, o = frames[j + 1][:3, 2], frames[j + 1][:3, 3]
        Jv[:, j] = np.cross(z, c - o)
        Jw[:, j] = z
    R = T[:3, :3]
    return MASS * Jv.T @ Jv + Jw.T @ (R @ INERTIA @ R.T) @ Jw, Jv


def _lagrange_with_payload(robot: O.RobotData, q, qd, qdd, h=1e-6):
    """The Lagrangian torque of the links plus the payload body (M by link Jacobians, its
    q-derivatives by central differences, gravity by -sum m Jv^T g)."""

    def M(x):
        return O.mass_matrix(robot, x) + _payload_mass_matrix(robot, x)[0]

    Mq = M(q)
    Mdot = (M(q + h * qd) - M(q - h * qd)) / (2 * h)
    dT = np.zeros(robot.n)
    for k in range(robot.n):
        e = np.zeros(robot.n)
        e[k] = h
        dT[k] = 0.5 * qd @ ((M(q + e) - M(q - e)) / (2 * h)) @ qd
    G = np.zeros(robot.n)
    for i, (Jv, _, _) in enumerate(O.link_jacobians(robot, q)):
        G -= robot.masses[i] * Jv.T @ robot.gravity
    G -= MASS * _payload_mass_matrix(robot, q)[1].T @ robot.gravity
    return Mq @ qdd + Mdot @ qd - dT + G


def test_dh_payload_against_the_lagrangian_of_an_extra_body():
    robot = O.random_rigid_robot_data(seed=11)  # full inertias, com offsets and a rotated tool offset
    spec = robot.spec()
    spec.payload = _payload()
    solver = core.RobotSolver(core.RobotModel(spec))
    bare = robot.solver()
    rng = np.random.default_rng(5)
    for _ in range(5):
        q, qd, qdd = rng.uniform(-2, 2, 6), rng.uniform(-1, 1, 6), rng.uniform(-2, 2, 6)
        tau = solver.rnea(q, qd, qdd)
        want = _lagrange_with_payload(robot, q, qd, qdd)
        assert np.allclose(tau, want, rtol=1e-6, atol=1e-6), (tau, want)
        # the payload changes the torques by a visible amount (not a vacuous comparison)
        assert np.max(np.abs(tau - bare.rnea(q, qd, qdd))) > 0.5
        M = np.asarray(solver.mass_matrix(q))
        assert np.allclose(M, O.mass_matrix(robot, q) + _payload_mass_matrix(robot, q)[0], atol=1e-12)


def _with_payload_link(xml: str, parent: str, tool_xyz, tool_rpy) -> str:
    """The URDF text with the payload as one more link fixed to `parent` at the tool frame (its
    <inertial> origin at COM in that frame: the inertia is about the com, tool frame axes)."""
    I = INERTIA.tolist()  # noqa: E741
    x, y, z = COM.tolist()
    link = (
        f'<link name="payload_body"><inertial><origin xyz="{x!r} {y!r} {z!r}" rpy="0 0 0"/>'
        f'<mass value="{MASS!r}"/><inertia ixx="{I[0][0]!r}" ixy="{I[0][1]!r}" ixz="{I[0][2]!r}" '
        f'iyy="{I[1][1]!r}" iyz="{I[1][2]!r}" izz="{I[2][2]!r}"/></inertial></link>'
        f'<joint name="payload_fix" type="fixed"><parent link="{parent}"/><child link="payload_body"/>'
        f'<origin xyz="{" ".join(repr(float(v)) for v in tool_xyz)}" '
        f'rpy="{" ".join(repr(float(v)) for v in tool_rpy)}"/></joint>'
    )
    return xml.replace("</robot>", link + "</robot>")


@pytest.mark.parametrize("which", ["arm3", "ur5"])
def test_urdf_payload_against_the_urdf_with_an_extra_fixed_link(which):
    if which == "arm3":
        path, base, tip = ARM3, "base_link", "tool_link"
    else:
        path, base, tip = ur5_path(), "base_link", "tool0"
    xml = path.read_text()
    tool_xyz, tool_rpy = [0.01, 0.02, 0.1], [0.2, -0.1, 0.3]
    chain = core.robot_from_urdf_file(str(path), core.UrdfOptions(base_link=base, tip_link=tip))
    spec = chain.spec
    spec.tool = spec.tool * core.Pose(R=core.rpy(*tool_rpy), p=np.array(tool_xyz))
    spec.payload = _payload()
    joints = list(spec.joints)
    for j in joints:
        j.qdd_max = 5.0
    spec.joints = joints
    solver = core.RobotSolver(core.RobotModel(spec))
    oracle = UrdfChainOracle(_with_payload_link(xml, tip, tool_xyz, tool_rpy), base, tip)
    rng = np.random.default_rng(8)
    n = spec.dof
    for _ in range(4):
        q, qd, qdd = rng.uniform(-2, 2, n), rng.uniform(-1, 1, n), rng.uniform(-2, 2, n)
        tau = np.asarray(solver.rnea(q, qd, qdd))
        want = oracle.lagrange_torque(q, qd, qdd)
        assert np.allclose(tau, want, rtol=1e-6, atol=1e-6), (tau, want)
        assert np.allclose(np.asarray(solver.mass_matrix(q)), oracle.mass_matrix(q), atol=1e-11)


@pytest.mark.parametrize(
    ("key", "value", "message"),
    [
        ("robot.payload.mass", -1.0, "robot.payload.mass: expected a finite mass >= 0 [kg], got -1"),
        ("robot.payload.inertia", [1.0, 1.0, 3.0], "robot.payload.inertia: expected a physical inertia"),
        (
            "robot.payload.inertia",
            [-1.0, 1.0, 1.0],
            "robot.payload.inertia: expected a positive semi-definite",
        ),
        ("robot.payload.com", [0.0, float("nan"), 0.0], "robot.payload.com: expected 3 finite numbers"),
        ("robot.payload.inertia", "big", "robot.payload.inertia: expected a symmetric 3x3 matrix"),
    ],
)
def test_bad_payload_names_the_key(key, value, message):
    with pytest.raises(ConfigError) as err:
        tetraj.load("examples/paper.toml", overrides={key: value})
    assert str(err.value).startswith(message), str(err.value)


def _payload_newton_euler(robot: O.RobotData, q, qd, qdd, mass, com, inertia, h=1e-4):
    """The payload's share of the joint torques by Newton-Euler of that one body (independent of the
    Lagrangian above): f = m (a_c - g) at its centre of mass c, n = I_w w' + w x I_w w about c (I_w the
    inertia turned into the base frame), tau_j = Jv_j . f + z_j . n. The accelerations a_c and w' are
    time differences of c(q(t)) and w(q(t), q'(t)) along q(t) = q + qd t + qdd t^2/2 (error ~h^2:
    1e-8 of the values here)."""

    def kinematics(x):
        T = O.dh_fk(robot, x)
        frames = O.dh_frames(robot, x)[1:]
        z = np.array([f[:3, 2] for f in frames])
        c = T[:3, :3] @ com + T[:3, 3]
        Jv = np.cross(z, c - np.array([f[:3, 3] for f in frames])).T
        return c, Jv, z.T, T[:3, :3]

    def q_at(t):
        return q + qd * t + 0.5 * qdd * t * t

    c0, Jv, Jw, R = kinematics(q)
    a_c = (kinematics(q_at(h))[0] - 2 * c0 + kinematics(q_at(-h))[0]) / h**2
    w = Jw @ qd
    w_dot = (kinematics(q_at(h))[2] @ (qd + qdd * h) - kinematics(q_at(-h))[2] @ (qd - qdd * h)) / (2 * h)
    I_w = R @ inertia @ R.T
    f = mass * (a_c - robot.gravity)
    n = I_w @ w_dot + np.cross(w, I_w @ w)
    return Jv.T @ f + Jw.T @ n


PLAN_PAYLOAD = {  # a 1.5 kg tool whose centre of mass is off all three axes, a full (physical) inertia
    "mass": 1.5,
    "com": [0.03, -0.04, 0.05],
    "inertia": [[0.02, 0.002, -0.001], [0.002, 0.025, 0.001], [-0.001, 0.001, 0.015]],
}


def _payload_overrides(mass, com, inertia):
    return {"robot.payload.mass": mass, "robot.payload.com": com, "robot.payload.inertia": inertia}


def _turning_paper(tmp_path):
    """examples/paper.toml with the tool turning (0.35 rad pitch, 0.25 rad yaw at half the loop, and
    back): with the paper's constant orientation the tool never rotates and no test could see the
    payload's inertia."""
    text = (ROOT / "examples" / "paper.toml").read_text()
    line = "rpy = [3.141592653589793, 0.0, 0.0]   # roll, pitch, yaw [rad]"
    assert text.count(line) == 1
    keys = (
        'kind = "interpolated"\nkeys = [{ fraction = 0.0, rpy = [3.141592653589793, 0.0, 0.0] }, '
        "{ fraction = 0.5, rpy = [3.141592653589793, 0.35, 0.25] }, "
        "{ fraction = 1.0, rpy = [3.141592653589793, 0.0, 0.0] }]"
    )
    out = tmp_path / "paper_turning.toml"
    out.write_text(text.replace(line, keys))
    return out


def test_the_plans_torques_carry_the_payload_by_newton_euler(tmp_path):
    """The plan's torques (direct mode: RNEA at each sample) with a payload from the configuration,
    minus the bare robot's at the same samples, against Newton-Euler of the payload alone, on the
    paper's loop with the tool turning; two payloads of the same mass with their centres of mass
    mirrored, and the payload without its inertia, are each told apart (the test does not hold for
    any payload of that mass)."""
    robot = O.paper_robot_data()  # examples/paper.toml's robot: the tool point at the flange
    config, x = _turning_paper(tmp_path), O.PAPER_X
    bare = tetraj.load(config).sample(*x, dt=0.05, mode="direct")
    m, com, inertia = PLAN_PAYLOAD["mass"], np.array(PLAN_PAYLOAD["com"]), np.array(PLAN_PAYLOAD["inertia"])
    worst, spin, got = 0.0, 0.0, {}
    for name, c in (("as given", com), ("com mirrored", -com)):
        problem = tetraj.load(config, _payload_overrides(m, c.tolist(), inertia.tolist()))
        tr = problem.sample(*x, dt=0.05, mode="direct")
        assert np.array_equal(np.asarray(tr.t), np.asarray(bare.t))  # the same timing law, same samples
        got[name] = np.asarray(tr.tau) - np.asarray(bare.tau)  # the links and friction cancel
        q, qd, qdd = (np.asarray(a) for a in (tr.q, tr.qd, tr.qdd))
        for k in range(0, len(tr.t), 3):
            want = _payload_newton_euler(robot, q[k], qd[k], qdd[k], m, c, inertia)
            worst = max(worst, np.abs(got[name][k] - want).max())
            still = _payload_newton_euler(robot, q[k], qd[k], qdd[k], m, c, np.zeros((3, 3)))
            spin = max(spin, np.abs(want - still).max())
    apart = np.abs(got["as given"] - got["com mirrored"]).max()
    # measured: the match to 1.7e-8 N m (the time differences' h^2; tolerance 1e-6, 60x above); the
    # mirrored centre of mass moves the torques by 1.05 N m and the inertia alone by 2.3e-3 N m: the
    # bounds 0.1 and 1e-4 are 10x and 23x below those and 1e5x and 100x above the tolerance, so a core
    # that flips the centre of mass or drops the inertia fails the match
    assert worst < 1e-6, worst
    assert apart > 0.1, apart
    assert spin > 1e-4, spin


def test_payload_in_the_plan_and_in_check():
    overrides = {"robot.payload.mass": 1.5, "robot.payload.com": [0, 0, 0.05], "robot.payload.inertia": 0.002}
    with_payload = tetraj.load("examples/paper.toml", overrides=overrides)
    bare = tetraj.load("examples/paper.toml")
    x = O.PAPER_X
    # holding 1.5 kg more costs energy: J_e grows (what the payload's torques are: the test above)
    assert with_payload.evaluate(*x).J_e > bare.evaluate(*x).J_e * 1.01
    report = check_path("examples/paper.toml", overrides)
    assert report["payload"] == {
        "mass": 1.5,
        "com": [0.0, 0.0, 0.05],
        "inertia": np.diag([0.002] * 3).tolist(),
    }
    lines = check_lines(report)
    assert (
        "Payload: 1.5 kg, centre of mass (0.0000, 0.0000, 0.0500) m (tool frame), "
        "inertia diagonal (0.002, 0.002, 0.002) kg m^2"
    ) in lines
    assert "Payload: none (robot.payload.mass = 0)" in check_lines(check_path("examples/paper.toml"))
    assert math.isfinite(with_payload.evaluate(*x).J)


def test_the_config_route_puts_the_payload_where_the_lagrangian_does():
    """robot.payload from the configuration (com, inertia in the tool frame of a rotated, offset tool)
    against the Lagrangian of the paper's robot with the payload as one more body; the com mirrored
    gives other torques (the comparison sees the sign of each component)."""
    tool_rpy, tool_xyz = [0.2, -0.1, 0.3], [0.01, 0.02, 0.1]
    robot = O.paper_robot_data(tool_R=O.rpy(*tool_rpy), tool_p=tool_xyz)
    over = {"robot.tool.rpy": tool_rpy, "robot.tool.xyz": tool_xyz, "robot.payload.mass": MASS}
    over.update({"robot.payload.com": COM.tolist(), "robot.payload.inertia": INERTIA.tolist()})
    solver = core.RobotSolver(tetraj.load("examples/paper.toml", overrides=over).robot)
    mirrored = [
        core.RobotSolver(
            tetraj.load("examples/paper.toml", overrides=dict(over, **{"robot.payload.com": com})).robot
        )
        for com in ([-COM[0], COM[1], COM[2]], [COM[0], -COM[1], COM[2]], [COM[0], COM[1], -COM[2]])
    ]
    rng = np.random.default_rng(12)
    for _ in range(3):
        q, qd, qdd = rng.uniform(-2, 2, 6), rng.uniform(-1, 1, 6), rng.uniform(-2, 2, 6)
        want = _lagrange_with_payload(robot, q, qd, qdd)
        assert np.allclose(solver.rnea(q, qd, qdd), want, rtol=1e-6, atol=1e-6)
        for other in mirrored:  # measured: 0.14 ... 2.6 N m apart (the match: 5e-10 N m)
            assert np.max(np.abs(np.asarray(other.rnea(q, qd, qdd)) - want)) > 0.05
