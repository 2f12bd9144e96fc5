"""Configuration files: schema, defaults, validation messages, overrides and examples/paper.toml."""

from __future__ import annotations

import copy
import math
import re
from pathlib import Path

import numpy as np
import pytest
import tetraj
from tetraj import _core
from tetraj.config import (
    SCHEMA,
    ConfigError,
    apply_overrides,
    build_robot,
    config_error,
    config_key,
    known_keys,
    load_toml,
    parse_override,
    resolve,
)

PI = math.pi


def minimal_config() -> dict:
    """The smallest valid configuration: only the required keys."""
    return {
        "robot": {
            "dh": [
                [0.0, 0.0, 0.0, 0.0],
                [-PI / 2, 0.051, 0.0, 0.0],
                [0.0, 0.295, 0.0, 0.0],
                [-PI / 2, 0.0973, 0.3435, 0.0],
                [PI / 2, 0.0, 0.0, 0.0],
                [-PI / 2, 0.0, 0.0, 0.0],
            ],
            "mass": [1.5, 3.5, 1.5, 3.0, 2.5, 0.5],
            "qd_max": 1,
            "qdd_max": 1.5,
            "tau_max": [10, 65, 45, 25, 10, 5],
        },
        "path": {
            "corners": [[0.2, -0.1, -0.05], [0.5, -0.1, -0.05], [0.5, 0.1, -0.05], [0.2, 0.1, -0.05]],
            "corner_radius": 0.03,
        },
        "ik": {"seed": [0.0] * 6},
    }


# ---- examples/paper.toml against the paper's tables ----------------------------------------


def test_paper_toml_matches_table_I(paper_config):
    robot = resolve(paper_config)["robot"]
    dh = np.array(robot["dh"])
    assert dh.shape == (6, 4)
    np.testing.assert_allclose(dh[:, 0], [0, -PI / 2, 0, -PI / 2, PI / 2, -PI / 2], atol=1e-15)
    np.testing.assert_allclose(dh[:, 1], [0, 0.051, 0.295, 0.0973, 0, 0], atol=1e-15)
    np.testing.assert_allclose(dh[:, 2], [0, 0, 0, 0.3435, 0, 0], atol=1e-15)
    np.testing.assert_allclose(dh[:, 3], 0.0)
    assert robot["mass"] == [1.5, 3.5, 1.5, 3.0, 2.5, 0.5]
    # documented defaults for what the paper leaves out: point masses at the frame origins
    assert robot["com"] == [[0.0, 0.0, 0.0]] * 6
    assert np.array(robot["inertia"]).shape == (6, 3, 3) and not np.any(robot["inertia"])
    assert robot["gravity"] == [0.0, 0.0, -9.81]
    assert robot["tool"] == {"xyz": [0.0, 0.0, 0.0], "rpy": [0.0, 0.0, 0.0]}


def test_paper_toml_matches_table_II(paper_config):
    robot = resolve(paper_config)["robot"]
    assert robot["qd_max"] == [1.0] * 6
    assert robot["qdd_max"] == [1.5] * 6
    assert robot["tau_max"] == [10.0, 65.0, 45.0, 25.0, 10.0, 5.0]
    assert robot["viscous"] == [10.0, 8.0, 6.0, 5.0, 2.0, 1.0]
    assert robot["q_min"] is None and robot["q_max"] is None


def test_paper_toml_matches_table_III_and_section_III(paper_config):
    cfg = resolve(paper_config)
    assert cfg["cost"] == {"w1": 1.0, "w2": 2e-4, "sigma": 1.0, "samples": 1000, "cruise": "closed_form"}
    pso = cfg["pso"]
    assert (pso["swarm_size"], pso["iterations"]) == (50, 100)
    assert pso["inertia"] == 0.7298 and pso["c1"] == 1.4962 and pso["c2"] == 1.4962
    assert pso["pseudo_time"] == 0.55 and pso["t_max"] == 20.0
    assert (pso["alpha1"], pso["alpha2"]) == (0.1, 0.8)
    assert (pso["bounds"], pso["constraints"], pso["seed"], pso["threads"]) == (
        "clamp",
        "feasibility_first",
        1,
        0,
    )
    path = cfg["path"]
    assert path["type"] == "rounded_polygon" and path["closed"] is True
    assert path["corners"] == [[0.2, -0.1, -0.05], [0.5, -0.1, -0.05], [0.5, 0.1, -0.05], [0.2, 0.1, -0.05]]
    assert path["corner_radius"] == 0.03
    np.testing.assert_allclose(path["orientation"]["rpy"], [PI, 0, 0])
    np.testing.assert_allclose(cfg["ik"]["seed"], np.radians([-23.5, -75, 70.6, 0, 4.4, -23.5]))
    assert (
        cfg["ik"]["ds"] == 0.001
        and cfg["ik"]["min_nodes_per_segment"] == 8
        and cfg["ik"]["tolerance"] == 1e-10
    )
    assert cfg["output"]["rate"] == 1000.0


