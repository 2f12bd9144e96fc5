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


# ----------------------------------------------------------------------------------------------
# The joint-state figures: limits in legends, off-scale limits, motionless joints, noise, binding
# ----------------------------------------------------------------------------------------------

import os  # noqa: E402
import types  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
import tetraj  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from tetraj import outputs, plots  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
T = np.linspace(0.0, 2.0, 41)  # sin(pi t) peaks at exactly 1 at t = 0.5 (a sample)
WAVE = np.sin(np.pi * T)


@pytest.fixture
def saved(monkeypatch):
    """The figures saved during the test, in order, not rendered (their artists are what is tested);
    drawn in this process (plots.draw_all would fork a child whose figures these lists never see)."""
    figures = []

    def savefig(self, f, *args, **kwargs):
        figures.append(self)
        f.write(b"\x89PNG\r\n\x1a\n")

    monkeypatch.setattr(Figure, "savefig", savefig)
    monkeypatch.setattr(plots, "_cores", lambda: 1)
    return figures


def two_joints():
    """Joint 1 moves (qd peak 0.9, tau peak 2.0); joint 2 does not move (q = 0.3 up to 1e-12 rad, its
    derivatives rounding noise) but holds a torque of 4 sin(pi t) N m."""
    q = np.column_stack([0.5 * WAVE, 0.3 + 1e-12 * np.cos(7 * T)])
    qd = np.column_stack([0.9 * WAVE, 1e-15 * np.cos(9 * T)])
    qdd = np.column_stack([3.0 * WAVE, -2e-15 * WAVE])
    tau = np.column_stack([2.0 * WAVE, 4.0 * WAVE])
    return types.SimpleNamespace(t=T, q=q, qd=qd, qdd=qdd, tau=tau)


LIMITS = {"qd": np.array([1.0, 2.0]), "qdd": np.array([30.0, 4.0]), "tau": np.array([8.0, 5.0])}


def legend(ax) -> list[str]:
    lg = ax.get_legend()
    return [t.get_text() for t in lg.get_texts()] if lg is not None else []


def test_each_limit_is_named_in_a_legend_and_one_far_above_the_curve_is_off_scale(saved, tmp_path):
    plots.fig_joint_states(two_joints(), LIMITS, tmp_path, name="arm (a.toml)")
    (fig,) = saved
    ax = fig.get_axes()  # rows q, qd, qdd, tau; columns joint 1, joint 2
    assert fig._suptitle.get_text() == "arm (a.toml): joint 1 and 2: q, qd, qdd, tau against t"
    assert legend(ax[2]) == ["limit ±1 rad/s"]  # 0.9 of it: in view
    assert legend(ax[4]) == ["limit ±30 rad/s^2 off scale (peak 10.0% of it)"]
    assert legend(ax[6]) == ["limit ±8 N m off scale (peak 25.0% of it)"]
    assert legend(ax[7]) == ["limit ±5 N m"]  # the still joint's torque is real, 0.8 of it
    # off scale: the axis fits the curve (5 % margins), it is not flattened by the limit
    assert ax[4].get_ylim() == pytest.approx((-3.3, 3.3), abs=1e-12)
    assert ax[6].get_ylim() == pytest.approx((-2.2, 2.2), abs=1e-12)
    # in view: the limit sets the scale
    lo, hi = ax[2].get_ylim()
    assert lo < -1.0 and hi > 1.0


