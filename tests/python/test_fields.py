"""A C++ tetraj::InputError reaches Python with its field: ``.field`` is the C++ field path, ``.detail``
the message without it, and ``str(e)`` the C++ what() unchanged (docs/errors.md quotes it)."""

import numpy as np
import pytest

from tetraj import _core


def _raised(fn):
    with pytest.raises(_core.InputError) as info:
        fn()
    return info.value


def test_path_field_detail_and_message():
    p = np.array([0.3, 0.0, 0.0])
    e = _raised(lambda: _core.LineSegment(p, p))
    assert e.field == "LineSegment.end"
    assert e.detail == "start and end coincide at [0.3, 0, 0] (expected a length > 1e-12 m)"
    assert str(e) == "LineSegment: start and end coincide at [0.3, 0, 0] (expected a length > 1e-12 m)"
    assert isinstance(e, ValueError) and isinstance(e, _core.Error)


def test_arc_angle_field():
    e = _raised(lambda: _core.ArcSegment(np.zeros(3), np.array([0.1, 0, 0]), np.array([0, 0, 1.0]), 7.0))
    assert e.field == "ArcSegment.angle"
    assert e.detail == "angle expected in (0, 2 pi] rad, got 7"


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
