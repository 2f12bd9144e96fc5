"""Robots from URDF files: the loader against an independent ElementTree + numpy reading of the file
(FK, mass matrix, Lagrangian torque with every link kept separate), the UR5 of example-robot-data
against Universal Robots' published D-H parameters, and the [robot] urdf keys of the configuration.

The UR5 tests need the PyPI package example-robot-data (``pip install "tetraj[robots]"``; the test
command of scripts/run.sh installs it). Without it they fail with that message; they never skip.
"""

from __future__ import annotations

import copy
import importlib.metadata
import math
import shutil
from pathlib import Path

import numpy as np
import oracles as O
import pytest
import tetraj
from oracles import core
from tetraj.check import check_path
from tetraj.config import ConfigError, resolve, urdf_file
from urdf_oracle import UrdfChainOracle, ur5_standard_dh_fk

DATA = Path(__file__).resolve().parents[1] / "data"
ARM3 = DATA / "arm3.urdf"
UR5_IN_PACKAGE = "robots/ur_description/urdf/ur5_robot.urdf"


def arm3_chain(base="base_link", tip="tool_link"):
    return core.robot_from_urdf_file(str(ARM3), core.UrdfOptions(base_link=base, tip_link=tip))


def solver_of(chain, qdd_max=5.0):
    spec = chain.spec
    joints = list(spec.joints)
    for j in joints:
        j.qdd_max = qdd_max
    spec.joints = joints
    return core.RobotSolver(core.RobotModel(spec))


def ur5_path() -> Path:
    try:
        importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        pytest.fail(
            "the UR5 tests need the PyPI package example-robot-data: pip install 'tetraj[robots]' "
            "(bash scripts/run.sh test installs it)"
        )
    return urdf_file(UR5_IN_PACKAGE, "example-robot-data")


# ---- the small arm -----------------------------------------------------------------------------


@pytest.fixture(scope="module")
def arm3():
    return UrdfChainOracle(ARM3.read_text(), "base_link", "tool_link")


def test_arm3_fk_and_link_poses_match_elementtree_product(arm3):
    solver = solver_of(arm3_chain())
    rng = np.random.default_rng(11)
    for _ in range(20):
        q = rng.uniform(-3, 3, size=3)
        assert np.allclose(solver.fk(q).matrix(), arm3.fk(q), rtol=0, atol=1e-12)
        frames = arm3.joint_frames(q)
        for i in range(3):
            assert np.allclose(solver.link_pose(q, i + 1).matrix(), frames[i], rtol=0, atol=1e-12)


def test_arm3_mass_matrix_and_rnea_match_unlumped_lagrangian(arm3):
    # The oracle keeps link2b, sensor and tool_link as separate bodies and leaves out the finger:
    # agreement checks the lumping of fixed links (inertial origins and rotations) as well as RNEA.
    solver = solver_of(arm3_chain())
    rng = np.random.default_rng(12)
    for _ in range(5):
        q, qd, qdd = rng.uniform(-2, 2, size=3), rng.uniform(-1.5, 1.5, size=3), rng.uniform(-3, 3, size=3)
        M = arm3.mass_matrix(q)
        assert np.allclose(solver.mass_matrix(q), M, rtol=0, atol=1e-12 * (1 + np.abs(M).max()))
        assert np.allclose(solver.gravity_torque(q), arm3.gravity_torque(q), rtol=0, atol=1e-11)
        tau = arm3.lagrange_torque(q, qd, qdd)
        assert np.allclose(solver.rnea(q, qd, qdd), tau, rtol=0, atol=1e-7 * (1 + np.abs(tau).max()))
        # eq. (1): plus the URDF damping 0.5, 0.3, 0.1 as viscous friction
        damping = np.array([0.5, 0.3, 0.1])
        assert np.allclose(solver.inverse_dynamics(q, qd, qdd), tau + damping * qd, atol=1e-6)


def test_arm3_limits_names_and_dropped_links(arm3):
    chain = arm3_chain()
    assert list(chain.joint_names) == [j.name for j in arm3.moving] == ["j1", "j2", "j3"]
    assert list(chain.dropped_links) == ["finger"]
    joints = chain.spec.joints
    for j, oj in zip(joints, arm3.moving):
        assert j.qd_max == oj.limit["velocity"]
        assert j.tau_max == oj.limit["effort"]
        assert j.viscous == oj.damping
        assert math.isinf(j.qdd_max)
        if oj.kind == "revolute":
            assert (j.q_min, j.q_max) == (oj.limit["lower"], oj.limit["upper"])
        else:  # continuous: no position limits
            assert math.isinf(j.q_min) and math.isinf(j.q_max)