def test_a_joint_that_does_not_move_is_drawn_flat_and_labelled_so(saved, tmp_path):
    plots.fig_joint_states(two_joints(), LIMITS, tmp_path)
    ax = saved[0].get_axes()
    assert ax[0].get_title() == "joint 1" and ax[1].get_title() == "joint 2 (does not move)"
    (q_line,) = ax[1].get_lines()
    assert q_line.get_label() == "joint 2 does not move (q = 0.3 rad)"
    np.testing.assert_array_equal(q_line.get_ydata(), np.full(len(T), 0.3 + 1e-12))
    assert ax[1].get_ylim() == pytest.approx((0.2 + 1e-12, 0.4 + 1e-12), abs=1e-15)
    for panel, key in ((ax[3], "qd"), (ax[5], "qdd")):
        line = panel.get_lines()[0]
        assert line.get_label() == f"{key} = 0 (joint 2 does not move)"
        np.testing.assert_array_equal(line.get_ydata(), np.zeros(len(T)))
        assert legend(panel)[0] == f"{key} = 0 (joint 2 does not move)"
    assert legend(ax[3])[1] == "limit ±2 rad/s"  # flat at 0 against its limit, not off scale
    # the moving joint's lines are its data
    np.testing.assert_array_equal(ax[2].get_lines()[0].get_ydata(), 0.9 * WAVE)


def test_rounding_noise_of_a_moving_joint_is_drawn_as_zero(saved, tmp_path):
    tr = two_joints()
    tr.tau = np.column_stack([3e-14 * np.cos(11 * T), 4.0 * WAVE])
    plots.fig_joint_states(tr, LIMITS, tmp_path)
    ax = saved[0].get_axes()
    assert legend(ax[6]) == ["tau = 0 (|tau| <= 1e-09 N m)", "limit ±8 N m"]
    np.testing.assert_array_equal(ax[6].get_lines()[0].get_ydata(), np.zeros(len(T)))


def test_the_binding_point_is_marked_on_its_curve(saved, tmp_path):
    binding = {"quantity": "qd", "joint": 0, "ratio": 0.9, "t": 1.5, "s": 0.1}  # qd = -0.9 there
    plots.fig_joint_states(two_joints(), LIMITS, tmp_path, binding=binding)
    ax = saved[0].get_axes()
    marks = [ln for a in ax for ln in a.get_lines() if ln.get_label().startswith("binding")]
    (mark,) = marks
    assert mark in ax[2].get_lines()
    assert mark.get_label() == "binding: qd of joint 1, ratio 0.9000 at t = 1.500 s"
    assert (mark.get_xdata()[0], mark.get_ydata()[0]) == (1.5, pytest.approx(-0.9, abs=1e-15))


def test_the_binding_point_is_at_the_verifications_ratio_where_the_samples_miss_the_peak(saved, tmp_path):
    # the verification's denser samples found 0.95 of the qd limit at t = 0.525 s, where the drawn
    # samples have 0.9 sin(0.525 pi) = 0.897 (a spike between two samples)
    binding = {"quantity": "qd", "joint": 0, "ratio": 0.95, "t": 0.525, "s": 0.1}
    plots.fig_joint_states(two_joints(), LIMITS, tmp_path, binding=binding)
    (mark,) = [ln for ln in saved[0].get_axes()[2].get_lines() if ln.get_label().startswith("binding")]
    assert (mark.get_xdata()[0], mark.get_ydata()[0]) == (0.525, pytest.approx(0.95 * 1.0, abs=1e-15))


def test_long_lines_are_decimated_to_the_pixels_keeping_every_peak():
    x = np.linspace(0.0, 1.0, 20001)
    y = np.sin(40 * x)
    y[12345] = 7.0
    y[777] = -5.0
    xd, yd = plots.decimate(x, y, columns=500)
    assert len(xd) <= 3 * 500 + 1
    assert (xd[0], xd[-1]) == (0.0, 1.0)
    assert 7.0 in yd and -5.0 in yd
    idx = np.searchsorted(x, xd)
    np.testing.assert_array_equal(y[idx], yd)  # samples of the line, not new values
    short = plots.decimate(x[:1000], y[:1000], columns=500)
    np.testing.assert_array_equal(short[1], y[:1000])


# ----------------------------------------------------------------------------------------------
# The figures of a real plan: titles, binding point, drawn in two processes
# ----------------------------------------------------------------------------------------------

X_PAPER = (10.5178, 8.4142, 0.7503)  # the README's mean plan of examples/paper.toml


