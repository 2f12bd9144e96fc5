"""Figures of the paper (Figs. 2, 4-8) as PNG files.

Every function takes already computed data (a :class:`tetraj.Trajectory`, histories, switching
times) and an output path, draws with matplotlib's Agg canvas (no display, no pyplot state) and
returns the path(s) written. Nothing here computes kinematics.

The figures tell the truth (issue 28): each title names the robot / configuration (``name``); every
limit line is named in a legend with its value; a limit the curve stays far below is not allowed to
set the scale (the axis fits the data, and the legend says the limit is off scale, with the peak's
share of it); a joint that does not move is drawn flat and labelled so; the plan's binding point
(``binding``: the dict of ``result.json``'s ``"binding"``) is marked. For speed the figures use fixed
margins (no ``tight_layout``), titles at a fixed height (``y=1.0``: matplotlib otherwise measures
every tick label of the axes to place them), few ticks, lines decimated to the pixel resolution and
a fast PNG compression level.
"""

from __future__ import annotations

import json
import os
import signal
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:  # (matplotlib is imported when the first figure is drawn: `import tetraj.plots` is cheap)
    from matplotlib.figure import Figure

from .export import atomic_write

__all__ = [
    "LIMIT_IN_VIEW",
    "MOTIONLESS_TOL",
    "ZERO_TOL",
    "decimate",
    "fig_convergence",
    "fig_joint_states",
    "fig_path_3d",
    "fig_profile",
    "fig_tool_speed",
    "front_figure",
    "fig_front",
]

_LIMIT_STYLE = {"color": "red", "linestyle": "--", "linewidth": 1.0}
#: The binding point: a hollow red circle on its curve, a dash-dotted red line on the time axes.
_BINDING_MARK = {
    "marker": "o",
    "markersize": 9,
    "markerfacecolor": "none",
    "color": "red",
    "linestyle": "None",
}
_BINDING_LINE = {"color": "red", "linestyle": "-.", "linewidth": 1.0}
#: The vertical grid of a panel with no x ticks, as ax.grid(True, alpha=0.3) draws it.
_TIME_GRID = {"color": "#b0b0b0", "linewidth": 0.8, "alpha": 0.3}
_DPI = 100
#: PNG compression (zlib level): 1 writes a figure in a fraction of the default's time, ~20 % larger.
_PIL_KWARGS = {"compress_level": 1}
#: A joint whose q stays within this [rad] of q0 over the whole plan does not move: its rows are drawn
#: flat and labelled so, not its rounding noise stretched over the axis.
MOTIONLESS_TOL = 1e-9
#: A limit is drawn in view (and sets the scale) when the curve reaches this share of it; below, the
#: axis is scaled to the data and the legend says the limit is off scale, with the peak's share.
LIMIT_IN_VIEW = 0.5
#: A qd, qdd, tau or qddd curve within this of 0 everywhere (in its SI unit) is rounding noise: it is
#: drawn as 0 and labelled so.
ZERO_TOL = 1e-9
#: Lines longer than twice this many points are decimated to the extremes of each of these columns.
_COLUMNS = 1000
_UNITS = {"q": "rad", "qd": "rad/s", "qdd": "rad/s^2", "tau": "N m", "qddd": "rad/s^3"}


def _new_figure(width: float, height: float) -> Figure:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), dpi=_DPI)
    FigureCanvasAgg(fig)
    return fig


def _locator(**options: Any) -> Any:
    """matplotlib's MaxNLocator(**options)."""
    from matplotlib.ticker import MaxNLocator

    return MaxNLocator(**options)


def _null_locator() -> Any:
    from matplotlib.ticker import NullLocator

    return NullLocator()


def _title(name: str | None, what: str) -> str:
    """A figure's title: the robot / configuration it shows, then what it shows."""
    return f"{name}: {what}" if name else what


def _layout(
    fig: Figure,
    left: float = 0.8,
    right: float = 0.2,
    bottom: float = 0.5,
    top: float = 0.45,
    wgap: float = 0.0,
    hgap: float = 0.0,
    grid: tuple[int, int] = (1, 1),
) -> None:
    """Fixed margins and gaps between the axes of a rows x cols ``grid``, in inches (no tight_layout:
    it draws the figure once more only to measure it)."""
    w, h = fig.get_size_inches()
    rows, cols = grid
    aw = (w - left - right - (cols - 1) * wgap) / cols
    ah = (h - top - bottom - (rows - 1) * hgap) / rows
    fig.subplots_adjust(
        left=left / w,
        right=1 - right / w,
        bottom=bottom / h,
        top=1 - top / h,
        wspace=wgap / aw,
        hspace=hgap / ah,
    )


def _few_ticks(ax: Any, bins: int = 5) -> None:
    """At most ``bins`` + 1 ticks per axis: readable labels, and fewer artists to draw."""
    ax.xaxis.set_major_locator(_locator(nbins=bins))
    ax.yaxis.set_major_locator(_locator(nbins=bins))


def decimate(x: Any, y: Any, columns: int = _COLUMNS) -> tuple[np.ndarray, np.ndarray]:
    """(x, y) reduced to the first, smallest and largest sample of each of ``columns`` runs of samples,
    and the last sample: what a line of that many pixel columns shows, its extremes (the peaks) kept
    exactly. Lines of at most 2 ``columns`` points are returned as they are."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    k = len(y)
    if k <= 2 * columns:
        return x, y
    m = -(-k // columns)
    padded = np.concatenate([y, np.full(columns * m - k, y[-1])]).reshape(columns, m)
    base = np.arange(columns) * m
    idx = np.concatenate([base, base + padded.argmin(axis=1), base + padded.argmax(axis=1), [k - 1]])
    idx = np.unique(np.clip(idx, 0, k - 1))
    return x[idx], y[idx]


def _line(ax: Any, x: Any, y: Any, *args: Any, **kwargs: Any) -> Any:
    """ax.plot of a decimated line (see :func:`decimate`)."""
    return ax.plot(*decimate(x, y), *args, **kwargs)


def _save(fig: Figure, path: str | Path) -> Path:
    """Write the figure atomically: replaced whole or not at all, like the data files."""
    path = Path(path)
    with atomic_write(path, "wb") as f:
        fig.savefig(f, format="png", pil_kwargs=_PIL_KWARGS)
    return path


def binding_label(binding: Mapping) -> str:
    """The legend entry of the binding point, e.g. ``"binding: qdd of joint 1, ratio 1.0000 at
    t = 7.880 s"``."""
    return (
        f"binding: {binding['quantity']} of joint {int(binding['joint']) + 1}, "
        f"ratio {float(binding['ratio']):.4f} at t = {float(binding['t']):.3f} s"
    )