def test_errors_name_the_link_or_joint():
    with pytest.raises(ValueError, match="tip_link: no link 'nope'"):
        arm3_chain(tip="nope")
    with pytest.raises(ValueError, match="joint 'finger_joint': type prismatic is not supported"):
        arm3_chain(base="link3", tip="finger")
    with pytest.raises(ValueError, match="cannot read the file"):
        core.robot_from_urdf_file("/nonexistent.urdf", core.UrdfOptions(base_link="a", tip_link="b"))
    with pytest.raises(ValueError, match="not a valid URDF"):
        core.robot_from_urdf_string("<robot name='x'><link name='a'/>", core.UrdfOptions("a", "b"))
    spec = arm3_chain().spec  # qdd_max is +inf: fine; but D-H rows and frames together are refused
    spec.dh = [core.DhRow()] * 3
    with pytest.raises(ValueError, match=r"RobotSpec\.dh/frames"):
        core.RobotModel(spec)


# ---- UR5 from example-robot-data against the published D-H parameters --------------------------


def test_ur5_fk_matches_published_dh_parameters():
    # ROS's UR5 URDF: the UR controller's "base" frame is base_link turned by pi about z (the URDF's
    # own base_link-base_fixed_joint), and tool0 is the D-H flange frame. So
    # T_DH(q) = RotZ(pi) * T_{base_link -> tool0}(q), with the same joint angles.
    chain = core.robot_from_urdf_file(
        str(ur5_path()), core.UrdfOptions(base_link="base_link", tip_link="tool0")
    )
    assert chain.spec.dof == 6
    solver = solver_of(chain)
    base_to_dh = O.homogeneous(R=O.rot_z(math.pi))
    rng = np.random.default_rng(5)
    for _ in range(50):
        q = rng.uniform(-math.pi, math.pi, size=6)
        assert np.allclose(base_to_dh @ solver.fk(q).matrix(), ur5_standard_dh_fk(q), rtol=0, atol=1e-9)
    # Loaded from the URDF's own "base" frame (above base_link): the same, with no correction.
    # (urdfdom refuses this chain as "not below": base is a child of base_link, so check the error.)
    with pytest.raises(ValueError, match="is not below base_link 'base'"):
        core.robot_from_urdf_file(str(ur5_path()), core.UrdfOptions(base_link="base", tip_link="tool0"))


def test_ur5_dynamics_match_elementtree_lagrangian():
    path = ur5_path()
    oracle = UrdfChainOracle(path.read_text(), "base_link", "tool0")
    solver = solver_of(core.robot_from_urdf_file(str(path), core.UrdfOptions("base_link", "tool0")))
    rng = np.random.default_rng(6)
    for _ in range(3):
        q, qd, qdd = rng.uniform(-3, 3, size=6), rng.uniform(-2, 2, size=6), rng.uniform(-3, 3, size=6)
        tau = oracle.lagrange_torque(q, qd, qdd)
        assert np.allclose(solver.rnea(q, qd, qdd), tau, rtol=0, atol=1e-6 * (1 + np.abs(tau).max()))


# ---- configuration -----------------------------------------------------------------------------


def arm3_config(urdf=str(ARM3)) -> dict:
    return {
        "robot": {"urdf": urdf, "base_link": "base_link", "tip_link": "tool_link", "qdd_max": 4.0},
        "path": {"corners": [[0.2, 0, 0.3], [0.3, 0, 0.3], [0.3, 0.1, 0.3]], "corner_radius": 0.02},
        "ik": {"seed": [0.0, 0.0, 0.0]},
    }


