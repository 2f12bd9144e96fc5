#include "bind.hpp"
#include "tetraj/problem.hpp"

namespace tetraj::python {

void bind_problem(py::module_& m) {
  py::class_<IkOptions>(m, "IkOptions", "Options of the IK along the path (s-grid density, Newton tolerances).")
      .def(py::init<>())
      .def(py::init([](double ds, int min_nodes, double tol, int max_it, double sing, double ill, double step, int threads) {
             IkOptions o;
             o.ds = ds;
             o.min_nodes_per_segment = min_nodes;
             o.tolerance = tol;
             o.max_iterations = max_it;
             o.singular_tol = sing;
             o.ill_conditioned_tol = ill;
             o.max_step = step;
             o.threads = threads;
             return o;
           }),
           py::arg("ds") = 1e-3, py::arg("min_nodes_per_segment") = 8, py::arg("tolerance") = 1e-10,
           py::arg("max_iterations") = 100, py::arg("singular_tol") = 1e-6, py::arg("ill_conditioned_tol") = 0.05,
           py::arg("max_step") = 0.5, py::arg("threads") = 0)
      .def_readwrite("ds", &IkOptions::ds, "node spacing [m]")
      .def_readwrite("min_nodes_per_segment", &IkOptions::min_nodes_per_segment)
      .def_readwrite("tolerance", &IkOptions::tolerance, "|dp| [m] + |dR| [rad]")
      .def_readwrite("max_iterations", &IkOptions::max_iterations)
      .def_readwrite("singular_tol", &IkOptions::singular_tol)
      .def_readwrite("ill_conditioned_tol", &IkOptions::ill_conditioned_tol)
      .def_readwrite("max_step", &IkOptions::max_step, "[rad]")
      .def_readwrite("threads", &IkOptions::threads, "threads for the grid's derivatives and RNEA (0: all cores)");

  py::class_<IkResult>(m, "IkResult")
      .def_readonly("q", &IkResult::q)
      .def_readonly("residual", &IkResult::residual)
      .def_readonly("iterations", &IkResult::iterations)
      .def_readonly("converged", &IkResult::converged);
  m.def("solve_ik",
        [](RobotSolver& solver, const Pose& target, const py::object& seed, const IkOptions& options) {
          return solve_ik(solver, target, vecx_arg(seed, "solve_ik: seed"), options);
        },
        py::arg("solver"), py::arg("target"), py::arg("seed"), py::arg("options") = IkOptions{},
        "Full-pose IK (6 joints) by damped Newton on KDL FK + Jacobian from seed (n,).");
  m.def("joint_derivatives",
        [](RobotSolver& solver, const py::object& q, const PathSample& sample) {
          const JointDerivatives d = joint_derivatives(solver, vecx_arg(q, "joint_derivatives: q"), sample);
          return py::make_tuple(d.dq, d.ddq, d.sigma_min);
        },
        py::arg("solver"), py::arg("q"), py::arg("sample"),
        "(g'(s) (n,) [rad/m], g''(s) (n,) [rad/m^2], smallest singular value of J).");

  py::class_<ProblemOptions>(m, "ProblemOptions", "Cost weights and sampling of the evaluation.")
      .def(py::init<>())
      .def(py::init([](int samples, double w1, double w2, double sigma, const IkOptions& ik) {
             return ProblemOptions{samples, w1, w2, sigma, ik};
           }),
           py::arg("samples") = 1000, py::arg("w1") = 1.0, py::arg("w2") = 2e-4, py::arg("sigma") = 1.0,
           py::arg("ik") = IkOptions{})
      .def_readwrite("samples", &ProblemOptions::samples, "minimum number of quadrature intervals")
      .def_readwrite("w1", &ProblemOptions::w1, "[1/s]")
      .def_readwrite("w2", &ProblemOptions::w2, "[1/(N^2 m^2 s)]")
      .def_readwrite("sigma", &ProblemOptions::sigma)
      .def_readwrite("ik", &ProblemOptions::ik);

  py::class_<JointPath>(m, "JointPath", "q = g(s) on the s-grid with g', g'' and the structured coefficients.")
      .def_property_readonly("s", [](const JointPath& j) { return j.table().s; })
      .def_property_readonly("segment", [](const JointPath& j) { return j.table().segment; })
      .def_property_readonly("q", [](const JointPath& j) { return j.table().q; })
      .def_property_readonly("dq", [](const JointPath& j) { return j.table().dq; })
      .def_property_readonly("ddq", [](const JointPath& j) { return j.table().ddq; })
      .def_property_readonly("a", [](const JointPath& j) { return j.table().a; })
      .def_property_readonly("b", [](const JointPath& j) { return j.table().b; })
      .def_property_readonly("c", [](const JointPath& j) { return j.table().c; })
      .def_property_readonly("dddq", [](const JointPath& j) { return j.table().dddq; },
                             "g''' (nodes, n) [rad/m^3]: 4th-order finite difference of g'' within each segment")
      .def_property_readonly("sigma_min", [](const JointPath& j) { return j.table().sigma_min; })
      .def_property_readonly("residual", [](const JointPath& j) { return j.table().residual; })
      .def_property_readonly("q_start", &JointPath::q_start)
      .def_property_readonly("diagnostics", [](const JointPath& j) {
        const JointPathDiagnostics& d = j.diagnostics();
        py::dict out;
        out["min_sigma"] = d.min_sigma;
        out["min_sigma_s"] = d.min_sigma_s;
        out["min_sigma_segment"] = d.min_sigma_segment;
        out["ill_conditioned_nodes"] = d.ill_conditioned_nodes;
        out["max_residual"] = d.max_residual;
        out["max_iterations"] = d.max_iterations;
        out["q_min"] = d.q_min;
        out["q_max"] = d.q_max;
        return out;
      });

  py::class_<Binding>(m, "Binding", "The constraint closest to, or furthest beyond, its limit.")
      .def_property_readonly("quantity", [](const Binding& b) { return std::string(quantity_name(b.quantity)); })
      .def_readonly("joint", &Binding::joint, "0-based")
      .def_readonly("ratio", &Binding::ratio, "max |value| / limit")
      .def_readonly("t", &Binding::t)
      .def_readonly("s", &Binding::s)
      .def_readonly("segment", &Binding::segment);

  py::class_<Evaluation>(m, "Evaluation",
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

  py::class_<Problem, std::shared_ptr<Problem>>(m, "Problem", "Robot + path + options; the joint path is solved once.")
      .def(py::init([](const RobotModel& robot, const Path& path, const py::object& q_seed, const ProblemOptions& o) {
             return std::make_shared<Problem>(robot, path, vecx_arg(q_seed, "Problem: q_seed"), o);
           }),
           py::arg("robot"),
           py::arg("path"), py::arg("q_seed"), py::arg("options") = ProblemOptions{},
           "Raises PathError when the path cannot be followed from the seed's branch.")
      .def_property_readonly("robot", &Problem::robot)
      .def_property_readonly("path", &Problem::path)
      .def_property_readonly("options", &Problem::options)
      .def_property_readonly("path_length", &Problem::path_length)
      .def_property_readonly("limits", &Problem::limits, "(Q n,) tau_max, qd_max, qdd_max (, jerk_max)")
      .def_property_readonly("quantities", &Problem::quantities,
                             "Q: 3 (tau, qd, qdd), or 4 (also qddd) when some joint has a finite jerk_max")
      .def_property_readonly("joint_path", &Problem::joint_path, py::return_value_policy::reference_internal)
      .def("evaluate",
           [](const Problem& p, double t_f, double t_u, double t_a, const std::string& mode, int samples, int threads) {
             const Mode md = mode_from_string(mode);
             std::unique_ptr<py::gil_scoped_release> release;
             if (md == Mode::direct) release = std::make_unique<py::gil_scoped_release>();
             return p.evaluate(t_f, t_u, t_a, md, samples, threads);
           },
           py::arg("t_f"), py::arg("t_u"), py::arg("t_a"), py::arg("mode") = "structured", py::arg("samples") = 0,
           py::arg("threads") = 1,
           "Evaluate x = [t_f, t_u, t_a] [s]; samples > 0 overrides options.samples; threads: direct mode only "
           "(the result does not depend on it).")
      .def("sample",
           [](const Problem& p, double t_f, double t_u, double t_a, double dt, const std::string& mode) {
             const Mode md = mode_from_string(mode);
             py::gil_scoped_release release;
             return p.sample(t_f, t_u, t_a, dt, md);
           },
           py::arg("t_f"), py::arg("t_u"), py::arg("t_a"), py::arg("dt"), py::arg("mode") = "direct",
           "Trajectory on t_k = k dt (plus t_f).")
      .def("sample_quadrature",
           [](const Problem& p, double t_f, double t_u, double t_a, const std::string& mode, int samples) {
             const Mode md = mode_from_string(mode);
             py::gil_scoped_release release;
             return p.sample_quadrature(t_f, t_u, t_a, md, samples);
           },
           py::arg("t_f"), py::arg("t_u"), py::arg("t_a"), py::arg("mode") = "structured", py::arg("samples") = 0,
           "Trajectory on the quadrature grid of evaluate() (one-sided duplicates at segment boundaries).")
      .def_static("penalty",
                  [](const py::object& h, const py::object& W, double sigma) {
                    return Problem::penalty(vecx_arg(h, "penalty: h"), vecx_arg(W, "penalty: W"), sigma);
                  },
                  py::arg("h"), py::arg("W"), py::arg("sigma"), "h, W (3n,); sigma >= 0.");
}

}  // namespace tetraj::python
