"""The public Python API: a planning :class:`Problem` built from a configuration, and plain result types.

Everything numerical happens in :mod:`tetraj._core`; this module converts its results into numpy
arrays and dataclasses with named fields and JSON-ready ``to_dict()`` methods.

Quantities are always keyed ``"tau"`` (joint torque [N m]), ``"qd"`` (joint speed [rad/s]) and
``"qdd"`` (joint acceleration [rad/s^2]), plus ``"qddd"`` (joint jerk [rad/s^3]) when the robot has a
joint jerk limit (``robot.jerk_max``); joints are 0-based in arrays and 1-based in labels.
"""

from __future__ import annotations

import copy
import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path as _FsPath
from typing import Any

import numpy as np

from . import _core
from .config import (
    SCHEMA,
    anchor_paths,
    apply_overrides,
    build_path,
    build_problem_options,
    build_pso_options,
    build_robot,
    load_toml,
    resolve,
    resolve_mode,
    resolve_pso,
)

__all__ = [
    "QUANTITIES",
    "ALL_QUANTITIES",
    "JERK",
    "Binding",
    "Evaluation",
    "Trajectory",
    "Result",
    "Problem",
    "load",
]

#: Row order of the 3 x n statistics of the core, and the keys of the per-quantity dicts.
QUANTITIES = ("tau", "qd", "qdd")

#: The 4th row, present only with a joint jerk limit (``Problem.quantities == ALL_QUANTITIES``).
JERK = "qddd"

#: Every quantity in row order: the statistics have the first 3, or all 4 with a jerk limit.
ALL_QUANTITIES = (*QUANTITIES, JERK)

#: Units of the quantities, for labels.
UNITS = {"tau": "N m", "qd": "rad/s", "qdd": "rad/s^2", "qddd": "rad/s^3"}


def _plain(value: Any) -> Any:
    """Numpy scalars/arrays and nested containers as plain Python floats, ints and lists."""
    if isinstance(value, np.ndarray):
        return _plain(value.tolist())
    if isinstance(value, (np.bool_, bool)):
        return bool(value)
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (np.floating, float)):
        return float(value)
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def _real(value: Any, name: str) -> float:
    """A real scalar argument as float, or ``tetraj.InputError`` (a ValueError) naming it."""
    ok = isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, (bool, np.bool_))
    if not ok and isinstance(value, np.ndarray) and value.shape == () and value.dtype.kind in "iuf":
        ok = True
    if not ok:
        shown = repr(value) if len(repr(value)) <= 60 else repr(value)[:57] + "..."
        raise _core.InputError(f"{name}: expected a real number, got {shown}")
    return float(value)


