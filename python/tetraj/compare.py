"""Our plan beside the time-optimal one: TOPP-RA under the same limits, scored with our cost.

TOPP-RA (PyPI ``toppra``, the optional extra ``tetraj[compare]``) computes the time-optimal path
parameterisation of the same joint path q = g(s) under the same limits; this module only builds its
constraints and calls it (the algorithm is TOPP-RA's, the dynamics are the core's).

The constraints are TOPP-RA's *canonical linear* form ``a_i u + b_i x + c_i = v, F v <= g`` in
u = s̈ and x = ṡ², built from the core's structured coefficients at the gridpoints
(``_core.path_coefficients``: g', g'', a = M g', b = M g'' + C g', c = G, cubic interpolation of the
IK grid exactly as our planner's evaluation), not from a spline fit of q(s):

- joint speed: ``|g'(s)| ṡ <= qd_max`` as the bound ``x <= min_j (qd_max_j / |g'_j|)^2``;
- joint acceleration: ``|g' u + g'' x| <= qdd_max``;
- torque: ``|a u + b x + c + mu g' ṡ| <= tau_max``.

Each interval [s_i, s_{i+1}] is checked with its own u at both ends (TOPP-RA's "interpolation"
discretisation: x_{i+1} = x_i + 2 Δ_i u, with the one-sided coefficients at segment boundaries, where
g'' jumps) and in the middle (x_i + Δ_i u; joint speed too). Between these points the limits can
still be exceeded slightly: our evaluation of the result reports by how much (paper example, default
grid of 4 gridpoints per ``ik.ds``: not at all beyond the margin; 1 mm grid: 6e-5).

Viscous friction mu g' ṡ = mu g' sqrt(x) is not of TOPP-RA's second-order form. It is bounded
conservatively by linear functions of x, valid for every x >= 0: where it pushes towards the limit,
by the tangent of the concave sqrt at a reference x_0 (sqrt(x) <= sqrt(x_0)/2 + x / (2 sqrt(x_0)));
where it pulls away, by the chord sqrt(x) >= x / sqrt(x_max) on [0, x_max] (x_max: the speed bound).
The reference starts at the speed bound and is then TOPP-RA's own previous solution
(``friction_passes`` rounds); every round's result satisfies the full friction model at the
gridpoints. ``friction="ignore"`` leaves the term out of TOPP-RA's constraints (our evaluation of the
result still includes it), which quantifies what the conservative treatment costs.

The limits are tightened by ``pso.limit_margin`` like the planner's. The resulting timing is scored by
:meth:`tetraj.Problem.evaluate_timing` (the core), with the same J = w1 t_f + w2 ∫τᵀτ dt.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import _core
from .config import ConfigError
from .problem import Problem, Result
from .timing import TimingEvaluation

__all__ = [
    "TOPPRA_HINT",
    "MissingDependencyError",
    "TimeOptimal",
    "Comparison",
    "require_toppra",
    "time_optimal",
    "compare",
]

#: What to install for this module.
TOPPRA_HINT = "pip install tetraj[compare]"


class MissingDependencyError(ImportError):
    """An optional dependency (TOPP-RA) is not installed; the message says what to install."""


def require_toppra() -> Any:
    """Import and return ``toppra``.

    Raises
    ------
    MissingDependencyError
        Naming ``pip install tetraj[compare]``.
    """
    try:
        import toppra
        import toppra.algorithm  # noqa: F401
        import toppra.constraint  # noqa: F401
    except ImportError as e:
        raise MissingDependencyError(
            f"the comparison needs TOPP-RA, which is not installed: {TOPPRA_HINT} (import error: {e})"
        ) from e
    return toppra


@dataclass(frozen=True, repr=False)
class TimeOptimal:
    """TOPP-RA's time-optimal timing of the problem's path, scored by the core.

    Attributes
    ----------
    evaluation : TimingEvaluation
        The timing (s, ṡ, s̈, t on the gridpoints) with our cost and limits.
    friction : str
        ``"bound"`` (conservative linear bounds of mu g' ṡ) or ``"ignore"``.
    passes : int
        TOPP-RA runs made (friction bound refinements).
    t_f_passes : list of float
        t_f after each run [s].
    sd_bound : numpy.ndarray (N+1,)
        The joint-speed bound on ṡ at the gridpoints [m/s].
    limit_margin : float
        Relative tightening of every limit given to TOPP-RA.
    gridpoints : int
        N + 1.
    """

    evaluation: TimingEvaluation
    friction: str
    passes: int
    t_f_passes: list
    sd_bound: np.ndarray
    limit_margin: float
    gridpoints: int

    @property
    def t_f(self) -> float:
        """Time-optimal duration [s]."""
        return self.evaluation.t_f

    def __repr__(self) -> str:
        return f"TimeOptimal(t_f={self.t_f:.6g}, friction={self.friction!r}, evaluation={self.evaluation!r})"

    def to_dict(self, arrays: bool = False) -> dict:
        """JSON-ready dict."""
        out = dict(
            self.evaluation.to_dict(arrays=arrays),
            friction=self.friction,
            passes=self.passes,
            t_f_passes=[float(x) for x in self.t_f_passes],
            limit_margin=self.limit_margin,
            gridpoints=self.gridpoints,
        )
        if arrays:
            out["sd_bound"] = self.sd_bound.tolist()
        return out


def _gridpoints(problem: Problem, count: int | None) -> np.ndarray:
    """Uniform gridpoints on [0, s_e] (``count`` of them, default four per IK node spacing) plus
    every segment boundary."""
    s_e = problem.path_length
    if count is None:
        # 4 per IK node spacing: at 1 mm spacing TOPP-RA's limits, enforced at the gridpoints, are
        # exceeded in between by up to 4e-4 (paper example); at 0.25 mm by less than limit_margin.
        count = 4 * int(math.ceil(s_e / problem.config["ik"]["ds"])) + 1
    if not isinstance(count, (int, np.integer)) or isinstance(count, bool) or count < 3:
        raise ValueError(f"gridpoints = {count!r}: expected an integer >= 3")
    grid = np.linspace(0.0, s_e, int(count))
    bounds = np.asarray(problem.path.boundaries, dtype=float)
    grid = np.union1d(grid, bounds[1:-1])
    grid = grid[np.concatenate(([True], np.diff(grid) > 1e-9 * s_e))]
    grid[0], grid[-1] = 0.0, s_e
    return grid


class _Rows:
    """Normalised constraint rows ``(a u + b x + c) / limit <= 1`` at each gridpoint."""

    def __init__(self, N1: int):
        self.a: list[np.ndarray] = []
        self.b: list[np.ndarray] = []
        self.c: list[np.ndarray] = []
        self.N1 = N1

    def add(self, a: np.ndarray, b: np.ndarray, c: np.ndarray, limit: np.ndarray) -> None:
        """Rows for ``|a u + b x + c| <= limit`` when the bounds of friction are already in b, c."""
        self.a.append(a / limit)
        self.b.append(b / limit)
        self.c.append(c / limit)

    def arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return np.hstack(self.a), np.hstack(self.b), np.hstack(self.c)


def _friction_bounds(
    k: np.ndarray, x0: np.ndarray, x_max: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Linear bounds of f(x) = k sqrt(x) for 0 <= x <= x_max (per gridpoint and joint):
    f <= b_up x + c_up and f >= b_lo x + c_lo, tangent at x0 where needed, chord elsewhere."""
    r0 = np.sqrt(x0)[:, None]
    rmax = np.sqrt(x_max)[:, None]
    tangent_b, tangent_c = k / (2.0 * r0), k * r0 / 2.0  # >= k sqrt(x) when k >= 0
    chord_b = k / rmax  # k x / sqrt(x_max): <= k sqrt(x) when k >= 0, on [0, x_max]
    pos = k >= 0
    b_up = np.where(pos, tangent_b, chord_b)
    c_up = np.where(pos, tangent_c, 0.0)
    b_lo = np.where(pos, chord_b, tangent_b)
    c_lo = np.where(pos, 0.0, tangent_c)
    return b_up, c_up, b_lo, c_lo


def _run_toppra(toppra: Any, problem: Problem, grid: np.ndarray, q_grid: np.ndarray, a, b, c, xbound):
    """One TOPP-RA run on precomputed canonical rows (F = [I], g = 1: each row <= 1)."""
    from toppra.constraint import ConstraintType, DiscretizationType, LinearConstraint

    m = a.shape[1]

    class _Precomputed(LinearConstraint):
        def __init__(self) -> None:
            super().__init__()
            self.constraint_type = ConstraintType.CanonicalLinear
            self.discretization_type = DiscretizationType.Interpolation
            self.identical = True
            self.dof = problem.dof

        def compute_constraint_params(self, path: Any, gridpoints: np.ndarray, *args: Any, **kwargs: Any):
            if len(gridpoints) != len(grid) or not np.array_equal(gridpoints, grid):
                raise ValueError("TOPP-RA asked for other gridpoints than the ones the rows were built on")
            return a, b, c, np.eye(m), np.ones(m), None, xbound

    path = toppra.SplineInterpolator(grid, q_grid)
    algo = toppra.algorithm.TOPPRA([_Precomputed()], path, gridpoints=grid, solver_wrapper="seidel")
    _sdd, sd, _v, K = algo.compute_parameterization(0.0, 0.0, return_data=True)
    if sd is None or not np.all(np.isfinite(sd)):
        raise _core.Error(
            "TOPP-RA found no feasible parameterisation of the path under the limits (the path is not "
            "controllable from rest to rest; controllable set at the start: "
            f"{None if K is None else K[0].tolist()})"
        )
    return np.sqrt(np.maximum(np.asarray(sd, dtype=float) ** 2, 0.0))


def time_optimal(
    problem: Problem,
    gridpoints: int | None = None,
    friction: str = "bound",
    friction_passes: int = 2,
    limit_margin: float | None = None,
    substeps: int = 8,
) -> TimeOptimal:
    """The time-optimal timing of the problem's path by TOPP-RA, under the problem's limits.

    Parameters
    ----------
    problem : Problem
    gridpoints : int, optional
        Number of uniform gridpoints (segment boundaries are added); default four per ``ik.ds``.
    friction : {"bound", "ignore"}
        How viscous friction enters TOPP-RA's torque constraint (see the module docstring).
    friction_passes : int
        TOPP-RA runs with ``friction="bound"``, each tightening the bound around the previous result.
    limit_margin : float, optional
        Relative tightening of every limit (default ``pso.limit_margin``, as the planner).
    substeps : int
        Simpson steps per interval of the core's evaluation.

    Returns
    -------
    TimeOptimal

    Raises
    ------
    MissingDependencyError
        Without TOPP-RA (``pip install tetraj[compare]``).
    ValueError
        For bad arguments, naming them.
    tetraj.TetrajError
        When TOPP-RA finds no feasible parameterisation.
    """
    if friction not in ("bound", "ignore"):
        raise ValueError(f'friction = {friction!r}: expected "bound" or "ignore"')
    if not isinstance(friction_passes, int) or friction_passes < 1:
        raise ValueError(f"friction_passes = {friction_passes!r}: expected an integer >= 1")
    margin = problem.config["pso"]["limit_margin"] if limit_margin is None else float(limit_margin)
    if not 0.0 <= margin < 1.0:
        raise ValueError(f"limit_margin = {limit_margin!r}: expected 0 <= limit_margin < 1")
    toppra = require_toppra()
    import logging

    logging.getLogger("toppra").setLevel(logging.ERROR)  # the library is quiet

    grid = _gridpoints(problem, gridpoints)
    core = problem.core
    L = _core.path_coefficients(core, grid, "left")
    R = _core.path_coefficients(core, grid, "right")
    lim = {k: v * (1.0 - margin) for k, v in problem.limits.items()}
    mu = np.asarray(problem.robot.viscous(), dtype=float)
    n = problem.dof
    N1 = len(grid)
    delta = np.diff(grid)

    dq_max = np.maximum(np.abs(np.asarray(L.dq)), np.abs(np.asarray(R.dq)))
    with np.errstate(divide="ignore"):
        x_speed = np.min((lim["qd"][None, :] / dq_max) ** 2, axis=1)
    x_speed = np.minimum(x_speed, 1e12)  # a point where no joint moves: no finite bound
    xbound = np.column_stack([np.zeros(N1), x_speed])

    # Interval i is checked with its own u_i at three points: the near end (right-side coefficients
    # at s_i, x_i), the middle (s_i + delta_i / 2, x_i + delta_i u_i: x is linear in s) and the far
    # end (left-side coefficients at s_{i+1}, x_i + 2 delta_i u_i). The last gridpoint's rows use its
    # own coefficients (its u is not used by the timing).
    mid_s = 0.5 * (grid[:-1] + grid[1:])
    M = _core.path_coefficients(core, mid_s, "right")  # no boundary inside an interval

    def near(arr: Any) -> np.ndarray:
        return np.asarray(arr, dtype=float)

    def far(arr: Any) -> np.ndarray:
        x = np.asarray(arr, dtype=float)
        return np.vstack([x[1:], x[-1:]])

    def mid(arr: Any, last: Any) -> np.ndarray:
        return np.vstack([np.asarray(arr, dtype=float), np.asarray(last, dtype=float)[-1:]])

    d2 = np.append(2.0 * delta, 0.0)[:, None]
    d1 = np.append(delta, 0.0)[:, None]
    sides = {
        "near": dict(g1=near(R.dq), g2=near(R.ddq), A=near(R.a), B=near(R.b), C=near(R.c), shift=0.0),
        "mid": dict(
            g1=mid(M.dq, L.dq),
            g2=mid(M.ddq, L.ddq),
            A=mid(M.a, L.a),
            B=mid(M.b, L.b),
            C=mid(M.c, L.c),
            shift=d1,
        ),
        "far": dict(g1=far(L.dq), g2=far(L.ddq), A=far(L.a), B=far(L.b), C=far(L.c), shift=d2),
    }
    with np.errstate(divide="ignore"):
        x_speed_mid = np.min((lim["qd"][None, :] / np.abs(sides["mid"]["g1"])) ** 2, axis=1)
    x_speed_mid = np.minimum(x_speed_mid, 1e12)
    x_speed_at = {"near": x_speed, "mid": x_speed_mid, "far": np.append(x_speed[1:], x_speed[-1])}

    def refs(x: np.ndarray) -> dict:
        return {"near": x, "mid": np.append(0.5 * (x[:-1] + x[1:]), x[-1]), "far": np.append(x[1:], x[-1])}

    x_ref = {side: x_speed_at[side].copy() for side in sides}
    finite = x_speed[x_speed < 1e12]
    x_floor = 1e-9 * (float(np.max(finite)) if finite.size else 1.0)  # keeps the tangent's slope finite
    ev = None
    passes = friction_passes if friction == "bound" else 1
    t_f_passes: list[float] = []
    sd = None
    for _ in range(passes):
        rows = _Rows(N1)
        # joint speed in the middle of the interval: x_i + delta_i u_i <= the bound there
        rows.add(d1 / x_speed_mid[:, None], np.ones((N1, 1)) / x_speed_mid[:, None], np.zeros((N1, 1)), 1.0)
        for side, co in sides.items():
            shift = co["shift"]
            zero = np.zeros((N1, n))
            # qdd = g' u + g'' x
            rows.add(co["g1"] + shift * co["g2"], co["g2"], zero, lim["qdd"])
            rows.add(-(co["g1"] + shift * co["g2"]), -co["g2"], zero, lim["qdd"])
            # tau = A u + B x + C + mu g' sqrt(x)
            if friction == "bound":
                xs = x_speed_at[side]
                x0 = np.clip(x_ref[side], x_floor, xs)
                b_up, c_up, b_lo, c_lo = _friction_bounds(mu[None, :] * co["g1"], x0, np.maximum(xs, x0))
            else:
                b_up = c_up = b_lo = c_lo = np.zeros((N1, n))
            Bu, Bl = co["B"] + b_up, co["B"] + b_lo
            rows.add(co["A"] + shift * Bu, Bu, co["C"] + c_up, lim["tau"])  # tau <= tau_max
            rows.add(-(co["A"] + shift * Bl), -Bl, -(co["C"] + c_lo), lim["tau"])  # -tau <= tau_max
        a, b, c = rows.arrays()
        sd = _run_toppra(toppra, problem, grid, np.asarray(L.q, dtype=float), a, b, c, xbound)
        ev = problem.evaluate_timing(grid, sd, substeps)
        t_f_passes.append(ev.t_f)
        x_ref = refs(sd**2)
    assert ev is not None
    return TimeOptimal(
        evaluation=ev,
        friction=friction,
        passes=passes,
        t_f_passes=t_f_passes,
        sd_bound=np.sqrt(x_speed),
        limit_margin=margin,
        gridpoints=N1,
    )


@dataclass(frozen=True, repr=False)
class Comparison:
    """Our plan and TOPP-RA's time-optimal timing of the same path under the same limits.

    Attributes
    ----------
    ours : Result
        The PSO plan (the configuration's settings and mode).
    toppra : TimeOptimal
        Time-optimal, friction bounded conservatively (feasible under the full model).
    toppra_no_friction : TimeOptimal or None
        Time-optimal with friction left out of TOPP-RA's constraints (scored with friction).
    """

    ours: Result
    toppra: TimeOptimal
    toppra_no_friction: TimeOptimal | None = None

    @property
    def time_ratio(self) -> float:
        """t_f(ours) / t_f(TOPP-RA, time-optimal): what the uniform-speed section and the smooth
        7-phase profile cost in time (>= 1)."""
        return self.ours.t_f / self.toppra.t_f

    def to_dict(self) -> dict:
        """JSON-ready dict."""
        out = {
            "ours": self.ours.to_dict(history=False),
            "toppra": self.toppra.to_dict(arrays=True),
            "time_ratio": self.time_ratio,
            "energy_ratio": self.ours.verification.J_e / self.toppra.evaluation.J_e,
        }
        if self.toppra_no_friction is not None:
            out["toppra_no_friction"] = self.toppra_no_friction.to_dict()
        return out


def compare(
    problem: Problem,
    seed: int | None = None,
    threads: int | None = None,
    gridpoints: int | None = None,
    no_friction_variant: bool = True,
    progress: Any = None,
) -> Comparison:
    """Plan with the PSO (configuration settings and mode) and compute TOPP-RA's time-optimal timing.

    Parameters
    ----------
    problem : Problem
    seed, threads : int, optional
        PSO seed and threads (defaults from ``[pso]``).
    gridpoints : int, optional
        TOPP-RA gridpoints (see :func:`time_optimal`).
    no_friction_variant : bool
        Also run TOPP-RA with friction left out of its constraints.
    progress : callable, optional
        Passed to :meth:`Problem.optimize`.

    Returns
    -------
    Comparison
    """
    require_toppra()
    if not isinstance(problem, Problem):
        raise ConfigError(f"problem: expected a tetraj.Problem, got {type(problem).__name__}")
    ours = problem.optimize(seed=seed, threads=threads, progress=progress)
    topp = time_optimal(problem, gridpoints=gridpoints, friction="bound")
    free = time_optimal(problem, gridpoints=gridpoints, friction="ignore") if no_friction_variant else None
    return Comparison(ours=ours, toppra=topp, toppra_no_friction=free)