def test_the_plan_figures_name_the_configuration_and_mark_the_binding(saved, tmp_path):
    problem = tetraj.load(ROOT / "examples" / "paper.toml")
    x = np.array(X_PAPER)
    verification = problem.verify(*x)
    doc = {"binding": verification.binding.to_dict()}
    runs = [types.SimpleNamespace(history=np.array([13.0, 12.0, 11.7]), seed=1)]
    written = outputs.write_plan_files(problem, doc, runs, x, tmp_path, plots)
    names = [p.name for p in written]
    assert names[0] == "result.json" and names[2:] == [
        "convergence.png",
        "joint_states_1_2.png",
        "joint_states_3_4.png",
        "joint_states_5_6.png",
        "path_3d.png",
        "profile.png",
        "tool_speed.png",
        "utilisation.png",
    ]
    js12, js34, js56, conv, path3d, profile, speed, _ = saved  # in the order they were drawn
    name = "sang2022-6dof (paper.toml)"
    assert conv.get_axes()[0].get_title() == f"{name}: PSO convergence"
    assert path3d.get_axes()[0].get_title() == f"{name}: path of the end effector"
    assert profile.get_axes()[0].get_title() == f"{name}: path profile (switching times dotted)"
    assert speed.get_axes()[0].get_title() == f"{name}: tool speed"
    assert js34.get_axes()[1].get_title() == "joint 4 (does not move)"  # the paper's joint 4
    # the README: the binding limit is qdd of joint 1 (ratio 1.0000, t = 7.88 s)
    label = "binding: qdd of joint 1, ratio 1.0000 at t = 7.880 s"
    qdd1 = js12.get_axes()[4]
    (mark,) = [ln for ln in qdd1.get_lines() if ln.get_label() == label]
    t_b = doc["binding"]["t"]
    assert mark.get_xdata()[0] == t_b and t_b == pytest.approx(7.88, abs=5e-3)
    # |qdd| there is the binding ratio times the limit qdd_max = 1.5 rad/s^2 (1 kHz samples)
    assert abs(mark.get_ydata()[0]) == pytest.approx(1.0 * 1.5, rel=2e-3)
    # on the path: P(s) of the binding's arc length, by the path itself (not the samples)
    point = np.asarray(problem.path.eval(doc["binding"]["s"]).p).ravel()
    (cross,) = [c for c in path3d.get_axes()[0].collections if c.get_label() == label]
    np.testing.assert_allclose(np.ravel(cross._offsets3d), point, atol=1e-4)
    for fig in (profile, speed):
        (line,) = [ln for ln in fig.get_axes()[0].get_lines() if ln.get_label() == label]
        assert tuple(line.get_xdata()) == (t_b, t_b)


def test_draw_all_runs_half_the_jobs_in_a_child_and_reraises_its_error_here(monkeypatch):
    monkeypatch.setattr(plots, "_cores", lambda: 2)
    pids = plots.draw_all([os.getpid, os.getpid, os.getpid])
    assert pids[0] == pids[2] == os.getpid() != pids[1]
    # what the child drew comes back as it was returned: paths, lists of paths (as JSON, not pickle)
    drawn = plots.draw_all([lambda: Path("a.png"), lambda: (Path("b.png"), Path("c.png")), os.getpid])
    assert drawn == [Path("a.png"), [Path("b.png"), Path("c.png")], os.getpid()]
    # by weight: the heaviest first, each to the lighter half (this process's on a tie)
    pids = plots.draw_all([os.getpid] * 5, weights=[1.0, 5.0, 1.0, 5.0, 2.0])
    assert pids[1] == pids[4] == os.getpid() and pids[0] == pids[2] == pids[3] != os.getpid()

    def fails():
        raise ValueError("the job's own error")

    with pytest.raises(ValueError, match="the job's own error"):
        plots.draw_all([os.getpid, fails])


# ----------------------------------------------------------------------------------------------
# No overlapping tick labels (rendered: the extents are the drawn text's)
# ----------------------------------------------------------------------------------------------