__all__ += ["binding_label"]


def fig_convergence(
    histories: Sequence[np.ndarray],
    path: str | Path,
    labels: Sequence[str] | None = None,
    name: str | None = None,
) -> Path:
    """Fig. 4: global-best fitness of every run against the iteration.

    Parameters
    ----------
    histories : sequence of array (N+1,)
        Global-best fitness after iterations 0..N, one array per run.
    path : str or pathlib.Path
        Output PNG.
    labels : sequence of str, optional
        Legend entry per run (default "run 1", "run 2", ...).
    name : str, optional
        The robot / configuration, first in the title.

    Returns
    -------
    pathlib.Path
    """
    fig = _new_figure(6.4, 4.0)
    ax = fig.add_subplot(1, 1, 1)
    finite_all = []
    for i, h in enumerate(histories):
        h = np.asarray(h, dtype=float)
        label = labels[i] if labels is not None else f"run {i + 1}"
        ax.plot(np.arange(len(h)), h, marker=".", markersize=3, linewidth=1.2, label=label)
        finite_all.append(h[np.isfinite(h)])
    values = np.concatenate(finite_all) if finite_all else np.array([])
    if values.size and values.min() > 0 and values.max() / values.min() > 100:
        ax.set_yscale("log")
    else:
        ax.yaxis.set_major_locator(_locator(nbins=5))
    ax.xaxis.set_major_locator(_locator(nbins=6, integer=True))
    ax.set_xlabel("iteration j")
    ax.set_ylabel("fitness of global best")
    ax.set_title(_title(name, "PSO convergence"), y=1.0)
    ax.grid(True, alpha=0.3)
    ax.legend()
    _layout(fig)
    return _save(fig, path)


def fig_joint_states(
    trajectory: Any,
    limits: Mapping[str, np.ndarray],
    out_dir: str | Path,
    prefix: str = "joint_states",
    joints_per_figure: int = 2,
    name: str | None = None,
    binding: Mapping | None = None,
    figures: Sequence[int] | None = None,
) -> list[Path]:
    """Figs. 5-7: q, qd, qdd and tau of each joint against time, with the +-limits dashed red; with a
    ``"qddd"`` (jerk) limit in ``limits`` also a 5th row, the joint jerk qddd.

    Each limit is named in the panel's legend (``"limit ±3.14 rad/s"``); one the curve stays below
    LIMIT_IN_VIEW of is off scale (``"limit ±3.14 rad/s off scale (peak 3.2% of it)"``, the axis fits
    the data). A joint whose q stays within MOTIONLESS_TOL of q0 is drawn flat (q = q0, qd = qdd =
    qddd = 0) and its q line labelled ``"joint j does not move (q = q0 rad)"``. ``binding`` is marked
    on its panel at (t, ratio x limit with the sign of the curve at t).

    Parameters
    ----------
    trajectory : Trajectory
        Samples x joints arrays ``t, q, qd, qdd, tau``.
    limits : Mapping
        ``"qd"`` [rad/s], ``"qdd"`` [rad/s^2], ``"tau"`` [N m] -> (n,) limits; optional ``"q_min"``,
        ``"q_max"`` [rad] (drawn where finite); optional ``"qddd"`` [rad/s^3] (the jerk limit: adds
        the jerk row, from ``trajectory.qddd``).
    out_dir : str or pathlib.Path
        Directory of the PNG files.
    prefix : str
        File name prefix; files are ``{prefix}_{j}_{k}.png`` with 1-based joint numbers.
    joints_per_figure : int
        Joints side by side in one figure (2 as in the paper).
    name : str, optional
        The robot / configuration, first in the title.
    binding : Mapping, optional
        ``quantity``, ``joint`` (0-based), ``ratio``, ``t`` [s] of the binding constraint.
    figures : sequence of int, optional
        Only these figures (0-based: 0 is joints 1 and 2 with 2 joints a figure), to draw in parallel.

    Returns
    -------
    list of pathlib.Path
    """
    t = np.asarray(trajectory.t, dtype=float)
    data, rows = _joint_state_rows(trajectory, limits)
    n = data["q"].shape[1]
    groups = [list(range(f, min(f + joints_per_figure, n))) for f in range(0, n, joints_per_figure)]
    paths = []
    for i, joints in enumerate(groups):
        if figures is not None and i not in figures:
            continue
        fig = _joint_state_figure(t, data, rows, joints, limits, name, binding)
        stem = "_".join(str(j + 1) for j in joints)
        paths.append(_save(fig, Path(out_dir) / f"{prefix}_{stem}.png"))
    return paths


