#include <cmath>
#include <optional>

#include "bind.hpp"
#include "tetraj/plan.hpp"

namespace tetraj::python {

namespace {

// A mode of TimingBox from Python: None, 0 or NaN is unset (free), as the configuration's 0.
std::optional<double> mode_value(const py::object& value, const char* name) {
  if (value.is_none()) return std::nullopt;
  const double v = real_arg(value, std::string("TimingBox: ") + name);
  if (v == 0.0 || std::isnan(v)) return std::nullopt;
  return v;
}

template <std::optional<double> TimingBox::* member>
void def_mode(py::class_<TimingBox>& cls, const char* name, const char* doc) {
  cls.def_property(
      name, [](const TimingBox& b) { return b.*member; },
      [name](TimingBox& b, const py::object& v) { b.*member = mode_value(v, name); }, doc);
}

void bind_box(py::module_& m) {
  bind_enum<UniformMode>(m, "UniformMode", "What the uniform-speed section covers.");
  py::class_<TimingBox> box(m, "TimingBox",
                            "The PSO's search box of x = [t_f, t_u, t_a] and its modes (unset: free).");
  keyword_init(box)
      .def_readwrite("t_max", &TimingBox::t_max, "largest motion time [s]")
      .def_readwrite("t_min", &TimingBox::t_min, "smallest motion time [s]")
      .def_readwrite("alpha1", &TimingBox::alpha1, "t_u > alpha1 t_f")
      .def_readwrite("alpha2", &TimingBox::alpha2, "t_u < alpha2 t_f")
      .def_readwrite("t_a_margin", &TimingBox::t_a_margin, "keeps t_b > 0")
      .def_readwrite("t_b_min", &TimingBox::t_b_min, "shortest transition t_b [s] (0: the paper's box)");
  def_mode<&TimingBox::cruise_speed>(
      box, "cruise_speed",
      "required cruise (uniform-section) tool speed [m/s]; 0: free (chosen by the optimiser)");
  def_mode<&TimingBox::total_time>(
      box, "total_time", "fixed total time t_f [s]; 0: free (the search runs over t_u, t_a only when set)");
  box.def_readwrite("uniform", &TimingBox::uniform, "what the uniform section covers: shares or seam")
      .def_readwrite("seam_lead", &TimingBox::seam_lead,
                     "mode seam: the shorter lead [m] (optimize() sets it from the path)");
  box.def(
      "validate", [](const TimingBox& b) { validate(b); },
      "Raise InputError (.field: the TimingBox field) unless this box is valid.");
}

void bind_swarm(py::module_& m) {
  bind_enum<BoundHandling>(m, "BoundHandling", "What happens to a particle that leaves the box.");
  bind_enum<ConstraintHandling>(m, "ConstraintHandling", "How limits enter the comparison of particles.");
  py::class_<PsoOptions> options(m, "PsoOptions",
                                 "The swarm's settings; defaults from the paper's Table III.");
  keyword_init(options)
      .def_readwrite("swarm_size", &PsoOptions::swarm_size, "particles m")
      .def_readwrite("iterations", &PsoOptions::iterations, "iterations N")
      .def_readwrite("inertia", &PsoOptions::inertia, "velocity inertia w")
      .def_readwrite("c1", &PsoOptions::c1, "individual factor")
      .def_readwrite("c2", &PsoOptions::c2, "social factor")
      .def_readwrite("pseudo_time", &PsoOptions::pseudo_time, "pseudo time interval p_t")
      .def_readwrite("bounds", &PsoOptions::bounds, "bound handling")
      .def_readwrite("constraints", &PsoOptions::constraints, "constraint handling")
      .def_readwrite("sigma", &PsoOptions::sigma,
                     "penalty factor of eq. (11) used by the swarm (None: the problem's, cost.sigma)")
      .def_readwrite("seed", &PsoOptions::seed, "random seed")
      .def_readwrite("threads", &PsoOptions::threads, "worker threads (0: all cores)")
      .def(
          "validate", [](const PsoOptions& o) { validate(o); },
          "Raise InputError (.field: the PsoOptions field) unless these options are valid.");
}

void bind_plan_options(py::module_& m) {
  py::class_<PlanOptions> plan(m, "PlanOptions",
                               "The settings of optimize(): swarm, box, margin, verification.");
  keyword_init(plan)
      .def_readwrite("swarm", &PlanOptions::swarm, "the swarm")
      .def_readwrite("box", &PlanOptions::box, "the search box and its modes")
      .def_readwrite("limit_margin", &PlanOptions::limit_margin,
                     "the swarm plans against limits x (1 - limit_margin)")
      .def_readwrite("verify_factor", &PlanOptions::verify_factor,
                     "the best x is verified in direct mode on verify_factor x cost.samples intervals")
      .def(
          "validate", [](const PlanOptions& o) { validate(o); },
          "Raise InputError (.field: PsoOptions, TimingBox or PlanOptions field) unless these options are "
          "valid; optimize() checks them again.");
}

}  // namespace

void bind_pso(py::module_& m) {
  bind_box(m);
  bind_swarm(m);
  bind_plan_options(m);
  m.def(
      "verification_samples",
      [](const Problem& problem, const py::object& factor, const std::string& field) {
        std::string name = field;  // "verify.factor" -> "verify: factor", as the other arguments
        if (name.find('.') != std::string::npos) name.replace(name.find('.'), 1, ": ");
        return verification_samples(problem, int_arg(factor, name), field);
      },
      py::arg("problem"), py::arg("factor"), py::arg("field") = "PlanOptions.verify_factor",
      "Intervals of the dense verification: factor x problem.options.samples, checked (InputError naming "
      "field).");
  m.attr("MAX_VERIFY_FACTOR") = kMaxVerifyFactor;
  m.def("cruise_speed_range", py::overload_cast<const TimingBox&, double>(&cruise_speed_range),
        py::arg("box"), py::arg("path_length"),
        "(v_min, v_max) [m/s]: the cruise speeds the box allows on a path of length s_e [m].");
  m.def(
      "cruise_speed_range",
      [](PlanOptions options, double path_length) {
        options.box.cruise_speed.reset();  // (the modes are ignored: checked without them)
        options.box.total_time.reset();
        validate(options);
        return cruise_speed_range(options.box, path_length);
      },
      py::arg("options"), py::arg("path_length"),
      "The same for options.box, after checking all the options.");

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
      "box_violation", &box_violation, py::arg("box"), py::arg("t_f"), py::arg("t_u"), py::arg("t_a"),
      py::arg("rtol") = 1e-9, py::arg("path_length") = 0.0,
      "Why x = [t_f, t_u, t_a] [s] is outside the PSO search box (naming the bound), or '' when inside (each "
      "bound relaxed by rtol relative).");
  m.def(
      "box_violation",
      [](const PlanOptions& options, double t_f, double t_u, double t_a, double rtol, double path_length) {
        validate(options);
        return box_violation(options.box, t_f, t_u, t_a, rtol, path_length);
      },
      py::arg("options"), py::arg("t_f"), py::arg("t_u"), py::arg("t_a"), py::arg("rtol") = 1e-9,
      py::arg("path_length") = 0.0, "The same for options.box, after checking all the options.");
  m.def(
      "box_violation",
      [](const Problem& problem, const PlanOptions& options, double t_f, double t_u, double t_a,
         double rtol) {
        validate(options);
        return box_violation(plan_box(problem, options.box), t_f, t_u, t_a, rtol, problem.path_length());
      },
      py::arg("problem"), py::arg("options"), py::arg("t_f"), py::arg("t_u"), py::arg("t_a"),
      py::arg("rtol") = 1e-9, "The same for the box optimize() searches on problem (its seam's lead).");

