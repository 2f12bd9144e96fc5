"""Any timing of the problem's path, evaluated by the core with the cost and limits of the plan.

:meth:`tetraj.Problem.evaluate_timing` wraps ``tetraj._core.evaluate_timing``: a timing given as path
speeds on an s-grid with constant path acceleration between gridpoints (the form TOPP-RA returns),
evaluated on the structured dynamics of the problem's joint path (friction included).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from .problem import QUANTITIES, Binding, _plain, _rows

__all__ = ["TimingEvaluation"]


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
        return _plain(out)