def test_paper_problem_is_built(paper):
    assert paper.dof == 6
    assert paper.path.num_segments == 8
    # 4 edges shortened by 2 r each, plus the 4 quarter circles
    r = 0.03
    assert paper.path_length == pytest.approx(2 * 0.3 + 2 * 0.2 - 8 * r + 2 * PI * r, rel=1e-12)
    np.testing.assert_allclose(paper.limits["tau"], [10, 65, 45, 25, 10, 5])
    np.testing.assert_allclose(paper.robot.viscous(), [10, 8, 6, 5, 2, 1])
    assert paper.core.path_length == pytest.approx(paper.path_length)
    assert paper.joint_path.q.shape[1] == 6


# ---- defaults and broadcasting -------------------------------------------------------------


def test_defaults_resolved():
    cfg = resolve(minimal_config())
    robot = cfg["robot"]
    assert robot["name"] == "robot"
    assert robot["gravity"] == [0.0, 0.0, -9.81]
    assert robot["viscous"] == [0.0] * 6
    assert robot["com"] == [[0.0] * 3] * 6
    assert robot["inertia"] == [[[0.0] * 3] * 3] * 6
    assert robot["q_min"] is None and robot["q_max"] is None
    assert robot["tool"] == {"xyz": [0.0] * 3, "rpy": [0.0] * 3}
    assert cfg["path"]["type"] == "rounded_polygon" and cfg["path"]["closed"] is True
    assert cfg["path"]["orientation"] == {"rpy": [0.0, 0.0, 0.0]}
    assert "segments" not in cfg["path"]
    ik = _core.IkOptions()
    assert cfg["ik"] == {
        "seed": [0.0] * 6,
        "ds": ik.ds,
        "min_nodes_per_segment": ik.min_nodes_per_segment,
        "tolerance": ik.tolerance,
        "max_iterations": ik.max_iterations,
        "singular_tol": ik.singular_tol,
        "ill_conditioned_tol": ik.ill_conditioned_tol,
        "max_step": ik.max_step,
        "threads": ik.threads,
        "task": "pose",
        "redundancy": "rest_posture",
        "redundancy_gain": 1.0,
        "rest_posture": None,
        "branch": "auto",
    }
    assert robot["payload"] == {"mass": 0.0, "com": [0.0] * 3, "inertia": [[0.0] * 3] * 3}
    assert cfg["ik"]["ds"] == 1e-3 and cfg["ik"]["max_iterations"] == 100
    assert cfg["cost"] == {"w1": 1.0, "w2": 2e-4, "sigma": 1.0, "samples": 1000, "cruise": "closed_form"}
    assert cfg["pso"] == {
        "swarm_size": 50,
        "iterations": 100,
        "inertia": 0.7298,
        "c1": 1.4962,
        "c2": 1.4962,
        "pseudo_time": 0.55,
        "t_max": None,  # (not given: the core's default_t_max for the path and the mode)
        "t_min": 1e-3,
        "alpha1": 0.1,
        "alpha2": 0.8,
        "t_a_margin": 1e-3,
        "t_b_min": 0.0,
        "limit_margin": 1e-5,
        "verify_factor": 2,
        "bounds": "clamp",
        "constraints": "feasibility_first",
        "seed": 1,
        "threads": 0,
    }
    assert cfg["output"] == {"rate": 1000.0, "format": "csv"}


def test_every_schema_key_is_resolved():
    cfg = resolve(minimal_config())
    skipped = {"path.segments", "path.orientation.matrix"}  # alternatives not taken
    skipped |= {k for k in known_keys() if k.endswith("_deg")}  # twins: resolved as K (test_degrees.py)
    # the URDF alternative of a D-H robot (tests/python/test_urdf.py resolves those)
    urdf_keys = ("urdf", "urdf_package", "base_link", "tip_link", "ignore_coulomb_friction")
    skipped |= {f"robot.{k}" for k in urdf_keys}
    # keys of the other path types and of an interpolated orientation
    skipped |= {"path.points", "path.blend_radius", "path.blend_radii", "path.junction_blend", "path.file"}
    skipped |= {"path.units.length", "path.units.angle"}  # (poses only)
    skipped |= {"path.join_collinear"}  # poses only
    skipped |= {"path.orientation.kind", "path.orientation.keys"}
    for key in known_keys():
        node = cfg
        for part in key.split("."):
            if key in skipped:
                break
            assert part in node, key
            node = node[part]


