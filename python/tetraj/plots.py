"""Figures of the paper (Figs. 2, 4-8) as PNG files.

Every function takes already computed data (a :class:`tetraj.Trajectory`, histories, switching
times) and an output path, draws with matplotlib's Agg canvas (no display, no pyplot state) and
returns the path(s) written. Nothing here computes kinematics.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .export import atomic_write

__all__ = [
    "fig_convergence",
    "fig_joint_states",
    "fig_path_3d",
    "fig_profile",
    "fig_tool_speed",
    "front_figure",
    "fig_front",
]

_LIMIT_STYLE = {"color": "red", "linestyle": "--", "linewidth": 1.0}
_DPI = 110


def _new_figure(width: float, height: float) -> Figure:
    fig = Figure(figsize=(width, height), dpi=_DPI)
    FigureCanvasAgg(fig)
    return fig


def _save(fig: Figure, path: str | Path) -> Path:
    """Write the figure atomically: replaced whole or not at all, like the data files."""
    path = Path(path)
    with atomic_write(path, "wb") as f:
        fig.savefig(f, format="png")
    return path


def fig_convergence(
    histories: Sequence[np.ndarray], path: str | Path, labels: Sequence[str] | None = None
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
    ax.set_xlabel("iteration j")
    ax.set_ylabel("fitness of global best")
    ax.set_title("PSO convergence")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    return _save(fig, path)


def fig_joint_states(
    trajectory: Any,
    limits: Mapping[str, np.ndarray],
    out_dir: str | Path,
    prefix: str = "joint_states",
    joints_per_figure: int = 2,
) -> list[Path]:
    """Figs. 5-7: q, qd, qdd and tau of each joint against time, with the +-limits dashed red; with a
    ``"qddd"`` (jerk) limit in ``limits`` also a 5th row, the joint jerk qddd.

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

    Returns
    -------
    list of pathlib.Path
    """
    t = np.asarray(trajectory.t, dtype=float)
    data, rows = _joint_state_rows(trajectory, limits)
    n = data["q"].shape[1]
    out_dir = Path(out_dir)
    paths = []
    for first in range(0, n, joints_per_figure):
        joints = list(range(first, min(first + joints_per_figure, n)))
        fig = _new_figure(4.2 * len(joints) + 0.6, 2.25 * len(rows))
        axes = fig.subplots(len(rows), len(joints), sharex=True, squeeze=False)
        for c, j in enumerate(joints):
            for r, (key, ylabel, limit_key) in enumerate(rows):
                _joint_state_panel(axes[r][c], t, data[key][:, j], key, limit_key, limits, j)
                axes[r][c].set_ylabel(ylabel)
                if r == 0:
                    axes[r][c].set_title(f"joint {j + 1}")
            axes[-1][c].set_xlabel("t [s]")
        fig.tight_layout()
        name = "_".join(str(j + 1) for j in joints)
        paths.append(_save(fig, out_dir / f"{prefix}_{name}.png"))
    return paths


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
    ax: Any, t: np.ndarray, y: np.ndarray, key: str, limit_key: str | None, limits: Mapping, j: int
) -> None:
    """One quantity of joint j against time, with its +-limit (or, for q, the finite joint range)."""
    ax.plot(t, y, color="tab:blue", linewidth=1.2)
    if limit_key is not None and limit_key in limits:
        lim = float(np.asarray(limits[limit_key])[j])
        if np.isfinite(lim):
            ax.axhline(lim, **_LIMIT_STYLE)
            ax.axhline(-lim, **_LIMIT_STYLE)
    elif key == "q":
        for name in ("q_min", "q_max"):
            if limits.get(name) is not None and np.isfinite(np.asarray(limits[name])[j]):
                ax.axhline(float(np.asarray(limits[name])[j]), **_LIMIT_STYLE)
    ax.grid(True, alpha=0.3)


def fig_path_3d(planned: np.ndarray, executed: np.ndarray, path: str | Path, arrows: int = 8) -> Path:
    """Fig. 8: planned path (dashed red), executed path by FK (blue), start (black star), direction.

    Parameters
    ----------
    planned : array (K, 3)
        P(s) along the trajectory [m].
    executed : array (K, 3)
        Tool position by forward kinematics of the sampled joints [m].
    path : str or pathlib.Path
        Output PNG.
    arrows : int
        Number of direction arrows along the path.

    Returns
    -------
    pathlib.Path
    """
    from mpl_toolkits.mplot3d import Axes3D  # noqa: F401  (registers the 3d projection)

    planned = np.asarray(planned, dtype=float)
    executed = np.asarray(executed, dtype=float)
    fig = _new_figure(6.4, 5.6)
    ax = fig.add_subplot(1, 1, 1, projection="3d")
    ax.plot(*planned.T, color="red", linestyle="--", linewidth=1.5, label="planned path")
    ax.plot(*executed.T, color="tab:blue", linewidth=1.0, label="executed path (FK)")
    ax.scatter(*executed[0], color="black", marker="*", s=120, label="start", depthshade=False)
    k = len(planned)
    if k > 2 and arrows > 0:
        span = float(np.max(np.ptp(planned, axis=0))) or 1.0
        idx = np.linspace(0, k - 2, arrows + 1, dtype=int)[:-1] + max(1, k // (4 * arrows))
        idx = np.clip(idx, 0, k - 2)
        d = planned[idx + 1] - planned[idx]
        norm = np.linalg.norm(d, axis=1, keepdims=True)
        norm[norm == 0] = 1.0
        d = d / norm * 0.08 * span
        ax.quiver(
            *planned[idx].T, *d.T, color="orange", linewidth=2.0, arrow_length_ratio=0.5, label="direction"
        )
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title("Path of the end effector")
    lo = np.minimum(planned.min(axis=0), executed.min(axis=0))
    hi = np.maximum(planned.max(axis=0), executed.max(axis=0))
    centre, half = (lo + hi) / 2, max(float(np.max(hi - lo)) / 2, 1e-3)
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.legend(loc="upper left", fontsize="small")
    fig.tight_layout()
    return _save(fig, path)


def _mark_switching(ax: Any, switching_times: Sequence[float]) -> None:
    for tk in list(switching_times)[1:-1]:
        ax.axvline(float(tk), color="gray", linestyle=":", linewidth=0.8)


def fig_profile(trajectory: Any, switching_times: Sequence[float], path: str | Path) -> Path:
    """Fig. 2: path acceleration, speed, position and jerk against time, switching times marked.

    Parameters
    ----------
    trajectory : Trajectory
        ``t, s, sd, sdd, sddd`` arrays.
    switching_times : sequence of 8 floats
        t_0 = 0, t_1 ... t_7 = t_f [s].
    path : str or pathlib.Path
        Output PNG.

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
    axes = fig.subplots(len(rows), 1, sharex=True, squeeze=False)
    for r, (key, label) in enumerate(rows):
        ax = axes[r][0]
        ax.plot(t, np.asarray(getattr(trajectory, key), dtype=float), color="tab:blue", linewidth=1.2)
        _mark_switching(ax, switching_times)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[0][0].set_title("Path profile (switching times dotted)")
    axes[-1][0].set_xlabel("t [s]")
    fig.tight_layout()
    return _save(fig, path)


