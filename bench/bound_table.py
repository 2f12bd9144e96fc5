"""The lower bound on J beside the plan and beside COPP (docs/compare.md, "The lower bound").

    PYTHONPATH=python python bench/bound_table.py examples/paper.toml [more.toml ...]

Per example: the plan (PSO, the configuration's settings) and its gap to the certified bound with its
own uniform section (refine 1 and 4 intervals per IK cell) and to the discretised optimum (which
converges from above); then, without the section and without friction, on the same 400-interval
gridpoints off the segment boundaries (``copp_grid``): COPP's TOPP2, COPP2 with the time term alone and
COPP2 (time-energy), tetraj's discretised optimum time-only and time-energy, and the certified bound
(refine 1): t_f, J_e, J and solve time; then each time-energy optimum scored by the other's energy
quadrature.
"""

from __future__ import annotations

import sys

import tetraj
from tetraj.bound import lower_bound, plan_bound
from tetraj.copp_side import copp_energy, copp_grid, copp_runs


def _line(name: str, t_f: float, J_e: float, J: float, seconds: float) -> str:
    return f"    {name:22s} t_f {t_f:8.4f} s  J_e {J_e:10.5g}  J {J:9.5g}  solve {seconds:6.3f} s"


def main(paths: list[str]) -> None:
    for path in paths:
        p = tetraj.load(path)
        plan = p.optimize()
        J = plan.verification.J
        print(f"== {path}: plan J = {J:.5g} (t_f {plan.t_f:.4g} s, J_e {plan.verification.J_e:.5g})")
        for name, lb in (
            ("certified, refine 1", plan_bound(p, plan)),
            ("certified, refine 4", plan_bound(p, plan, refine=4)),
            ("discretised, 800", plan_bound(p, plan, certified=False, intervals=800)),
        ):
            print(f"  {name:20s} J >= {lb.J:.5g} (J_t {lb.J_t:.4g}, J_e {lb.J_e:.5g}) gap {lb.gap(J):.2f} %")
        _side_by_side(path, p)


def _side_by_side(path: str, p: tetraj.Problem) -> None:
    grid = copp_grid(p, 400)
    free = lower_bound(p, friction=False, certified=False, grid=grid)
    fast = lower_bound(tetraj.load(path, ["cost.w2=0"]), friction=False, certified=False, grid=grid)
    cert = lower_bound(p, friction=False)
    runs = copp_runs(p, grid)
    print(f"  no section, no friction, {free.gridpoints} gridpoints off the segment boundaries:")
    print(_line("tetraj time only", fast.J_t, float("nan"), fast.J, fast.solve_time))
    print(_line("tetraj discretised", free.J_t, free.J_e, free.J, free.solve_time))
    print(_line("tetraj certified", cert.J_t, cert.J_e, cert.J, cert.solve_time))
    for r in runs.values():
        print(_line("COPP " + r.solver, r.t_f, r.energy, r.objective, r.solve_time))
    w1, w2 = float(p.config["cost"]["w1"]), float(p.config["cost"]["w2"])
    copp2 = runs["COPP2"]
    ours = w1 * free.J_t + w2 * copp_energy(p, free.s, free.sd**2)
    print(
        f"  J(COPP2) / J(tetraj) - 1 = {copp2.objective / free.J - 1:.2e}; by COPP2's rule tetraj's timing "
        f"has J {ours:.9g}, COPP2's {copp2.objective:.9g} ({ours / copp2.objective - 1:.1e})"
    )
    print(
        f"  t_f: COPP2 time only / tetraj - 1 = {runs['COPP2_time'].t_f / fast.J_t - 1:.1e}, "
        f"TOPP2 / tetraj - 1 = {runs['TOPP2'].t_f / fast.J_t - 1:.1e}"
    )


if __name__ == "__main__":
    main(sys.argv[1:] or ["examples/paper.toml"])
