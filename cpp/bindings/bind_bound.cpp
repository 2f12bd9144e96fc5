#include "bind.hpp"
#include "tetraj/bound.hpp"

namespace tetraj::python {

void bind_bound(py::module_& m) {
  py::class_<BoundOptions> options(m, "BoundOptions", "What the lower bound of bound_problem() covers.");
  keyword_init(options)
      .def_readwrite("uniform_begin", &BoundOptions::uniform_begin, "start of the uniform section [m]")
      .def_readwrite("uniform_end", &BoundOptions::uniform_end,
                     "end of the uniform section [m] (= begin: none)")
      .def_readwrite("cruise_speed", &BoundOptions::cruise_speed, "fixed cruise speed [m/s] (0: free)")
      .def_readwrite("total_time", &BoundOptions::total_time, "t_f <= total_time [s] (0: free)")
      .def_readwrite("friction", &BoundOptions::friction, "viscous friction by the relaxation (False: none)")
      .def_readwrite("certified", &BoundOptions::certified,
                     "the certified relaxation (False: the Verscheure discretisation, converging from above)")
      .def_readwrite("refine", &BoundOptions::refine,
                     "bound_grid(): intervals per IK cell of the certified grid (1 ... 64)")
      .def_readwrite("intervals", &BoundOptions::intervals,
                     "bound_grid(): uniform intervals of the discretisation's grid (2 ... 100000)");
  py::class_<BoundProblem>(m, "BoundProblem",
                           "The bound's SOCP min q^T z + q0 s.t. A z + s = h, s in K (Clarabel's form).")
      .def_readonly("s", &BoundProblem::s, "(N+1,) gridpoints [m]")
      .def_readonly("A_row", &BoundProblem::A_row)
      .def_readonly("A_col", &BoundProblem::A_col)
      .def_readonly("A_val", &BoundProblem::A_val)
      .def_readonly("rows", &BoundProblem::rows)
      .def_readonly("cols", &BoundProblem::cols)
      .def_readonly("h", &BoundProblem::h)
      .def_readonly("zero", &BoundProblem::zero, "rows of the zero cone (first)")
      .def_readonly("nonnegative", &BoundProblem::nonnegative, "rows of the nonnegative cone (next)")
      .def_readonly("soc", &BoundProblem::soc, "sizes of the second-order cones (then, in order)")
      .def_readonly("q_time", &BoundProblem::q_time, "J_t = q_time^T z")
      .def_readonly("q_energy", &BoundProblem::q_energy, "J_e = q_energy^T z + energy0")
      .def_readonly("energy0", &BoundProblem::energy0)
      .def_readonly("b_index", &BoundProblem::b_index, "b_k = sd^2 at z[b_index + k]")
      .def_readonly("c_index", &BoundProblem::c_index, "c_k <= sqrt(b_k) at z[c_index + k]");
  m.def(
      "bound_problem",
      [](const Problem& p, const py::object& grid, const BoundOptions& o) {
        const VectorX g = vecx_arg(grid, "bound_problem: grid");
        py::gil_scoped_release release;
        return bound_problem(p, g, o);
      },
      py::arg("problem"), py::arg("grid"), py::arg_v("options", BoundOptions{}, "BoundOptions()"),
      "The lower bound's SOCP on the gridpoints grid (N+1,) [m] (cpp/include/tetraj/bound.hpp).");
  m.def(
      "bound_grid",
      [](const Problem& p, const BoundOptions& o) {
        py::gil_scoped_release release;
        return bound_grid(p, o);
      },
      py::arg("problem"), py::arg_v("options", BoundOptions{}, "BoundOptions()"),
      "The bound's gridpoints [m] for options: the IK nodes refined (certified) or uniform intervals plus "
      "the "
      "segment boundaries, with the uniform section's ends.");
}

}  // namespace tetraj::python
