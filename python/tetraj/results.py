"""Result types: plain dataclasses with named fields and JSON-ready ``to_dict()`` methods.

Everything numerical happens in :mod:`tetraj._core`; this module only copies its results into numpy
arrays and dataclasses. It imports no other module of the package, so every module may use it.

Quantities are always keyed ``"tau"`` (joint torque [N m]), ``"qd"`` (joint speed [rad/s]) and
``"qdd"`` (joint acceleration [rad/s^2]), plus ``"qddd"`` (joint jerk [rad/s^3]) when the robot has a
joint jerk limit (``robot.jerk_max``); joints are 0-based in arrays and 1-based in labels.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from . import _core

__all__ = [
    "QUANTITIES",
    "ALL_QUANTITIES",
    "JERK",
    "UNITS",
    "to_plain",
    "Binding",
    "Evaluation",
    "Trajectory",
    "Result",
    "TimingEvaluation",
]

#: Row order of the 3 x n statistics of the core, and the keys of the per-quantity dicts.
QUANTITIES = ("tau", "qd", "qdd")

#: The 4th row, present only with a joint jerk limit (``Problem.quantities == ALL_QUANTITIES``).
JERK = "qddd"

#: Every quantity in row order: the statistics have the first 3, or all 4 with a jerk limit.
ALL_QUANTITIES = (*QUANTITIES, JERK)

#: Units of the quantities, for labels.
UNITS = {"tau": "N m", "qd": "rad/s", "qdd": "rad/s^2", "qddd": "rad/s^3"}


def to_plain(value: Any, strict: bool = False) -> Any:
    """Numpy scalars/arrays, tuples, paths and nested containers as plain Python values.

    Parameters
    ----------
    value : object
        A result, a dict of arrays, ...
    strict : bool
        Strict JSON: non-finite floats (an unlimited joint, an undefined statistic) become ``None``
        (JSON ``null``), so that every JSON parser reads the output. By default they stay floats.
    """
    if isinstance(value, np.ndarray):
        return to_plain(value.tolist(), strict)
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        x = float(value)
        return None if strict and not math.isfinite(x) else x
    if isinstance(value, Mapping):
        return {str(k): to_plain(v, strict) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [to_plain(v, strict) for v in value]
    if isinstance(value, Path):
        return str(value)
    return value


def _rows(matrix: Any, dtype: type = float) -> dict[str, np.ndarray]:
    m = np.asarray(matrix, dtype=dtype)
    return {name: m[i].copy() for i, name in enumerate(ALL_QUANTITIES[: m.shape[0]])}


@dataclass(frozen=True)
class Binding:
    """The constraint closest to (or furthest beyond) its limit.

    Attributes
    ----------
    quantity : str
        ``"tau"``, ``"qd"`` or ``"qdd"``.
    joint : int
        0-based joint index.
    ratio : float
        max |value| / limit (> 1 means violated).
    t : float
        Time of the maximum [s].
    s : float
        Arc length of the maximum [m].
    segment : int
        0-based path segment of the maximum.
    """

    quantity: str
    joint: int
    ratio: float
    t: float
    s: float
    segment: int

    @property
    def label(self) -> str:
        """Human label with a 1-based joint number, e.g. ``"tau of joint 2"``."""
        return f"{self.quantity} of joint {self.joint + 1}"

    def to_dict(self) -> dict:
        """JSON-ready dict (0-based joint and segment, plus the label)."""
        return {
            "quantity": self.quantity,
            "joint": int(self.joint),
            "label": self.label,
            "ratio": float(self.ratio),
            "t": float(self.t),
            "s": float(self.s),
            "segment": int(self.segment),
        }

    @classmethod
    def from_core(cls, b: Any) -> Binding:
        q = b.quantity
        name = q if isinstance(q, str) else ALL_QUANTITIES[int(q)]
        return cls(name, int(b.joint), float(b.ratio), float(b.t), float(b.s), int(b.segment))


@dataclass(frozen=True, repr=False)
class Evaluation:
    """Cost and constraint statistics of one timing x = [t_f, t_u, t_a].

    Attributes
    ----------
    t_f, t_u, t_a, t_b : float
        Total, uniform-speed, constant-acceleration and transition durations [s] (eq. 7).
    sdd_max : float
        Peak path acceleration [m/s^2] (from s_e, after eq. 7).
    sd_max : float
        Cruise (uniform) path speed [m/s].
    J_t : float
        Motion time [s].
    J_e : float
        Energy indicator, integral of tau^T tau dt [N^2 m^2 s].
    J : float
        w1 J_t + w2 J_e (eq. 9).
    penalty : float
        Penalty of eq. (11), weights normalised over this evaluation alone.
    fitness : float
        J + penalty (eq. 12).
    violation : float
        Sum over the constraints of max(0, h_k) / limit_k (dimensionless; 0 iff feasible).
    feasible : bool
        Every constraint of eq. (8) holds on the sample grid.
    max_abs, ratio, at_t, at_s, at_segment, limits : dict of str -> numpy.ndarray (n,)
        Per quantity (``"tau"``, ``"qd"``, ``"qdd"``, and ``"qddd"`` with a jerk limit): the maximum
        |value| per joint, its ratio to the limit, the time [s], arc length [m] and 0-based segment
        where it occurs, and the limit (inf, ratio 0: a joint without a jerk limit).
    h : numpy.ndarray (3n,) or (4n,)
        Constraint values h_k = max|value| - limit (tau, then qd, then qdd, then qddd).
    binding : Binding
        The constraint with the largest ratio.
    samples : int
        Number of samples used.
    mode : str
        ``"structured"`` (interpolated path coefficients) or ``"direct"`` (IK + RNEA per sample).
    conditioning : dict
        How close the path comes to a singularity (the same for every x): ``min_sigma`` (smallest
        singular value of the Jacobian on the IK grid), ``s`` [m] and ``segment`` where it occurs, and
        ``ill_conditioned_nodes`` (nodes below ``ik.ill_conditioned_tol``). Reported, not refused.
    uniform_share : float
        Share of the path covered at the uniform speed, sd_max t_u / s_e (``Profile.uniform_share``;
        NaN when the path length was not given to :meth:`from_core`).
    outside_box : str
        Empty when x lies in the optimiser's search box (``[pso]`` t_min, t_max, alpha1, alpha2,
        t_a_margin, t_b_min), else the bound it breaks (see :meth:`Problem.evaluate`, ``box``).
    """

    t_f: float
    t_u: float
    t_a: float
    t_b: float
    sdd_max: float
    sd_max: float
    J_t: float
    J_e: float
    J: float
    penalty: float
    fitness: float
    violation: float
    feasible: bool
    max_abs: dict[str, np.ndarray]
    ratio: dict[str, np.ndarray]
    at_t: dict[str, np.ndarray]
    at_s: dict[str, np.ndarray]
    at_segment: dict[str, np.ndarray]
    limits: dict[str, np.ndarray]
    h: np.ndarray
    binding: Binding
    samples: int
    mode: str
    conditioning: dict = field(default_factory=dict)
    uniform_share: float = math.nan
    outside_box: str = ""

    @classmethod
    def from_core(
        cls,
        ev: Any,
        limits: Mapping[str, np.ndarray],
        path_length: float | None = None,
        outside_box: str = "",
    ) -> Evaluation:
        """Wrap a ``tetraj._core.Evaluation``; ``limits`` maps quantity -> (n,) limits; with the
        path length s_e [m] the uniform-speed share is filled in (from the core's Profile);
        ``outside_box``: see :meth:`Problem.evaluate`."""
        mode = ev.mode if isinstance(ev.mode, str) else str(ev.mode).rsplit(".", 1)[-1]
        share = (
            math.nan
            if path_length is None
            else float(_core.Profile(ev.t_f, ev.t_u, ev.t_a, float(path_length)).uniform_share)
        )
        return cls(
            outside_box=outside_box,
            t_f=float(ev.t_f),
            t_u=float(ev.t_u),
            t_a=float(ev.t_a),
            t_b=float(ev.t_b),
            sdd_max=float(ev.sdd_max),
            sd_max=float(ev.sd_max),
            J_t=float(ev.J_t),
            J_e=float(ev.J_e),
            J=float(ev.J),
            penalty=float(ev.penalty),
            fitness=float(ev.fitness),
            violation=float(ev.violation),
            feasible=bool(ev.feasible),
            max_abs=_rows(ev.max_abs),
            ratio=_rows(ev.ratio),
            at_t=_rows(ev.at_t),
            at_s=_rows(ev.at_s),
            at_segment=_rows(ev.at_segment, int),
            limits={k: np.asarray(v, dtype=float).copy() for k, v in limits.items()},
            h=np.asarray(ev.h, dtype=float).copy(),
            binding=Binding.from_core(ev.binding),
            samples=int(ev.samples),
            mode=mode,
            conditioning={
                "min_sigma": float(ev.min_sigma),
                "s": float(ev.min_sigma_s),
                "segment": int(ev.min_sigma_segment),
                "ill_conditioned_nodes": int(ev.ill_conditioned_nodes),
            },
            uniform_share=share,
        )

    @property
    def x(self) -> np.ndarray:
        """The timing [t_f, t_u, t_a] [s]."""
        return np.array([self.t_f, self.t_u, self.t_a])

    def __repr__(self) -> str:
        b = self.binding
        return (
            f"Evaluation(x=[{self.t_f:.6g}, {self.t_u:.6g}, {self.t_a:.6g}], J={self.J:.6g}, "
            f"penalty={self.penalty:.6g}, feasible={self.feasible}, binding={b.label!r} at {b.ratio:.7g}, "
            f"mode={self.mode!r}, samples={self.samples})"
        )

    def max_ratio(self) -> float:
        """Largest max |value| / limit over all quantities and joints (<= 1 when feasible)."""
        return self.binding.ratio

    @property
    def quantities(self) -> tuple[str, ...]:
        """The quantities checked, in row order: ``QUANTITIES``, plus ``"qddd"`` with a jerk limit."""
        return tuple(q for q in ALL_QUANTITIES if q in self.ratio)

    def violations(self) -> list[Binding]:
        """Every violated constraint (ratio > 1, or h > 0), worst first."""
        out = []
        n = len(self.ratio["tau"])
        for qi, name in enumerate(self.quantities):
            for j in range(n):
                if self.h[qi * n + j] > 0 or self.ratio[name][j] > 1.0:
                    out.append(
                        Binding(
                            name,
                            j,
                            float(self.ratio[name][j]),
                            float(self.at_t[name][j]),
                            float(self.at_s[name][j]),
                            int(self.at_segment[name][j]),
                        )
                    )
        return sorted(out, key=lambda b: -b.ratio)

    def to_dict(self) -> dict:
        """JSON-ready dict of every field (plain floats and lists; per-quantity dicts of n values)."""
        out: dict[str, Any] = {}
        for name in ("t_f", "t_u", "t_a", "t_b", "sdd_max", "sd_max", "J_t", "J_e", "J"):
            out[name] = float(getattr(self, name))
        out.update(
            penalty=self.penalty,
            fitness=self.fitness,
            violation=self.violation,
            feasible=self.feasible,
            max_ratio=self.max_ratio(),
            mode=self.mode,
            samples=self.samples,
            conditioning=dict(self.conditioning),
            uniform_share=self.uniform_share,
            outside_box=self.outside_box,
        )
        for name in ("max_abs", "ratio", "at_t", "at_s", "at_segment", "limits"):
            out[name] = to_plain(getattr(self, name))
        out["h"] = to_plain(self.h)
        out["binding"] = self.binding.to_dict()
        return to_plain(out)


@dataclass(frozen=True)
class Trajectory:
    """A sampled trajectory; per-joint arrays are samples x joints.

    Attributes
    ----------
    t : numpy.ndarray (K,)
        Time [s].
    s, sd, sdd, sddd : numpy.ndarray (K,)
        Path position [m], speed [m/s], acceleration [m/s^2] and jerk [m/s^3].
    segment : numpy.ndarray (K,) of int
        0-based path segment.
    q, qd, qdd, tau : numpy.ndarray (K, n)
        Joint positions [rad], speeds [rad/s], accelerations [rad/s^2], torques [N m].
    qddd : numpy.ndarray (K, n)
        Joint jerk [rad/s^3], g''' sd^3 + 3 g'' sd sdd + g' sddd from the IK grid's g', g'', g'''
        (both modes; always filled, whether or not a jerk limit is set).
    tool_position : numpy.ndarray (K, 3)
        Tool point by forward kinematics of q [m] (the executed path).
    path_position : numpy.ndarray (K, 3)
        P(s) [m] (the planned path).
    tool_speed : numpy.ndarray (K,)
        |J_v(q) qd| [m/s].
    """

    t: np.ndarray
    s: np.ndarray
    sd: np.ndarray
    sdd: np.ndarray
    sddd: np.ndarray
    segment: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    tool_position: np.ndarray
    path_position: np.ndarray
    tool_speed: np.ndarray
    qddd: np.ndarray | None = None

    @classmethod
    def from_core(cls, tr: Any) -> Trajectory:
        """Copy a ``tetraj._core.Trajectory`` into numpy arrays."""

        def arr(name: str, dtype: type = float) -> np.ndarray:
            return np.ascontiguousarray(np.asarray(getattr(tr, name), dtype=dtype))

        return cls(
            t=arr("t"),
            s=arr("s"),
            sd=arr("sd"),
            sdd=arr("sdd"),
            sddd=arr("sddd"),
            segment=arr("segment", int),
            q=arr("q"),
            qd=arr("qd"),
            qdd=arr("qdd"),
            tau=arr("tau"),
            tool_position=arr("tool_position"),
            path_position=arr("path_position"),
            tool_speed=arr("tool_speed"),
            qddd=arr("qddd"),
        )

    def __len__(self) -> int:
        return len(self.t)

    @property
    def dof(self) -> int:
        """Number of joints."""
        return int(self.q.shape[1])


@dataclass(frozen=True, repr=False)
class Result:
    """Outcome of one PSO run (:meth:`Problem.optimize`).

    Attributes
    ----------
    x : numpy.ndarray (3,)
        The global best [t_f, t_u, t_a] [s].
    t_f, t_u, t_a : float
        The components of x [s].
    fitness, penalty, J : float
        As reported by the optimiser (penalty at the final swarm weights in "paper" mode).
    J_t, J_e : float
        Time [s] and energy [N^2 m^2 s] of the best x (structured evaluation).
    violation : float
        Normalised violation of the best x.
    feasible : bool
        Whether the best x satisfies every constraint on the optimiser's grid.
    history : numpy.ndarray (N+1,)
        Global-best fitness after iterations 0..N.
    history_violation : numpy.ndarray (N+1,)
        Global-best violation after iterations 0..N.
    history_x : numpy.ndarray (N+1, 3)
        Global best position after iterations 0..N.
    best : Evaluation
        Structured evaluation of x on the optimiser's grid.
    verification : Evaluation
        Direct-mode evaluation of x on a ``pso.verify_factor`` times denser grid.
    seed, threads, evaluations : int
        Random seed, worker threads used, number of objective evaluations.
    wall_time : float
        Duration of the run [s].
    uniform_share : float
        Share of the path covered at the uniform speed at x (sd_max t_u / s_e).
    cruise_speed, total_time : float
        The mode of the run (``[mode]``): required cruise speed [m/s] or fixed total time [s];
        0 when free.
    """

    x: np.ndarray
    t_f: float
    t_u: float
    t_a: float
    fitness: float
    penalty: float
    J: float
    J_t: float
    J_e: float
    violation: float
    feasible: bool
    history: np.ndarray
    history_violation: np.ndarray
    history_x: np.ndarray
    best: Evaluation
    verification: Evaluation
    seed: int
    threads: int
    evaluations: int
    wall_time: float = field(default=math.nan)
    uniform_share: float = math.nan
    cruise_speed: float = 0.0
    total_time: float = 0.0

    def __repr__(self) -> str:
        return (
            f"Result(x=[{self.t_f:.6g}, {self.t_u:.6g}, {self.t_a:.6g}], fitness={self.fitness:.6g}, "
            f"feasible={self.feasible}, seed={self.seed}, verification={self.verification!r})"
        )

    def violations(self) -> list[Binding]:
        """Every constraint the best x violates, worst first; empty when the plan is feasible.

        Each entry names the quantity and joint, the ratio to the limit and where (t, s, segment):
        from the dense verification, or from the optimiser's grid when only that one is violated.
        """
        if self.feasible:
            return []
        return self.verification.violations() or self.best.violations()

    def to_dict(self, history: bool = True) -> dict:
        """JSON-ready dict; ``history=False`` leaves out the per-iteration arrays."""
        out: dict[str, Any] = {
            "seed": self.seed,
            "x": self.x,
            "t_f": self.t_f,
            "t_u": self.t_u,
            "t_a": self.t_a,
            "fitness": self.fitness,
            "penalty": self.penalty,
            "J": self.J,
            "J_t": self.J_t,
            "J_e": self.J_e,
            "violation": self.violation,
            "feasible": self.feasible,
            "threads": self.threads,
            "evaluations": self.evaluations,
            "wall_time": self.wall_time,
            "uniform_share": self.uniform_share,
            "mode": {"cruise_speed": self.cruise_speed, "total_time": self.total_time},
            "best": self.best.to_dict(),
            "verification": self.verification.to_dict(),
        }
        if history:
            out["history"] = self.history
            out["history_violation"] = self.history_violation
            out["history_x"] = self.history_x
        return to_plain(out)


@dataclass(frozen=True, repr=False)
class TimingEvaluation:
    """Cost and constraint statistics of a timing on an s-grid.

    Attributes
    ----------
    s, sd, t : numpy.ndarray (N+1,)
        Gridpoints [m], path speed there [m/s], time there [s] (t_0 = 0).
    sdd : numpy.ndarray (N,)
        Constant path acceleration on each interval [m/s^2].
    t_f, J_t, J_e, J : float
        Duration [s], J_t = t_f, energy integral of tau^T tau dt [N^2 m^2 s], w1 J_t + w2 J_e.
    violation : float
        Sum over the constraints of max(0, h_k) / limit_k.
    feasible : bool
        Every limit holds on the samples.
    sd_max : float
        Largest path speed [m/s].
    max_abs, ratio, at_t, at_s, limits : dict of str -> numpy.ndarray (n,)
        Per quantity ``"tau"``, ``"qd"``, ``"qdd"``: max |value|, its ratio to the limit, where, the limit.
    binding : Binding
        The largest ratio.
    samples : int
        Evaluated samples.
    """

    s: np.ndarray
    sd: np.ndarray
    sdd: np.ndarray
    t: np.ndarray
    t_f: float
    J_t: float
    J_e: float
    J: float
    violation: float
    feasible: bool
    sd_max: float
    max_abs: dict[str, np.ndarray]
    ratio: dict[str, np.ndarray]
    at_t: dict[str, np.ndarray]
    at_s: dict[str, np.ndarray]
    limits: dict[str, np.ndarray]
    binding: Binding
    samples: int

    @classmethod
    def from_core(cls, te: Any, limits: Mapping[str, np.ndarray]) -> TimingEvaluation:
        """Wrap a ``tetraj._core.TimingEvaluation``."""

        def arr(name: str) -> np.ndarray:
            return np.asarray(getattr(te, name), dtype=float).copy()

        return cls(
            s=arr("s"),
            sd=arr("sd"),
            sdd=arr("sdd"),
            t=arr("t"),
            t_f=float(te.t_f),
            J_t=float(te.J_t),
            J_e=float(te.J_e),
            J=float(te.J),
            violation=float(te.violation),
            feasible=bool(te.feasible),
            sd_max=float(te.sd_max),
            max_abs=_rows(te.max_abs),
            ratio=_rows(te.ratio),
            at_t=_rows(te.at_t),
            at_s=_rows(te.at_s),
            limits={k: np.asarray(v, dtype=float).copy() for k, v in limits.items()},
            binding=Binding.from_core(te.binding),
            samples=int(te.samples),
        )

    def max_ratio(self, quantity: str | None = None) -> float:
        """Largest max |value| / limit, over one quantity or all of them."""
        names = QUANTITIES if quantity is None else (quantity,)
        return float(max(np.max(self.ratio[q]) for q in names))

    def __repr__(self) -> str:
        return (
            f"TimingEvaluation(t_f={self.t_f:.6g}, J={self.J:.6g}, feasible={self.feasible}, "
            f"binding={self.binding.label!r} at {self.binding.ratio:.7g}, gridpoints={len(self.s)})"
        )

    def to_dict(self, arrays: bool = False) -> dict:
        """JSON-ready dict; ``arrays=True`` adds s, sd, sdd and t."""
        out: dict[str, Any] = {
            name: getattr(self, name)
            for name in ("t_f", "J_t", "J_e", "J", "violation", "feasible", "sd_max", "samples")
        }
        out["max_ratio"] = self.max_ratio()
        for name in ("max_abs", "ratio", "at_t", "at_s", "limits"):
            out[name] = getattr(self, name)
        out["binding"] = self.binding.to_dict()
        if arrays:
            out.update(s=self.s, sd=self.sd, sdd=self.sdd, t=self.t)
        return to_plain(out)
