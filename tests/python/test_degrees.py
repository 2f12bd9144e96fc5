"""``_deg`` twins (docs/configuration.md, Conventions): every angle-valued key K also as K_deg in degrees.

The expectations are the radian values written out (pi / 180 by hand), not the configuration layer's
own conversion.
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest
from tetraj.config import ConfigError, apply_overrides, known_keys, resolve
from tetraj.config.degrees import ANGLE_KEYS

PI = 3.141592653589793
D = PI / 180.0  # one degree [rad]

#: For each twin: (the section path, the value in degrees, the expected value of K in radians).
CASES = {
    "robot.qd_max_deg": (("robot",), 90.0, [PI / 2] * 6),
    "robot.qdd_max_deg": (
        ("robot",),
        [180.0, 90, 45, 30, 60, 360],
        [PI, PI / 2, PI / 4, PI / 6, PI / 3, 2 * PI],
    ),
    "robot.jerk_max_deg": (("robot",), [1800.0] * 6, [10 * PI] * 6),
    "robot.q_min_deg": (
        ("robot",),
        [-170.0, -190, -120, -185, -120, -350],
        [-170 * D, -190 * D, -120 * D, -185 * D, -120 * D, -350 * D],
    ),
    "robot.q_max_deg": (
        ("robot",),
        [170.0, 45, 156, 185, 120, math.inf],
        [170 * D, 45 * D, 156 * D, 185 * D, 120 * D, math.inf],
    ),
    "robot.tool.rpy_deg": (("robot", "tool"), [180.0, 0, 90], [PI, 0.0, PI / 2]),
    "path.orientation.rpy_deg": (("path", "orientation"), [180.0, 0, 0], [PI, 0.0, 0.0]),
    "ik.seed_deg": (
        ("ik",),
        [-23.5, -75, 70.6, 0, 4.4, -23.5],
        [-23.5 * D, -75 * D, 70.6 * D, 0.0, 4.4 * D, -23.5 * D],
    ),
    "ik.rest_posture_deg": (("ik",), [0.0, -90, 90, 0, 45, 0], [0.0, -PI / 2, PI / 2, 0.0, PI / 4, 0.0]),
    "ik.max_step_deg": (("ik",), 30.0, PI / 6),
}


def _at(cfg: dict, path: tuple[str, ...]) -> dict:
    for part in path:
        cfg = cfg.setdefault(part, {})
    return cfg


def test_every_angle_key_has_a_case_here():
    twins = {".".join((*k[:-1], k[-1] + "_deg")) for k in ANGLE_KEYS}
    assert twins == set(CASES) | {"robot.dh_deg"}
    assert twins <= set(known_keys())


@pytest.mark.parametrize("twin", sorted(CASES))
def test_twin_resolves_to_radians(paper_config, twin):
    section, degrees, radians = CASES[twin]
    cfg = copy.deepcopy(paper_config)
    name = twin.rsplit(".", 1)[1]
    base = name[: -len("_deg")]
    table = _at(cfg, section)
    table.pop(base, None)
    if twin == "ik.seed_deg":
        table.pop("seed_deg", None)
    table[name] = degrees
    out = resolve(cfg)
    got = _at(out, section)
    assert name not in got
    assert got[base] == pytest.approx(radians, rel=1e-15, abs=1e-15)
    assert resolve(out) == out  # a resolved configuration holds K only


def test_dh_deg_converts_alpha_and_theta_only(paper_config):
    cfg = copy.deepcopy(paper_config)
    dh = cfg["robot"].pop("dh")
    cfg["robot"]["dh_deg"] = [
        [0.0, 0.0, 0.0, 0.0],
        [-90, 0.051, 0, 0],
        [0, 0.295, 0, 90],
        [-90, 0.0973, 0.3435, 0],
        [90, 0, 0, 0],
        [-90, 0, 0, -180],
    ]
    got = resolve(cfg)["robot"]["dh"]
    want = [list(r) for r in dh]
    want[2][3], want[5][3] = PI / 2, -PI
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-15)  # a, d: metres, unchanged


@pytest.mark.parametrize("twin", [*sorted(CASES), "robot.dh_deg"])
def test_both_twins_is_an_error_naming_both(paper_config, twin):
    cfg = copy.deepcopy(paper_config)
    path, name = twin.rsplit(".", 1)
    base = name[: -len("_deg")]
    table = _at(cfg, tuple(path.split(".")))
    value = CASES[twin][1] if twin in CASES else table["dh"]
    table[name] = value
    table[base] = table.get(base, value) if twin != "ik.seed_deg" else [0.0] * 6
    with pytest.raises(ConfigError) as info:
        resolve(cfg)
    assert str(info.value).startswith(f"{path}.{base}, {twin}: both given; keep one")


def test_twin_of_wrong_shape_names_the_twin(paper_config):
    cfg = copy.deepcopy(paper_config)
    cfg["robot"]["q_min_deg"] = [-170.0, -190.0]
    with pytest.raises(ConfigError) as info:
        resolve(cfg)
    assert str(info.value).startswith("robot.q_min_deg: expected ")


def test_override_of_a_twin_removes_the_other(paper_config):
    cfg = copy.deepcopy(paper_config)
    cfg["robot"]["qd_max"] = 1.0
    out = apply_overrides(cfg, ["robot.qd_max_deg=[100, 100, 100, 100, 100, 100]"])
    assert "qd_max" not in out["robot"]
    assert resolve(out)["robot"]["qd_max"] == pytest.approx([100 * D] * 6, rel=1e-15)
    back = apply_overrides(out, ["robot.qd_max=2.0"])
    assert "qd_max_deg" not in back["robot"] and resolve(back)["robot"]["qd_max"] == [2.0] * 6


def _arc_path(paper_config, **angle) -> dict:
    cfg = copy.deepcopy(paper_config)
    arc = {
        "kind": "arc",
        "centre": [0.35, 0.0, -0.05],
        "start": [0.45, 0.0, -0.05],
        "normal": [0, 0, 1],
        **angle,
    }
    cfg["path"] = {"type": "segments", "segments": [arc], "orientation": cfg["path"]["orientation"]}
    return cfg


def test_arc_angle_deg(paper_config):
    seg = resolve(_arc_path(paper_config, angle_deg=90.0))["path"]["segments"][0]
    assert seg["angle"] == pytest.approx(PI / 2, rel=1e-15) and "angle_deg" not in seg
    with pytest.raises(ConfigError) as info:
        resolve(_arc_path(paper_config, angle=1.0, angle_deg=90.0))
    assert str(info.value).startswith("path.segments[0].angle, path.segments[0].angle_deg: both given")


def test_orientation_key_rpy_deg(paper_config):
    cfg = copy.deepcopy(paper_config)
    keys = [{"s": 0.0, "rpy_deg": [180.0, 0.0, 0.0]}, {"fraction": 1.0, "rpy": [PI, 0.0, PI / 2]}]
    cfg["path"]["orientation"] = {"kind": "interpolated", "keys": keys}
    got = resolve(cfg)["path"]["orientation"]["keys"]
    assert got[0] == {"s": 0.0, "rpy": pytest.approx([PI, 0.0, 0.0], rel=1e-15)}
    keys[0]["rpy"] = [PI, 0, 0]
    with pytest.raises(ConfigError) as info:
        resolve(cfg)
    assert str(info.value).startswith(
        "path.orientation.keys[0].rpy, path.orientation.keys[0].rpy_deg: both given"
    )
