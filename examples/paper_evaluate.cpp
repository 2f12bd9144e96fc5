// C++ twin of examples/paper_evaluate.py: evaluate the paper's averaged timing, eq. (15), check it in
// direct mode, and optionally run a short PSO. Built as tetraj_example_paper (ctest runs it).
//
//   tetraj_example_paper [--optimize]
#include <cstdio>
#include <cstring>

#include "paper_problem.hpp"
#include "tetraj/plan.hpp"

using namespace tetraj;

int main(int argc, char** argv) {
  const Problem problem = example::paper_problem();
  std::printf("paper problem: path %.4f m in %d segments, %zu IK nodes\n", problem.path_length(),
              problem.path().num_segments(), problem.joint_path().nodes().size());

  const Evaluation ev = problem.evaluate(10.498, 8.394, 0.568);  // structured mode
  std::printf("J_t = %.3f s, J_e = %.1f N^2 m^2 s, J = %.4f, penalty = %.3g\n", ev.J_t, ev.J_e, ev.J,
              ev.penalty);
  const Binding& b = ev.binding;
  std::printf("feasible: %s; binding: %s of joint %d at %.4f of its limit (t = %.2f s)\n",
              ev.feasible ? "yes" : "no", quantity_name(b.quantity), b.joint + 1, b.ratio, b.t);

  const Evaluation ver = problem.evaluate(10.498, 8.394, 0.568, Mode::direct, 10 * problem.options().samples);
  std::printf("direct-mode check (%d samples): J = %.4f, max ratio %.4f\n", ver.samples, ver.J,
              ver.binding.ratio);

  const Trajectory traj = problem.sample(10.498, 8.394, 0.568, 1e-3);
  std::printf("%ld samples; peak tool speed %.4f m/s\n", static_cast<long>(traj.t.size()),
              traj.tool_speed.maxCoeff());

  if (argc > 1 && std::strcmp(argv[1], "--optimize") == 0) {
    PlanOptions o;
    o.swarm.swarm_size = 20;
    o.swarm.iterations = 30;
    const PlanResult r = optimize(problem, o);
    std::printf("PSO (20 x 30): t_f = %.3f, t_u = %.3f, t_a = %.3f s, fitness = %.4f, feasible = %s\n",
                r.pso.x(0), r.pso.x(1), r.pso.x(2), r.pso.fitness, r.feasible ? "yes" : "no");
    return r.feasible ? 0 : 3;
  }
  return 0;
}
