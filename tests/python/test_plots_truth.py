"""Figures that tell the truth (issue 28): a degenerate time-energy front says so."""

from __future__ import annotations

import pytest
from tetraj.plots import front_figure

MESSAGE = "t_f constant within 1e-09 s: no trade-off over these w2"


def _texts(ax) -> list[str]:
    return [t.get_text() for t in ax.texts]


def test_a_front_with_t_f_constant_to_1e_9_says_there_is_no_trade_off():
    points = {
        "w2": [1e-4, 2e-4, 4e-4],
        "t_f": [10.5, 10.5 + 4e-10, 10.5 + 9e-10],
        "J_e": [5800.0, 5801.0, 5802.0],
    }
    ax = front_figure(points, 2e-4).axes[0]
    assert MESSAGE in _texts(ax)
    lo, hi = ax.get_ylim()
    # 2 ms of readable ticks around the mean, not 1e-9 s
    assert (lo, hi) == pytest.approx((10.5 + 4.5e-10 - 1e-3, 10.5 + 4.5e-10 + 1e-3), abs=1e-12)


def test_a_real_front_has_no_such_message():
    points = {"w2": [1e-4, 2e-4], "t_f": [10.0, 10.0 + 2e-9], "J_e": [5800.0, 5000.0]}
    ax = front_figure(points, 2e-4).axes[0]
    assert MESSAGE not in _texts(ax)
    assert ax.get_ylim()[1] - ax.get_ylim()[0] < 1e-6
