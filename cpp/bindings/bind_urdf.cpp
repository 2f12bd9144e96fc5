#include "bind.hpp"
#include "tetraj/urdf.hpp"

namespace tetraj::python {

void bind_urdf(py::module_& m) {
  py::class_<UrdfOptions> options(m, "UrdfOptions", "How robot_from_urdf_* reads a URDF.");
  keyword_init(options, {"base_link", "tip_link", "ignore_coulomb_friction"})
      .def_readwrite("base_link", &UrdfOptions::base_link, "Link that becomes the base frame.")
      .def_readwrite("tip_link", &UrdfOptions::tip_link, "Link whose frame becomes the tool frame.")
      .def_readwrite("ignore_coulomb_friction", &UrdfOptions::ignore_coulomb_friction,
                     "Drop a nonzero <dynamics friction> instead of refusing it.");

  py::class_<UrdfChain>(m, "UrdfChain",
                        "A chain read from a URDF: general-form RobotSpec and the URDF names.")
      .def_readonly("spec", &UrdfChain::spec,
                    "RobotSpec with frames (not dh); qdd_max is +inf (not in URDF).")
      .def_readonly("joint_names", &UrdfChain::joint_names, "URDF names of the n moving joints, base to tip.")
      .def_readonly("link_names", &UrdfChain::link_names, "URDF child link of each moving joint.")
      .def_readonly("dropped_links", &UrdfChain::dropped_links,
                    "Links behind moving joints off the chain: their mass is not in the model.");

  m.def("robot_from_urdf_file", &robot_from_urdf_file, py::arg("path"), py::arg("options"),
        "Read the chain options.base_link -> options.tip_link of a URDF file (urdfdom). Raises ValueError "
        "naming "
        "the file, link or joint.");
  m.def("robot_from_urdf_string", &robot_from_urdf_string, py::arg("xml"), py::arg("options"),
        "Same as robot_from_urdf_file, from the URDF's XML text.");
}

}  // namespace tetraj::python
