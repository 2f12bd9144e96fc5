#include "bind.hpp"
#include "tetraj/pso.hpp"

namespace tetraj::python {

void bind_pso(py::module_& m) {
  py::class_<PsoOptions> options(m, "PsoOptions", "PSO settings; defaults from the paper's Table III.");
  keyword_init(options)
      .def_readwrite("swarm_size", &PsoOptions::swarm_size, "m")
      .def_readwrite("iterations", &PsoOptions::iterations, "N")
      .def_readwrite("inertia", &PsoOptions::inertia, "w")
      .def_readwrite("c1", &PsoOptions::c1)
      .def_readwrite("c2", &PsoOptions::c2)
      .def_readwrite("pseudo_time", &PsoOptions::pseudo_time, "p_t")
      .def_readwrite("t_max", &PsoOptions::t_max, "[s]")
      .def_readwrite("t_min", &PsoOptions::t_min, "[s]")
      .def_readwrite("alpha1", &PsoOptions::alpha1)
      .def_readwrite("alpha2", &PsoOptions::alpha2)
      .def_readwrite("t_a_margin", &PsoOptions::t_a_margin)
      .def_readwrite("t_b_min", &PsoOptions::t_b_min, "shortest transition t_b [s] (0: the paper's box)")
      .def_property(
          "bounds", [](const PsoOptions& o) { return std::string(to_string(o.bounds)); },
          [](PsoOptions& o, const std::string& v) { o.bounds = bound_handling_from_string(v); },
          "\"clamp\" | \"reflect\" | \"fraction\"")
      .def_property(
          "constraints", [](const PsoOptions& o) { return std::string(to_string(o.constraints)); },
          [](PsoOptions& o, const std::string& v) { o.constraints = constraint_handling_from_string(v); },
          "\"feasibility_first\" | \"paper\"")
      .def_readwrite("sigma", &PsoOptions::sigma)
      .def_readwrite("seed", &PsoOptions::seed)
      .def_readwrite("threads", &PsoOptions::threads, "0: hardware concurrency")
      .def_readwrite(
          "limit_margin", &PsoOptions::limit_margin,
          "optimize() plans against limits x (1 - limit_margin); the verification uses the true ones")
      .def_readwrite("verify_factor", &PsoOptions::verify_factor,
                     "optimize() verifies the best x in direct mode on verify_factor x samples intervals")
      .def_readwrite("cruise_speed", &PsoOptions::cruise_speed,
                     "mode: required cruise speed sd_max [m/s] (t_u = 2 s_e / v - t_f); 0 or NaN: free")
      .def_readwrite("total_time", &PsoOptions::total_time,
                     "mode: fixed total time t_f [s] (search over t_u, t_a); 0 or NaN: free")
      .def(
          "validate", [](const PsoOptions& o) { validate(o); },
          "Raise InputError (.field: the PsoOptions field) unless these options are valid; the swarm checks "
          "them again when it starts.");
  m.def(
      "verification_samples",
      [](const Problem& problem, const py::object& factor, const std::string& field) {
        std::string name = field;  // "verify.factor" -> "verify: factor", as the other arguments
        if (name.find('.') != std::string::npos) name.replace(name.find('.'), 1, ": ");
        return verification_samples(problem, int_arg(factor, name), field);
      },
      py::arg("problem"), py::arg("factor"), py::arg("field") = "PsoOptions.verify_factor",
      "Intervals of the dense verification: factor x problem.options.samples, checked (InputError naming "
      "field).");
  m.attr("MAX_VERIFY_FACTOR") = kMaxVerifyFactor;
  m.def("cruise_speed_range", &cruise_speed_range, py::arg("options"), py::arg("path_length"),
        "(v_min, v_max) [m/s]: the cruise speeds the box of options allows on a path of length s_e [m].");

  py::class_<PsoResult>(m, "PsoResult", "One PSO run; iteration 0 is the initial swarm.")
      .def_readonly("x", &PsoResult::x, "[t_f, t_u, t_a] [s]")
      .def_readonly("J", &PsoResult::J)
      .def_readonly("penalty", &PsoResult::penalty)
      .def_readonly("fitness", &PsoResult::fitness)
      .def_readonly("violation", &PsoResult::violation)
      .def_readonly("feasible", &PsoResult::feasible)
      .def_readonly("history", &PsoResult::history, "global-best fitness per iteration (N+1,)")
      .def_readonly("history_violation", &PsoResult::history_violation)
      .def_readonly("history_x", &PsoResult::history_x, "(N+1, 3)")
      .def_readonly("evaluations", &PsoResult::evaluations)
      .def_readonly("threads", &PsoResult::threads)
      .def_readonly("seed", &PsoResult::seed);

  py::class_<PlanResult>(m, "PlanResult",
                         "PSO result, structured evaluation of the best x, dense direct verification.")
      .def_readonly("pso", &PlanResult::pso)
      .def_readonly("feasible", &PlanResult::feasible, "pso.feasible and verification.feasible")
      .def_readonly("best", &PlanResult::best)
      .def_readonly("verification", &PlanResult::verification);

  m.def(
      "box_violation", &box_violation, py::arg("options"), py::arg("t_f"), py::arg("t_u"), py::arg("t_a"),
      py::arg("rtol") = 1e-9,
      "Why x = [t_f, t_u, t_a] [s] is outside the PSO search box of `options` (naming the bound), or '' when "
      "inside (each bound relaxed by rtol relative).");

  m.def(
      "optimize",
      [](const Problem& problem, const PsoOptions& options, const py::object& progress) {
        // The PSO runs without the GIL; the callback runs on this (the calling) thread, re-acquires the
        // GIL, lets Ctrl-C through, and forwards to the Python callable if there is one.
        if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
          throw InputError(
              "optimize.progress",
              "expected a callable or None, got " + std::string(py::repr(progress)).substr(0, 60),
              "optimize: progress: expected a callable or None, got " +
                  std::string(py::repr(progress)).substr(0, 60));
        PsoProgress cb = [&progress](int it, int N, double best) {
          py::gil_scoped_acquire gil;
          if (PyErr_CheckSignals() != 0) throw py::error_already_set();
          if (progress.is_none()) return true;
          py::object r = progress(it, N, best);
          return r.is_none() || r.cast<bool>();
        };
        py::gil_scoped_release release;
        return optimize(problem, options, cb);
      },
      py::arg("problem"), py::arg_v("options", PsoOptions{}, "PsoOptions()"),
      py::arg("progress") = py::none(),
      "Optimise x = [t_f, t_u, t_a] with the parallel PSO (GIL released), then verify the best x in direct "
      "mode on a "
      "grid options.verify_factor x denser. progress(iteration, iterations, best_fitness) may return False "
      "to stop.");
}

}  // namespace tetraj::python
