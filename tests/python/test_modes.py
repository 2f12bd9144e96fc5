"""The planning modes ([mode]: required cruise speed, fixed total time) and the uniform-speed share."""

from __future__ import annotations

import json

import numpy as np
import pytest
import tetraj
from tetraj.config import ConfigError, apply_overrides, resolve

SMALL = dict(swarm_size=12, iterations=12)


def in_box(res: tetraj.Result, pso: dict) -> bool:
    t_f, t_u, t_a = res.x
    return bool(
        pso["t_min"] <= t_f <= pso["t_max"]
        and pso["alpha1"] * t_f <= t_u <= pso["alpha2"] * t_f
        and 0 <= t_a <= (1 - pso["t_a_margin"]) * (t_f - t_u) / 2
    )


def test_mode_defaults_are_free_and_documented(paper_config):
    cfg = resolve(paper_config)
    assert cfg["mode"] == {"cruise_speed": 0.0, "total_time": 0.0, "uniform": "shares"}
    assert resolve(cfg) == cfg


@pytest.mark.parametrize(
    "mode, match",
    [
        ({"total_time": "ten"}, r"^mode\.total_time: expected"),
        ({"speed": 0.08}, r"mode\.speed"),
    ],
)
def test_bad_mode_values_name_the_key(paper_config, mode, match):
    paper_config["mode"] = mode
    with pytest.raises(ConfigError, match=match):
        resolve(paper_config)


@pytest.mark.parametrize(
    "mode, message",
    [
        (
            {"cruise_speed": -0.1},
            "mode.cruise_speed: expected 0 or NaN (free) or a finite speed > 0 [m/s], got -0.1",
        ),
        (
            {"cruise_speed": 0.08, "total_time": 12.0},
            "mode.total_time: expected at most one of cruise_speed and total_time (0 = free), "
            "got 12 with cruise_speed = 0.08",
        ),
        (
            {"total_time": 25.0},
            "mode.total_time: expected 0 or NaN (free) or a time in the box, 0.001 <= total_time <= "
            "t_max = 20 [s] (pso.t_min, pso.t_max), got 25",
        ),
    ],
)
def test_mode_values_are_checked_by_the_core_when_the_problem_is_built(paper_config, mode, message):
    paper_config["mode"] = mode
    with pytest.raises(ConfigError) as info:
        tetraj.Problem.from_config(paper_config)
    assert str(info.value) == message


def test_an_override_of_one_mode_frees_the_other(paper_config):
    paper_config["mode"] = {"cruise_speed": 0.08}
    cfg = resolve(apply_overrides(paper_config, ["mode.total_time=12.0"]))
    assert cfg["mode"] == {"cruise_speed": 0.0, "total_time": 12.0, "uniform": "shares"}


def test_required_cruise_speed_is_met_exactly(paper):
    v = 0.08  # slower than the free optimum (0.1002 m/s)
    res = paper.optimize(seed=3, threads=2, cruise_speed=v, **SMALL)
    assert res.cruise_speed == v and res.total_time == 0.0
    assert abs(res.best.sd_max - v) < 1e-9
    assert abs(res.verification.sd_max - v) < 1e-9
    # Closed form from eq. (7) and s_e: sd_max = 2 s_e / (t_f + t_u).
    assert abs(2 * paper.path_length / (res.t_f + res.t_u) - v) < 1e-12
    assert res.feasible
    assert in_box(res, paper.pso_settings())
    # Deterministic whatever the thread count.
    other = paper.optimize(seed=3, threads=1, cruise_speed=v, **SMALL)
    assert np.array_equal(other.x, res.x) and np.array_equal(other.history, res.history)


def test_fixed_total_time_is_exact(paper):
    res = paper.optimize(seed=2, threads=2, total_time=12.0, **SMALL)
    assert res.t_f == 12.0 and res.best.t_f == 12.0
    assert res.feasible and in_box(res, paper.pso_settings())
    assert np.all(res.history_x[:, 0] == 12.0)
    other = paper.optimize(seed=2, threads=1, total_time=12.0, **SMALL)
    assert np.array_equal(other.x, res.x)


def test_mode_from_the_configuration(paper_toml):
    p = tetraj.load(paper_toml, ["mode.total_time=11.5"])
    res = p.optimize(seed=1, threads=2, **SMALL)
    assert res.t_f == 11.5 and res.total_time == 11.5
    # A keyword replaces the configured mode.
    res = p.optimize(seed=1, threads=2, cruise_speed=0.09, **SMALL)
    assert res.total_time == 0.0 and abs(res.best.sd_max - 0.09) < 1e-9


def test_mode_values_the_box_cannot_hold_give_clear_errors(paper):
    lo, hi = paper.cruise_speed_range()
    # By hand: t_f + t_u <= t_max (1 + alpha2) = 36 s, so v >= 2 s_e / 36.
    assert lo == pytest.approx(2 * paper.path_length / 36.0, rel=1e-12)
    speed = r"^mode\.cruise_speed: expected .*0\.0526.*t_max = 20 s.*, got 0\.03$"
    with pytest.raises(ConfigError, match=speed):
        paper.optimize(cruise_speed=0.03)
    # (checked by the core, PsoOptions.total_time; the message names the [mode] key)
    time = r"^mode\.total_time: expected .*total_time <= t_max = 20 \[s\] \(pso\.t_min, pso\.t_max\), got 25$"
    with pytest.raises(ConfigError, match=time):
        paper.optimize(total_time=25.0)
    with pytest.raises(
        ConfigError, match=r"^mode\.total_time: expected at most one of cruise_speed and total_time"
    ):
        paper.optimize(cruise_speed=0.08, total_time=12.0)
    # A raised t_max makes 0.03 m/s reachable.
    assert paper.cruise_speed_range(t_max=40.0)[0] < 0.03


def test_uniform_share_is_reported(paper, paper_x):
    ev = paper.evaluate(*paper_x)
    t_f, t_u, _ = paper_x
    # sd_max t_u / s_e with sd_max = 2 s_e / (t_f + t_u): 2 t_u / (t_f + t_u).
    assert ev.uniform_share == pytest.approx(2 * t_u / (t_f + t_u), rel=1e-12)
    assert ev.to_dict()["uniform_share"] == ev.uniform_share
    res = paper.optimize(seed=1, threads=2, **SMALL)
    assert res.uniform_share == pytest.approx(2 * res.t_u / (res.t_f + res.t_u), rel=1e-12)
    doc = res.to_dict(history=False)
    assert doc["uniform_share"] == res.uniform_share
    assert doc["mode"] == {"cruise_speed": 0.0, "total_time": 0.0}


def test_cli_plan_prints_the_mode_and_the_share(run_cli, tmp_path):
    out = tmp_path / "r.json"
    run = run_cli(
        "plan",
        "examples/paper.toml",
        "--json",
        out,
        "--set",
        "mode.cruise_speed=0.08",
        "pso.swarm_size=10",
        "pso.iterations=8",
    )
    assert run.returncode == 0, run.stderr
    assert "Mode: required cruise speed 0.08 m/s" in run.stdout
    assert "uniform speed over" in run.stdout
    doc = json.loads(out.read_text())
    assert abs(doc["mean"]["sd_max"] - 0.08) < 1e-9
    assert 0 < doc["mean"]["uniform_share"] < 1
    run = run_cli("plan", "examples/paper.toml", "--set", "mode.cruise_speed=0.01")
    assert run.returncode == 2
    assert run.stderr.strip().startswith("tetraj: error: mode.cruise_speed: expected a speed the box allows")
    assert run.stderr.strip().endswith(", got 0.01")