def _joint_state_figure(
    t: np.ndarray,
    data: dict,
    rows: list,
    joints: list[int],
    limits: Mapping,
    name: str | None,
    binding: Mapping | None,
) -> Figure:
    """One figure of fig_joint_states: the rows of ``joints`` side by side."""
    fig = _new_figure(4.2 * len(joints) + 0.6, 1.9 * len(rows) + 0.8)
    axes = fig.subplots(len(rows), len(joints), squeeze=False)
    for c, j in enumerate(joints):
        still = bool(np.ptp(data["q"][:, j]) <= MOTIONLESS_TOL)
        for r, (key, ylabel, limit_key) in enumerate(rows):
            ax = axes[r][c]
            _joint_state_panel(ax, t, data[key][:, j], (key, limit_key), limits, j, still)
            if binding is not None and binding["quantity"] == key and int(binding["joint"]) == j:
                limit = np.asarray(limits[key], dtype=float)[j] if key in limits else np.inf
                _mark_binding(ax, t, data[key][:, j], binding, limit)
            _panel_frame(ax, ylabel, t, last=r == len(rows) - 1)
        axes[0][c].set_title(f"joint {j + 1}" + (" (does not move)" if still else ""), y=1.0)
    what = "joint " + " and ".join(str(j + 1) for j in joints) + ": " + ", ".join(k for k, _, _ in rows)
    fig.suptitle(_title(name, what + " against t"), fontsize="medium")
    _layout(fig, left=0.75, top=0.6, wgap=0.85, hgap=0.15, grid=(len(rows), len(joints)))
    return fig


def _panel_frame(ax: Any, ylabel: str, t: np.ndarray, last: bool, legend: bool = True) -> None:
    """Labels, grid, ticks and (with ``legend``) the legend of one panel against time, in the corner
    the curves leave free; the time axis labelled on the last row."""
    ax.set_ylabel(ylabel)
    ax.set_xlim(float(t[0]), float(t[-1]))
    _few_ticks(ax, 4)
    ax.grid(True, alpha=0.3)
    if last:
        ax.set_xlabel("t [s]")
    else:  # no x ticks (unlabelled, each one 5 artists to make): the time grid as one collection
        ax.xaxis.set_major_locator(_null_locator())
        grid = _locator(nbins=4).tick_values(float(t[0]), float(t[-1]))
        grid = grid[(grid >= t[0]) & (grid <= t[-1])]
        ax.vlines(grid, 0, 1, transform=ax.get_xaxis_transform(), **_TIME_GRID)
    if legend and ax.get_legend_handles_labels()[0]:
        lg = ax.legend(loc="upper right", fontsize=7, framealpha=0.8, handlelength=1.5)
        box = lg.get_window_extent(ax.figure.canvas.get_renderer()).transformed(ax.transAxes.inverted())
        lg.set_loc(quiet_corner(ax, box.width, box.height))


#: The places quiet_corner chooses from, in order of preference, as (name, x, y): where the legend's
#: box starts in axes fractions (0: at the left / bottom edge, 1: at the right / top, 0.5: centred).
_CORNERS = (
    ("upper right", 1.0, 1.0),
    ("upper left", 0.0, 1.0),
    ("lower right", 1.0, 0.0),
    ("lower left", 0.0, 0.0),
    ("upper center", 0.5, 1.0),
    ("lower center", 0.5, 0.0),
    ("center right", 1.0, 0.5),
    ("center left", 0.0, 0.5),
)


def quiet_corner(ax: Any, width: float = 0.45, height: float = 0.4) -> str:
    """Where in ``ax`` a legend box of ``width`` x ``height`` (axes fractions) covers the fewest points
    of the data lines: a cheap ``loc="best"`` (matplotlib's tests every segment of every line against
    many places, a third of a joint-state figure's drawing time). Lines in axes coordinates (axhline:
    the limits) do not count."""
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    pts = [np.column_stack(ln.get_data()) for ln in ax.get_lines() if ln.get_transform() is ax.transData]
    xy = np.concatenate(pts).astype(float) if pts else np.empty((0, 2))
    u, v = (xy[:, 0] - x0) / (x1 - x0), (xy[:, 1] - y0) / (y1 - y0)

    def count(place: tuple) -> int:
        _, fx, fy = place
        ua, va = fx * (1 - width), fy * (1 - height)
        return int(np.count_nonzero((u >= ua) & (u <= ua + width) & (v >= va) & (v <= va + height)))

    return min(_CORNERS, key=count)[0]  # the first of the emptiest


def _joint_state_rows(trajectory: Any, limits: Mapping[str, np.ndarray]) -> tuple[dict, list]:
    """The samples x joints arrays of each row of fig_joint_states, and the rows (key, y label, limit
    key): q, qd, qdd, tau, and the jerk qddd with a jerk limit."""
    data = {k: np.asarray(getattr(trajectory, k), dtype=float) for k in ("q", "qd", "qdd", "tau")}
    rows = [
        ("q", "q [rad]", None),
        ("qd", "qd [rad/s]", "qd"),
        ("qdd", "qdd [rad/s^2]", "qdd"),
        ("tau", "tau [N m]", "tau"),
    ]
    if "qddd" in limits:
        data["qddd"] = np.asarray(trajectory.qddd, dtype=float)
        rows.append(("qddd", "qddd [rad/s^3]", "qddd"))
    return data, rows


def _joint_state_panel(
    ax: Any, t: np.ndarray, y: np.ndarray, keys: tuple, limits: Mapping, j: int, still: bool
) -> None:
    """One quantity of joint j against time, with its +-limit (or, for q, the finite joint range). A
    joint that does not move is drawn flat, and so is a curve within ZERO_TOL of 0 (rounding noise),
    each labelled; their scale is the limit's. A still joint's torque is drawn as it is (it may hold
    the joint against gravity)."""
    key, limit_key = keys
    unit = _UNITS[key]
    label = None
    if still and key == "q":
        q0 = float(y[0]) if abs(y[0]) > MOTIONLESS_TOL else 0.0
        y, label = np.full_like(y, q0), f"joint {j + 1} does not move (q = {q0:.4g} rad)"
    elif still and key != "tau":
        y, label = np.zeros_like(y), f"{key} = 0 (joint {j + 1} does not move)"
    elif key != "q" and float(np.max(np.abs(y))) <= ZERO_TOL:
        y, label = np.zeros_like(y), f"{key} = 0 (|{key}| <= {ZERO_TOL:g} {unit})"
    _line(ax, t, y, color="tab:blue", linewidth=1.2, label=label)
    if limit_key is not None and limit_key in limits:
        lim = float(np.asarray(limits[limit_key])[j])
        if np.isfinite(lim):
            _symmetric_limit(ax, y, lim, unit, in_view=label is not None)
    elif key == "q":
        _joint_range(ax, y, limits, j)
        if still:  # a flat line: every bound off scale (or none), ±0.1 rad about q0
            _fit_to(ax, y)