def test_resolve_is_idempotent(paper_config):
    once = resolve(paper_config)
    assert resolve(once) == once
    assert resolve(copy.deepcopy(once)) == once


def test_resolve_does_not_modify_its_input(paper_config):
    before = copy.deepcopy(paper_config)
    resolve(paper_config)
    assert paper_config == before


def test_scalars_broadcast_to_every_joint():
    cfg = minimal_config()
    cfg["robot"].update(
        mass=2.0, tau_max=7, viscous=0.5, q_min=-3, q_max=3.0, com=[0.0, 0.0, 0.1], inertia=0.01
    )
    cfg["ik"] = {"seed_deg": 0}
    robot = resolve(cfg)["robot"]
    assert robot["mass"] == [2.0] * 6
    assert robot["tau_max"] == [7.0] * 6 and all(isinstance(x, float) for x in robot["tau_max"])
    assert robot["viscous"] == [0.5] * 6
    assert robot["q_min"] == [-3.0] * 6 and robot["q_max"] == [3.0] * 6
    assert robot["com"] == [[0.0, 0.0, 0.1]] * 6
    assert robot["inertia"] == [[[0.01, 0, 0], [0, 0.01, 0], [0, 0, 0.01]]] * 6
    assert resolve(cfg)["ik"]["seed"] == [0.0] * 6


def test_inertia_forms():
    cfg = minimal_config()
    cfg["robot"]["inertia"] = [[1, 2, 3]] + [0.0] * 5  # principal moments, then numbers
    inertia = resolve(cfg)["robot"]["inertia"]
    assert inertia[0] == [[1, 0, 0], [0, 2, 0], [0, 0, 3]]
    sym = [[1.0, 0.1, 0.0], [0.1, 2.0, 0.0], [0.0, 0.0, 3.0]]
    cfg["robot"]["inertia"] = sym  # one matrix for every link
    assert resolve(cfg)["robot"]["inertia"] == [sym] * 6


def test_position_limits_must_be_ordered():
    cfg = minimal_config()
    cfg["robot"].update(q_min=[-1.0] * 6, q_max=[1.0] * 5 + [-2.0])
    # (checked by the core, RobotSpec.joints[5].q_min/q_max; the message names the key and the joint)
    message = r"^robot\.q_min\[5\]: expected q_min < q_max \[rad\], got \[-1, -2\]$"
    with pytest.raises(ConfigError, match=message):
        build_robot(resolve(cfg)["robot"])


def test_infinite_limits_allowed():
    cfg = minimal_config()
    cfg["robot"]["qdd_max"] = math.inf
    assert resolve(cfg)["robot"]["qdd_max"] == [math.inf] * 6


def test_seed_deg_is_converted_to_radians():
    cfg = minimal_config()
    del cfg["ik"]["seed"]
    cfg["ik"]["seed_deg"] = [90, 0, -45, 0, 0, 180]
    ik = resolve(cfg)["ik"]
    assert "seed_deg" not in ik
    np.testing.assert_allclose(ik["seed"], [PI / 2, 0, -PI / 4, 0, 0, PI])


def test_orientation_matrix_alternative(paper):
    cfg = paper.config
    cfg["path"]["orientation"] = {"matrix": [[1, 0, 0], [0, -1, 0], [0, 0, -1]]}
    resolved = resolve(cfg)
    assert resolved["path"]["orientation"] == {
        "matrix": [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]]
    }
    problem = tetraj.Problem.from_config(cfg)
    np.testing.assert_allclose(problem.joint_path.q, paper.joint_path.q, atol=1e-9)


def test_segments_path_equals_rounded_polygon(paper):
    z = -0.05
    up = [0.0, 0.0, 1.0]
    segments = [
        {"kind": "line", "start": [0.23, -0.1, z], "end": [0.47, -0.1, z]},
        {"kind": "arc", "centre": [0.47, -0.07, z], "start": [0.47, -0.1, z], "normal": up, "angle": PI / 2},
        {"kind": "line", "start": [0.5, -0.07, z], "end": [0.5, 0.07, z]},
        {"kind": "arc", "centre": [0.47, 0.07, z], "start": [0.5, 0.07, z], "normal": up, "angle": PI / 2},
        {"kind": "line", "start": [0.47, 0.1, z], "end": [0.23, 0.1, z]},
        {"kind": "arc", "centre": [0.23, 0.07, z], "start": [0.23, 0.1, z], "normal": up, "angle": PI / 2},
        {"kind": "line", "start": [0.2, 0.07, z], "end": [0.2, -0.07, z]},
        {"kind": "arc", "centre": [0.23, -0.07, z], "start": [0.2, -0.07, z], "normal": up, "angle": PI / 2},
    ]
    cfg = paper.config
    cfg["path"] = {"type": "segments", "segments": segments, "orientation": cfg["path"]["orientation"]}
    problem = tetraj.Problem.from_config(cfg)
    assert problem.path.num_segments == 8
    assert problem.path_length == pytest.approx(paper.path_length, rel=1e-12)
    a = problem.evaluate(10.498, 8.394, 0.568)
    b = paper.evaluate(10.498, 8.394, 0.568)
    assert a.J == pytest.approx(b.J, rel=1e-6)


