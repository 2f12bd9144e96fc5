#include <charconv>
#include <string>

#include "bind.hpp"
#include "tetraj/problem.hpp"

namespace tetraj::python {
namespace {

// JointPath::table() builds the arrays; a JointPath object keeps the one it built in its __dict__.
py::object cached_table(const py::object& self) {
  py::dict d = self.attr("__dict__");
  if (!d.contains("_table")) d["_table"] = py::cast(self.cast<const JointPath&>().table());
  return d["_table"];
}

// IK options, the IK of one pose and the joint derivatives at one sample.
void bind_ik(py::module_& m) {
  py::class_<IkOptions> ik(m, "IkOptions",
                           "Options of the IK along the path (s-grid density, Newton tolerances).");
  keyword_init(ik)
      .def_readwrite("ds", &IkOptions::ds, "node spacing of the IK grid [m]")
      .def_readwrite("min_nodes_per_segment", &IkOptions::min_nodes_per_segment,
                     "minimum IK intervals on a segment that curves or turns the tool (a steady line: >= 3)")
      .def_readwrite("tolerance", &IkOptions::tolerance, "IK convergence [m + rad]: |dp| [m] + |dR| [rad]")
      .def_readwrite("max_iterations", &IkOptions::max_iterations, "Newton iterations per node")
      .def_readwrite("singular_tol", &IkOptions::singular_tol, "refuse the path below this sigma_min")
      .def_readwrite("ill_conditioned_tol", &IkOptions::ill_conditioned_tol,
                     "flag nodes below this sigma_min (reported, not refused)")
      .def_readwrite("max_step", &IkOptions::max_step, "largest Newton step [rad]")
      .def_readwrite("threads", &IkOptions::threads,
                     "threads for the grid's derivatives and RNEA (0: all cores)")
      .def_readwrite(
          "task", &IkOptions::task,
          "what the tool follows: the whole pose (6-D) or the tool axis (position and tool z, 5-D)")
      .def_readwrite("redundancy", &IkOptions::redundancy,
                     "secondary objective of a redundant robot's self-motion")
      .def_readwrite("redundancy_gain", &IkOptions::redundancy_gain, "gain k of z(q) [1/m]")
      .def_readwrite("rest_posture", &IkOptions::rest_posture, "[rad]; empty: the start configuration")
      .def_readwrite("branch", &IkOptions::branch,
                     "IK branch without a seed: auto (best joint-limit margin), elbow_up, elbow_down, "
                     "wrist_positive or wrist_negative (docs/robots.md)");

  py::class_<BranchCandidate>(m, "BranchCandidate", "One IK branch at the path's start and how it fared.")
      .def_readonly("q_start", &BranchCandidate::q_start, "the IK solution at s = 0 [rad]")
      .def_readonly("elbow_up", &BranchCandidate::elbow_up)
      .def_readonly("wrist_positive", &BranchCandidate::wrist_positive)
      .def_readonly("feasible", &BranchCandidate::feasible, "followed inside the joint limits")
      .def_readonly("margin", &BranchCandidate::margin, "smallest distance to a position limit [rad]")
      .def_readonly("margin_joint", &BranchCandidate::margin_joint, "its joint (0-based; -1: no limits)")
      .def_readonly("min_sigma", &BranchCandidate::min_sigma, "smallest singular value of J along the path")
      .def_readonly("rejected", &BranchCandidate::rejected, "why not chosen (empty: the chosen one)")
      .def_readonly("joint", &BranchCandidate::joint, "joint of the failure (-1: not a joint limit)")
      .def_readonly("s", &BranchCandidate::s, "where it failed [m]")
      .def_readonly("segment", &BranchCandidate::segment);
  py::class_<BranchChoice>(m, "BranchChoice", "The automatic IK branch choice (no seed given).")
      .def_readonly("candidates", &BranchChoice::candidates)
      .def_readonly("chosen", &BranchChoice::chosen, "index into candidates")
      .def_readonly("starts", &BranchChoice::starts, "IK starts tried at s = 0")
      .def_readonly("preference", &BranchChoice::preference);
  m.def(
      "branch_seeds", [](const RobotModel& robot) { return detail::branch_seeds(robot); }, py::arg("robot"),
      "The multi-start seeds of the automatic IK branch (docs/robots.md).");

  py::class_<IkResult>(m, "IkResult")
      .def_readonly("q", &IkResult::q)
      .def_readonly("residual", &IkResult::residual)
      .def_readonly("iterations", &IkResult::iterations)
      .def_readonly("converged", &IkResult::converged);
  m.def(
      "solve_ik",
      [](RobotSolver& solver, const Pose& target, const py::object& seed, const IkOptions& options) {
        return solve_ik(solver, target, vecx_arg(seed, "solve_ik: seed"), options);
      },
      py::arg("solver"), py::arg("target"), py::arg("seed"), py::arg_v("options", IkOptions{}, "IkOptions()"),
      "Full-pose IK (6 joints) by damped Newton on KDL FK + Jacobian from seed (n,).");
  m.def(
      "joint_derivatives",
      [](RobotSolver& solver, const py::object& q, const PathSample& sample) {
        const JointDerivatives d = joint_derivatives(solver, vecx_arg(q, "joint_derivatives: q"), sample);
        return py::make_tuple(d.dq, d.ddq, d.sigma_min);
      },
      py::arg("solver"), py::arg("q"), py::arg("sample"),
      "(g'(s) (n,) [rad/m], g''(s) (n,) [rad/m^2], smallest singular value of J).");
  m.def(
      "joint_third_derivative",
      [](RobotSolver& solver, const py::object& q, const PathSample& sample) {
        return joint_derivatives(solver, vecx_arg(q, "joint_third_derivative: q"), sample, false).dddq;
      },
      py::arg("solver"), py::arg("q"), py::arg("sample"),
      "g'''(s) (n,) [rad/m^3], analytic (the velocity-level relation differentiated twice).");
}

// The joint path: its table, its diagnostics.
void bind_joint_path(py::module_& m) {
  py::class_<JointPathDiagnostics>(m, "JointPathDiagnostics", "Conditioning and reach of the IK grid.")
      .def_readonly("min_sigma", &JointPathDiagnostics::min_sigma, "smallest singular value of J on the grid")
      .def_readonly("min_sigma_s", &JointPathDiagnostics::min_sigma_s, "where [m]")
      .def_readonly("min_sigma_segment", &JointPathDiagnostics::min_sigma_segment)
      .def_readonly("ill_conditioned_nodes", &JointPathDiagnostics::ill_conditioned_nodes,
                    "nodes with sigma_min < ik.ill_conditioned_tol")
      .def_readonly("max_residual", &JointPathDiagnostics::max_residual, "largest IK residual on the grid")
      .def_readonly("max_iterations", &JointPathDiagnostics::max_iterations,
                    "most Newton iterations of any node")
      .def_readonly("q_min", &JointPathDiagnostics::q_min,
                    "(n,) smallest q of each joint along the path [rad]")
      .def_readonly("q_max", &JointPathDiagnostics::q_max,
                    "(n,) largest q of each joint along the path [rad]")
      // (the mapping form d["min_sigma"] of earlier versions)
      .def(
          "__getitem__",
          [](const py::object& self, const std::string& key) -> py::object { return self.attr(key.c_str()); },
          py::arg("key"));

  py::class_<JointPathTable>(m, "JointPathTable", "The IK grid as arrays (nodes, n), row-major.")
      .def_readonly("s", &JointPathTable::s, "(nodes,) [m]")
      .def_readonly("segment", &JointPathTable::segment, "(nodes,) 0-based")
      .def_readonly("q", &JointPathTable::q, "g(s) [rad]")
      .def_readonly("dq", &JointPathTable::dq, "g'(s) [rad/m]")
      .def_readonly("ddq", &JointPathTable::ddq, "g''(s) [rad/m^2]")
      .def_readonly("a", &JointPathTable::a, "M g'")
      .def_readonly("b", &JointPathTable::b, "M g'' + C(q, g') g'")
      .def_readonly("c", &JointPathTable::c, "G(q) [N m]")
      .def_readonly("dddq", &JointPathTable::dddq, "g''' [rad/m^3], analytic at each node")
      .def_readonly("sigma_min", &JointPathTable::sigma_min, "(nodes,) smallest singular value of J")
      .def_readonly("residual", &JointPathTable::residual, "(nodes,) IK residual");

  py::class_<JointPath> joint_path(m, "JointPath", py::dynamic_attr(),
                                   "q = g(s) on the s-grid with g', g'' and the structured coefficients.");
  joint_path.def_property_readonly("table", &cached_table, "The grid as one JointPathTable (built once).");
  for (const char* name :
       {"s", "segment", "q", "dq", "ddq", "a", "b", "c", "dddq", "sigma_min", "residual"}) {
    joint_path.def_property_readonly(
        name, [name](const py::object& self) -> py::object { return cached_table(self).attr(name); },
        "table.<name> (a view).");
  }
  joint_path.def_property_readonly("q_start", &JointPath::q_start)
      .def_property_readonly("diagnostics", &JointPath::diagnostics,
                             py::return_value_policy::reference_internal);
}

// What an evaluation returns: Binding, Evaluation, Trajectory.
void bind_results(py::module_& m) {
  py::class_<Binding>(m, "Binding", "The constraint closest to, or furthest beyond, its limit.")
      .def_property_readonly("quantity",
                             [](const Binding& b) { return std::string(quantity_name(b.quantity)); })
      .def_readonly("joint", &Binding::joint, "0-based")
      .def_readonly("ratio", &Binding::ratio, "max |value| / limit")
      .def_readonly("t", &Binding::t)
      .def_readonly("s", &Binding::s)
      .def_readonly("segment", &Binding::segment);

  py::class_<Evaluation>(
      m, "Evaluation",
      "Cost and constraints of one x; statistics are (Q,n): rows tau, qd, qdd (, qddd when "
      "Problem.quantities == 4, i.e. with a joint jerk limit).")
      .def_readonly("t_f", &Evaluation::t_f)
      .def_readonly("t_u", &Evaluation::t_u)
      .def_readonly("t_a", &Evaluation::t_a)
      .def_readonly("t_b", &Evaluation::t_b)
      .def_readonly("sdd_max", &Evaluation::sdd_max)
      .def_readonly("sd_max", &Evaluation::sd_max)
      .def_readonly("J_t", &Evaluation::J_t)
      .def_readonly("J_e", &Evaluation::J_e)
      .def_readonly("J", &Evaluation::J)
      .def_readonly("penalty", &Evaluation::penalty)
      .def_readonly("fitness", &Evaluation::fitness)
      .def_readonly("violation", &Evaluation::violation)
      .def_readonly("feasible", &Evaluation::feasible)
      .def_readonly("max_abs", &Evaluation::max_abs)
      .def_readonly("ratio", &Evaluation::ratio)
      .def_readonly("at_t", &Evaluation::at_t)
      .def_readonly("at_s", &Evaluation::at_s)
      .def_readonly("at_segment", &Evaluation::at_segment)
      .def_readonly("h", &Evaluation::h)
      .def_readonly("binding", &Evaluation::binding)
      .def_readonly("samples", &Evaluation::samples)
      .def_property_readonly("mode", [](const Evaluation& e) { return std::string(to_string(e.mode)); })
      .def_readonly("min_sigma", &Evaluation::min_sigma, "smallest singular value of J on the path")
      .def_readonly("min_sigma_s", &Evaluation::min_sigma_s, "where [m]")
      .def_readonly("min_sigma_segment", &Evaluation::min_sigma_segment)
      .def_readonly("ill_conditioned_nodes", &Evaluation::ill_conditioned_nodes,
                    "IK nodes with sigma_min < ik.ill_conditioned_tol");

  py::class_<Trajectory>(m, "Trajectory", "Sampled trajectory; arrays are samples x joints.")
      .def_readonly("t", &Trajectory::t)
      .def_readonly("s", &Trajectory::s)
      .def_readonly("sd", &Trajectory::sd)
      .def_readonly("sdd", &Trajectory::sdd)
      .def_readonly("sddd", &Trajectory::sddd)
      .def_readonly("segment", &Trajectory::segment)
      .def_readonly("q", &Trajectory::q)
      .def_readonly("qd", &Trajectory::qd)
      .def_readonly("qdd", &Trajectory::qdd)
      .def_readonly("tau", &Trajectory::tau)
      .def_readonly("qddd", &Trajectory::qddd, "joint jerk (K, n) [rad/s^3], from the grid's g', g'', g'''")
      .def_readonly("tool_position", &Trajectory::tool_position)
      .def_readonly("path_position", &Trajectory::path_position)
      .def_readonly("tool_speed", &Trajectory::tool_speed);
}

// The rows of a (K, C) float64 array as CSV text: values separated by ',', rows ended by '\n', each value
// as printf's "%.<digits>g" (std::to_chars, general format: the same characters, ~10x numpy.savetxt's speed).
py::bytes csv_text(const py::array_t<double, py::array::c_style | py::array::forcecast>& a, int digits) {
  if (a.ndim() != 2)
    throw InputError("csv_text.a", "expected a 2-D array, got " + std::to_string(a.ndim()) + " dimension(s)");
  if (digits < 1 || digits > 17)
    throw InputError("csv_text.digits",
                     "expected 1 ... 17 significant digits, got " + std::to_string(digits));
  const py::ssize_t rows = a.shape(0), cols = a.shape(1);
  const double* v = a.data();
  std::string out;
  {
    py::gil_scoped_release release;
    out.resize(static_cast<size_t>(rows * cols) * (digits + 8) + static_cast<size_t>(rows) + 1);
    char* p = out.data();
    char* const end = out.data() + out.size();
    for (py::ssize_t i = 0; i < rows; ++i)
      for (py::ssize_t j = 0; j < cols; ++j) {
        p = std::to_chars(p, end, v[i * cols + j], std::chars_format::general, digits).ptr;
        *p++ = j + 1 < cols ? ',' : '\n';
      }
    out.resize(static_cast<size_t>(p - out.data()));
  }
  return py::bytes(out);
}

// Streaming export: the sampler of Problem.sample() in blocks, and the CSV text of a block.
void bind_export(py::module_& m) {
  m.attr("MAX_EXPORT_SAMPLES") = kMaxExportSamples;
  py::class_<TrajectorySampler>(m, "TrajectorySampler",
                                "Problem.sample() a block at a time: the same rows, bit for bit.")
      .def(py::init([](const Problem& p, const py::object& t_f, const py::object& t_u, const py::object& t_a,
                       const py::object& dt, const py::object& mode) {
             const double x[4] = {real_arg(t_f, "sample: t_f"), real_arg(t_u, "sample: t_u"),
                                  real_arg(t_a, "sample: t_a"), real_arg(dt, "sample: dt")};
             return std::make_unique<TrajectorySampler>(p, x[0], x[1], x[2], x[3],
                                                        from_string<Mode>(str_arg(mode, "sample: mode")));
           }),
           py::arg("problem"), py::arg("t_f"), py::arg("t_u"), py::arg("t_a"), py::arg("dt"),
           py::arg("mode") = "direct", py::keep_alive<1, 2>())
      .def_property_readonly("samples", &TrajectorySampler::samples, "samples of the whole trajectory")
      .def_property_readonly("done", &TrajectorySampler::done, "samples returned so far")
      .def(
          "next",
          [](TrajectorySampler& s, Eigen::Index count) {
            py::gil_scoped_release release;
            return s.next(count);
          },
          py::arg("count"), "The next min(count, samples - done) samples as a Trajectory.");
  m.def("csv_text", &csv_text, py::arg("a"), py::arg("digits") = 12,
        "CSV text (bytes) of a (K, C) array, every value as \"%.<digits>g\".");
}
}  // namespace

void bind_problem(py::module_& m) {
  bind_ik(m);
  bind_joint_path(m);
  bind_results(m);

  bind_enum<Mode>(m, "Mode", "How the trajectory is computed from x: direct (IK and RNEA) or structured.");
  bind_enum<CruiseMode>(m, "CruiseMode", "How structured mode evaluates the cruise phase.");
  py::class_<ProblemOptions> problem_options(m, "ProblemOptions",
                                             "Cost weights and sampling of the evaluation.");
  keyword_init(problem_options)
      .def_readwrite("samples", &ProblemOptions::samples, "quadrature intervals on [0, t_f]")
      .def_readwrite("w1", &ProblemOptions::w1, "weight of J_t [1/s]")
      .def_readwrite("w2", &ProblemOptions::w2, "weight of J_e [1/(N^2 m^2 s)]")
      .def_readwrite("sigma", &ProblemOptions::sigma, "penalty factor of eq. (11)")
      .def_readwrite("cruise", &ProblemOptions::cruise,
                     "how the structured evaluation treats the cruise phase")
      .def_readwrite("ik", &ProblemOptions::ik);

  m.def(
      "trajectory_samples",
      [](const py::object& t_f, const py::object& dt, const std::string& field, int limit) {
        return trajectory_samples(real_arg(t_f, "trajectory_samples: t_f"),
                                  real_arg(dt, "trajectory_samples: dt"), field, limit);
      },
      py::arg("t_f"), py::arg("dt"), py::arg("field") = "sample.dt", py::arg("limit") = kMaxTrajectorySamples,
      "Samples of a trajectory over [0, t_f] [s] every dt [s]; InputError (naming field) beyond the bound.");
  m.attr("MAX_TRAJECTORY_SAMPLES") = kMaxTrajectorySamples;

  py::class_<Problem, std::shared_ptr<Problem>>(m, "Problem",
                                                "Robot + path + options; the joint path is solved once.")
      .def(py::init([](const RobotModel& robot, const Path& path, const py::object& q_seed,
                       const ProblemOptions& o) {
             const VectorX seed = q_seed.is_none() ? VectorX() : vecx_arg(q_seed, "Problem: q_seed");
             return std::make_shared<Problem>(robot, path, seed, o);
           }),
           py::arg("robot"), py::arg("path"), py::arg("q_seed"),
           py::arg_v("options", ProblemOptions{}, "ProblemOptions()"),
           "Raises PathError when the path cannot be followed from the seed's branch; q_seed None: the "
           "branch is chosen automatically (ik_branch).")
      .def_property_readonly(
          "ik_branch",
          [](const Problem& p) -> py::object {
            return p.ik_branch() ? py::cast(*p.ik_branch()) : py::none();
          },
          "The automatic IK branch choice (BranchChoice), or None when a seed was given.")
      .def_property_readonly("robot", &Problem::robot)
      .def_property_readonly("path", &Problem::path)
      // (a copy: the options were validated when the problem was built and cannot change after)
      .def_property_readonly(
          "options", [](const Problem& p) { return p.options(); },
          "A copy of the options (read-only: changing it "
          "changes nothing).")
      .def_property_readonly("path_length", &Problem::path_length)
      .def_property_readonly("limits", &Problem::limits, "(Q n,) tau_max, qd_max, qdd_max (, jerk_max)")
      .def_property_readonly("quantities", &Problem::quantities,
                             "Q: 3 (tau, qd, qdd), or 4 (also qddd) when some joint has a finite jerk_max")
      .def_property_readonly("joint_path", &Problem::joint_path, py::return_value_policy::reference_internal)
      .def(
          "evaluate",
          [](const Problem& p, const py::object& t_f, const py::object& t_u, const py::object& t_a,
             const py::object& mode, const py::object& samples, const py::object& threads) {
            const double x[3] = {real_arg(t_f, "evaluate: t_f"), real_arg(t_u, "evaluate: t_u"),
                                 real_arg(t_a, "evaluate: t_a")};
            const Mode md = from_string<Mode>(str_arg(mode, "evaluate: mode"));
            const int n = int_arg(samples, "evaluate: samples"), th = int_arg(threads, "evaluate: threads");
            std::unique_ptr<py::gil_scoped_release> release;
            if (md == Mode::direct) release = std::make_unique<py::gil_scoped_release>();
            return p.evaluate(x[0], x[1], x[2], md, n, th);
          },
          py::arg("t_f"), py::arg("t_u"), py::arg("t_a"), py::arg("mode") = "structured",
          py::arg("samples") = 0, py::arg("threads") = 1,
          "Evaluate x = [t_f, t_u, t_a] [s]; samples > 0 overrides options.samples; threads: direct mode "
          "only "
          "(the result does not depend on it).")
      .def(
          "sample",
          [](const Problem& p, const py::object& t_f, const py::object& t_u, const py::object& t_a,
             const py::object& dt, const py::object& mode) {
            const double x[4] = {real_arg(t_f, "sample: t_f"), real_arg(t_u, "sample: t_u"),
                                 real_arg(t_a, "sample: t_a"), real_arg(dt, "sample: dt")};
            const Mode md = from_string<Mode>(str_arg(mode, "sample: mode"));
            py::gil_scoped_release release;
            return p.sample(x[0], x[1], x[2], x[3], md);
          },
          py::arg("t_f"), py::arg("t_u"), py::arg("t_a"), py::arg("dt"), py::arg("mode") = "direct",
          "Trajectory on t_k = k dt (plus t_f).")
      .def(
          "sample_quadrature",
          [](const Problem& p, const py::object& t_f, const py::object& t_u, const py::object& t_a,
             const py::object& mode, const py::object& samples) {
            const double x[3] = {real_arg(t_f, "sample_quadrature: t_f"),
                                 real_arg(t_u, "sample_quadrature: t_u"),
                                 real_arg(t_a, "sample_quadrature: t_a")};
            const Mode md = from_string<Mode>(str_arg(mode, "sample_quadrature: mode"));
            const int n = int_arg(samples, "sample_quadrature: samples");
            py::gil_scoped_release release;
            return p.sample_quadrature(x[0], x[1], x[2], md, n);
          },
          py::arg("t_f"), py::arg("t_u"), py::arg("t_a"), py::arg("mode") = "structured",
          py::arg("samples") = 0,
          "Trajectory on the quadrature grid of evaluate() (one-sided duplicates at segment boundaries).")
      .def_static(
          "penalty",
          [](const py::object& h, const py::object& W, double sigma) {
            return Problem::penalty(vecx_arg(h, "penalty: h"), vecx_arg(W, "penalty: W"), sigma);
          },
          py::arg("h"), py::arg("W"), py::arg("sigma"),
          "h, W (3n,), or (4n,) with a joint jerk limit; sigma >= 0.");
  bind_export(m);  // after Problem, which the sampler takes
}

}  // namespace tetraj::python
