"""The 7-phase profile of eq. (6)-(7) and s_e against the paper's formulas and numerical integration."""

import math
import re

import numpy as np
import oracles as O
import pytest
from oracles import core

S_E = 2 * (0.3 + 0.2) - 8 * O.PAPER_RADIUS + 2 * math.pi * O.PAPER_RADIUS
CASES = [
    (10.498, 8.394, 0.568, S_E),  # the paper's optimum (15)
    (2.0, 1.2, 0.2, S_E),
    (5.0, 0.0, 0.0, 1.0),  # no hold, no cruise: four raised cosines
    (3.0, 1.0, 0.7, 0.3),
    (1e-2, 2e-3, 1e-3, 5e-4),  # small times
]


def _ids(case):
    return "tf={:g},tu={:g},ta={:g}".format(*case[:3])


@pytest.fixture(params=CASES, ids=_ids)
def case(request):
    t_f, t_u, t_a, s_e = request.param
    return core.Profile(t_f, t_u, t_a, s_e), O.ProfileOracle(t_f, t_u, t_a, s_e)


def _times(oracle, count=400):
    return np.linspace(0.0, oracle.t_f, count)


def test_eq7_eq8_and_switching_times(case):
    prof, orc = case
    t_f, t_u, t_a, s_e = orc.t_f, orc.t_u, orc.t_a, orc.s_e
    assert prof.t_f == t_f and prof.t_u == t_u and prof.t_a == t_a and prof.s_e == s_e
    assert prof.t_b == pytest.approx((t_f - t_u - 2 * t_a) / 4, rel=1e-14)
    t_b = (t_f - t_u - 2 * t_a) / 4
    assert prof.sdd_max == pytest.approx(s_e / ((t_a + t_b) * (t_a + 2 * t_b + t_u)), rel=1e-14)
    assert prof.sd_max == pytest.approx(prof.sdd_max * (t_a + t_b), rel=1e-14)
    durations = [t_b, t_a, t_b, t_u, t_b, t_a, t_b]
    np.testing.assert_allclose(
        prof.switching_times, np.concatenate([[0.0], np.cumsum(durations)]), rtol=0, atol=1e-14 * t_f
    )
    assert prof.switching_times[-1] == pytest.approx(t_f, rel=1e-14)


def test_state_matches_closed_form(case):
    prof, orc = case
    A, v = orc.A, orc.v_cruise
    for t in _times(orc):
        st = prof.at(t)
        s, sd, sdd, sddd = orc.state(t)
        assert st.s == pytest.approx(s, abs=1e-12 * orc.s_e)
        assert st.sd == pytest.approx(sd, abs=1e-12 * v)
        assert st.sdd == pytest.approx(sdd, abs=1e-12 * A)
        assert st.sddd == pytest.approx(sddd, abs=1e-11 * A / orc.t_b)
        if not any(abs(t - T) < 1e-12 for T in orc.T):
            assert st.phase == orc.phase(t)


def test_vectorised_evaluate_matches_at(case):
    prof, orc = case
    t = _times(orc, 57)
    table = prof.evaluate(t)
    assert table.shape == (57, 4)
    for row, ti in zip(table, t):
        st = prof.at(ti)
        np.testing.assert_array_equal(row, [st.s, st.sd, st.sdd, st.sddd])


def _phase_pieces(orc, t):
    """[0, t] cut at the switching times (Simpson needs smooth pieces)."""
    edges = [0.0] + [T for T in orc.T[1:-1] if T < t] + [t]
    return list(zip(edges[:-1], edges[1:]))


def test_state_matches_numerical_integration_of_eq6(case):
    """sd = int sdd, s = int (t - u) sdd(u) du, with sdd taken literally from eq. (6)."""
    prof, orc = case
    for t in np.linspace(0.0, orc.t_f, 23):
        pieces = _phase_pieces(orc, t)
        sd = sum(O.simpson(lambda u: orc.sdd_eq6(u), a, b, 400) for a, b in pieces)
        s = sum(O.simpson(lambda u, t=t: (t - u) * orc.sdd_eq6(u), a, b, 400) for a, b in pieces)
        st = prof.at(t)
        assert st.sd == pytest.approx(sd, abs=1e-10 * orc.v_cruise)
        assert st.s == pytest.approx(s, abs=1e-10 * orc.s_e)
        assert st.sdd == pytest.approx(orc.sdd_eq6(t), abs=1e-12 * orc.A)


def test_end_conditions(case):
    prof, orc = case
    start, end = prof.at(0.0), prof.at(orc.t_f)
    assert start.s == 0.0 and start.sd == 0.0
    assert abs(start.sdd) <= 1e-15 * orc.A
    assert end.s == pytest.approx(orc.s_e, rel=1e-13)
    assert abs(end.sd) <= 1e-13 * orc.v_cruise
    assert abs(end.sdd) <= 1e-13 * orc.A
    assert abs(end.sddd) <= 1e-12 * orc.A / orc.t_b
    assert abs(start.sddd) <= 1e-12 * orc.A / orc.t_b
    # clamped outside [0, t_f]
    assert prof.at(-1.0).s == 0.0
    assert prof.at(orc.t_f + 1.0).s == pytest.approx(orc.s_e, rel=1e-13)