def _symmetric_limit(ax: Any, y: np.ndarray, lim: float, unit: str, in_view: bool = False) -> None:
    """The ±lim lines, named in the legend; off scale (the axis fitted to the data, the legend giving
    the peak's share) when the curve stays below LIMIT_IN_VIEW of the limit."""
    share = float(np.max(np.abs(y))) / lim if lim > 0 else np.inf
    label = f"limit ±{lim:.4g} {unit}"
    off = not in_view and share < LIMIT_IN_VIEW
    if off:
        label += f" off scale (peak {share:.1%} of it)"
    ax.axhline(lim, label=label, **_LIMIT_STYLE)
    ax.axhline(-lim, **_LIMIT_STYLE)
    if off:
        _fit_to(ax, y)


def _joint_range(ax: Any, q: np.ndarray, limits: Mapping, j: int) -> None:
    """The finite q_min / q_max of joint j, named in the legend; a bound further from the curve than the
    curve's own span (or any bound of a flat curve) is off scale and the axis fits the curve."""
    span = float(np.ptp(q))
    off_any = False
    for key, nearest in (("q_min", float(np.min(q))), ("q_max", float(np.max(q)))):
        if limits.get(key) is None or not np.isfinite(np.asarray(limits[key])[j]):
            continue
        value = float(np.asarray(limits[key])[j])
        off = abs(value - nearest) > span
        off_any |= off
        ax.axhline(value, label=f"{key} {value:.4g} rad" + (" off scale" if off else ""), **_LIMIT_STYLE)
    if off_any:
        _fit_to(ax, q)


def _fit_to(ax: Any, y: np.ndarray) -> None:
    """The y axis fitted to the curve (5 % margins; a flat curve gets ±max(0.1, 5 % of |y|))."""
    lo, hi = float(np.min(y)), float(np.max(y))
    pad = 0.05 * (hi - lo) if hi > lo else max(0.1, 0.05 * abs(hi))
    ax.set_ylim(lo - pad, hi + pad)


def _mark_binding(ax: Any, t: np.ndarray, y: np.ndarray, binding: Mapping, limit: float) -> None:
    """The binding point: at t, the binding ratio times ``limit`` with the sign of the curve there (the
    verification's peak: a spike between two samples, of the jerk, has it above the drawn line)."""
    tb = float(binding["t"])
    value = float(np.interp(tb, t, y))
    if np.isfinite(limit):
        value = float(np.copysign(float(binding["ratio"]) * limit, value))
    ax.plot([tb], [value], label=binding_label(binding), **_BINDING_MARK)