def test_config_defaults_come_from_the_urdf_and_overrides_win():
    robot = resolve(arm3_config())["robot"]
    assert robot["name"] == "arm3"
    assert robot["qd_max"] == [2.0, 1.5, 3.0]
    assert robot["tau_max"] == [40.0, 30.0, 10.0]
    assert robot["viscous"] == [0.5, 0.3, 0.1]
    assert robot["q_min"][:2] == [-3.0, -2.0] and math.isinf(robot["q_min"][2])
    assert robot["qdd_max"] == [4.0] * 3
    assert "dh" not in robot and "mass" not in robot
    assert resolve(resolve(arm3_config())) == resolve(arm3_config())
    cfg = arm3_config()
    cfg["robot"].update(qd_max=1.0, tau_max=[5, 6, 7], viscous=0.0, name="mine")
    robot = resolve(cfg)["robot"]
    assert (
        robot["qd_max"] == [1.0] * 3 and robot["tau_max"] == [5.0, 6.0, 7.0] and robot["viscous"] == [0.0] * 3
    )
    assert robot["name"] == "mine"
    model = tetraj.config.build_robot(robot)
    assert list(model.qd_max()) == [1.0] * 3 and list(model.viscous()) == [0.0] * 3


def test_a_problem_reads_its_urdf_once(monkeypatch, repo_root):
    # resolve() needs the file (joint count, default limits); build_robot() takes the chain it read.
    ur5_path()  # a clear failure when example-robot-data is missing
    calls = []
    real = core.robot_from_urdf_file
    monkeypatch.setattr(core, "robot_from_urdf_file", lambda *a: calls.append(a[0]) or real(*a))
    problem = tetraj.load(repo_root / "examples" / "ur5_surface.toml")
    assert len(calls) == 1 and calls[0].endswith("ur5_robot.urdf") and problem.dof == 6
    calls.clear()
    report = check_path(repo_root / "examples" / "ur5_surface.toml")
    assert len(calls) == 1 and report["reachable"] is True


def test_config_tool_is_in_the_tip_link_frame(arm3):
    cfg = arm3_config()
    cfg["robot"]["tool"] = {"xyz": [0.01, 0.02, 0.05], "rpy": [0.1, 0.2, 0.3]}
    solver = core.RobotSolver(tetraj.config.build_robot(resolve(cfg)["robot"]))
    q = np.array([0.4, -0.7, 1.1])
    tool = O.homogeneous(R=O.rpy(0.1, 0.2, 0.3), p=[0.01, 0.02, 0.05])
    assert np.allclose(solver.fk(q).matrix(), arm3.fk(q) @ tool, rtol=0, atol=1e-12)


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda r: r.pop("qdd_max"), "robot.qdd_max: missing"),
        (lambda r: r.pop("tip_link"), "robot.tip_link: missing"),
        (lambda r: r.update(tip_link="nope"), "robot.tip_link: no link 'nope'"),
        (lambda r: r.update(base_link="nope"), "robot.base_link: no link 'nope'"),
        (lambda r: r.update(mass=1.0), "robot.mass: not used with robot.urdf"),
        (lambda r: r.update(dh=[[0, 0, 0, 0]]), "robot.dh: not used with robot.urdf"),
        (lambda r: r.update(urdf="missing.urdf"), "robot.urdf: expected an existing URDF file"),
        (lambda r: r.update(urdf_package="other"), "robot.urdf_package: expected one of"),
        (
            lambda r: r.update(tip_link="finger", base_link="link3"),
            "robot.urdf: joint 'finger_joint': type prismatic is not supported",
        ),
    ],
)
def test_config_errors_name_the_key(edit, message):
    cfg = arm3_config()
    edit(cfg["robot"])
    with pytest.raises(ConfigError, match=message):
        resolve(cfg)


def test_config_urdf_keys_without_urdf_are_refused(paper_config):
    cfg = copy.deepcopy(paper_config)
    cfg["robot"]["base_link"] = "base"
    with pytest.raises(ConfigError, match="robot.base_link: only used with robot.urdf"):
        resolve(cfg)


def test_config_zero_velocity_limit_needs_an_override(tmp_path):
    text = ARM3.read_text().replace('effort="40" velocity="2.0"', 'effort="40" velocity="0"')
    (tmp_path / "arm.urdf").write_text(text)
    cfg = arm3_config(str(tmp_path / "arm.urdf"))
    expected = (
        "robot.qd_max[0]: expected > 0 [rad/s], got 0 (the URDF gives <limit velocity> = 0 for joint 'j1'; "
        "set robot.qd_max in the configuration)"
    )
    with pytest.raises(ConfigError) as info:
        tetraj.Problem(cfg)
    assert str(info.value) == expected
    # a limit the configuration gives is reported as such, without the URDF's hint
    cfg["robot"]["qd_max"] = [-1.0, 1.0, 1.0]
    with pytest.raises(ConfigError) as info:
        tetraj.Problem(cfg)
    assert str(info.value) == "robot.qd_max[0]: expected > 0 [rad/s], got -1"
    cfg["robot"]["qd_max"] = 1.0
    assert resolve(cfg)["robot"]["qd_max"] == [1.0] * 3