  py::class_<ActiveBound>(m, "ActiveBound", "A bound of the search box that x sits on (key '' if none).")
      .def_readonly("bound", &ActiveBound::bound, "e.g. 't_u = alpha2 t_f'")
      .def_readonly("key", &ActiveBound::key, "the configuration key that moves it, e.g. 'pso.alpha2'")
      .def_readonly("value", &ActiveBound::value, "the bound's value [s]");
  m.def(
      "active_box_bound",
      [](const Problem& problem, const PlanOptions& options, double t_f, double t_u, double t_a,
         double rtol) {
        validate(options);
        return active_box_bound(plan_box(problem, options.box), t_f, t_u, t_a, problem.path_length(), rtol);
      },
      py::arg("problem"), py::arg("options"), py::arg("t_f"), py::arg("t_u"), py::arg("t_a"),
      py::arg("rtol") = 1e-6, "The box bound x sits on within rtol (ActiveBound; key '' when none).");
  m.def("uniform_shares", &uniform_shares, py::arg("box"), py::arg("path_length"),
        "(lower, upper) shares of t_f that bound t_u: (alpha1, alpha2), or the seam's in mode seam.");
  m.def("default_t_max", &default_t_max, py::arg("box"), py::arg("path_length"),
        "The default of t_max [s] for this box's mode on a path of length s_e [m]: 20 s, raised to "
        "total_time and to the largest t_f of the required cruise speed.");
  py::class_<FeasibleLimits>(m, "FeasibleLimits", "What would plan feasibly on the same path and limits.")
      .def_readonly("cruise_speed", &FeasibleLimits::cruise_speed,
                    "fastest feasible cruise speed [m/s] (0: none)")
      .def_readonly("total_time", &FeasibleLimits::total_time, "shortest feasible total time [s] (0: none)")
      .def_readonly("speed_t_max", &FeasibleLimits::speed_t_max, "the t_max [s] the speed was planned with")
      .def_readonly("time_t_max", &FeasibleLimits::time_t_max, "the t_max [s] the time was planned with")
      .def_readonly("plans", &FeasibleLimits::plans, "optimize() runs spent");
  m.def(
      "feasible_limits",
      [](const Problem& problem, const PlanOptions& options, double rel_tol) {
        py::gil_scoped_release release;
        return feasible_limits(problem, options, rel_tol);
      },
      py::arg("problem"), py::arg("options"), py::arg("rel_tol") = 1e-3,
      "The fastest feasible cruise speed and the shortest feasible total time, by bisection with "
      "optimize().");
  m.def("cruise_speed_cap", &cruise_speed_cap, py::arg("problem"), py::arg("s_a"), py::arg("s_b"),
        "The fastest cruise speed [m/s] the cruise alone admits at the grid nodes of [s_a, s_b] (closed "
        "form: qd = g' v, qdd = g'' v^2, qddd = g''' v^3, tau = b v^2 + mu g' v + c); 0: none, inf: "
        "unlimited.");
  m.def("always_cruising", &always_cruising, py::arg("box"), py::arg("path_length"),
        "[d, s_e - d] [m]: the part of the path every x in the box keeps in its uniform section.");
  m.def("seam_lead", &seam_lead, py::arg("path"), "The shorter lead of a path [m] (0 without leads).");