def overlaps(fig) -> list[tuple[str, str]]:
    """Pairs of drawn, non-empty tick labels (of any axis of one Axes, x, y and z) or axis labels whose
    rendered boxes intersect."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    pairs = []
    for ax in fig.get_axes():
        texts = []
        for axis in [ax.xaxis, ax.yaxis] + ([ax.zaxis] if hasattr(ax, "zaxis") else []):
            lo, hi = sorted(axis.get_view_interval())
            ticks = zip(axis.get_majorticklocs(), axis.get_ticklabels())
            # labels of ticks outside the view are not drawn (mplot3d keeps them, at stale places)
            texts += [t for v, t in ticks if lo <= v <= hi and t.get_visible() and t.get_text()]
            texts.append(axis.label)
        boxes = [t.get_window_extent(renderer) for t in texts]
        for i in range(len(boxes)):
            for k in range(i + 1, len(boxes)):
                if boxes[i].overlaps(boxes[k]):
                    pairs.append((texts[i].get_text(), texts[k].get_text()))
    return pairs


def rounded_rectangle(k: int = 4001) -> np.ndarray:
    """A closed path like the paper's: 0.26 m x 0.2 m in a horizontal plane, corners cut."""
    u = np.linspace(0.0, 1.0, k)
    x = 0.22 + 0.26 * np.clip(np.abs(4 * u - 2) - 0.5, 0, 1)
    y = -0.1 + 0.2 * np.clip(np.abs(4 * ((u + 0.25) % 1) - 2) - 0.5, 0, 1)
    return np.column_stack([x, y, np.full(k, -0.05)])


def test_a_front_of_long_values_has_readable_ticks():
    points = {  # J_e varying in the 7th decimal: 8 overlapping labels before
        "w2": [1e-4, 2e-4, 4e-4, 8e-4],
        "t_f": [10.5178, 10.5179, 10.518, 10.5181],
        "J_e": [5801.1234561, 5801.1234564, 5801.1234567, 5801.1234569],
    }
    fig = front_figure(points, 2e-4, name="sang2022-6dof (paper.toml)")
    assert fig.axes[0].get_title() == "sang2022-6dof (paper.toml): time-energy front (w1 fixed, w2 swept)"
    assert overlaps(fig) == []


@pytest.mark.parametrize("scale", [1.0, 0.3, 0.05, 0.01])  # 0.3 ... 0.01 overlapped before
def test_the_3d_path_has_readable_ticks(saved, tmp_path, scale):
    planned = rounded_rectangle() * scale
    plots.fig_path_3d(planned, planned + 1e-5 * scale, tmp_path / "p.png", name="ur5 (u.toml)")
    (fig,) = saved
    assert fig.get_axes()[0].get_title() == "ur5 (u.toml): path of the end effector"
    assert overlaps(fig) == []


def test_the_legend_goes_to_the_corner_the_curve_leaves_free():
    fig = plots._new_figure(4, 3)
    ax = fig.subplots()
    t = np.linspace(0.0, 1.0, 500)
    ax.plot(t, t)  # a rising line: through the lower left and the upper right
    ax.axhline(0.98)  # a limit near the top, in axes coordinates along x: not counted
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    assert plots.quiet_corner(ax) == "upper left"
    ax.plot(t, 0.8 + 0.0 * t)  # now something in the upper left too, and in the upper right
    assert plots.quiet_corner(ax) == "lower right"
    ax.clear()
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.plot(t, 1 - t)  # falling: the upper right is free, the first choice
    assert plots.quiet_corner(ax) == "upper right"


# ----------------------------------------------------------------------------------------------
# Limit utilisation: |value| / limit per joint, on one scale whatever the limits
# ----------------------------------------------------------------------------------------------

import csv  # noqa: E402

import tomllib  # noqa: E402


