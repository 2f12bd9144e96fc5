"""Orientation keys placed by ``fraction`` of the path length: a key at fraction 0.5 sits at s = L/2,
checked through the path's pose there and through the tool orientation that the IK reaches (the
numpy D-H product of the joint path's q), against a numpy rotation."""

from __future__ import annotations

import math

import numpy as np
import oracles as O
import pytest
import tetraj
from tetraj.config import load_toml

MID_PITCH = 0.3  # [rad]: the tool tilts by this at mid-path and back


@pytest.fixture(scope="module")
def keyed(paper_toml):
    cfg = load_toml(paper_toml)
    cfg["path"]["orientation"] = {
        "kind": "interpolated",
        "keys": [
            {"fraction": 0.0, "rpy": [math.pi, 0.0, 0.0]},
            {"fraction": 0.5, "rpy": [math.pi, MID_PITCH, 0.0]},
            {"fraction": 0.75, "rpy": [math.pi, 0.0, 0.1]},
            {"fraction": 1.0, "rpy": [math.pi, 0.0, 0.0]},
        ],
    }
    return tetraj.Problem(cfg)


def test_fraction_keys_sit_at_their_share_of_the_length(keyed):
    L = O.paper_path_oracle().length
    assert keyed.path_length == pytest.approx(L, abs=1e-12)
    np.testing.assert_allclose(
        list(keyed.path.orientation.key_s), [0.0, L / 2, 0.75 * L, L], rtol=0, atol=1e-12
    )


def test_tool_orientation_at_mid_path_is_the_key(keyed):
    L = O.paper_path_oracle().length
    R_mid = O.rot_z(0.0) @ O.rot_y(MID_PITCH) @ O.rot_x(math.pi)
    bounds = np.asarray(keyed.path.boundaries)
    k = int(np.searchsorted(bounds, L / 2, side="right") - 1)
    pose = keyed.path.eval_on(k, L / 2)
    assert O.rotation_angle(np.asarray(pose.R), R_mid) < 1e-12
    np.testing.assert_allclose(pose.p, O.paper_path_oracle().eval_on(k, L / 2)[0], rtol=0, atol=1e-12)
    # the IK grid node nearest L/2: the tool is at rest in rotation at a key (lambda' = 0), so within
    # half a node spacing (0.5 mm of 0.47 m) it is still the key's rotation to ~1e-8
    jp = keyed.joint_path
    s, q = np.asarray(jp.s), np.asarray(jp.q)
    i = int(np.argmin(np.abs(s - L / 2)))
    assert abs(s[i] - L / 2) <= 0.6e-3
    T = O.dh_fk(O.paper_robot_data(), q[i])
    assert O.rotation_angle(T[:3, :3], R_mid) < 1e-7
    # and away from the keys it has turned: the keys are where they should be, not anywhere
    j = int(np.argmin(np.abs(s - L / 4)))
    between = O.rotation_angle(O.dh_fk(O.paper_robot_data(), q[j])[:3, :3], R_mid)
    assert between > 0.1
