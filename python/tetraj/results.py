"""Result types: plain, picklable dataclasses with named fields and JSON-ready ``to_dict()`` methods.

Everything numerical happens in :mod:`tetraj._core`; this module only copies its results into numpy
arrays and dataclasses. Each field is declared once: :func:`_from_core` reads the core object's
attribute of the same name and converts it by the field's type, and :func:`_fields_dict` writes every
field, in declaration order, to the JSON-ready dict. It imports no other module of the package, so
every module may use it.

Quantities are always keyed ``"tau"`` (joint torque [N m]), ``"qd"`` (joint speed [rad/s]) and
``"qdd"`` (joint acceleration [rad/s^2]), plus ``"qddd"`` (joint jerk [rad/s^3]) when the robot has a
joint jerk limit (``robot.jerk_max``); joints are 0-based in arrays and 1-based in labels.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, fields, is_dataclass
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
    "LowerBound",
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


# ----------------------------------------------------------------------------------------------
# The generic converters: core object -> dataclass, dataclass -> JSON-ready dict
# ----------------------------------------------------------------------------------------------

#: Field metadata: an integer array (or per-quantity dict of integer arrays) instead of float.
_INT = {"dtype": int}
#: Field metadata: left out of ``to_dict()`` unless asked for (histories, grids).
_OPTIONAL = {"optional": True}
#: Field metadata: written to ``to_dict()`` inside the ``"mode"`` dict.
_MODE = {"group": "mode"}


def _array(value: Any, dtype: type) -> np.ndarray:
    return np.array(value, dtype=dtype, order="C")  # always a copy: nothing refers to the core's memory


def _rows(matrix: Any, dtype: type) -> dict[str, np.ndarray]:
    """The (Q, n) statistics of the core as one (n,) array per quantity (row order ALL_QUANTITIES)."""
    m = _array(matrix, dtype)
    return {name: m[i].copy() for i, name in enumerate(ALL_QUANTITIES[: m.shape[0]])}


#: How a core attribute becomes a field of each declared type (``dtype``: the field's metadata); the
#: keys are the annotations as written (strings: this module has ``from __future__ import annotations``).
_CONVERT = {
    "float": lambda v, dtype: float(v),
    "int": lambda v, dtype: int(v),
    "bool": lambda v, dtype: bool(v),
    "str": lambda v, dtype: str(v),
    "np.ndarray": _array,
    "dict[str, np.ndarray]": _rows,
    "Binding": lambda v, dtype: Binding.from_core(v),
}


def _from_core(cls: type, core: Any, **given: Any) -> Any:
    """A result dataclass from a core object: every field not ``given`` is the core's attribute of
    the same name, converted by the field's declared type."""
    values = dict(given)
    for f in fields(cls):
        if f.name not in given:
            values[f.name] = _CONVERT[f.type](getattr(core, f.name), f.metadata.get("dtype", float))
    return cls(**values)


def _fields_dict(obj: Any, optional: bool = False, **after: dict) -> dict:
    """Every field of a result dataclass as plain values, in declaration order (nested results by
    their ``to_dict()``; fields of a group in one dict). ``optional`` adds the optional fields;
    ``after[name]``: derived entries written right after the field ``name``."""
    out: dict[str, Any] = {}
    for f in fields(obj):
        if f.metadata.get("optional") and not optional:
            continue
        value = getattr(obj, f.name)
        value = value.to_dict() if is_dataclass(value) else to_plain(value)
        group = f.metadata.get("group")
        (out.setdefault(group, {}) if group else out)[f.name] = value
        out.update(after.get(f.name, {}))
    return out


# ----------------------------------------------------------------------------------------------
# The result types
# ----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Binding:
    """The constraint closest to (or furthest beyond) its limit."""

    quantity: str  #: "tau", "qd", "qdd" (or "qddd")
    joint: int  #: 0-based joint index
    ratio: float  #: max |value| / limit (> 1 means violated)
    t: float  #: time of the maximum [s]
    s: float  #: arc length of the maximum [m]
    segment: int  #: 0-based path segment of the maximum

    @property
    def label(self) -> str:
        """Human label with a 1-based joint number, e.g. ``"tau of joint 2"``."""
        return f"{self.quantity} of joint {self.joint + 1}"

    def to_dict(self) -> dict:
        """JSON-ready dict (0-based joint and segment, plus the label)."""
        return _fields_dict(self, joint={"label": self.label})

    @classmethod
    def from_core(cls, b: Any) -> Binding:
        return _from_core(cls, b)