def fig_path_3d(
    planned: np.ndarray,
    executed: np.ndarray,
    path: str | Path,
    arrows: int = 8,
    name: str | None = None,
    binding: tuple[np.ndarray, str] | None = None,
) -> Path:
    """Fig. 8: planned path (dashed red), executed path by FK (blue), start (black star), direction.

    Parameters
    ----------
    planned : array (K, 3)
        P(s) along the trajectory [m] (drawn in mm when the path is under 0.1 m across).
    executed : array (K, 3)
        Tool position by forward kinematics of the sampled joints [m].
    path : str or pathlib.Path
        Output PNG.
    arrows : int
        Number of direction arrows along the path.
    name : str, optional
        The robot / configuration, first in the title.
    binding : (array (3,), str), optional
        The binding point P(s) [m] and its legend entry, marked with a red cross.

    Returns
    -------
    pathlib.Path
    """
    from mpl_toolkits.mplot3d import Axes3D  # noqa: F401  (registers the 3d projection)

    planned = np.asarray(planned, dtype=float)
    executed = np.asarray(executed, dtype=float)
    # a path under 0.1 m across in mm: its ticks read 2.4, 3.2 rather than 0.0024, 0.0032
    unit, k = ("mm", 1e3) if np.max(np.ptp(np.vstack([planned, executed]), axis=0)) < 0.1 else ("m", 1.0)
    planned, executed = k * planned, k * executed
    fig = _new_figure(6.4, 5.6)
    ax = fig.add_subplot(1, 1, 1, projection="3d")
    step = max(1, len(planned) // (2 * _COLUMNS))  # a smooth curve: every step-th sample is enough
    ax.plot(*planned[::step].T, color="red", linestyle="--", linewidth=1.5, label="planned path")
    ax.plot(*executed[::step].T, color="tab:blue", linewidth=1.0, label="executed path (FK)")
    ax.scatter(*executed[0], color="black", marker="*", s=120, label="start", depthshade=False)
    if binding is not None:
        ax.scatter(
            *(k * np.asarray(binding[0], dtype=float)), color="red", marker="X", s=90, label=binding[1]
        )
    _direction_arrows(ax, planned, arrows)
    ax.set_title(_title(name, "path of the end effector"))
    _cube_axes(ax, np.vstack([planned, executed]), unit)
    ax.legend(loc="upper left", fontsize="small")
    _layout(fig, left=0.2, right=0.2, bottom=0.2, top=0.45)
    return _save(fig, path)


def _cube_axes(ax: Any, points: np.ndarray, unit: str) -> None:
    """Equal scales on x, y, z about the points' centre (a cube, so the path is not distorted), each
    axis labelled with ``unit`` and at most 5 ticks (3-D ticks crowd: fewer keep them apart)."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    centre, half = (lo + hi) / 2, max(float(np.max(hi - lo)) / 2, 1e-3)
    axes = (ax.xaxis, ax.yaxis, ax.zaxis)
    setters = (ax.set_xlim, ax.set_ylim, ax.set_zlim)
    labels = (ax.set_xlabel, ax.set_ylabel, ax.set_zlabel)
    for axis, set_lim, set_label, c, letter in zip(axes, setters, labels, centre, "xyz"):
        set_lim(c - half, c + half)
        set_label(f"{letter} [{unit}]", labelpad=8)
        axis.set_major_locator(_locator(nbins=4))


def _direction_arrows(ax: Any, planned: np.ndarray, arrows: int) -> None:
    """``arrows`` orange arrows along the planned path, in its direction of travel."""
    k = len(planned)
    if k <= 2 or arrows <= 0:
        return
    span = float(np.max(np.ptp(planned, axis=0))) or 1.0
    idx = np.linspace(0, k - 2, arrows + 1, dtype=int)[:-1] + max(1, k // (4 * arrows))
    idx = np.clip(idx, 0, k - 2)
    d = planned[idx + 1] - planned[idx]
    norm = np.linalg.norm(d, axis=1, keepdims=True)
    norm[norm == 0] = 1.0
    d = d / norm * 0.08 * span
    ax.quiver(*planned[idx].T, *d.T, color="orange", linewidth=2.0, arrow_length_ratio=0.5, label="direction")


def _mark_switching(ax: Any, switching_times: Sequence[float]) -> None:
    for tk in list(switching_times)[1:-1]:
        ax.axvline(float(tk), color="gray", linestyle=":", linewidth=0.8)


def _binding_time(ax: Any, binding: Mapping | None, label: bool) -> None:
    """The binding instant as a dash-dotted red vertical line (in the legend when ``label``)."""
    if binding is not None:
        ax.axvline(float(binding["t"]), label=binding_label(binding) if label else None, **_BINDING_LINE)


def _time_panel(
    ax: Any,
    t: np.ndarray,
    ylabel: str,
    binding: Mapping | None,
    label_binding: bool = True,
    last: bool = True,
    legend: bool = True,
) -> None:
    """The frame of a panel against time (fig_profile, fig_tool_speed, fig_utilisation): the binding
    instant (in the legend with ``label_binding``), then :func:`_panel_frame`."""
    _binding_time(ax, binding, label=label_binding)
    _panel_frame(ax, ylabel, t, last=last, legend=legend)


def fig_profile(
    trajectory: Any,
    switching_times: Sequence[float],
    path: str | Path,
    name: str | None = None,
    binding: Mapping | None = None,
) -> Path:
    """Fig. 2: path acceleration, speed, position and jerk against time, switching times marked.

    Parameters
    ----------
    trajectory : Trajectory
        ``t, s, sd, sdd, sddd`` arrays.
    switching_times : sequence of 8 floats
        t_0 = 0, t_1 ... t_7 = t_f [s].
    path : str or pathlib.Path
        Output PNG.
    name : str, optional
        The robot / configuration, first in the title.
    binding : Mapping, optional
        The binding constraint (``quantity``, ``joint``, ``ratio``, ``t``): its instant marked.

    Returns
    -------
    pathlib.Path
    """
    t = np.asarray(trajectory.t, dtype=float)
    rows = [
        ("sdd", "sdd [m/s^2]"),
        ("sd", "sd [m/s]"),
        ("s", "s [m]"),
        ("sddd", "jerk [m/s^3]"),
    ]
    fig = _new_figure(6.4, 8.0)
    axes = fig.subplots(len(rows), 1, squeeze=False)
    for r, (key, label) in enumerate(rows):
        ax = axes[r][0]
        _line(ax, t, np.asarray(getattr(trajectory, key), dtype=float), color="tab:blue", linewidth=1.2)
        _mark_switching(ax, switching_times)
        _time_panel(ax, t, label, binding, label_binding=r == 0, last=r == len(rows) - 1)
    axes[0][0].set_title(_title(name, "path profile (switching times dotted)"), fontsize="medium", y=1.0)
    _layout(fig, left=0.85, top=0.4, hgap=0.15, grid=(len(rows), 1))
    return _save(fig, path)


def fig_tool_speed(
    trajectory: Any,
    switching_times: Sequence[float],
    path: str | Path,
    name: str | None = None,
    binding: Mapping | None = None,
) -> Path:
    """Tool speed against time, with the uniform-speed section [t_3, t_4] shaded.

    Parameters
    ----------
    trajectory : Trajectory
        ``t``, ``tool_speed`` (by the Jacobian of the sampled joints) and ``sd`` (planned).
    switching_times : sequence of 8 floats
        t_0 ... t_7 [s].
    path : str or pathlib.Path
        Output PNG.
    name : str, optional
        The robot / configuration, first in the title.
    binding : Mapping, optional
        The binding constraint (``quantity``, ``joint``, ``ratio``, ``t``): its instant marked.

    Returns
    -------
    pathlib.Path
    """
    t = np.asarray(trajectory.t, dtype=float)
    fig = _new_figure(6.4, 3.8)
    ax = fig.add_subplot(1, 1, 1)
    T = [float(x) for x in switching_times]
    ax.axvspan(T[3], T[4], color="green", alpha=0.12, label="uniform speed section")
    sd, v = (np.asarray(getattr(trajectory, k), dtype=float) for k in ("sd", "tool_speed"))
    _line(ax, t, sd, color="red", linestyle="--", linewidth=1.0, label="planned path speed")
    _line(ax, t, v, color="tab:blue", linewidth=1.2, label="tool speed (executed)")
    _time_panel(ax, t, "speed [m/s]", binding)
    ax.set_title(_title(name, "tool speed"), y=1.0)
    _layout(fig)
    return _save(fig, path)


#: The rows of fig_utilisation, in the joint-state figures' order (those of ``ratios`` it has).
_UTILISATION_ROWS = ("qd", "qdd", "tau", "qddd")


def fig_utilisation(
    t: Any,
    ratios: Mapping[str, np.ndarray],
    limits: Mapping[str, np.ndarray],
    path: str | Path,
    name: str | None = None,
    binding: Mapping | None = None,
) -> Path:
    """Limit utilisation: |value| / limit of every joint against time, one panel per quantity (qd,
    qdd, tau, and qddd with a jerk limit), so that a plan far below its limits (process speeds) is
    not drawn as flat lines under the limit lines of the joint-state figures.

    One legend, right of the panels, names each joint's colour and its limits (``"joint 1: 1 rad/s,
    1.5 rad/s^2, 10 N m"``, in the panels' order; a limit that is not finite is left out, and so is
    that joint's line in its panel), the limit, the dashed red line at ratio 1 (``"limit (ratio
    1)"``), and the binding instant, a dash-dotted red line in every panel (the binding point a hollow
    circle in its quantity's panel, at the binding ratio: the verification's peak, which a spike
    between two samples may put above the drawn line). A panel whose peak stays below LIMIT_IN_VIEW of
    the limit is scaled to the data and says so (``"limit (ratio 1) off scale (peak 2.0% of it)"``).
    Each line is labelled ``"joint 1 (limit 1 rad/s)"`` (not drawn). The figure is as wide as the
    panels and the legend beside them.

    Parameters
    ----------
    t : array (K,)
        Sample times [s].
    ratios : Mapping
        Quantity -> (K, n) |value| / limit (:func:`tetraj.html_report.limit_ratios`).
    limits : Mapping
        Quantity -> (n,) limits (SI), named in the legend.
    path : str or pathlib.Path
        Output PNG.
    name : str, optional
        The robot / configuration, first in the title.
    binding : Mapping, optional
        ``quantity``, ``joint`` (0-based), ``ratio``, ``t`` [s] of the binding constraint.

    Returns
    -------
    pathlib.Path
    """
    t = np.asarray(t, dtype=float)
    rows = [q for q in _UTILISATION_ROWS if q in ratios]
    left, panel, height, top = 0.75, 5.3, 1.9 * len(rows) + 0.9, 0.35  # [in]
    fig = _new_figure(9.0, height)
    axes = fig.subplots(len(rows), 1, squeeze=False)[:, 0]
    for r, (ax, q) in enumerate(zip(axes, rows)):
        in_view = _utilisation_panel(ax, t, q, np.asarray(ratios[q], dtype=float), limits[q], binding)
        _time_panel(ax, t, f"|{q}| / limit", binding, last=r == len(rows) - 1, legend=False)
        if in_view:  # 0, 0.5, 1: three ticks (the 4 of MaxNLocator fall on 0.3, 0.6, 0.9)
            ax.set_yticks(np.arange(0.0, ax.get_ylim()[1], 0.5))
    legend = _utilisation_legend(fig, axes, rows, limits, (left + panel + 0.1, height - top))
    # the figure as wide as the panels and the legend beside them (its labels' lengths vary)
    right = 0.2 + legend.get_window_extent(fig.canvas.get_renderer()).width / fig.dpi
    fig.set_size_inches(left + panel + right, height)
    axes[0].set_title(_title(name, "limit utilisation: |value| / limit per joint"), fontsize="medium", y=1.0)
    _layout(fig, left=left, right=right, top=top, hgap=0.15, grid=(len(rows), 1))
    return _save(fig, path)


def _utilisation_legend(fig: Figure, axes: Any, rows: Sequence[str], limits: Mapping, anchor: tuple) -> Any:
    """fig_utilisation's one legend, its upper left corner at ``anchor`` (inches from the figure's lower
    left): the first line of each joint (its gid) named with its limits, then the limit and the binding
    instant."""
    handles: dict[Any, Any] = {}
    for ax in axes:
        for line in ax.get_lines():
            if not line.get_label().startswith("_"):  # matplotlib's "_child3": not for a legend
                handles.setdefault(line.get_gid() if line.get_gid() is not None else line.get_label(), line)
    labels = [_joint_limits(j, rows, limits) if isinstance(j, int) else j for j in handles]
    return fig.legend(
        list(handles.values()),
        labels,
        loc="upper left",
        bbox_to_anchor=anchor,
        bbox_transform=fig.dpi_scale_trans,
        borderaxespad=0.0,
        fontsize=7,
    )


def _joint_limits(j: int, rows: Sequence[str], limits: Mapping) -> str:
    """The legend entry of joint j in fig_utilisation: its finite limits, in the panels' order."""
    parts = [f"{float(limits[q][j]):.4g} {_UNITS[q]}" for q in rows if np.isfinite(limits[q][j])]
    return f"joint {j + 1}: " + ", ".join(parts)


