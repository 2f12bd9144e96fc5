"""Property-based tests (hypothesis): the profile for random valid x, and configuration loading for
random valid and random corrupted configurations.

The hypothesis profile is fixed (derandomize=True, no example database), so CI runs the same
examples every time; the example counts keep the file at a few seconds.
"""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import oracles as O
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from oracles import core
from tetraj.config import (
    SCHEMA,
    ConfigError,
    build_path,
    build_pso_options,
    build_robot,
    known_keys,
    load_toml,
    resolve,
)

settings.register_profile(
    "tetraj",
    derandomize=True,
    database=None,
    deadline=None,
    max_examples=60,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile("tetraj")

PAPER = Path(__file__).resolve().parents[2] / "examples" / "paper.toml"
BASE = load_toml(PAPER)


# ---- the profile --------------------------------------------------------------------------------


@st.composite
def valid_x(draw):
    """x = [t_f, t_u, t_a] with t_b > 0, and a path length s_e, over several orders of magnitude."""
    t_f = draw(st.floats(1e-2, 100.0))
    u = draw(st.floats(0.0, 0.98))  # t_u / t_f
    v = draw(st.floats(0.0, 0.98))  # t_a / ((t_f - t_u)/2)
    t_u = u * t_f
    t_a = v * (t_f - t_u) / 2
    s_e = draw(st.floats(1e-3, 10.0))
    return t_f, t_u, t_a, s_e


@given(valid_x())
def test_profile_reaches_s_e_with_nonnegative_speed(x):
    t_f, t_u, t_a, s_e = x
    p = core.Profile(t_f, t_u, t_a, s_e)
    end = p.at(t_f)
    assert end.s == pytest.approx(s_e, rel=1e-10)
    assert abs(end.sd) <= 1e-10 * s_e / t_f and abs(end.sdd) <= 1e-9 * p.sdd_max
    assert p.at(0.0).s == 0.0 and p.at(0.0).sd == 0.0
    t = np.linspace(0.0, t_f, 301)
    states = p.evaluate(t)
    scale = s_e / t_f
    assert np.all(states[:, 1] >= -1e-12 * scale)  # sd >= 0
    assert np.all(np.diff(states[:, 0]) >= -1e-12 * s_e)  # s non-decreasing
    # Closed form of eq. (8): the cruise speed is s_e / (t_a + 2 t_b + t_u).
    assert p.sd_max == pytest.approx(s_e / (t_a + 2 * p.t_b + t_u), rel=1e-12)


@given(valid_x(), st.floats(0.0, 1.0))
def test_profile_state_matches_the_closed_form_of_eq6(x, frac):
    t_f, t_u, t_a, s_e = x
    p = core.Profile(t_f, t_u, t_a, s_e)
    orc = O.ProfileOracle(t_f, t_u, t_a, s_e)
    t = frac * t_f
    got = p.at(t)
    s, sd, sdd, sddd = orc.state(t, got.phase)
    assert got.s == pytest.approx(s, rel=1e-9, abs=1e-12 * s_e)
    assert got.sd == pytest.approx(sd, rel=1e-9, abs=1e-12 * s_e / t_f)
    assert got.sdd == pytest.approx(sdd, rel=1e-9, abs=1e-9 * orc.A)
    assert got.sddd == pytest.approx(sddd, rel=1e-8, abs=1e-8 * orc.A / orc.t_b)


@given(valid_x())
def test_sdd_and_jerk_are_continuous_at_every_switching_time(x):
    t_f, t_u, t_a, s_e = x
    p = core.Profile(t_f, t_u, t_a, s_e)
    T = p.switching_times
    A = p.sdd_max
    jerk_scale = A * math.pi / (2 * p.t_b)  # the largest jerk of eq. (6)
    for k in range(1, 7):
        left, right = p.at_phase(k - 1, T[k]), p.at_phase(k, T[k])
        assert abs(left.s - right.s) <= 1e-9 * s_e
        assert abs(left.sd - right.sd) <= 1e-9 * s_e / t_f + 1e-9 * p.sd_max
        assert abs(left.sdd - right.sdd) <= 1e-9 * A
        assert abs(left.sddd - right.sddd) <= 1e-7 * jerk_scale


@given(valid_x())
def test_speed_and_acceleration_by_finite_differences(x):
    t_f, t_u, t_a, s_e = x
    p = core.Profile(t_f, t_u, t_a, s_e)
    # Central differences inside one phase (away from the switching times by 2h).
    h = 1e-4 * p.t_b
    T = p.switching_times
    for k in range(7):
        if T[k + 1] - T[k] < 10 * h:
            continue
        t = 0.5 * (T[k] + T[k + 1])
        a, b, c = p.at_phase(k, t - h), p.at_phase(k, t), p.at_phase(k, t + h)
        assert (c.s - a.s) / (2 * h) == pytest.approx(b.sd, rel=1e-6, abs=1e-6 * p.sd_max)
        assert (c.sd - a.sd) / (2 * h) == pytest.approx(b.sdd, rel=1e-5, abs=1e-5 * p.sdd_max)


@given(
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(allow_nan=True, allow_infinity=True),
)
def test_any_x_gives_a_profile_or_a_value_error_with_the_reason(t_f, t_u, t_a):
    reason = core.Profile.check(t_f, t_u, t_a, 1.0)
    if reason:
        with pytest.raises(ValueError, match=r"^Profile\.(t_f|t_u|t_a|x): "):
            core.Profile(t_f, t_u, t_a, 1.0)
    else:
        p = core.Profile(t_f, t_u, t_a, 1.0)
        assert math.isfinite(p.sdd_max) and p.t_b > 0


# ---- configuration loading ----------------------------------------------------------------------


def _set(cfg: dict, dotted: str, value) -> None:
    node = cfg
    parts = dotted.split(".")
    for part in parts[:-1]:
        node = node.setdefault(part, {})
    node[parts[-1]] = value


positive = st.floats(1e-3, 1e3)


@st.composite
def valid_config(draw):
    """examples/paper.toml with random valid values; returns (config, what was set)."""
    cfg = copy.deepcopy(BASE)
    chosen = {
        "robot.mass": draw(st.lists(st.floats(0.0, 20.0), min_size=6, max_size=6)),
        "robot.tau_max": draw(st.lists(positive | st.just(math.inf), min_size=6, max_size=6)),
        "robot.qd_max": draw(positive),
        "robot.viscous": draw(st.lists(st.floats(0.0, 5.0), min_size=6, max_size=6)),
        "path.corner_radius": draw(st.floats(1e-3, 0.09)),
        "cost.w2": draw(st.floats(0.0, 1.0)),
        "cost.samples": draw(st.integers(16, 5000)),
        "pso.swarm_size": draw(st.integers(1, 500)),
        "pso.iterations": draw(st.integers(0, 500)),
        "pso.threads": draw(st.integers(0, 8)),
        "pso.bounds": draw(st.sampled_from(["clamp", "reflect", "fraction"])),
    }
    a1 = draw(st.floats(0.01, 0.9))
    chosen["pso.alpha1"] = a1
    chosen["pso.alpha2"] = draw(st.floats(a1 + 0.01, 0.99))
    for key, value in chosen.items():
        _set(cfg, key, value)
    return cfg, chosen


def _get(resolved: dict, dotted: str):
    node = resolved
    for part in dotted.split("."):
        node = node[part]
    return node


@settings(max_examples=40)
@given(valid_config())
def test_random_valid_configs_load_with_the_values_given(case):
    cfg, chosen = case
    r = resolve(cfg)
    for key, value in chosen.items():
        got = _get(r, key)
        expected = [float(value)] * 6 if key == "robot.qd_max" else value
        assert got == expected, key
    build_robot(r["robot"])
    build_path(r["path"])
    options = build_pso_options(r["pso"])
    assert options.swarm.swarm_size == chosen["pso.swarm_size"] and options.box.alpha2 == chosen["pso.alpha2"]


#: Values of every kind, most of them wrong for most keys.
junk = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(10**12), 10**12),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=8),
    st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=7),
    st.lists(st.lists(st.integers(-3, 3), max_size=4), max_size=7),
    st.dictionaries(st.text(max_size=4), st.integers(), max_size=2),
)
LEAVES = known_keys()