# ---- validation: every error names the key ---------------------------------------------------

BAD_VALUES = [
    ("robot.tau_max", [10, 65], "6 numbers"),
    ("robot.tau_max", "strong", "6 numbers"),
    ("robot.qdd_max", [1.5] * 5 + [math.nan], "6 numbers"),
    ("robot.mass", [1, 2, 3, 4, 5, "x"], "6 finite numbers"),
    ("robot.viscous", True, "6 finite numbers"),
    ("robot.name", 7, "a string"),
    ("robot.gravity", [0, -9.81], "3 finite numbers"),
    ("robot.dh", [[0, 0, 0]] * 6, "4 finite numbers"),
    ("robot.dh", [], "D-H rows"),
    ("robot.com", [[0, 0, 0]] * 5, "6 points"),
    ("robot.com", [[0, 0, 0]] * 5 + [[0, 0]], "point [x, y, z]"),
    ("robot.q_min", [0.0] * 5 + [math.nan], "6 numbers"),
    ("robot.tool.xyz", [0, 0, "up"], "3 finite numbers"),
    ("robot.tool.rpy", 0.0, "3 finite numbers"),
    ("path.type", "spline", '"rounded_polygon", "segments"'),
    ("path.corners", [[0.2, 0.1]], "points [x, y, z]"),
    ("path.corners", [[0.2, 0.1, 0.0]], "at least 2"),
    ("path.closed", "yes", "true or false"),
    ("path.orientation.rpy", [PI, 0], "3 finite numbers"),
    ("path.orientation.matrix", [[1, 0, 0], [0, 1, 0]], "3x3 rotation matrix"),
    ("robot.inertia", [[1, 2, 3], [4, 5, "x"]], "6 symmetric 3x3 matrices"),
    ("path.segments", [{"kind": "line", "start": [0, 0, 0], "end": [1, 0, 0]}], "path.type"),
    ("ik.seed", [0, 0, 0], "6 finite numbers"),
    ("ik.seed_deg", "elbow up", "6 finite numbers"),
    ("ik.min_nodes_per_segment", 8.5, "an integer"),
    ("cost.w1", "one", "a finite number"),
    ("cost.sigma", math.inf, "a finite number"),
    ("pso.swarm_size", 1.5, "an integer"),
    ("pso.iterations", -(2**31) - 1, ">= -2147483648"),
    ("pso.t_max", [20], "a finite number"),
    ("pso.bounds", "bounce", "expected one of clamp, reflect, fraction, got 'bounce'"),
    ("pso.constraints", 1, "expected one of paper, feasibility_first, got 1"),
    ("pso.seed", -1, ">= 0"),
    ("pso.threads", 1.5, "an integer"),
    ("output.rate", 0, "positive"),
]


@pytest.mark.parametrize(
    ("key", "value", "expected"), BAD_VALUES, ids=[f"{k}={v!r}" for k, v, _ in BAD_VALUES]
)
def test_bad_value_names_the_key(paper_config, key, value, expected):
    cfg = apply_overrides(paper_config, {key: value})
    with pytest.raises(ConfigError) as info:
        resolve(cfg)
    message = str(info.value)
    assert message.startswith(key), message
    assert expected in message, message
    assert isinstance(info.value, ValueError)


