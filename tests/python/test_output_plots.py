"""The figures (``tetraj.plots``) read through their matplotlib artists, not their file sizes: which
data each axis draws, one line per joint, the limit lines at +limit and -limit (and q_min / q_max).

The figures are caught as they are saved (``Figure.savefig`` replaced), so the tests depend only on
the public functions of tetraj.plots and on matplotlib."""

from __future__ import annotations

import types

import numpy as np
import pytest
from matplotlib.figure import Figure
from tetraj import plots

N = 3  # joints: two figures with joints_per_figure = 2, the second with one joint


@pytest.fixture
def saved(monkeypatch):
    """The figures saved during the test, in order. They are not rendered (the artists are what is
    tested; rendering the PNGs would take most of the time): each file gets a PNG signature only."""
    figures = []

    def savefig(self, f, *args, **kwargs):
        figures.append(self)
        f.write(b"\x89PNG\r\n\x1a\n")

    monkeypatch.setattr(Figure, "savefig", savefig)
    return figures


def synthetic_trajectory(k=41):
    """Arrays with a different, known curve in every (quantity, joint) cell."""
    t = np.linspace(0.0, 2.0, k)
    cols = {}
    for m, name in enumerate(("q", "qd", "qdd", "tau", "qddd")):
        cols[name] = np.column_stack([(m + 1) * np.sin(t + j) + 10 * j for j in range(N)])
    s = 0.1 * t**2
    return types.SimpleNamespace(t=t, s=s, sd=0.2 * t, sdd=0.2 + 0 * t, sddd=np.cos(5 * t), **cols)


LIMITS = {
    "qd": np.array([1.0, 2.0, 3.0]),
    "qdd": np.array([1.5, 2.5, 3.5]),
    "tau": np.array([10.0, 65.0, 45.0]),
}


def data_lines(ax):
    """Lines that carry data (not the dashed red limit lines)."""
    return [ln for ln in ax.get_lines() if ln.get_linestyle() != "--"]


def limit_levels(ax):
    """The y values of the horizontal dashed limit lines of an axis, sorted."""
    levels = []
    for ln in ax.get_lines():
        if ln.get_linestyle() == "--":
            y = np.asarray(ln.get_ydata(), dtype=float)
            assert np.all(y == y[0]), "a limit line is horizontal"
            levels.append(float(y[0]))
    return sorted(levels)


def grid_of(fig, rows):
    axes = [ax for ax in fig.get_axes()]
    cols = len(axes) // rows
    assert len(axes) == rows * cols
    # subplots() adds the axes row by row
    return [[axes[r * cols + c] for c in range(cols)] for r in range(rows)]


def test_joint_states_draw_each_joint_with_both_limits(saved, tmp_path):
    tr = synthetic_trajectory()
    limits = dict(LIMITS, q_min=np.array([-1.0, -np.inf, -3.0]), q_max=np.array([1.2, np.inf, 3.3]))
    paths = plots.fig_joint_states(tr, limits, tmp_path)
    assert [p.name for p in paths] == ["joint_states_1_2.png", "joint_states_3.png"]
    assert all(p.read_bytes().startswith(b"\x89PNG") for p in paths)
    assert len(saved) == 2
    joints = [[0, 1], [2]]
    rows = ("q", "qd", "qdd", "tau")
    for fig, js in zip(saved, joints):
        grid = grid_of(fig, len(rows))
        assert len(grid[0]) == len(js)
        for c, j in enumerate(js):
            assert grid[0][c].get_title() == f"joint {j + 1}"
            for r, name in enumerate(rows):
                ax = grid[r][c]
                lines = data_lines(ax)
                assert len(lines) == 1, (name, j)
                np.testing.assert_array_equal(lines[0].get_xdata(), tr.t)
                np.testing.assert_array_equal(lines[0].get_ydata(), getattr(tr, name)[:, j])
                assert ax.get_ylabel().startswith(name + " ")
                if name == "q":
                    lo, hi = limits["q_min"][j], limits["q_max"][j]
                    expected = sorted(v for v in (lo, hi) if np.isfinite(v))
                else:
                    lim = LIMITS[name][j]
                    expected = [-lim, lim]
                assert limit_levels(ax) == expected, (name, j)
            assert grid[-1][c].get_xlabel() == "t [s]"