  py::class_<SeamWindow>(m, "SeamWindow", "Where the profile of x puts the seam of the path.")
      .def_readonly("s_begin", &SeamWindow::s_begin, "s at the seam's start [m]")
      .def_readonly("s_end", &SeamWindow::s_end, "s at the seam's end [m]")
      .def_readonly("ramp", &SeamWindow::ramp, "length of each ramp [m]")
      .def_readonly("lead_in", &SeamWindow::lead_in, "lead-in length used by the acceleration ramp [m]")
      .def_readonly("lead_out", &SeamWindow::lead_out, "lead-out length used by the deceleration ramp [m]")
      .def_readonly("share", &SeamWindow::share, "share of the seam's length at the cruise speed")
      .def_readonly("t_on", &SeamWindow::t_on, "t at the seam's start [s] (process on)")
      .def_readonly("t_off", &SeamWindow::t_off, "t at the seam's end [s] (process off)")
      .def_readonly("speed", &SeamWindow::speed, "cruise speed [m/s]");
  m.def("seam_window", &seam_window, py::arg("problem"), py::arg("t_f"), py::arg("t_u"), py::arg("t_a"),
        "The seam window of x on the problem's path.");

  m.def(
      "optimize",
      [](const Problem& problem, const PlanOptions& options, const py::object& progress) {
        // The PSO runs without the GIL; the callback runs on this (the calling) thread, re-acquires the
        // GIL, lets Ctrl-C through, and forwards to the Python callable if there is one.
        if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
          throw InputError("optimize.progress", "expected a callable or None, got " +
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
      py::arg("problem"), py::arg_v("options", PlanOptions{}, "PlanOptions()"),
      py::arg("progress") = py::none(),
      "Optimise x = [t_f, t_u, t_a] with the parallel PSO (GIL released), then verify the best x in direct "
      "mode on a "
      "grid options.verify_factor x denser. progress(iteration, iterations, best_fitness) may return False "
      "to stop.");
}

}  // namespace tetraj::python