def _utilisation_panel(
    ax: Any, t: np.ndarray, q: str, ratio: np.ndarray, limit: Any, binding: Mapping | None
) -> bool:
    """The ratio of each joint with a finite limit (its gid the joint), the limit at 1 (off scale
    below LIMIT_IN_VIEW, said in the panel) and the binding instant (with its point in the binding
    quantity's panel). Returns whether the limit is in view."""
    limit = np.asarray(limit, dtype=float)
    joints = [j for j in range(ratio.shape[1]) if np.isfinite(limit[j]) and limit[j] > 0]
    for j in joints:
        label = f"joint {j + 1} (limit {limit[j]:.4g} {_UNITS[q]})"
        (line,) = _line(ax, t, ratio[:, j], color=f"C{j % 10}", linewidth=1.1, label=label)
        line.set_gid(j)
    peak = float(np.max(ratio[:, joints])) if joints else 0.0
    ax.axhline(1.0, label="limit (ratio 1)", **_LIMIT_STYLE)
    in_view = peak >= LIMIT_IN_VIEW
    if in_view:
        ax.set_ylim(0.0, 1.05 * max(1.0, peak))
    else:
        ax.set_ylim(0.0, 1.1 * peak if peak > 0 else 1.0)
        note = f"limit (ratio 1) off scale (peak {peak:.1%} of it)"
        ax.text(0.01, 0.96, note, transform=ax.transAxes, va="top", fontsize=7, color="red")
    if binding is not None and binding["quantity"] == q:
        # at the verification's ratio: a jerk spike narrower than the samples' spacing has its peak
        # between two samples, where the drawn line does not reach it
        ax.plot([float(binding["t"])], [float(binding["ratio"])], **_BINDING_MARK)
    return in_view