def test_cruise_speed_during_t_u(case):
    prof, orc = case
    # (with t_u = 0 the interval is the single instant T3 = T4, still at the cruise speed)
    for t in np.linspace(orc.T[3], orc.T[4], 11):
        st = prof.at(t)
        assert st.sd == pytest.approx(orc.v_cruise, rel=1e-13)
        assert abs(st.sdd) <= 1e-13 * orc.A
    # the hold phases are at +- sdd_max
    for t in np.linspace(orc.T[1], orc.T[2], 5):
        assert prof.at(t).sdd == pytest.approx(orc.A, rel=1e-14)
    for t in np.linspace(orc.T[5], orc.T[6], 5):
        assert prof.at(t).sdd == pytest.approx(-orc.A, rel=1e-14)


def test_continuity_at_switching_times(case):
    """s, sd, sdd and the jerk have equal one-sided limits at every switching time."""
    prof, orc = case
    eps = 1e-9 * orc.t_f
    jerk_scale = orc.A * math.pi / (2 * orc.t_b)  # the largest jerk
    for T in orc.T[1:-1]:
        lo, hi = prof.at(T - eps), prof.at(T + eps)
        assert abs(hi.s - lo.s) <= 3 * eps * orc.v_cruise + 1e-15
        assert abs(hi.sd - lo.sd) <= 3 * eps * orc.A + 1e-15
        assert abs(hi.sdd - lo.sdd) <= 3 * eps * jerk_scale + 1e-15
        # the jerk is zero at every switching time, from both sides
        assert abs(lo.sddd) <= 1e-6 * jerk_scale and abs(hi.sddd) <= 1e-6 * jerk_scale


def test_derivatives_by_finite_differences(case):
    prof, orc = case
    h = 1e-5 * orc.t_f
    rng = np.random.default_rng(11)
    count = 0
    for t in rng.uniform(0, orc.t_f, 200):
        if min(abs(t - T) for T in orc.T) < 3 * h:
            continue
        f = lambda x: np.array([prof.at(x).s, prof.at(x).sd, prof.at(x).sdd])  # noqa: E731
        d = O.fd_derivative(f, t, h, order=1)
        st = prof.at(t)
        assert d[0] == pytest.approx(st.sd, abs=1e-8 * orc.v_cruise)
        assert d[1] == pytest.approx(st.sdd, abs=1e-8 * orc.A)
        assert d[2] == pytest.approx(st.sddd, abs=1e-6 * orc.A / orc.t_b)
        count += 1
    assert count > 100


def test_time_at_inverts_s(case):
    prof, orc = case
    for s in np.linspace(0.0, orc.s_e, 101):
        t = prof.time_at(s)
        assert 0.0 <= t <= orc.t_f
        assert prof.at(t).s == pytest.approx(s, abs=1e-13 * orc.s_e)
    for t in np.linspace(0.0, orc.t_f, 51):
        if orc.state(t)[1] > 0.1 * orc.v_cruise:  # where s(t) is well conditioned
            assert prof.time_at(orc.state(t)[0]) == pytest.approx(t, abs=1e-11 * orc.t_f)
    assert prof.time_at(-1.0) == 0.0
    assert prof.time_at(orc.s_e + 1.0) == pytest.approx(orc.t_f, rel=1e-14)


@pytest.mark.parametrize(
    "x, reason",
    [
        ((10.0, 8.0, 1.0), r"t_b"),  # t_b = 0
        ((10.0, 8.0, 1.5), r"t_b"),  # t_b < 0
        ((10.0, 12.0, 0.1), r"t_b|t_u"),  # t_u > t_f
        ((10.0, 8.0, -0.1), r"t_a"),
        ((10.0, -1.0, 0.5), r"t_u"),
        ((-1.0, 0.0, 0.0), r"t_f"),
        ((0.0, 0.0, 0.0), r"t_f"),
        ((float("nan"), 8.0, 0.5), r"(?i)finite|nan"),
        ((10.0, float("nan"), 0.5), r"(?i)finite|nan"),
        ((10.0, 8.0, float("inf")), r"(?i)finite|inf"),
    ],
)
def test_invalid_x_raises_with_reason(x, reason):
    with pytest.raises(ValueError, match=reason):
        core.Profile(*x, 1.0)
    msg = core.Profile.check(*x, 1.0)
    assert msg != ""
    assert re.search(reason, msg), msg


@pytest.mark.parametrize("s_e", [0.0, -1.0, float("nan")])
def test_invalid_length_raises(s_e):
    with pytest.raises(ValueError, match="(?i)s_e|length|finite"):
        core.Profile(10.0, 8.0, 0.5, s_e)


def test_check_accepts_valid_x():
    for t_f, t_u, t_a, s_e in CASES:
        assert core.Profile.check(t_f, t_u, t_a, s_e) == ""