def test_the_utilisation_figure_draws_each_joints_value_over_its_own_limit(saved, tmp_path):
    problem = tetraj.load(ROOT / "examples" / "paper.toml")
    x = np.array(X_PAPER)
    doc = {"binding": problem.verify(*x).binding.to_dict()}
    runs = [types.SimpleNamespace(history=np.array([13.0, 12.0]), seed=1)]
    written = outputs.write_plan_files(problem, doc, runs, x, tmp_path, plots)
    assert written[-1] == tmp_path / "utilisation.png"
    util = saved[-1]
    qd, qdd, tau = util.get_axes()
    assert qd.get_title() == "sang2022-6dof (paper.toml): limit utilisation: |value| / limit per joint"
    assert [ax.get_ylabel() for ax in (qd, qdd, tau)] == ["|qd| / limit", "|qdd| / limit", "|tau| / limit"]
    binding = "binding: qdd of joint 1, ratio 1.0000 at t = 7.880 s"
    (figure_legend,) = util.legends  # one, right of the panels: colours, limits, the binding
    assert [t.get_text() for t in figure_legend.get_texts()] == [
        "joint 1: 1 rad/s, 1.5 rad/s^2, 10 N m",
        "joint 2: 1 rad/s, 1.5 rad/s^2, 65 N m",
        "joint 3: 1 rad/s, 1.5 rad/s^2, 45 N m",
        "joint 4: 1 rad/s, 1.5 rad/s^2, 25 N m",
        "joint 5: 1 rad/s, 1.5 rad/s^2, 10 N m",
        "joint 6: 1 rad/s, 1.5 rad/s^2, 5 N m",
        "limit (ratio 1)",
        binding,
    ]
    # each legend entry's colour is its joint's in every panel
    colours = [h.get_color() for h in figure_legend.legend_handles]
    for ax, unit in ((qd, "rad/s"), (qdd, "rad/s^2"), (tau, "N m")):
        assert ax.get_legend() is None
        for j in range(6):
            (line,) = [ln for ln in ax.get_lines() if ln.get_label().startswith(f"joint {j + 1} (limit ")]
            assert line.get_color() == colours[j] and line.get_label().endswith(f" {unit})")
    # the oracle: the exported trajectory's columns over the configuration file's limits
    with (tmp_path / "trajectory.csv").open() as f:
        rows = list(csv.reader(f))
    table = {name: np.array([float(r[k]) for r in rows[1:]]) for k, name in enumerate(rows[0])}
    robot = tomllib.loads((ROOT / "examples" / "paper.toml").read_text())["robot"]
    limits = {"qd": [robot["qd_max"]] * 6, "qdd": [robot["qdd_max"]] * 6, "tau": robot["tau_max"]}
    units = {"qd": "rad/s", "qdd": "rad/s^2", "tau": "N m"}
    for ax, key in ((qd, "qd"), (qdd, "qdd"), (tau, "tau")):
        lines = {ln.get_label(): ln for ln in ax.get_lines()}
        for j in range(6):
            line = lines[f"joint {j + 1} (limit {limits[key][j]:g} {units[key]})"]
            # decimated: samples of the trajectory (the file's t printed to 12 digits)
            idx = np.searchsorted(table["t"], line.get_xdata() - 1e-9)
            np.testing.assert_allclose(line.get_xdata(), table["t"][idx], rtol=0, atol=1e-9)
            expected = np.abs(table[f"{key}{j + 1}"][idx]) / limits[key][j]
            np.testing.assert_allclose(line.get_ydata(), expected, rtol=1e-9, atol=1e-12, err_msg=(key, j))
            # 10k samples drawn as ~2k: the peak survives the decimation
            peak = np.max(np.abs(table[f"{key}{j + 1}"])) / limits[key][j]
            assert np.max(line.get_ydata()) == pytest.approx(peak, rel=1e-9)
        (one,) = [ln for ln in ax.get_lines() if ln.get_label().startswith("limit (ratio 1)")]
        assert tuple(one.get_ydata()) == (1.0, 1.0)
        assert ax.get_ylim() == pytest.approx((0.0, 1.05), abs=2e-3)  # the binding ratio 1.0000
    # the binding instant in every panel, its point on joint 1's |qdd| / limit at ratio 1
    t_b = doc["binding"]["t"]
    for ax in (qd, qdd, tau):
        (line,) = [ln for ln in ax.get_lines() if ln.get_linestyle() == "-."]
        assert tuple(line.get_xdata()) == (t_b, t_b)
    (point,) = [ln for ln in qdd.get_lines() if ln.get_marker() == "o"]
    assert point.get_xdata()[0] == t_b
    assert point.get_ydata()[0] == pytest.approx(1.0, abs=2e-3)