def test_load_takes_urdf_paths_relative_to_the_config_file(tmp_path, monkeypatch):
    folder = tmp_path / "cell"
    folder.mkdir()
    shutil.copy(ARM3, folder / "arm3.urdf")
    (folder / "job.toml").write_text(
        '[robot]\nurdf = "arm3.urdf"\nbase_link = "base_link"\ntip_link = "tool_link"\nqdd_max = 4.0\n'
        "[path]\ncorners = [[0.25, 0.0, 0.45], [0.3, 0.0, 0.45], [0.3, 0.05, 0.45]]\ncorner_radius = 0.01\n"
        "closed = false\n[ik]\nseed = [0.0, 0.3, 0.2]\n"
    )
    monkeypatch.chdir(tmp_path)  # not the config's folder
    cfg = tetraj.config.anchor_paths(tetraj.config.load_toml(folder / "job.toml"), folder)
    assert Path(cfg["robot"]["urdf"]) == folder / "arm3.urdf"
    assert resolve(cfg)["robot"]["name"] == "arm3"


def test_missing_package_is_a_clear_config_error(monkeypatch):
    def missing(name):
        raise importlib.metadata.PackageNotFoundError(name)

    monkeypatch.setattr(importlib.metadata, "distribution", missing)
    cfg = arm3_config(UR5_IN_PACKAGE)
    cfg["robot"]["urdf_package"] = "example-robot-data"
    expected = r"robot.urdf_package: \"example-robot-data\" is not installed.*pip install '.*\[robots\]'\)"
    with pytest.raises(ConfigError, match=expected):
        resolve(cfg)


def test_ur5_example_config_builds_the_problem(repo_root):
    ur5_path()  # a clear failure when example-robot-data is missing
    problem = tetraj.load(repo_root / "examples" / "ur5_surface.toml")
    assert problem.dof == 6
    robot = problem.config["robot"]
    assert robot["tau_max"] == [150.0, 150.0, 150.0, 28.0, 28.0, 28.0]
    assert robot["qd_max"] == [3.15, 3.15, 3.15, 3.2, 3.2, 3.2]
    # the path's start pose is reached by the tool point 10 cm below the flange, pointing down
    tr = problem.sample(8.0, 6.0, 0.5, dt=0.5)
    assert np.allclose(tr.tool_position[0], [0.35 + 0.04, -0.10, 0.10], atol=1e-9)
    # ... pointing straight down: the tool z axis along -z of the base, at every sample
    solver = core.RobotSolver(tetraj.config.build_robot(robot))
    for q in tr.q:
        assert np.allclose(solver.fk(q).R[:, 2], [0.0, 0.0, -1.0], atol=1e-9)


def test_parse_errors_are_quiet_and_in_the_exception(capfd):
    # urdfdom logs through console_bridge (to stderr by default): the library collects it instead.
    with pytest.raises(ValueError, match="urdfdom:"):
        core.robot_from_urdf_string(
            "<robot name='x'><joint name='j' type='revolute'/></robot>", core.UrdfOptions("a", "b")
        )
    out, err = capfd.readouterr()
    assert out == "" and err == ""


def test_config_coulomb_friction_is_refused_unless_ignored(tmp_path):
    text = ARM3.read_text().replace('damping="0.5" friction="0.0"', 'damping="0.5" friction="2.0"')
    (tmp_path / "arm.urdf").write_text(text)
    cfg = arm3_config(str(tmp_path / "arm.urdf"))
    with pytest.raises(ConfigError, match=r"robot.urdf: joint 'j1': <dynamics friction> = 2"):
        resolve(cfg)
    cfg["robot"]["ignore_coulomb_friction"] = True
    robot = resolve(cfg)["robot"]
    assert robot["viscous"] == [0.5, 0.3, 0.1] and robot["ignore_coulomb_friction"] is True
    assert list(tetraj.config.build_robot(robot).viscous()) == [0.5, 0.3, 0.1]