__all__ += ["fig_utilisation"]


def fig_speed_comparison(
    curves: Sequence[tuple[str, np.ndarray, np.ndarray]],
    path: str | Path,
    bound: tuple[np.ndarray, np.ndarray] | None = None,
    name: str | None = None,
) -> Path:
    """Path speed ṡ against arc length s for several timings of one path, overlaid.

    Parameters
    ----------
    curves : sequence of (label, s (K,), sd (K,))
        Each timing: arc length [m] and path speed [m/s].
    path : str or pathlib.Path
        Output PNG.
    bound : (s (M,), sd (M,)), optional
        The joint-speed bound on ṡ, drawn dashed.
    name : str, optional
        The robot / configuration, first in the title.

    Returns
    -------
    pathlib.Path
    """
    fig = _new_figure(7.2, 4.0)
    ax = fig.add_subplot(1, 1, 1)
    if bound is not None:
        ax.plot(np.asarray(bound[0]), np.asarray(bound[1]), label="joint speed limit on ṡ", **_LIMIT_STYLE)
    for label, s, sd in curves:
        ax.plot(np.asarray(s, dtype=float), np.asarray(sd, dtype=float), linewidth=1.3, label=label)
    tops = [float(np.max(sd)) for _, _, sd in curves]
    if tops:
        ax.set_ylim(0.0, 1.25 * max(tops))
    ax.set_xlabel("s [m]")
    ax.set_ylabel("ṡ [m/s]")
    ax.set_title(_title(name, "path speed along the path"))
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    fig.tight_layout()
    return _save(fig, path)


__all__ += ["fig_speed_comparison"]


def fig_corner_comparison(
    curves: Sequence[tuple[str, Any]],
    joint: int,
    limits: Mapping[str, np.ndarray],
    path: str | Path,
    name: str | None = None,
) -> Path:
    """q̈ and joint jerk of one joint against time for plans that differ in their corner blend
    (``tetraj plan --compare-corners``): the jerk is d q̈ / dt of the sampled trajectory (central
    differences), which shows a curvature jump's step in q̈ as a spike of about step / dt.

    Parameters
    ----------
    curves : sequence of (label, Trajectory)
        The direct-mode trajectories, one per corner blend.
    joint : int
        0-based joint (the binding one).
    limits : Mapping
        ``"qdd"`` and optionally ``"qddd"`` (n,) limits, drawn dashed red where finite.
    path : str or pathlib.Path
        PNG file.
    name : str, optional
        The robot / configuration, first in the title.
    """
    fig = _new_figure(8.0, 5.6)
    axes = fig.subplots(2, 1, sharex=True)
    for label, tr in curves:
        t = np.asarray(tr.t, dtype=float)
        qdd = np.asarray(tr.qdd, dtype=float)[:, joint]
        axes[0].plot(t, qdd, linewidth=1.1, label=label)
        axes[1].plot(t, np.gradient(qdd, t), linewidth=1.1, label=label)
    for ax, key, ylabel in ((axes[0], "qdd", "qdd [rad/s^2]"), (axes[1], "qddd", "jerk [rad/s^3]")):
        lim = limits.get(key)
        if lim is not None and np.isfinite(np.asarray(lim)[joint]):
            ax.axhline(float(np.asarray(lim)[joint]), **_LIMIT_STYLE)
            ax.axhline(-float(np.asarray(lim)[joint]), **_LIMIT_STYLE)
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
    jerk_lim = limits.get("qddd")
    if jerk_lim is not None and np.isfinite(np.asarray(jerk_lim)[joint]):
        top = 4.0 * float(np.asarray(jerk_lim)[joint])
        axes[1].set_ylim(-top, top)  # a step's spike (~ step / dt) would hide the rest
        axes[1].set_title("spikes at curvature jumps clipped at 4x the limit", fontsize="small")
    axes[0].set_title(_title(name, f"joint {joint + 1}: corner blends compared"))
    axes[1].set_xlabel("t [s]")
    axes[0].legend(fontsize="small")
    fig.tight_layout()
    return _save(fig, path)


__all__ += ["fig_corner_comparison"]