#: Values of [ik] and [cost] that the core refuses (IkOptions, ProblemOptions) when the problem is built.
CORE_BAD_VALUES = [
    ("ik.ds", 0, "expected a node spacing > 0 m, got 0"),
    ("ik.min_nodes_per_segment", 2, "expected 3 ... 1e6, got 2"),
    ("ik.tolerance", -1e-10, "expected > 0, got -1e-10"),
    # [path]: the core's path constructors
    ("path.corner_radius", -0.01, "expected a finite radius > 0 m, got -0.01"),
    (
        "path.corner_radius",
        0.0,
        "expected a radius > 0 m or a corner_tolerance > 0 m, got neither (radius 0, tolerance 0)",
    ),
    ("ik.singular_tol", 0.0, "expected a finite sigma_min > 0, got 0"),
    ("ik.ill_conditioned_tol", -0.1, "expected a finite sigma_min >= 0, got -0.1"),
    ("cost.samples", 3, "expected 16 ... 1e6 quadrature intervals, got 3"),
    ("cost.samples", 10**7, "expected 16 ... 1e6 quadrature intervals, got 10000000"),
    ("cost.w2", -2e-4, "expected a finite weight >= 0, got -0.0002"),
    ("cost.cruise", "exact", "expected one of closed_form, sampled, got 'exact'"),
    # [robot]: RobotSpec's checks, under the key of the joint or link they name
    ("robot.tau_max[1]", [10, -1, 45, 25, 10, 5], "expected > 0 [N m], got -1"),
    ("robot.qd_max[0]", 0, "expected > 0 [rad/s], got 0"),
    ("robot.qdd_max[5]", [1.5] * 5 + [0.0], "expected > 0 [rad/s^2], got 0"),
    ("robot.jerk_max[0]", 0, "expected > 0 [rad/s^3] (+inf: no jerk limit), got 0"),
    ("robot.jerk_max[0]", -5.0, "expected > 0 [rad/s^3] (+inf: no jerk limit), got -5"),
    ("robot.mass[5]", [1, 2, 3, 4, 5, -6], "expected a finite mass >= 0 [kg], got -6"),
    ("robot.viscous[0]", -0.1, "expected a finite number >= 0 [N m s/rad], got -0.1"),
    # [pso]: PsoOptions.validate(), called by build_pso_options
    ("pso.swarm_size", 0, "expected 1 ... 1000000 particles, got 0"),
    ("pso.threads", 4096, "expected 0 (hardware concurrency) ... 1024, got 4096"),
    ("pso.iterations", -5, "expected >= 0, got -5"),
    ("pso.c1", -1.0, "expected finite and >= 0, got -1"),
    ("pso.c2", -0.5, "expected finite and >= 0, got -0.5"),
    ("pso.pseudo_time", 0.0, "expected finite and > 0, got 0"),
    ("pso.alpha1", 1.5, "expected 0 < alpha1 < alpha2 < 1, got 1.5"),
    ("pso.alpha2", 0.05, "expected alpha1 = 0.1 < alpha2 < 1, got 0.05"),
]


@pytest.mark.parametrize(
    ("key", "value", "expected"), CORE_BAD_VALUES, ids=[f"{k}={v!r}" for k, v, _ in CORE_BAD_VALUES]
)
def test_bad_core_option_names_the_key(paper_config, key, value, expected):
    with pytest.raises(ConfigError) as info:
        tetraj.Problem.from_config(paper_config, {key.partition("[")[0]: value})
    assert str(info.value) == f"{key}: {expected}"
    assert isinstance(info.value, ValueError)


#: Values the core refuses (RobotSpec, ConstantOrientation) under the configuration key it maps to.
CORE_BAD_MATRICES = [
    (
        "robot.inertia",
        [[1, 2, 3], [4, 5, 6], [7, 8, 9]],  # one matrix for all links
        "robot.inertia[0]: expected a symmetric 3x3 inertia [kg m^2], got [[1, 2, 3], [4, 5, 6], [7, 8, 9]]",
    ),
    (
        "robot.inertia",
        [0.0, -1.0, 0.0, 0.0, 0.0, 0.0],
        "robot.inertia[1]: expected a positive semi-definite inertia [kg m^2], got "
        "[[-1, 0, 0], [0, -1, 0], [0, 0, -1]] (smallest eigenvalue -1)",
    ),
    (
        "robot.inertia",
        [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [1.0, -2.0, 1.0]] + [0.0] * 3,
        "robot.inertia[2]: expected a positive semi-definite inertia [kg m^2], got "
        "[[1, 0, 0], [0, -2, 0], [0, 0, 1]] (smallest eigenvalue -2)",
    ),
    (
        "path.orientation.matrix",
        [[1, 0, 0], [0, 1, 0], [0, 0, 2]],
        "path.orientation.matrix: expected a rotation matrix (orthonormal to 1e-9, det +1), got "
        "[[1, 0, 0], [0, 1, 0], [0, 0, 2]]",
    ),
    (
        "path.orientation.matrix",
        [[1, 0, 0], [0, 1, 0], [0, 0, -1]],  # a reflection
        "path.orientation.matrix: expected a rotation matrix (orthonormal to 1e-9, det +1), got "
        "[[1, 0, 0], [0, 1, 0], [0, 0, -1]]",
    ),
]


@pytest.mark.parametrize(("key", "value", "message"), CORE_BAD_MATRICES)
def test_bad_core_matrix_names_the_key(paper_config, key, value, message):
    with pytest.raises(ConfigError) as info:
        tetraj.Problem.from_config(paper_config, {key: value})
    assert str(info.value) == message