def fig_tool_speed(trajectory: Any, switching_times: Sequence[float], path: str | Path) -> Path:
    """Tool speed against time, with the uniform-speed section [t_3, t_4] shaded.

    Parameters
    ----------
    trajectory : Trajectory
        ``t``, ``tool_speed`` (by the Jacobian of the sampled joints) and ``sd`` (planned).
    switching_times : sequence of 8 floats
        t_0 ... t_7 [s].
    path : str or pathlib.Path
        Output PNG.

    Returns
    -------
    pathlib.Path
    """
    t = np.asarray(trajectory.t, dtype=float)
    fig = _new_figure(6.4, 3.8)
    ax = fig.add_subplot(1, 1, 1)
    T = [float(x) for x in switching_times]
    ax.axvspan(T[3], T[4], color="green", alpha=0.12, label="uniform speed section")
    ax.plot(
        t,
        np.asarray(trajectory.sd, dtype=float),
        color="red",
        linestyle="--",
        linewidth=1.0,
        label="planned path speed",
    )
    ax.plot(
        t,
        np.asarray(trajectory.tool_speed, dtype=float),
        color="tab:blue",
        linewidth=1.2,
        label="tool speed (executed)",
    )
    ax.set_xlabel("t [s]")
    ax.set_ylabel("speed [m/s]")
    ax.set_title("Tool speed")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    fig.tight_layout()
    return _save(fig, path)


def fig_speed_comparison(
    curves: Sequence[tuple[str, np.ndarray, np.ndarray]],
    path: str | Path,
    bound: tuple[np.ndarray, np.ndarray] | None = None,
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
    ax.set_title("Path speed along the path")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    fig.tight_layout()
    return _save(fig, path)


__all__ += ["fig_speed_comparison"]


def fig_corner_comparison(
    curves: Sequence[tuple[str, Any]], joint: int, limits: Mapping[str, np.ndarray], path: str | Path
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
    axes[0].set_title(f"Joint {joint + 1}: corner blends compared")
    axes[1].set_xlabel("t [s]")
    axes[0].legend(fontsize="small")
    fig.tight_layout()
    return _save(fig, path)


__all__ += ["fig_corner_comparison"]


def front_figure(points: Mapping[str, Sequence[float]], marked_w2: float) -> Figure:
    """The time-energy front: t_f against J_e of the plans for each weight w2 (``points``: lists
    ``w2``, ``t_f``, ``J_e`` ordered by w2), the plan of ``marked_w2`` (the paper's weight) marked.

    The first line of the axes is the front, the second the marked plan (if it is among the points).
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
        ax.plot(
            [J_e[i]],
            [t_f[i]],
            "*",
            color="tab:red",
            markersize=14,
            label=f"paper's weights (w2 = {marked_w2:g})",
        )
    ax.set_xlabel("J_e = ∫ τᵀτ dt [N² m² s]")
    ax.set_ylabel("t_f [s]")
    ax.ticklabel_format(useOffset=False)
    if t_f:
        spans = f"t_f {min(t_f):.6g} ... {max(t_f):.6g} s, J_e {min(J_e):.6g} ... {max(J_e):.6g} N² m² s"
        ax.text(0.02, 0.02, spans, transform=ax.transAxes, fontsize=8, color="0.3")
    ax.set_title("Time-energy front (w1 fixed, w2 swept)")
    _note_flat_front(ax, t_f)
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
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


def fig_front(points: Mapping[str, Sequence[float]], marked_w2: float, path: str | Path) -> Path:
    """:func:`front_figure` written to ``path``."""
    return _save(front_figure(points, marked_w2), path)