def test_joint_states_add_a_jerk_row_with_its_limits(saved, tmp_path):
    tr = synthetic_trajectory()
    limits = dict(LIMITS, qddd=np.array([6.0, np.inf, 8.0]))
    plots.fig_joint_states(tr, limits, tmp_path, joints_per_figure=3)
    (fig,) = saved
    grid = grid_of(fig, 5)
    for j in range(N):
        ax = grid[4][j]
        (line,) = data_lines(ax)
        np.testing.assert_array_equal(line.get_ydata(), tr.qddd[:, j])
        lim = limits["qddd"][j]
        assert limit_levels(ax) == ([-lim, lim] if np.isfinite(lim) else [])
        assert limit_levels(grid[0][j]) == []  # no q_min / q_max given


def test_convergence_draws_one_line_per_run(saved, tmp_path):
    histories = [
        np.array([5.0, 4.0, 3.5, 3.5]),
        np.array([6.0, 3.0, 3.0, 2.9]),
        np.array([4.0, 4.0, 3.9, 3.1]),
    ]
    plots.fig_convergence(histories, tmp_path / "c.png", labels=["a", "b", "c"])
    (ax,) = saved[0].get_axes()
    lines = ax.get_lines()
    assert [ln.get_label() for ln in lines] == ["a", "b", "c"]
    for ln, h in zip(lines, histories):
        np.testing.assert_array_equal(ln.get_xdata(), np.arange(len(h)))
        np.testing.assert_array_equal(ln.get_ydata(), h)


def test_profile_rows_and_switching_times(saved, tmp_path):
    tr = synthetic_trajectory()
    switching = [0.0, 0.2, 0.5, 0.7, 1.3, 1.5, 1.8, 2.0]
    plots.fig_profile(tr, switching, tmp_path / "p.png")
    axes = saved[0].get_axes()
    assert len(axes) == 4
    for ax, name in zip(axes, ("sdd", "sd", "s", "sddd")):
        lines = ax.get_lines()
        solid = [ln for ln in lines if ln.get_linestyle() == "-"]
        (line,) = solid
        np.testing.assert_array_equal(line.get_ydata(), getattr(tr, name))
        marks = sorted(float(ln.get_xdata()[0]) for ln in lines if ln.get_linestyle() == ":")
        assert marks == switching[1:-1]


def test_tool_speed_shades_the_uniform_section(saved, tmp_path):
    tr = synthetic_trajectory()
    tr.tool_speed = tr.sd * 1.01
    switching = [0.0, 0.2, 0.5, 0.7, 1.3, 1.5, 1.8, 2.0]
    plots.fig_tool_speed(tr, switching, tmp_path / "v.png")
    (ax,) = saved[0].get_axes()
    by_label = {ln.get_label(): ln for ln in ax.get_lines()}
    np.testing.assert_array_equal(by_label["planned path speed"].get_ydata(), tr.sd)
    np.testing.assert_array_equal(by_label["tool speed (executed)"].get_ydata(), tr.tool_speed)
    (span,) = ax.patches
    x0 = span.get_x()
    assert (x0, x0 + span.get_width()) == pytest.approx((0.7, 1.3), abs=1e-15)


def test_corner_comparison_overlays_qdd_and_its_time_derivative(saved, tmp_path):
    a, b = synthetic_trajectory(), synthetic_trajectory(61)
    b.qdd = b.qdd * 0.5
    limits = dict(LIMITS, qddd=np.array([6.0, 7.0, 8.0]))
    path = plots.fig_corner_comparison([("arc", a), ("g2", b)], 1, limits, tmp_path / "c.png")
    assert path.name == "c.png" and len(saved) == 1
    top, bottom = saved[0].get_axes()
    assert top.get_title() == "joint 2: corner blends compared"
    assert [ln.get_label() for ln in data_lines(top)] == ["arc", "g2"]
    for tr, ln_q, ln_j in zip((a, b), data_lines(top), data_lines(bottom)):
        np.testing.assert_array_equal(ln_q.get_ydata(), tr.qdd[:, 1])
        # the jerk row: central differences of qdd in time (numpy's gradient), an independent check
        dt = tr.t[1] - tr.t[0]
        y = tr.qdd[:, 1]
        np.testing.assert_allclose(ln_j.get_ydata()[1:-1], (y[2:] - y[:-2]) / (2 * dt), rtol=0, atol=1e-12)
    assert limit_levels(top) == [-2.5, 2.5]
    assert limit_levels(bottom) == [-7.0, 7.0]
    assert bottom.get_ylim() == (-28.0, 28.0)
