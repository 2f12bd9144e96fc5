"""Re-verification at the controller: the motion the controller executes, rebuilt from the exported
points, checked against the joint limits by finite differences at the controller's period.

Rebuilt motions:

- ``"linear"`` (URScript servoj, a KUKA RSI / ABB EGM stream): the controller moves linearly between
  successive targets, m = controller rate / export rate cycles each; the robot rests at the first
  target before and at the last one after.
- ``"quintic"`` (a ROS 2 JointTrajectory with positions, velocities and accelerations): the
  joint_trajectory_controller's quintic spline through each pair of points, sampled at its update rate.

On the controller grid q_j = q(j T_c): velocity (q_{j+1} - q_j)/T_c, acceleration second difference /
T_c^2, jerk third difference / T_c^3, each as max |value| / limit over samples and joints.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

#: A ratio above this is a violation.
RATIO_TOL = 1.0 + 1e-9

#: Quantities checked, with their names in messages and units.
CHECKED = {"qd": ("velocity", "rad/s"), "qdd": ("acceleration", "rad/s^2"), "qddd": ("jerk", "rad/s^3")}


@dataclass
class Worst:
    """The worst ratio of one quantity: value / limit, where (joint, time)."""

    ratio: float
    value: float
    limit: float
    joint: str
    t: float


@dataclass
class Reverification:
    """Worst ratio per quantity of the rebuilt controller motion (``ok``: every ratio <= 1)."""

    interpolation: str
    controller_rate: float
    worst: dict = field(default_factory=dict)
    suggested_rate: float | None = None
    note: str = ""

    @property
    def ok(self) -> bool:
        """Every ratio <= 1 (+ 1e-9: a plan binding at its limit is not flagged for its last digit)."""
        return all(w.ratio <= RATIO_TOL for w in self.worst.values())

    def to_dict(self) -> dict:
        return {
            "interpolation": self.interpolation,
            "controller_rate": self.controller_rate,
            "ok": self.ok,
            "worst": {q: vars(w).copy() for q, w in self.worst.items()},
            "suggested_rate": self.suggested_rate,
            "note": self.note,
        }


def linear_motion(q: np.ndarray, m: int) -> np.ndarray:
    """Targets ``q`` (K, n) m controller cycles apart, linearly interpolated: (m (K - 1) + 1, n)."""
    q = np.asarray(q, dtype=float)
    if m == 1 or len(q) < 2:
        return q.copy()
    w = np.arange(m) / m
    seg = q[:-1, None, :] + w[None, :, None] * (q[1:] - q[:-1])[:, None, :]
    return np.vstack([seg.reshape(-1, q.shape[1]), q[-1:]])


def quintic_motion(
    t: np.ndarray, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, period: float
) -> np.ndarray:
    """The quintic Hermite spline through (t_k, q_k, qd_k, qdd_k), sampled at j ``period`` up to t_K."""
    t = np.asarray(t, dtype=float)
    grid = np.arange(int(np.floor(t[-1] / period + 1e-9)) + 1) * period
    k = np.clip(np.searchsorted(t, grid, side="right") - 1, 0, len(t) - 2)
    h = (t[k + 1] - t[k])[:, None]
    u = ((grid - t[k])[:, None]) / h
    p0, v0, a0 = q[k], qd[k] * h, qdd[k] * h**2
    p1, v1, a1 = q[k + 1], qd[k + 1] * h, qdd[k + 1] * h**2
    u2, u3 = u * u, u * u * u
    h00 = 1 - 10 * u3 + 15 * u3 * u - 6 * u3 * u2
    h10 = u - 6 * u3 + 8 * u3 * u - 3 * u3 * u2
    h20 = 0.5 * u2 - 1.5 * u3 + 1.5 * u3 * u - 0.5 * u3 * u2
    h01 = 10 * u3 - 15 * u3 * u + 6 * u3 * u2
    h11 = -4 * u3 + 7 * u3 * u - 3 * u3 * u2
    h21 = 0.5 * u3 - u3 * u + 0.5 * u3 * u2
    return h00 * p0 + h10 * v0 + h20 * a0 + h01 * p1 + h11 * v1 + h21 * a1


def check_motion(motion: np.ndarray, period: float, limits: dict, names: list) -> dict:
    """Worst ratio per checked quantity (those in ``limits``: qd, qdd, optionally qddd) of a motion
    sampled at ``period``, at rest before its first and after its last sample."""
    padded = np.vstack([motion[:1]] * 3 + [motion] + [motion[-1:]] * 3)
    out = {}
    d = padded
    for order, name in enumerate(("qd", "qdd", "qddd"), start=1):
        d = np.diff(d, axis=0)
        if name not in limits:
            continue
        value = np.abs(d) / period**order
        limit = np.asarray(limits[name], dtype=float)
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.where(np.isinf(limit), 0.0, value / limit)
        j, col = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
        # (a difference of order r at row j spans samples j-3 ... j-3+r; its time is their middle)
        t = float((j - 3 + 0.5 * order) * period)
        out[name] = Worst(float(ratio[j, col]), float(value[j, col]), float(limit[col]), names[col], t)
    return out


def reverify(points: object, options: object, limits: dict) -> Reverification:
    """Rebuild the controller's motion from the exported ``points`` and check it (see the module doc)."""
    limits = {k: v for k, v in limits.items() if k in CHECKED}
    if options.fmt in ("ros2", "ros2-bag"):
        motion = quintic_motion(points.t, points.q, points.qd, points.qdd, options.controller_period)
        kind = "quintic"
    else:
        m = round(options.controller_rate / options.rate)
        motion = linear_motion(points.q, m)
        kind = "linear"
    worst = check_motion(motion, options.controller_period, limits, points.names)
    return Reverification(kind, options.controller_rate, worst)


def summary_line(label: str, rv: Reverification, rate: float) -> str:
    """One line: the worst ratio per quantity of an export's controller motion."""
    parts = ", ".join(f"{CHECKED[q][0]} {w.ratio:.4f}" for q, w in rv.worst.items())
    return (
        f"  {label}: {rate:g} Hz points, {rv.interpolation} at {rv.controller_rate:g} Hz: worst "
        f"|value| / limit: {parts}"
    )


def warning_lines(label: str, rv: Reverification) -> list:
    """A WARNING line per quantity above its limit, with the rate that would do (or why none does)."""
    lines = []
    for q, w in rv.worst.items():
        if w.ratio > RATIO_TOL:
            lines.append(
                f"WARNING: {label}: the controller's joint {CHECKED[q][0]} reaches {w.value:.6g} "
                f"{CHECKED[q][1]} = {w.ratio:.4f} x the limit {w.limit:.6g} {CHECKED[q][1]} (joint "
                f"{w.joint}, t = {w.t:.4f} s)"
            )
    if lines and rv.suggested_rate is not None:
        lines.append(f"WARNING: {label}: --rate {rv.suggested_rate:g} keeps every ratio <= 1")
    elif lines and rv.note:
        lines.append(f"WARNING: {label}: {rv.note}")
    return lines
