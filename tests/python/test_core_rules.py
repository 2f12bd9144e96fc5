"""The core functions the Python layer uses instead of its own copies (issue #10, section 1).

rpy_angles inverts rpy, Pose * Pose is the homogeneous matrix product, SegmentJoint.ok is the test
Path applies to a joint, and PsoOptions.validate() refuses what the swarm would refuse.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from tetraj import _core


def test_rpy_angles_inverts_rpy():
    rng = np.random.default_rng(3)
    for _ in range(50):
        r, y = rng.uniform(-3.1, 3.1, 2)
        p = rng.uniform(-1.5, 1.5)
        np.testing.assert_allclose(_core.rpy_angles(_core.rpy(r, p, y)), [r, p, y], atol=1e-12)
    # A tilted tool: 30 deg of pitch only (the closed form).
    pitch = math.radians(30)
    np.testing.assert_allclose(_core.rpy_angles(_core.rot_y(pitch)), [0, pitch, 0], atol=1e-15)


def test_pose_product_is_the_matrix_product():
    a = _core.Pose(R=_core.rpy(0.3, -0.7, 1.9), p=np.array([0.1, -0.2, 0.35]))
    b = _core.Pose(R=_core.rpy(-1.2, 0.4, -0.5), p=np.array([-0.05, 0.6, 0.02]))
    np.testing.assert_allclose((a * b).matrix(), a.matrix() @ b.matrix(), atol=1e-15)


def test_segment_joint_ok_is_paths_test():
    seam = [
        _core.LineSegment(np.zeros(3), np.array([0.1, 0.0, 0.0])),
        _core.LineSegment(np.array([0.1, 0.0, 0.0]), np.array([0.2, 0.0, 0.0])),  # straight on
        _core.LineSegment(np.array([0.2, 0.0, 0.0]), np.array([0.2, 0.1, 0.0])),  # a 90 deg turn
        _core.LineSegment(np.array([0.2, 0.1 + 1e-6, 0.0]), np.array([0.2, 0.2, 0.0])),  # a 1 um gap
    ]
    joints = _core.tangent_continuity(seam)
    assert [j.ok for j in joints] == [True, False, False]
    for j in joints:
        assert j.ok == (j.gap <= _core.PATH_MAX_GAP and j.angle <= _core.PATH_MAX_TURN)


def test_pso_options_validate():
    assert _core.PsoOptions().validate() is None
    assert _core.TimingBox().validate() is None and _core.PlanOptions().validate() is None
    with pytest.raises(_core.InputError) as info:
        _core.TimingBox(alpha1=0.9, alpha2=0.8).validate()
    assert info.value.field == "TimingBox.alpha2"
    assert info.value.detail == "expected alpha1 = 0.9 < alpha2 < 1, got 0.8"
    with pytest.raises(_core.InputError, match=r"^PsoOptions\.c1: expected finite and >= 0, got -1$"):
        _core.PsoOptions(c1=-1.0).validate()
    with pytest.raises(
        _core.InputError, match=r"^PlanOptions\.verify_factor: expected an integer 1 \.\.\. 100, got 0$"
    ):
        _core.PlanOptions(verify_factor=0).validate()
    with pytest.raises(_core.InputError, match=r"^TimingBox\.t_max: "):
        _core.PlanOptions(box=_core.TimingBox(t_max=0.0)).validate()