def _integer(value: Any, name: str) -> int:
    """An integer argument, or ``tetraj.InputError`` naming it."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise _core.InputError(f"{name}: expected an integer, got {value!r}")
    return int(value)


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
        Peak path acceleration [m/s^2] (eq. 8).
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
            out[name] = _plain(getattr(self, name))
        out["h"] = _plain(self.h)
        out["binding"] = self.binding.to_dict()
        return _plain(out)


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
        return _plain(out)


class Problem:
    """A planning problem: robot, path, IK branch, cost weights and PSO settings.

    Build it with :func:`load` (from a TOML file) or :meth:`from_config` (from a dict). The joint
    path q = g(s) is solved once, at construction, by the core.

    Parameters
    ----------
    config : Mapping
        A configuration (see ``examples/paper.toml``); validated and completed by
        :func:`tetraj.config.resolve`.
    source : str or pathlib.Path, optional
        The file the configuration came from (informational).

    Raises
    ------
    ConfigError
        For an invalid configuration (naming the key).
    PathError
        When the robot cannot follow the path (unreachable pose, singularity, position limit).
    """

    def __init__(self, config: Mapping, *, source: str | _FsPath | None = None):
        self._config = resolve(config)
        self._source = None if source is None else str(source)
        cfg = self._config
        self._robot = build_robot(cfg["robot"])
        self._path = build_path(cfg["path"])
        self._core = _core.Problem(
            self._robot, self._path, np.asarray(cfg["ik"]["seed"], dtype=float), build_problem_options(cfg)
        )
        self._limits = {
            "tau": np.asarray(self._robot.tau_max(), dtype=float),
            "qd": np.asarray(self._robot.qd_max(), dtype=float),
            "qdd": np.asarray(self._robot.qdd_max(), dtype=float),
        }
        self._pso_options = build_pso_options(cfg["pso"])
        if self._core.quantities == 4:
            self._limits[JERK] = np.asarray(self._robot.jerk_max(), dtype=float)

    @classmethod
    def from_config(cls, config: Mapping, overrides: Sequence[str] | Mapping[str, Any] = ()) -> Problem:
        """Build a problem from a configuration dict (parsed TOML or resolved), with optional overrides."""
        return cls(apply_overrides(config, overrides) if overrides else config)

    # ---- properties ------------------------------------------------------------------------

    @property
    def config(self) -> dict:
        """The resolved configuration (a copy)."""
        return copy.deepcopy(self._config)

    @property
    def source(self) -> str | None:
        """The configuration file, if loaded from one."""
        return self._source

    @property
    def robot(self) -> _core.RobotModel:
        """The core robot model."""
        return self._robot

    @property
    def path(self) -> _core.Path:
        """The core path."""
        return self._path

    @property
    def core(self) -> _core.Problem:
        """The underlying ``tetraj._core.Problem``."""
        return self._core

    @property
    def joint_path(self) -> _core.JointPath:
        """The joint path g(s), g'(s), g''(s) on the IK grid, with its diagnostics."""
        return self._core.joint_path

    @property
    def dof(self) -> int:
        """Number of joints n."""
        return int(self._robot.dof)

    @property
    def path_length(self) -> float:
        """Path length s_e [m]."""
        return float(self._core.path_length)

    @property
    def limits(self) -> dict[str, np.ndarray]:
        """Joint limits per quantity: ``"tau"`` [N m], ``"qd"`` [rad/s], ``"qdd"`` [rad/s^2], each (n,);
        with a jerk limit also ``"qddd"`` [rad/s^3] (inf for a joint without one)."""
        return {k: v.copy() for k, v in self._limits.items()}

    @property
    def quantities(self) -> tuple[str, ...]:
        """The quantities the evaluation checks: ``QUANTITIES``, plus ``"qddd"`` with a jerk limit."""
        return ALL_QUANTITIES[: int(self._core.quantities)]

    @property
    def has_jerk_limit(self) -> bool:
        """Some joint has a finite ``robot.jerk_max``: the joint jerk is checked."""
        return int(self._core.quantities) == 4

    @property
    def output_rate(self) -> float:
        """Sample rate of exported trajectories [Hz] (``output.rate``)."""
        return float(self._config["output"]["rate"])

    def __repr__(self) -> str:
        return (
            f"Problem(robot={self._config['robot']['name']!r}, dof={self.dof}, "
            f"path={self._config['path']['type']!r}, length={self.path_length:.4f} m)"
        )

    # ---- evaluation ------------------------------------------------------------------------

    def box_violation(self, t_f: float, t_u: float, t_a: float) -> str:
        """Why x is outside the optimiser's search box of the ``[pso]`` settings, or ``""``.

        The box (t_min <= t_f <= t_max, alpha1 t_f <= t_u <= alpha2 t_f, 0 <= t_a <= (1 - t_a_margin)
        (t_f - t_u)/2, t_b >= t_b_min) holds the paper's uniform-section bounds; each bound is relaxed
        by 1e-9 relative. Computed by the core (``tetraj._core.box_violation``).
        """
        return _core.box_violation(self._pso_options, _real(t_f, "t_f"), _real(t_u, "t_u"), _real(t_a, "t_a"))

    def evaluate(
        self,
        t_f: float,
        t_u: float,
        t_a: float,
        mode: str = "structured",
        samples: int = 0,
        threads: int = 1,
        box: str = "report",
    ) -> Evaluation:
        """Cost and constraints of the timing x = [t_f, t_u, t_a].

        Parameters
        ----------
        t_f, t_u, t_a : float
            Total, uniform-speed and constant-acceleration durations [s].
        mode : {"structured", "direct"}
            Interpolated path coefficients (fast, what the optimiser uses) or IK + RNEA at every
            sample (the reference).
        samples : int
            Quadrature intervals; 0 uses ``cost.samples``.
        threads : int
            Direct mode only: threads sharing the samples (the result does not depend on it).
        box : {"report", "error"}
            What to do with an x outside the optimiser's search box (:meth:`box_violation`), e.g. a
            uniform section shorter than ``pso.alpha1`` t_f: ``"report"`` (default) evaluates it and
            says so in ``Evaluation.outside_box``; ``"error"`` raises ``tetraj.InputError`` naming
            the bound. Either way an x that defines no profile (t_b <= 0, ...) raises.

        Returns
        -------
        Evaluation

        Raises
        ------
        ValueError
            For an invalid timing (e.g. t_b = (t_f - t_u - 2 t_a)/4 <= 0), with the reason
            (``tetraj.InputError``); with ``box="error"``, for an x outside the box.
        """
        if box not in ("report", "error"):
            raise _core.InputError(f'evaluate: box: expected "report" or "error", got {box!r}')
        x = (_real(t_f, "evaluate: t_f"), _real(t_u, "evaluate: t_u"), _real(t_a, "evaluate: t_a"))
        # (an x that defines no profile is refused by the core below, with its own reason)
        reason = "" if _core.Profile.check(*x, 1.0) else self.box_violation(*x)
        if reason and box == "error":
            raise _core.InputError(
                f"evaluate: x = [{x[0]:.10g}, {x[1]:.10g}, {x[2]:.10g}] s is outside the optimiser's box: "
                f"{reason}"
            )
        ev = self._core.evaluate(
            *x,
            mode=mode,
            samples=_integer(samples, "evaluate: samples"),
            threads=_integer(threads, "evaluate: threads"),
        )
        return Evaluation.from_core(ev, self._limits, self.path_length, reason)

    def verify(
        self, t_f: float, t_u: float, t_a: float, factor: int | None = None, threads: int = 1
    ) -> Evaluation:
        """Direct-mode evaluation on a grid ``factor`` (default ``pso.verify_factor``) times denser
        than ``cost.samples``, as optimize() verifies its result."""
        factor = self._config["pso"]["verify_factor"] if factor is None else int(factor)
        return self.evaluate(
            t_f,
            t_u,
            t_a,
            mode="direct",
            samples=factor * self._config["cost"]["samples"],
            threads=threads,
        )

    def sample(
        self, t_f: float, t_u: float, t_a: float, dt: float = 1e-3, mode: str = "direct"
    ) -> Trajectory:
        """The trajectory on the uniform time grid t_k = k dt (plus t_f).

        Parameters
        ----------
        t_f, t_u, t_a : float
            The timing [s].
        dt : float
            Time step [s].
        mode : {"direct", "structured"}
            IK at every sample (reference) or interpolation of the IK grid.

        Returns
        -------
        Trajectory
        """
        return Trajectory.from_core(
            self._core.sample(
                _real(t_f, "sample: t_f"),
                _real(t_u, "sample: t_u"),
                _real(t_a, "sample: t_a"),
                _real(dt, "sample: dt"),
                mode=mode,
            )
        )

    def evaluate_timing(self, s: Any, sd: Any, substeps: int = 8) -> Any:
        """Cost and limits of any timing given on an s-grid (e.g. TOPP-RA's).

        Parameters
        ----------
        s : array (N+1,)
            Gridpoints [m], strictly increasing from 0 to s_e.
        sd : array (N+1,)
            Path speed at the gridpoints [m/s], >= 0; constant path acceleration in between.
        substeps : int
            Simpson steps per interval (even).

        Returns
        -------
        tetraj.timing.TimingEvaluation
        """
        from .timing import TimingEvaluation

        te = _core.evaluate_timing(
            self._core, np.asarray(s, dtype=float), np.asarray(sd, dtype=float), int(substeps)
        )
        return TimingEvaluation.from_core(te, {k: self._limits[k] for k in QUANTITIES})  # no jerk: s̈ jumps

    def profile(self, t_f: float, t_u: float, t_a: float) -> _core.Profile:
        """The path profile s(t) of the timing (``switching_times``, ``sdd_max``, ...)."""
        return _core.Profile(
            _real(t_f, "profile: t_f"),
            _real(t_u, "profile: t_u"),
            _real(t_a, "profile: t_a"),
            self.path_length,
        )

    # ---- optimisation ----------------------------------------------------------------------

    def pso_settings(self, seed: int | None = None, threads: int | None = None, **overrides: Any) -> dict:
        """The resolved ``[pso]`` settings with keyword overrides (unknown names raise ConfigError)."""
        return resolve_pso(self._config["pso"], dict(overrides, seed=seed, threads=threads))

    def mode_settings(self, cruise_speed: float | None = None, total_time: float | None = None) -> dict:
        """The resolved ``[mode]`` (``cruise_speed`` [m/s], ``total_time`` [s]; 0 = free).

        Either keyword, when not ``None``, replaces the configured mode (the other one becomes free).
        """
        return resolve_mode(self._config["mode"], {"cruise_speed": cruise_speed, "total_time": total_time})

    def cruise_speed_range(self, **pso_overrides: Any) -> tuple[float, float]:
        """Cruise speeds [m/s] the PSO box (``[pso]``: t_max, alpha1, alpha2, ...) allows on this path."""
        options = build_pso_options(self.pso_settings(**pso_overrides))
        lo, hi = _core.cruise_speed_range(options, self.path_length)
        return float(lo), float(hi)

    def optimize(
        self,
        seed: int | None = None,
        threads: int | None = None,
        progress: Callable[[int, int, float], Any] | None = None,
        cruise_speed: float | None = None,
        total_time: float | None = None,
        **pso_overrides: Any,
    ) -> Result:
        """Run the PSO of Section II-B on x = [t_f, t_u, t_a], then verify the best x.

        Parameters
        ----------
        seed : int, optional
            Random seed (default ``pso.seed``). Results do not depend on the thread count.
        threads : int, optional
            Worker threads (default ``pso.threads``; 0 = all cores).
        progress : callable, optional
            ``progress(iteration, iterations, best_fitness)`` after every iteration, on the calling
            thread; returning ``False`` stops the run early.
        cruise_speed, total_time : float, optional
            The mode (default ``[mode]``): a required cruise speed [m/s] (t_u = 2 s_e / v - t_f, the
            search runs over t_f and t_a) or a fixed total time [s] (the search runs over t_u and
            t_a); 0 = free. Giving one replaces the configured mode.
        **pso_overrides
            Any other ``[pso]`` key, e.g. ``swarm_size=20``; also ``sigma``, the penalty factor of
            eq. (11) used by the swarm (default ``cost.sigma``, which the evaluations always use).

        Returns
        -------
        Result
        """
        sigma = pso_overrides.pop("sigma", None)
        sigma = (
            self._config["cost"]["sigma"]
            if sigma is None
            else SCHEMA["cost"]["sigma"].convert(sigma, "sigma", {})
        )
        settings = self.pso_settings(seed=seed, threads=threads, **pso_overrides)
        options = build_pso_options(settings, sigma=sigma)
        mode = self.mode_settings(cruise_speed, total_time)
        self._check_mode(mode, settings, options)
        options.cruise_speed = mode["cruise_speed"]
        options.total_time = mode["total_time"]
        start = time.perf_counter()
        plan = _core.optimize(self._core, options, progress)
        wall = time.perf_counter() - start
        pso = plan.pso
        best = Evaluation.from_core(plan.best, self._limits, self.path_length)
        verification = Evaluation.from_core(plan.verification, self._limits, self.path_length)
        x = np.asarray(pso.x, dtype=float).copy()
        return Result(
            x=x,
            t_f=float(x[0]),
            t_u=float(x[1]),
            t_a=float(x[2]),
            fitness=float(pso.fitness),
            penalty=float(pso.penalty),
            J=float(pso.J),
            J_t=best.J_t,
            J_e=best.J_e,
            violation=float(pso.violation),
            feasible=bool(plan.feasible),
            history=np.asarray(pso.history, dtype=float).copy(),
            history_violation=np.asarray(pso.history_violation, dtype=float).copy(),
            history_x=np.asarray(pso.history_x, dtype=float).copy(),
            best=best,
            verification=verification,
            seed=int(pso.seed),
            threads=int(pso.threads),
            evaluations=int(pso.evaluations),
            wall_time=wall,
            uniform_share=best.uniform_share,
            cruise_speed=mode["cruise_speed"],
            total_time=mode["total_time"],
        )

    def _check_mode(self, mode: Mapping, settings: Mapping, options: Any) -> None:
        """Mode values the PSO box cannot hold, as ConfigErrors naming the ``[mode]`` key."""
        from .config import ConfigError

        v, T = mode["cruise_speed"], mode["total_time"]
        if v > 0:
            lo, hi = _core.cruise_speed_range(options, self.path_length)
            if not lo <= v <= hi:
                raise ConfigError(
                    f"mode.cruise_speed = {v} m/s: expected a speed the PSO box allows on this path "
                    f"(s_e = {self.path_length:.6g} m), {lo:.6g} <= v <= {hi:.6g} m/s (sd_max = "
                    f"2 s_e / (t_f + t_u) with t_f <= pso.t_max = {settings['t_max']} s and "
                    f"pso.alpha1 t_f <= t_u <= pso.alpha2 t_f)"
                )
        if T > 0:
            lo = settings["t_min"]
            if settings["t_b_min"] > 0:
                lo = max(lo, 4 * settings["t_b_min"] / (1 - settings["alpha1"]))
            if not lo <= T <= settings["t_max"]:
                raise ConfigError(
                    f"mode.total_time = {T} s: expected a time in the PSO box, {lo:.6g} <= t_f <= "
                    f"pso.t_max = {settings['t_max']} s"
                )


def load(path: str | _FsPath, overrides: Sequence[str] | Mapping[str, Any] = ()) -> Problem:
    """Load a TOML configuration file into a :class:`Problem`.

    Parameters
    ----------
    path : str or pathlib.Path
        The TOML file (e.g. ``examples/paper.toml``).
    overrides : sequence of str or Mapping, optional
        ``"KEY=VALUE"`` strings (e.g. ``"pso.seed=3"``) or a dotted-key mapping, applied before
        validation.

    Returns
    -------
    Problem

    Raises
    ------
    FileNotFoundError
        If the file does not exist.
    ConfigError
        For invalid TOML or configuration values.
    PathError
        When the robot cannot follow the path.
    """
    cfg = anchor_paths(load_toml(path), _FsPath(path).parent)
    if overrides:
        cfg = apply_overrides(cfg, overrides)
    return Problem(cfg, source=path)