@settings(max_examples=150)
@given(st.sampled_from(LEAVES), junk)
@example("pso.seed", float(2**64))  # found by hypothesis: an integer beyond what the core's field holds
@example("pso.iterations", 10**12)
def test_random_corruptions_give_a_config_error_naming_the_key(key, value):
    cfg = copy.deepcopy(BASE)
    _set(cfg, key, value)
    try:
        r = resolve(cfg)
        build_robot(r["robot"])
        build_path(r["path"])
        build_pso_options(r["pso"])
    except ConfigError as e:
        message = str(e)
        section = key.split(".")[0]
        # The message starts with the key, one of its alternatives, or (for a core check) its section.
        assert message.startswith(section), (key, value, message)
        assert "\n" not in message
    # Any other exception type fails the test.


@settings(max_examples=60)
@given(st.text(min_size=1, max_size=8), st.sampled_from([""] + [f"{s}." for s in SCHEMA]))
def test_random_unknown_keys_are_refused_by_name(name, prefix):
    cfg = copy.deepcopy(BASE)
    dotted = prefix + name
    section = prefix[:-1]
    if section and name in SCHEMA[section] or not section and name in SCHEMA:
        return
    if section:
        cfg.setdefault(section, {})[name] = 1
    else:
        cfg[name] = {}
    with pytest.raises(ConfigError) as info:
        resolve(cfg)
    assert str(info.value).startswith(f"{dotted}: unknown key")


