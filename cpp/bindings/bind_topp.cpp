#include "bind.hpp"
#include "tetraj/topp.hpp"

namespace tetraj::python {

void bind_topp(py::module_& m) {
  py::enum_<ToppFriction>(m, "ToppFriction",
                          "How viscous friction enters the torque rows of canonical_rows().")
      .value("bound", ToppFriction::bound, "bounded conservatively by linear functions of x = sd^2")
      .value("ignore", ToppFriction::ignore, "left out");

  py::class_<ToppRows>(m, "ToppRows",
                       "TOPP-RA's canonical linear constraints (a u + b x + c) <= 1 per gridpoint, u = sdd, "
                       "x = sd^2, normalised by the limits.")
      .def_readonly("a", &ToppRows::a, "(N+1, 1 + 12 n) coefficient of u [s^2/m]")
      .def_readonly("b", &ToppRows::b, "(N+1, 1 + 12 n) coefficient of x [s^2/m^2]")
      .def_readonly("c", &ToppRows::c, "(N+1, 1 + 12 n) constant term (dimensionless)")
      .def_readonly("x_speed", &ToppRows::x_speed,
                    "(N+1,) joint-speed bound on x at the gridpoints [m^2/s^2]");

  m.def(
      "check_topp_gridpoints",
      [](const py::object& count, const std::string& field) {
        std::string name = field;  // "compare.gridpoints" -> "compare: gridpoints", as the other arguments
        if (name.find('.') != std::string::npos) name.replace(name.find('.'), 1, ": ");
        // (a Python int of any size is a count: 1e12 is refused as too many, not as an overflow)
        const bool integer = PyLong_Check(count.ptr()) && !PyBool_Check(count.ptr());
        check_topp_gridpoints(integer ? py::cast<double>(count) : int_arg(count, name), field);
      },
      py::arg("count"), py::arg("field") = "canonical_rows.grid",
      "InputError (naming field) unless 3 <= count <= MAX_TOPP_GRIDPOINTS.");
  m.attr("MAX_TOPP_GRIDPOINTS") = kMaxToppGridpoints;
  m.def(
      "canonical_rows", &canonical_rows, py::arg("problem"), py::arg("grid"), py::arg("limit_margin"),
      py::arg_v("friction", ToppFriction::bound, "ToppFriction.bound"), py::arg_v("x_ref", VectorX(), "[]"),
      "TOPP-RA's constraint rows for problem on the gridpoints grid (N+1,) [m] (0 ... s_e, increasing), "
      "limits "
      "tightened by the relative limit_margin in [0, 1). Columns: the joint-speed row in the middle of each "
      "interval, then for the near end, middle and far end of each interval: qdd <= qdd_max, -qdd <= "
      "qdd_max, "
      "tau <= tau_max, -tau <= tau_max (n columns each). friction=bound bounds mu g' sd by its tangent at "
      "the "
      "reference x_ref (N+1,) [m^2/s^2] (empty: the speed bound) and its chord on [0, x_speed].",
      py::call_guard<py::gil_scoped_release>());
}

}  // namespace tetraj::python