def test_interpolated_key_matrix_names_its_key(paper_config):
    paper_config["path"]["orientation"] = {
        "kind": "interpolated",
        "keys": [
            {"s": 0.0, "rpy": [3.14159, 0.0, 0.0]},
            {"fraction": 1.0, "matrix": [[1, 0, 0], [0, 2, 0], [0, 0, 1]]},
        ],
    }
    with pytest.raises(ConfigError) as info:
        tetraj.Problem.from_config(paper_config)
    assert str(info.value) == (
        "path.orientation.keys[1].matrix: expected a rotation matrix (orthonormal to 1e-9, det +1), got "
        "[[1, 0, 0], [0, 2, 0], [0, 0, 1]]"
    )


def test_message_shows_value_and_expectation(paper_config):
    paper_config["robot"]["tau_max"] = [10, "x", 45, 25, 10, 5]
    with pytest.raises(
        ConfigError,
        match=re.escape("robot.tau_max: expected 6 numbers (one per joint: robot.dh has 6 rows)"),
    ) as e:
        resolve(paper_config)
    assert "got [10, 'x', 45, 25, 10, 5]" in str(e.value)


def test_long_values_are_shortened(paper_config):
    paper_config["robot"]["tau_max"] = list(range(-100, 0))
    with pytest.raises(ConfigError) as e:
        resolve(paper_config)
    assert "..." in str(e.value) and len(str(e.value)) < 250


BAD_STRUCTURE = [
    (lambda c: c["robot"].update(masses=[1] * 6), "robot.masses: unknown key"),
    (lambda c: c.update(solver={"x": 1}), "solver: unknown key"),
    (lambda c: c["pso"].update(swarm=3), "pso.swarm: unknown key"),
    (lambda c: c["robot"]["tool"].update(offset=0), "robot.tool.offset: unknown key"),
    (
        lambda c: c["path"]["orientation"].update(quaternion=[1, 0, 0, 0]),
        "path.orientation.quaternion: unknown",
    ),
    (lambda c: c.update(pso=3), "pso: expected a table"),
    (lambda c: c["robot"].pop("dh"), "robot.dh: missing"),
    (lambda c: c["robot"].pop("tau_max"), "robot.tau_max: missing"),
    (lambda c: c["ik"].update(seed=[0.0] * 6), "ik.seed, ik.seed_deg: both given"),
    (lambda c: c["path"]["orientation"].update(matrix=np.eye(3).tolist()), "path.orientation: give either"),
    (lambda c: c["path"].update(type="segments"), "path.corners: only used with"),
    (
        lambda c: c.update(path={"type": "segments", "segments": [{"kind": "line", "start": [0, 0, 0]}]}),
        "path.segments[0].end: missing",
    ),
    (
        lambda c: c.update(path={"type": "segments", "segments": [{"kind": "spline"}]}),
        "path.segments[0].kind: expected",
    ),
    (
        lambda c: c.update(
            path={
                "type": "segments",
                "segments": [{"kind": "line", "start": [0, 0, 0], "end": [1, 0, 0], "r": 1}],
            }
        ),
        "path.segments[0].r: unknown key",
    ),
    (lambda c: c.update(path={"type": "segments"}), "path.segments: missing"),
]


@pytest.mark.parametrize(("mutate", "expected"), BAD_STRUCTURE, ids=[e for _, e in BAD_STRUCTURE])
def test_bad_structure_names_the_key(paper_config, mutate, expected):
    mutate(paper_config)
    with pytest.raises(ConfigError) as info:
        resolve(paper_config)
    assert str(info.value).startswith(expected), str(info.value)


def test_core_rejections_become_config_errors(paper_config):
    # an arc of radius 0.15 m does not fit on the 0.2 m edges: the core refuses the path
    paper_config["path"]["corner_radius"] = 0.15
    with pytest.raises(ConfigError) as info:
        tetraj.Problem.from_config(paper_config)
    assert str(info.value) == (
        "path.corner_radius: 0.15 m does not fit on the edge corners[1] -> corners[2] (length 0.2 m, the two "
        "arcs need 0.3 m; the largest radius that fits is 0.1 m)"
    )


