"""A C++ tetraj::InputError reaches Python with its field: ``.field`` is the C++ field path, ``.detail``
the message without it, and ``str(e)`` the C++ what() unchanged (docs/errors.md quotes it)."""

import math
from pathlib import Path

import numpy as np
import pytest
import tetraj
from tetraj import _core

PAPER = Path(__file__).resolve().parents[2] / "examples" / "paper.toml"


def _raised(fn):
    with pytest.raises(_core.InputError) as info:
        fn()
    return info.value


def test_path_field_detail_and_message():
    p = np.array([0.3, 0.0, 0.0])
    e = _raised(lambda: _core.LineSegment(p, p))
    assert e.field == "LineSegment.end"
    assert e.detail == "start and end coincide at [0.3, 0, 0] (expected a length > 1e-12 m)"
    assert str(e) == "LineSegment.end: start and end coincide at [0.3, 0, 0] (expected a length > 1e-12 m)"
    assert isinstance(e, ValueError) and isinstance(e, _core.Error)


def test_arc_angle_field():
    e = _raised(lambda: _core.ArcSegment(np.zeros(3), np.array([0.1, 0, 0]), np.array([0, 0, 1.0]), 7.0))
    assert e.field == "ArcSegment.angle"
    assert e.detail == "expected in (0, 2 pi] rad, got 7"
    assert str(e) == "ArcSegment.angle: expected in (0, 2 pi] rad, got 7"


def test_robot_spec_field():
    spec = _core.RobotSpec()
    spec.dh = [_core.DhRow(alpha=0.0, a=0.0, d=0.0, theta_offset=0.0)]
    spec.links = [_core.LinkInertia()]
    spec.joints = [_core.JointLimits(qd_max=0.0)]
    e = _raised(lambda: _core.RobotModel(spec))
    assert e.field == "RobotSpec.joints[0].qd_max"
    assert e.detail == "expected > 0 [rad/s], got 0"
    assert str(e) == "RobotSpec.joints[0].qd_max: expected > 0 [rad/s], got 0"


def test_plain_invalid_argument_has_no_field():
    # a check that concerns no single field still maps to InputError, with field None
    e = _core.InputError("raised from Python")
    assert e.field is None and e.detail is None


def test_struct_keywords_and_positional_fields():
    box = _core.TimingBox(alpha2=0.7, cruise_speed=0.1)
    assert (box.alpha2, box.cruise_speed, box.total_time) == (0.7, 0.1, None)
    for free in (0.0, math.nan, None):  # the configuration's 0 (and NaN) is the unset mode
        assert _core.TimingBox(cruise_speed=free).cruise_speed is None
    o = _core.PsoOptions(bounds=_core.BoundHandling("reflect"))
    assert (o.bounds, str(o.bounds), o.sigma) == (_core.BoundHandling.reflect, "reflect", None)
    assert _core.PsoOptions().swarm_size == 50  # the C++ header's default
    plan = _core.PlanOptions(swarm=o, box=box, verify_factor=3)
    assert (plan.swarm.bounds, plan.box.alpha2, plan.verify_factor, plan.limit_margin) == (
        o.bounds,
        0.7,
        3,
        1e-5,
    )
    assert _core.DhRow(0.1, 0.2, 0.3, 0.4).theta_offset == 0.4
    e = _raised(lambda: _core.TimingBox(alpha3=0.5))
    assert e.field == "TimingBox.alpha3" and "alpha2" in e.detail
    e = _raised(lambda: _core.BoundHandling("clip"))
    assert e.field == "PsoOptions.bounds"
    assert str(e) == "PsoOptions.bounds: expected one of clamp, reflect, fraction, got 'clip'"
    assert _core.BoundHandling.names == ("clamp", "reflect", "fraction")
    assert _core.ConstraintHandling.names == ("paper", "feasibility_first")
    assert _core.CruiseMode.names == ("closed_form", "sampled")
    assert _core.Mode.names == ("direct", "structured")
    e = _raised(lambda: _core.TimingBox(cruise_speed="fast"))
    assert str(e) == "TimingBox.cruise_speed: expected a real number, got 'fast'"
    e = _raised(lambda: _core.DhRow(0.0, alpha=1.0))
    assert e.field == "DhRow.alpha"


def test_array_argument_field():
    e = _raised(lambda: _core.LineSegment(np.array([0.0, 0.0]), np.array([1.0, 0.0, 0.0])))
    assert e.field == "LineSegment.start"
    assert str(e) == "LineSegment.start: expected an array of shape (3,), got shape (2,)"
    e = _raised(lambda: _core.Pose(np.ones((2, 2))))
    assert e.field == "Pose.R"


def test_joint_path_table_is_built_once():
    jp = tetraj.load(PAPER).core.joint_path
    assert jp.table is jp.table
    assert jp.q.base is not None  # a view of the cached table, not a fresh copy
    assert jp.diagnostics.min_sigma == jp.diagnostics["min_sigma"]