TEXT = PAPER.read_text()


EDITS = ["", "[", "]", "=", '"', "x", "-", "\n", "0", ",", "#"]


@settings(max_examples=80)
@given(st.integers(0, len(TEXT) - 1), st.sampled_from(EDITS))
def test_random_edits_of_the_toml_text_load_or_give_a_config_error(tmp_path_factory, pos, insert):
    text = TEXT[:pos] + insert + TEXT[pos + 1 :]
    path = tmp_path_factory.mktemp("cfg") / "edited.toml"
    path.write_text(text)
    try:
        cfg = load_toml(path)
        r = resolve(cfg)
        build_robot(r["robot"])
        build_path(r["path"])
    except ConfigError as e:
        assert "\n" not in str(e)
        assert str(e).startswith(str(path)) or str(e).split(":")[0].split(".")[0].split("[")[0] in (
            list(SCHEMA) + ["configuration"]
        ), str(e)


# ---- the optimiser's box ------------------------------------------------------------------------


@st.composite
def box_and_fraction(draw):
    a1 = draw(st.floats(0.01, 0.8))
    a2 = draw(st.floats(a1 + 0.01, 0.99))
    t_min = draw(st.floats(1e-3, 1.0))
    t_max = t_min + draw(st.floats(0.1, 50.0))
    margin = draw(st.floats(0.0, 0.5))
    options = core.TimingBox(t_min=t_min, t_max=t_max, alpha1=a1, alpha2=a2, t_a_margin=margin)
    u = draw(st.tuples(st.floats(0.0, 1.0), st.floats(0.0, 1.0), st.floats(0.0, 1.0)))
    return options, u


@given(box_and_fraction(), st.sampled_from([0, 1, 2]), st.floats(0.01, 0.5))
def test_box_violation_matches_the_box_written_out(case, coordinate, push):
    o, u = case
    # x(u) by the formulas of pso.hpp: inside the box for every u in [0, 1]^3.
    t_f = o.t_min + u[0] * (o.t_max - o.t_min)
    t_u = (o.alpha1 + u[1] * (o.alpha2 - o.alpha1)) * t_f
    t_a = u[2] * (1 - o.t_a_margin) * (t_f - t_u) / 2
    assert core.box_violation(o, t_f, t_u, t_a) == ""
    # Pushed beyond the upper bound of one coordinate by a fraction of t_f: named.
    x = [t_f, t_u, t_a]
    upper = [o.t_max, o.alpha2 * t_f, (1 - o.t_a_margin) * (t_f - t_u) / 2]
    x[coordinate] = upper[coordinate] + push * (o.t_max if coordinate == 0 else t_f)
    reason = core.box_violation(o, *x)
    assert reason.startswith(("t_f", "t_u", "t_a")[coordinate] + " = ") and " is above " in reason