def test_utilisation_far_below_the_limits_is_scaled_to_the_data(saved, tmp_path):
    # a process-speed plan: 2 % of the qd limits at most; joint 3 unlimited (no line)
    ratios = {"qd": np.column_stack([0.02 * WAVE, 0.01 * WAVE, 0.0 * WAVE])}
    limits = {"qd": np.array([2.0, 4.0, np.inf])}
    plots.fig_utilisation(T, ratios, limits, tmp_path / "u.png", name="arm (a.toml)")
    ((ax,),) = [saved[0].get_axes()]
    (figure_legend,) = saved[0].legends
    assert [t.get_text() for t in figure_legend.get_texts()] == [
        "joint 1: 2 rad/s",
        "joint 2: 4 rad/s",
        "limit (ratio 1)",
    ]
    assert [t.get_text() for t in ax.texts] == ["limit (ratio 1) off scale (peak 2.0% of it)"]
    assert ax.get_ylim() == pytest.approx((0.0, 0.022), abs=1e-15)
    np.testing.assert_array_equal(ax.get_lines()[1].get_ydata(), 0.01 * WAVE)


def test_utilisation_has_a_jerk_panel_with_a_jerk_limit_and_marks_a_jerk_binding(saved, tmp_path):
    ratios = {q: np.column_stack([k * WAVE, 0.5 * k * WAVE]) for q, k in (("qd", 0.9), ("qddd", 1.0))}
    limits = {"qd": np.array([1.0, 2.0]), "qddd": np.array([6.0, 3.0])}
    binding = {"quantity": "qddd", "joint": 0, "ratio": 1.0, "t": 0.5, "s": 0.1}
    plots.fig_utilisation(T, ratios, limits, tmp_path / "u.png", binding=binding)
    qd, qddd = saved[0].get_axes()
    assert (qd.get_ylabel(), qddd.get_ylabel()) == ("|qd| / limit", "|qddd| / limit")
    (figure_legend,) = saved[0].legends
    assert [t.get_text() for t in figure_legend.get_texts()] == [
        "joint 1: 1 rad/s, 6 rad/s^3",
        "joint 2: 2 rad/s, 3 rad/s^3",
        "limit (ratio 1)",
        "binding: qddd of joint 1, ratio 1.0000 at t = 0.500 s",
    ]
    # the binding point on joint 1's jerk ratio at t = 0.5 s (sin(pi / 2) = 1), none on qd
    (point,) = [ln for ln in qddd.get_lines() if ln.get_marker() == "o"]
    assert (point.get_xdata()[0], point.get_ydata()[0]) == (0.5, 1.0)
    assert not [ln for ln in qd.get_lines() if ln.get_marker() == "o"]


def test_the_utilisation_legend_fits_beside_the_panels_whatever_its_labels(saved, tmp_path):
    ratios = {q: np.column_stack([0.9 * WAVE, 0.5 * WAVE]) for q in ("qd", "qdd", "tau", "qddd")}
    limits = {q: np.array([1234.5678, 0.00123456]) for q in ratios}  # long labels: 4 limits each
    binding = {"quantity": "tau", "joint": 1, "ratio": 0.5, "t": 0.5, "s": 0.1}
    plots.fig_utilisation(T, ratios, limits, tmp_path / "u.png", name="a long robot name", binding=binding)
    (fig,) = saved
    fig.canvas.draw()
    (lg,) = fig.legends
    assert lg.get_texts()[0].get_text() == "joint 1: 1235 rad/s, 1235 rad/s^2, 1235 N m, 1235 rad/s^3"
    box = lg.get_window_extent()
    assert fig.bbox.x0 <= box.x0 and box.x1 <= fig.bbox.x1 and box.y0 >= fig.bbox.y0  # not clipped
    assert all(box.x0 > ax.get_window_extent().x1 for ax in fig.get_axes())  # beside the panels