def test_invalid_toml_names_the_file(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[robot\nname = 1\n")
    with pytest.raises(ConfigError, match="bad.toml: invalid TOML"):
        load_toml(bad)
    with pytest.raises(FileNotFoundError):
        tetraj.load(tmp_path / "missing.toml")


# ---- overrides ---------------------------------------------------------------------------------


def test_overrides_are_applied(paper_config):
    before = copy.deepcopy(paper_config)
    cfg = apply_overrides(
        paper_config,
        [
            "path.corner_radius=0.04",
            "pso.seed=3",
            "robot.tau_max=[10,65,45,25,10,5]",
            "robot.qd_max = 2",
            "pso.bounds=reflect",
            "robot.name=my robot",
            "path.closed=false",
            "robot.tool.xyz=[0, 0, 0.1]",
            "cost.w2=1e-3",
        ],
    )
    assert paper_config == before  # not modified
    r = resolve(cfg)
    assert r["path"]["corner_radius"] == 0.04
    assert r["pso"]["seed"] == 3
    assert r["robot"]["tau_max"] == [10.0, 65.0, 45.0, 25.0, 10.0, 5.0]
    assert r["robot"]["qd_max"] == [2.0] * 6
    assert r["pso"]["bounds"] == "reflect"
    assert r["robot"]["name"] == "my robot"
    assert r["path"]["closed"] is False
    assert r["robot"]["tool"]["xyz"] == [0.0, 0.0, 0.1]
    assert r["cost"]["w2"] == 1e-3


@pytest.mark.parametrize(
    ("text", "key", "value"),
    [
        ("pso.seed=3", "pso.seed", 3),
        ("path.corner_radius=0.04", "path.corner_radius", 0.04),
        ("robot.tau_max=[10, 65.5]", "robot.tau_max", [10, 65.5]),
        ("pso.bounds=reflect", "pso.bounds", "reflect"),
        ('pso.bounds="reflect"', "pso.bounds", "reflect"),
        ("path.closed=true", "path.closed", True),
        ("robot.qdd_max=inf", "robot.qdd_max", math.inf),
        ("robot.name=a=b", "robot.name", "a=b"),
        ("ik.seed_deg=[0, -90, 90, 0, 0, 0]", "ik.seed_deg", [0, -90, 90, 0, 0, 0]),
    ],
)
def test_parse_override(text, key, value):
    assert parse_override(text) == (key, value)


@pytest.mark.parametrize(
    ("override", "expected"),
    [
        ("pso.swarmsize=3", "pso.swarmsize: unknown key"),
        ("solver.x=1", "solver.x: unknown key"),
        ("robot.tool.offset=[0,0,0]", "robot.tool.offset: unknown key"),
        ("pso.seed.value=1", "pso.seed.value: unknown key"),
        ("robot.tool=1", "robot.tool: is a table"),
        ("pso.seed", "pso.seed: expected KEY=VALUE"),
        ("=3", "=3: expected KEY=VALUE"),
        ("pso.seed=", "pso.seed=: expected KEY=VALUE"),
    ],
)
def test_bad_overrides_are_rejected(paper_config, override, expected):
    with pytest.raises(ConfigError) as info:
        apply_overrides(paper_config, [override])
    assert str(info.value).startswith(expected), str(info.value)


def test_override_with_bad_value_names_the_key(paper_config):
    cfg = apply_overrides(paper_config, ["pso.swarm_size=many"])
    expected = r"^pso\.swarm_size: expected an integer, got 'many'$"
    with pytest.raises(ConfigError, match=expected):
        resolve(cfg)


def test_no_seed_resolves_to_none_the_core_chooses_the_branch(paper_config):
    paper_config["ik"].pop("seed_deg")
    ik = resolve(paper_config)["ik"]
    assert ik["seed"] is None and ik["branch"] == "auto"


def test_override_of_an_alternative_removes_the_other(paper_config):
    cfg = apply_overrides(paper_config, ["ik.seed=[0.1, 0, 0, 0, 0, 0]"])
    assert "seed_deg" not in cfg["ik"]
    assert resolve(cfg)["ik"]["seed"] == [0.1, 0, 0, 0, 0, 0]
    cfg = apply_overrides(paper_config, ["path.orientation.matrix=[[1,0,0],[0,-1,0],[0,0,-1]]"])
    assert resolve(cfg)["path"]["orientation"] == {"matrix": [[1, 0, 0], [0, -1, 0], [0, 0, -1]]}


def test_overrides_of_a_resolved_config(paper):
    cfg = apply_overrides(paper.config, ["ik.seed_deg=[-23.5, -75, 70.6, 0, 4.4, -23.5]", "pso.iterations=7"])
    r = resolve(cfg)
    assert r["pso"]["iterations"] == 7
    np.testing.assert_allclose(r["ik"]["seed"], paper.config["ik"]["seed"])


def test_load_with_overrides(paper_toml):
    problem = tetraj.load(paper_toml, overrides=["path.corner_radius=0.04", "pso.seed=3"])
    assert problem.config["path"]["corner_radius"] == 0.04
    assert problem.config["pso"]["seed"] == 3
    assert problem.source == str(paper_toml)
    r = 0.04
    assert problem.path_length == pytest.approx(1.0 - 8 * r + 2 * PI * r, rel=1e-12)


def test_pso_keyword_overrides_are_validated(paper):
    settings = paper.pso_settings(seed=5, threads=2, swarm_size=7)
    assert (settings["seed"], settings["threads"], settings["swarm_size"]) == (5, 2, 7)
    assert paper.pso_settings()["seed"] == 1
    with pytest.raises(ConfigError, match=r"^pso\.swarmsize: unknown key"):
        paper.pso_settings(swarmsize=7)
    with pytest.raises(ConfigError, match=r"^pso\.iterations: expected an integer"):
        paper.optimize(iterations="ten")
    with pytest.raises(ConfigError, match=r"^cost\.sigma: expected finite and >= 0, got -1$"):
        paper.optimize(sigma=-1.0)


# ---- package surface ---------------------------------------------------------------------------


def test_schema_sections():
    assert list(SCHEMA)[:6] == ["robot", "path", "ik", "cost", "pso", "output"]
    assert "mode" in SCHEMA and "mode.cruise_speed" in known_keys()
    assert "robot.tool.xyz" in known_keys() and "pso.constraints" in known_keys()


def test_version_is_declared_once(repo_root: Path):
    import sys

    if sys.version_info >= (3, 11):
        import tomllib
    else:
        import tomli as tomllib
    version = tomllib.loads((repo_root / "pyproject.toml").read_text())["project"]["version"]
    assert tetraj.__version__ == version == _core.__version__


def test_public_names():
    for name in (
        "load",
        "Problem",
        "Evaluation",
        "Result",
        "Trajectory",
        "ConfigError",
        "TetrajError",
        "PathError",
    ):
        assert name in tetraj.__all__ and hasattr(tetraj, name)
    assert tetraj.TetrajError is _core.Error
    assert tetraj.PathError is _core.PathError
    assert issubclass(tetraj.ConfigError, ValueError)


# ---- the core's fields in configuration terms ----------------------------------------------------


@pytest.mark.parametrize(
    "field, key",
    [
        ("RobotSpec.links[2].inertia", "robot.inertia[2]"),
        ("RobotSpec.links[0].mass", "robot.mass[0]"),
        ("RobotSpec.joints[5].qd_max", "robot.qd_max[5]"),
        ("RobotSpec.joints[3].q_min/q_max", "robot.q_min[3]"),
        ("RobotSpec.dh[1].alpha", "robot.dh[1]"),
        ("RobotSpec.gravity", "robot.gravity"),
        ("UrdfOptions.tip_link", "robot.tip_link"),
        ("TimingBox.alpha2", "pso.alpha2"),
        ("PsoOptions.swarm_size", "pso.swarm_size"),
        ("PsoOptions.sigma", "cost.sigma"),
        ("TimingBox.cruise_speed", "mode.cruise_speed"),
        ("TimingBox.total_time", "mode.total_time"),
        ("TimingBox.t_b_min", "pso.t_b_min"),
        ("PlanOptions.verify_factor", "pso.verify_factor"),
        ("PsoOptions.bounds", "pso.bounds"),
        ("IkOptions.ds", "ik.ds"),
        ("ProblemOptions.samples", "cost.samples"),
        ("ProblemOptions.cruise", "cost.cruise"),
        ("ProblemOptions.ik.max_step", "ik.max_step"),
        # no configuration key: the error keeps its own words
        ("PsoOptions.no_such_option", None),
        ("ArcSegment.angle", None),
        ("evaluate.samples", None),
        ("", None),
        (None, None),
    ],
)
def test_core_fields_map_to_config_keys(field, key):
    assert config_key(field) == key


def test_every_mapped_core_field_names_a_schema_key():
    from tetraj.config.core_fields import _CORE_FIELDS

    keys = set(known_keys())
    for field, key in _CORE_FIELDS.items():
        # (a key inside a list of tables, path.orientation.keys[].matrix: its list is the schema key,
        # and the table key one that list's field accepts)
        head, _, sub = key.partition("[]")
        assert head in keys, (field, key)
        assert sub in ("", ".matrix", ".s"), (field, key)


def test_a_core_error_about_a_field_becomes_a_config_error_naming_the_key():
    cfg = minimal_config()
    cfg["robot"]["inertia"] = [[2.0, 0.1, 0.1]] + [0.0] * 5  # principal moments: 2 > 0.1 + 0.1
    with pytest.raises(ConfigError, match=r"^robot\.inertia\[0\]: expected a physical inertia, got "):
        build_robot(resolve(cfg)["robot"])
    error = _core.InputError("TimingBox.alpha2: expected 0 < alpha1 < alpha2 < 1, got 1")
    assert config_error(error) is None  # raised from Python: no field
    error.field, error.detail = "TimingBox.alpha2", "expected 0 < alpha1 < alpha2 < 1, got 1"
    assert str(config_error(error)) == "pso.alpha2: expected 0 < alpha1 < alpha2 < 1, got 1"
