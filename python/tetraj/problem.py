"""The public Python API: a planning :class:`Problem` built from a configuration, and :func:`load`.

The result types it returns (:class:`Evaluation`, :class:`Result`, ...) live in :mod:`tetraj.results`
and are re-exported here.
"""

from __future__ import annotations

import copy
import time
from collections.abc import Callable, Mapping, Sequence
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
    config_keys,
    load_toml,
    resolve_loaded,
    resolve_mode,
    resolve_pso,
)
from .results import (
    ALL_QUANTITIES,
    JERK,
    QUANTITIES,
    UNITS,
    Binding,
    Evaluation,
    Result,
    TimingEvaluation,
    Trajectory,
)

__all__ = [
    "QUANTITIES",
    "ALL_QUANTITIES",
    "JERK",
    "UNITS",
    "Binding",
    "Evaluation",
    "Trajectory",
    "Result",
    "Problem",
    "load",
]


def _real(value: Any, name: str) -> float:
    """A real scalar argument as float, or ``tetraj.InputError`` (a ValueError) naming it."""
    ok = isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, (bool, np.bool_))
    if not ok and isinstance(value, np.ndarray) and value.shape == () and value.dtype.kind in "iuf":
        ok = True
    if not ok:
        shown = repr(value) if len(repr(value)) <= 60 else repr(value)[:57] + "..."
        raise _core.InputError(f"{name}: expected a real number, got {shown}")
    return float(value)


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
        self._build(*resolve_loaded(config))
        self._source = None if source is None else str(source)

    @classmethod
    def _from_resolved(cls, config: dict, chain: Any) -> Problem:
        """The problem of a configuration already resolved by ``resolve_loaded`` (with its URDF chain),
        without resolving it (and reading its URDF) again."""
        self = cls.__new__(cls)
        self._build(config, chain)
        self._source = None
        return self

    def _build(self, config: dict, chain: Any) -> None:
        """The core objects of a resolved configuration (the joint path is solved here)."""
        self._config = cfg = dict(config, pso=dict(config["pso"]))  # (t_max is filled in below)
        self._robot = build_robot(cfg["robot"], chain)
        self._path = build_path(cfg["path"])
        with config_keys():  # IkOptions / ProblemOptions are checked here, by the core
            seed = None if cfg["ik"]["seed"] is None else np.asarray(cfg["ik"]["seed"], dtype=float)
            self._core = _core.Problem(self._robot, self._path, seed, build_problem_options(cfg))
        self._limits = {
            "tau": np.asarray(self._robot.tau_max(), dtype=float),
            "qd": np.asarray(self._robot.qd_max(), dtype=float),
            "qdd": np.asarray(self._robot.qdd_max(), dtype=float),
        }
        self._auto_t_max = cfg["pso"]["t_max"] is None  # derived from the path and the mode
        mode = resolve_mode(cfg["mode"])
        self._pso_options = build_pso_options(cfg["pso"], mode=mode, path=self.path)
        cfg["pso"]["t_max"] = self._pso_options.box.t_max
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
    def ik_branch(self) -> _core.BranchChoice | None:
        """The automatic IK branch choice (None when ik.seed is given): docs/robots.md."""
        return self._core.ik_branch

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
        x = (_real(t_f, "t_f"), _real(t_u, "t_u"), _real(t_a, "t_a"))
        return _core.box_violation(self._core, self._pso_options, *x)

    def box_bound(self, t_f: float, t_u: float, t_a: float) -> Any:
        """The bound of the optimiser's box that x sits on (``tetraj._core.ActiveBound``: ``bound``,
        its configuration ``key`` and ``value``; ``key == ""`` when x is inside, off every bound)."""
        x = (_real(t_f, "t_f"), _real(t_u, "t_u"), _real(t_a, "t_a"))
        return _core.active_box_bound(self._core, self._pso_options, *x)

    def box_bound_dict(self, t_f: float, t_u: float, t_a: float) -> dict:
        """:meth:`box_bound` as a JSON-ready dict (empty when x is off every bound)."""
        b = self.box_bound(t_f, t_u, t_a)
        return {"bound": b.bound, "key": b.key, "value": float(b.value)} if b.key else {}

    def seam_dict(self, t_f: float, t_u: float, t_a: float) -> dict:
        """Where the profile of x puts the seam (``tetraj._core.seam_window``), JSON-ready: the seam
        [s_begin, s_end] [m], the share of its length at the cruise speed, the ramp length and the
        lead lengths the ramps use [m], the process-on/off instants t_on, t_off [s] and the speed."""
        w = _core.seam_window(self._core, _real(t_f, "t_f"), _real(t_u, "t_u"), _real(t_a, "t_a"))
        names = ("s_begin", "s_end", "share", "ramp", "lead_in", "lead_out", "t_on", "t_off", "speed")
        out = {name: float(getattr(w, name)) for name in names}
        out["leads"] = [float(w.s_begin), float(self.path_length - w.s_end)]
        out["uniform"] = str(self._pso_options.box.uniform)
        return out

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
        ev = self._core.evaluate(*x, mode=mode, samples=samples, threads=threads)  # (checked by the core)
        return Evaluation.from_core(ev, self._limits, self.path_length, reason)

    def verify(
        self, t_f: float, t_u: float, t_a: float, factor: int | None = None, threads: int = 1
    ) -> Evaluation:
        """Direct-mode evaluation on a grid ``factor`` (default ``pso.verify_factor``) times denser
        than ``cost.samples``, as optimize() verifies its result (factor: an integer 1 ... 100)."""
        factor = self._config["pso"]["verify_factor"] if factor is None else factor
        samples = _core.verification_samples(self._core, factor, "verify.factor")
        return self.evaluate(t_f, t_u, t_a, mode="direct", samples=samples, threads=threads)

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
            Simpson steps per interval (an even integer 2 ... 1000; at most 1e7 samples in all).

        Returns
        -------
        TimingEvaluation
        """
        te = _core.evaluate_timing(self._core, s, sd, substeps)  # (arguments checked by the core)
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
        options = build_pso_options(self.pso_settings(**pso_overrides), path=self.path)
        with config_keys():
            lo, hi = _core.cruise_speed_range(options, self.path_length)
        return float(lo), float(hi)

    def _plan_options(
        self, seed: Any, threads: Any, cruise_speed: Any, total_time: Any, pso_overrides: dict
    ) -> tuple[_core.PlanOptions, dict]:
        """The core options of a run of :meth:`optimize` (and its mode), from ``[pso]``, ``[mode]`` and
        the overrides (``sigma``: the swarm's penalty factor; t_max derived again for the mode when
        ``pso.t_max`` was not given)."""
        pso_overrides = dict(pso_overrides)
        sigma = pso_overrides.pop("sigma", None)
        sigma = (
            self._config["cost"]["sigma"]
            if sigma is None
            else SCHEMA["cost"]["sigma"].convert(sigma, "sigma", {})
        )
        settings = self.pso_settings(seed=seed, threads=threads, **pso_overrides)
        if self._auto_t_max and "t_max" not in pso_overrides:
            settings["t_max"] = None  # derived again for the mode of this run
        mode = self.mode_settings(cruise_speed, total_time)
        return build_pso_options(settings, sigma=sigma, mode=mode, path=self.path), mode

    def feasible_limits(
        self, seed: int | None = None, threads: int | None = None, rel_tol: float = 1e-3, **pso_overrides: Any
    ) -> dict:
        """What would plan feasibly on this path and limits (``tetraj._core.feasible_limits``): the fastest
        feasible required cruise speed [m/s] and the shortest feasible fixed total time [s] (0: none in the
        box), each found by bisection to ``rel_tol`` with :meth:`optimize`'s search over the remaining free
        parameters (same ``[pso]`` settings and overrides), the t_max each was planned with (raised above
        ``pso.t_max`` when the mode needs it) and the number of plans it took."""
        options, _ = self._plan_options(seed, threads, None, None, pso_overrides)
        with config_keys():
            found = _core.feasible_limits(self._core, options, rel_tol)
        names = ("cruise_speed", "speed_t_max", "total_time", "time_t_max", "plans")
        return {name: getattr(found, name) for name in names}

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
        options, mode = self._plan_options(seed, threads, cruise_speed, total_time, pso_overrides)
        start = time.perf_counter()
        with config_keys():  # the core checks the mode against the box: name its [mode] key
            plan = _core.optimize(self._core, options, progress)
        return Result.from_core(plan, self._limits, self.path_length, time.perf_counter() - start, mode)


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