@dataclass(frozen=True, repr=False)
class Evaluation:
    """Cost and constraint statistics of one timing x = [t_f, t_u, t_a].

    The per-quantity dicts (``max_abs`` ... ``limits``) are keyed ``"tau"``, ``"qd"``, ``"qdd"``, and
    ``"qddd"`` with a jerk limit, each an (n,) array per joint; a joint without a jerk limit has limit
    inf and ratio 0. ``conditioning`` tells how close the path comes to a singularity (the same for
    every x; reported, not refused): ``min_sigma`` (smallest singular value of the Jacobian on the IK
    grid), ``s`` [m] and ``segment`` where it occurs, and ``ill_conditioned_nodes`` (nodes below
    ``ik.ill_conditioned_tol``).
    """

    t_f: float  #: total duration [s] (eq. 7)
    t_u: float  #: uniform-speed duration [s]
    t_a: float  #: constant-acceleration duration [s]
    t_b: float  #: transition duration [s]
    sdd_max: float  #: peak path acceleration [m/s^2] (from s_e, after eq. 7)
    sd_max: float  #: cruise (uniform) path speed [m/s]
    J_t: float  #: motion time [s]
    J_e: float  #: energy indicator, integral of tau^T tau dt [N^2 m^2 s]
    J: float  #: w1 J_t + w2 J_e (eq. 9)
    penalty: float  #: penalty of eq. (11), weights normalised over this evaluation alone
    fitness: float  #: J + penalty (eq. 12)
    violation: float  #: sum over the constraints of max(0, h_k) / limit_k (0 iff feasible)
    feasible: bool  #: every constraint of eq. (8) holds on the sample grid
    mode: str  #: "structured" (interpolated path coefficients) or "direct" (IK + RNEA per sample)
    samples: int  #: number of samples used
    conditioning: dict  #: see above
    #: share of the path covered at the uniform speed, sd_max t_u / s_e (``Profile.uniform_share``;
    #: NaN when the path length was not given to :meth:`from_core`)
    uniform_share: float
    #: empty when x lies in the optimiser's search box ([pso] t_min, t_max, alpha1, alpha2,
    #: t_a_margin, t_b_min), else the bound it breaks (see :meth:`Problem.evaluate`, ``box``)
    outside_box: str
    max_abs: dict[str, np.ndarray]  #: maximum |value| per joint
    ratio: dict[str, np.ndarray]  #: its ratio to the limit
    at_t: dict[str, np.ndarray]  #: time where it occurs [s]
    at_s: dict[str, np.ndarray]  #: arc length where it occurs [m]
    at_segment: dict[str, np.ndarray] = field(metadata=_INT)  #: 0-based segment where it occurs
    limits: dict[str, np.ndarray]  #: the limits
    h: np.ndarray  #: (3n,) or (4n,): h_k = max|value| - limit (tau, then qd, then qdd, then qddd)
    binding: Binding  #: the constraint with the largest ratio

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
        share = (
            math.nan
            if path_length is None
            else float(_core.Profile(ev.t_f, ev.t_u, ev.t_a, float(path_length)).uniform_share)
        )
        conditioning = {
            "min_sigma": float(ev.min_sigma),
            "s": float(ev.min_sigma_s),
            "segment": int(ev.min_sigma_segment),
            "ill_conditioned_nodes": int(ev.ill_conditioned_nodes),
        }
        return _from_core(
            cls,
            ev,
            limits={k: _array(v, float) for k, v in limits.items()},
            conditioning=conditioning,
            uniform_share=share,
            outside_box=outside_box,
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
                    at = (self.at_t[name][j], self.at_s[name][j], self.at_segment[name][j])
                    out.append(
                        Binding(name, j, float(self.ratio[name][j]), float(at[0]), float(at[1]), int(at[2]))
                    )
        return sorted(out, key=lambda b: -b.ratio)

    def to_dict(self) -> dict:
        """JSON-ready dict of every field (plain floats and lists; per-quantity dicts of n values)."""
        return _fields_dict(self, feasible={"max_ratio": self.max_ratio()})


@dataclass(frozen=True)
class Trajectory:
    """A sampled trajectory of K samples; per-joint arrays are samples x joints (K, n)."""

    t: np.ndarray  #: (K,) time [s]
    s: np.ndarray  #: (K,) path position [m]
    sd: np.ndarray  #: (K,) path speed [m/s]
    sdd: np.ndarray  #: (K,) path acceleration [m/s^2]
    sddd: np.ndarray  #: (K,) path jerk [m/s^3]
    segment: np.ndarray = field(metadata=_INT)  #: (K,) 0-based path segment
    q: np.ndarray  #: joint positions [rad]
    qd: np.ndarray  #: joint speeds [rad/s]
    qdd: np.ndarray  #: joint accelerations [rad/s^2]
    tau: np.ndarray  #: joint torques [N m]
    tool_position: np.ndarray  #: (K, 3) tool point by forward kinematics of q [m] (the executed path)
    path_position: np.ndarray  #: (K, 3) P(s) [m] (the planned path)
    tool_speed: np.ndarray  #: (K,) |J_v(q) qd| [m/s]
    #: joint jerk [rad/s^3], g''' sd^3 + 3 g'' sd sdd + g' sddd from the IK grid's g', g'', g'''
    #: (both modes; always filled, whether or not a jerk limit is set)
    qddd: np.ndarray

    @classmethod
    def from_core(cls, tr: Any) -> Trajectory:
        """Copy a ``tetraj._core.Trajectory`` into numpy arrays."""
        return _from_core(cls, tr)

    def __len__(self) -> int:
        return len(self.t)

    @property
    def dof(self) -> int:
        """Number of joints."""
        return int(self.q.shape[1])


@dataclass(frozen=True, repr=False)
class Result:
    """Outcome of one PSO run (:meth:`Problem.optimize`)."""

    seed: int  #: random seed
    x: np.ndarray  #: (3,) the global best [t_f, t_u, t_a] [s]
    t_f: float  #: the components of x [s]
    t_u: float
    t_a: float
    fitness: float  #: as reported by the optimiser
    penalty: float  #: as reported by the optimiser (at the final swarm weights in "paper" mode)
    J: float  #: as reported by the optimiser
    J_t: float  #: time [s] of the best x (structured evaluation)
    J_e: float  #: energy [N^2 m^2 s] of the best x (structured evaluation)
    violation: float  #: normalised violation of the best x
    feasible: bool  #: whether the best x satisfies every constraint on the optimiser's grid
    threads: int  #: worker threads used
    evaluations: int  #: number of objective evaluations
    wall_time: float  #: duration of the run [s]
    uniform_share: float  #: share of the path covered at the uniform speed at x (sd_max t_u / s_e)
    #: the mode of the run ([mode]): required cruise speed [m/s] or fixed total time [s]; 0 when free
    cruise_speed: float = field(metadata=_MODE)
    total_time: float = field(metadata=_MODE)
    best: Evaluation  #: structured evaluation of x on the optimiser's grid
    verification: Evaluation  #: direct-mode evaluation of x on a pso.verify_factor times denser grid
    history: np.ndarray = field(metadata=_OPTIONAL)  #: (N+1,) global-best fitness after iterations 0..N
    history_violation: np.ndarray = field(metadata=_OPTIONAL)  #: (N+1,) its violation
    history_x: np.ndarray = field(metadata=_OPTIONAL)  #: (N+1, 3) global-best position

    @classmethod
    def from_core(
        cls, plan: Any, limits: Mapping[str, np.ndarray], path_length: float, wall_time: float, mode: Mapping
    ) -> Result:
        """Wrap a ``tetraj._core.PlanResult``: its PSO run, the structured evaluation of the best x
        and the dense verification; ``mode`` is the resolved ``[mode]`` of the run."""
        best = Evaluation.from_core(plan.best, limits, path_length)
        x = _array(plan.pso.x, float)
        return _from_core(
            cls,
            plan.pso,
            x=x,
            t_f=float(x[0]),
            t_u=float(x[1]),
            t_a=float(x[2]),
            J_t=best.J_t,
            J_e=best.J_e,
            feasible=bool(plan.feasible),
            wall_time=wall_time,
            uniform_share=best.uniform_share,
            cruise_speed=mode["cruise_speed"],
            total_time=mode["total_time"],
            best=best,
            verification=Evaluation.from_core(plan.verification, limits, path_length),
        )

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
        return _fields_dict(self, optional=history)


@dataclass(frozen=True, repr=False)
class TimingEvaluation:
    """Cost and constraint statistics of a timing on an s-grid (N+1 gridpoints)."""

    t_f: float  #: duration [s]
    J_t: float  #: J_t = t_f [s]
    J_e: float  #: energy, integral of tau^T tau dt [N^2 m^2 s]
    J: float  #: w1 J_t + w2 J_e
    violation: float  #: sum over the constraints of max(0, h_k) / limit_k
    feasible: bool  #: every limit holds on the samples
    sd_max: float  #: largest path speed [m/s]
    samples: int  #: evaluated samples
    max_abs: dict[str, np.ndarray]  #: per quantity "tau", "qd", "qdd": max |value| per joint
    ratio: dict[str, np.ndarray]  #: its ratio to the limit
    at_t: dict[str, np.ndarray]  #: where it occurs [s]
    at_s: dict[str, np.ndarray]  #: where it occurs [m]
    limits: dict[str, np.ndarray]  #: the limits
    binding: Binding  #: the largest ratio
    s: np.ndarray = field(metadata=_OPTIONAL)  #: (N+1,) gridpoints [m]
    sd: np.ndarray = field(metadata=_OPTIONAL)  #: (N+1,) path speed there [m/s]
    sdd: np.ndarray = field(metadata=_OPTIONAL)  #: (N,) constant path acceleration on each interval
    t: np.ndarray = field(metadata=_OPTIONAL)  #: (N+1,) time there [s] (t_0 = 0)

    @classmethod
    def from_core(cls, te: Any, limits: Mapping[str, np.ndarray]) -> TimingEvaluation:
        """Wrap a ``tetraj._core.TimingEvaluation``."""
        return _from_core(cls, te, limits={k: _array(v, float) for k, v in limits.items()})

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
        return _fields_dict(self, optional=arrays, samples={"max_ratio": self.max_ratio()})


@dataclass(frozen=True, repr=False)
class LowerBound:
    """A lower bound on J for a path, its limits and a uniform-speed section, and the optimal timing
    of its cone program (:func:`tetraj.bound.lower_bound`; what it covers: docs/compare.md)."""

    #: the bound on J = w1 J_t + w2 J_e: with ``certified`` a lower bound on the J of every timing
    #: (jerk limits left out, friction as ``friction`` says); without, the discretised optimum
    J: float
    #: time [s] and energy [N^2 m^2 s] of the program's optimal timing (their weighted sum is J up to
    #: the solver's tolerance; neither alone bounds the plan's J_t or J_e)
    J_t: float
    J_e: float
    uniform: tuple  #: the uniform section [s_begin, s_end] [m] (equal ends: none)
    cruise_speed: float = field(metadata=_MODE)  #: the mode: a fixed cruise speed [m/s]; 0: free
    total_time: float = field(metadata=_MODE)  #: the mode: t_f <= total_time [s]; 0: free
    friction: bool  #: viscous friction included (relaxed, never tightened); False: the frictionless problem
    certified: bool  #: the relaxation every continuous timing satisfies (False: the discretised optimum)
    gridpoints: int  #: gridpoints of the program
    solve_time: float  #: Clarabel's solve time [s]
    status: str  #: Clarabel's status
    s: np.ndarray = field(metadata=_OPTIONAL)  #: (N+1,) gridpoints [m]
    sd: np.ndarray = field(metadata=_OPTIONAL)  #: (N+1,) the program's path speed sqrt(b) [m/s]
    t: np.ndarray = field(metadata=_OPTIONAL)  #: (N+1,) its time [s] (t_0 = 0)

    def gap(self, J: float) -> float:
        """How far J is above the bound, in per cent of the bound."""
        return 100.0 * (J - self.J) / self.J

    def __repr__(self) -> str:
        return (
            f"LowerBound(J={self.J:.6g}, J_t={self.J_t:.6g}, J_e={self.J_e:.6g}, "
            f"certified={self.certified}, gridpoints={self.gridpoints})"
        )

    def to_dict(self, arrays: bool = False) -> dict:
        """JSON-ready dict; ``arrays=True`` adds s, sd and t."""
        return _fields_dict(self, optional=arrays)
