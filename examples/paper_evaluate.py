"""Scripting example: evaluate the paper's averaged optimal timing, eq. (15), and run a short PSO.

Run from the repository root::

    python examples/paper_evaluate.py [--optimize]
"""

from __future__ import annotations

import sys
from pathlib import Path

import tetraj

HERE = Path(__file__).resolve().parent


def main() -> int:
    problem = tetraj.load(HERE / "paper.toml")
    print(problem)

    # The paper's mean solution (15): t_f = 10.498 s, t_u = 8.394 s, t_a = 0.568 s.
    ev = problem.evaluate(10.498, 8.394, 0.568)
    print(f"J_t = {ev.J_t:.3f} s, J_e = {ev.J_e:.1f} N^2 m^2 s, J = {ev.J:.4f}, penalty = {ev.penalty:.3g}")
    print(f"cruise speed {ev.sd_max:.4f} m/s for {ev.t_u / ev.t_f:.0%} of the motion")
    b = ev.binding
    print(f"feasible: {ev.feasible}; binding: {b.label} at {b.ratio:.3f} of its limit (t = {b.t:.2f} s)")
    for q in ("tau", "qd", "qdd"):
        print(f"  max {q:>3} / limit: " + " ".join(f"{r:6.3f}" for r in ev.ratio[q]))

    # The reference evaluation (IK + RNEA at every sample), pso.verify_factor (default 2) times denser.
    ver = problem.verify(10.498, 8.394, 0.568)
    print(f"direct-mode check ({ver.samples} samples): J = {ver.J:.4f}, max ratio {ver.max_ratio():.4f}")

    # The trajectory at 1 kHz: samples x joints arrays.
    traj = problem.sample(10.498, 8.394, 0.568, dt=1e-3)
    print(f"{len(traj)} samples; peak tool speed {traj.tool_speed.max():.4f} m/s")

    if "--optimize" in sys.argv[1:]:
        result = problem.optimize(seed=1, swarm_size=20, iterations=30)
        print(
            f"PSO (20 x 30): t_f = {result.t_f:.3f}, t_u = {result.t_u:.3f}, t_a = {result.t_a:.3f} s, "
            f"fitness = {result.fitness:.4f}, feasible = {result.feasible} ({result.wall_time:.2f} s)"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