def front_figure(points: Mapping[str, Sequence[float]], marked_w2: float, name: str | None = None) -> Figure:
    """The time-energy front: t_f against J_e of the plans for each weight w2 (``points``: lists
    ``w2``, ``t_f``, ``J_e`` ordered by w2), the plan of ``marked_w2`` (the paper's weight) marked.

    The first line of the axes is the front, the second the marked plan (if it is among the points).
    At most 5 ticks an axis, so that long labels (t_f to 9 decimals) do not overlap.
    """
    fig = _new_figure(7.0, 4.8)
    ax = fig.add_subplot(1, 1, 1)
    w2, t_f, J_e = (list(points[k]) for k in ("w2", "t_f", "J_e"))
    ax.plot(J_e, t_f, "o-", color="tab:blue", label="optimal plans")
    labels: dict[tuple[float, float], list[str]] = {}  # one label per point: plans that coincide share it
    for w, x, y in zip(w2, J_e, t_f):
        labels.setdefault((x, y), []).append(f"{w:.3g}")
    for (x, y), ws in labels.items():
        ax.annotate("w2 = " + ", ".join(ws), (x, y), textcoords="offset points", xytext=(6, 4), fontsize=8)
    mark = [i for i, w in enumerate(w2) if w == marked_w2]
    if mark:
        i = mark[0]
        label = f"paper's weights (w2 = {marked_w2:g})"
        ax.plot([J_e[i]], [t_f[i]], "*", color="tab:red", markersize=14, label=label)
    ax.set_xlabel("J_e = ∫ τᵀτ dt [N² m² s]")
    ax.set_ylabel("t_f [s]")
    ax.ticklabel_format(useOffset=False)
    _few_ticks(ax, 4)
    if t_f:
        spans = f"t_f {min(t_f):.6g} ... {max(t_f):.6g} s, J_e {min(J_e):.6g} ... {max(J_e):.6g} N² m² s"
        ax.text(0.02, 0.02, spans, transform=ax.transAxes, fontsize=8, color="0.3")
    ax.set_title(_title(name, "time-energy front (w1 fixed, w2 swept)"))
    _note_flat_front(ax, t_f)
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()  # the tick labels' width varies with the data: measured, not fixed margins
    return fig


#: A front whose t_f spans at most this [s] has no trade-off to show.
FLAT_FRONT_TOL = 1e-9


def _note_flat_front(ax: Any, t_f: Sequence[float]) -> None:
    """A front with t_f constant within FLAT_FRONT_TOL says so, on readable ticks (1 ms either side),
    instead of stretching rounding noise into a steep 'trade-off'."""
    if len(t_f) < 2 or max(t_f) - min(t_f) > FLAT_FRONT_TOL:
        return
    mid = 0.5 * (max(t_f) + min(t_f))
    ax.set_ylim(mid - 1e-3, mid + 1e-3)
    ax.text(
        0.5,
        0.6,
        f"t_f constant within {FLAT_FRONT_TOL:g} s: no trade-off over these w2",
        transform=ax.transAxes,
        ha="center",
        fontsize=10,
        color="tab:red",
    )


def fig_front(
    points: Mapping[str, Sequence[float]], marked_w2: float, path: str | Path, name: str | None = None
) -> Path:
    """:func:`front_figure` written to ``path``."""
    return _save(front_figure(points, marked_w2, name), path)


def draw_all(jobs: Sequence[Callable[[], Any]], weights: Sequence[float] | None = None) -> list:
    """Run the figure ``jobs`` (each draws and saves figures and returns what it wrote) and return
    their results in order. Where the machine has a second core and ``os.fork``, a forked child draws
    half of the jobs while this process draws the others: matplotlib holds the GIL, so threads would
    not help. matplotlib is imported before the fork, once for both (0.25-0.3 s of CPU). The halves
    are every second job, or with ``weights`` (each job's relative cost) the heaviest first, each to
    the lighter half (this process's on a tie). A child that fails in any way has its jobs run again
    here, so that the error (if it was not the fork's) is raised in this process, with its
    traceback."""
    if len(jobs) < 2 or not hasattr(os, "fork") or _cores() < 2:
        return [job() for job in jobs]
    _import_matplotlib()  # once, before the fork: the child inherits it instead of importing it again
    results: list[Any] = [None] * len(jobs)
    theirs = _halve(weights) if weights is not None else list(range(1, len(jobs), 2))
    mine = [i for i in range(len(jobs)) if i not in theirs]
    read_end, write_end = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: draw, send the results, leave without Python's clean-up
        code = 1
        try:
            os.close(read_end)
            with os.fdopen(write_end, "w", encoding="utf-8") as pipe:
                json.dump([_to_json(jobs[i]()) for i in theirs], pipe)
            code = 0
        finally:
            os._exit(code)
    os.close(write_end)
    try:
        for i in mine:
            results[i] = jobs[i]()
        with os.fdopen(read_end, "r", encoding="utf-8") as pipe:
            data = pipe.read()
    except BaseException:
        os.kill(pid, signal.SIGTERM)
        raise
    finally:
        _, status = os.waitpid(pid, 0)
    try:
        received = _from_json(json.loads(data)) if os.waitstatus_to_exitcode(status) == 0 else None
    except Exception:
        received = None
    for k, i in enumerate(theirs):
        results[i] = received[k] if received is not None else jobs[i]()
    return results


def _import_matplotlib() -> None:
    """Import what every figure needs (the Figure, the Agg canvas, the tick locators, the 3-D axes)."""
    from matplotlib.backends import backend_agg  # noqa: F401
    from matplotlib.figure import Figure  # noqa: F401
    from matplotlib.ticker import MaxNLocator  # noqa: F401
    from mpl_toolkits.mplot3d import Axes3D  # noqa: F401


def _to_json(x: Any) -> Any:
    """What a figure job returns (a Path, a list of them, a number), as JSON for the pipe from the
    drawing child (no pickle: nothing is evaluated on reading)."""
    if isinstance(x, Path):
        return {"path": str(x)}
    return [_to_json(v) for v in x] if isinstance(x, (list, tuple)) else x


def _from_json(x: Any) -> Any:
    """The inverse of _to_json (tuples come back as lists)."""
    if isinstance(x, dict):
        return Path(x["path"])
    return [_from_json(v) for v in x] if isinstance(x, list) else x


def _halve(weights: Sequence[float]) -> list[int]:
    """The indices of the jobs of the second half (the child's): the heaviest job first, each to the
    half with the smaller sum so far (the first half on a tie)."""
    sums, theirs = [0.0, 0.0], []
    for i in sorted(range(len(weights)), key=lambda k: -weights[k]):
        side = int(sums[1] < sums[0])
        sums[side] += weights[i]
        if side:
            theirs.append(i)
    return sorted(theirs)


def _cores() -> int:
    """The cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


__all__ += ["draw_all"]
