#include "bind.hpp"
#include "tetraj/timing.hpp"

namespace tetraj::python {

void bind_timing(py::module_& m) {
  py::class_<PathCoefficients>(m, "PathCoefficients",
                               "Structured coefficients at given s; arrays (points, n): q, dq, ddq, a, b, c.")
      .def_readonly("s", &PathCoefficients::s, "(K,) [m]")
      .def_readonly("segment", &PathCoefficients::segment, "(K,) 0-based")
      .def_readonly("q", &PathCoefficients::q, "g(s) (K,n) [rad]")
      .def_readonly("dq", &PathCoefficients::dq, "g'(s) (K,n) [rad/m]")
      .def_readonly("ddq", &PathCoefficients::ddq, "g''(s) (K,n) [rad/m^2]")
      .def_readonly("a", &PathCoefficients::a, "M g' (K,n)")
      .def_readonly("b", &PathCoefficients::b, "M g'' + C(q, g') g' (K,n)")
      .def_readonly("c", &PathCoefficients::c, "G(q) (K,n) [N m]");
  m.def(
      "path_coefficients",
      [](const Problem& p, const py::object& s_arg, const py::object& side_arg) {
        const VectorX s = vecx_arg(s_arg, "path_coefficients: s");
        const std::string side = str_arg(side_arg, "path_coefficients: side");
        if (side != "left" && side != "right") {
          throw std::invalid_argument("path_coefficients: side = \"" + side +
                                      "\": expected \"left\" or \"right\"");
        }
        return path_coefficients(p, s, side == "left" ? Side::left : Side::right);
      },
      py::arg("problem"), py::arg("s"), py::arg("side") = "right",
      "Coefficients at s (K,) [m] in [0, s_e]; at a segment boundary side 'left' uses the segment before "
      "it.");

  py::class_<TimingEvaluation>(
      m, "TimingEvaluation", "Cost and limits of a timing on an s-grid; statistics (3,n): rows tau, qd, qdd.")
      .def_readonly("s", &TimingEvaluation::s, "(N+1,) [m]")
      .def_readonly("sd", &TimingEvaluation::sd, "(N+1,) [m/s]")
      .def_readonly("sdd", &TimingEvaluation::sdd, "(N,) constant per interval [m/s^2]")
      .def_readonly("t", &TimingEvaluation::t, "(N+1,) time at the gridpoints [s]")
      .def_readonly("t_f", &TimingEvaluation::t_f)
      .def_readonly("J_t", &TimingEvaluation::J_t)
      .def_readonly("J_e", &TimingEvaluation::J_e)
      .def_readonly("J", &TimingEvaluation::J)
      .def_readonly("violation", &TimingEvaluation::violation)
      .def_readonly("feasible", &TimingEvaluation::feasible)
      .def_readonly("sd_max", &TimingEvaluation::sd_max)
      .def_readonly("max_abs", &TimingEvaluation::max_abs)
      .def_readonly("ratio", &TimingEvaluation::ratio)
      .def_readonly("at_t", &TimingEvaluation::at_t)
      .def_readonly("at_s", &TimingEvaluation::at_s)
      .def_readonly("h", &TimingEvaluation::h)
      .def_readonly("binding", &TimingEvaluation::binding)
      .def_readonly("samples", &TimingEvaluation::samples)
      .def_readonly(
          "overflow", &TimingEvaluation::overflow,
          "why J is +inf when the timing overflowed (the first sample whose torques are not finite); "
          "'' otherwise");
  m.def(
      "evaluate_timing",
      [](const Problem& p, const py::object& s, const py::object& sd, const py::object& substeps) {
        const VectorX s_ = vecx_arg(s, "evaluate_timing: s"), sd_ = vecx_arg(sd, "evaluate_timing: sd");
        const int n = int_arg(substeps, "evaluate_timing: substeps");
        py::gil_scoped_release release;
        return evaluate_timing(p, s_, sd_, n);
      },
      py::arg("problem"), py::arg("s"), py::arg("sd"), py::arg("substeps") = 8,
      "Cost and limits of the timing with path speed sd (N+1,) [m/s] at gridpoints s (N+1,) [m] (0 .. s_e) "
      "and "
      "constant path acceleration in between (TOPP-RA's form); substeps Simpson steps per interval.");
}

}  // namespace tetraj::python
