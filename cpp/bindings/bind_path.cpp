#include "bind.hpp"
#include "tetraj/path.hpp"
#include "tetraj/profile.hpp"

namespace tetraj::python {

void bind_path(py::module_& m) {
  py::class_<PathPoint>(m, "PathPoint", "P(s) [m], P'(s), P''(s) [1/m].")
      .def_readonly("p", &PathPoint::p)
      .def_readonly("dp", &PathPoint::dp)
      .def_readonly("ddp", &PathPoint::ddp);

  py::class_<Segment, std::shared_ptr<Segment>>(m, "Segment", "A path segment parameterised by its arc length u [m].")
      .def("length", &Segment::length)
      .def("eval", &Segment::eval, py::arg("u"))
      .def("kind", &Segment::kind);
  py::class_<LineSegment, Segment, std::shared_ptr<LineSegment>>(m, "LineSegment", "Straight line (eq. 13).")
      .def(py::init([](const py::object& a, const py::object& b) {
             return std::make_shared<LineSegment>(vec3_arg(a, "LineSegment: start"), vec3_arg(b, "LineSegment: end"));
           }),
           py::arg("start"), py::arg("end"), "start, end (3,) [m].")
      .def_property_readonly("start", &LineSegment::start)
      .def_property_readonly("end", &LineSegment::end);
  py::class_<ArcSegment, Segment, std::shared_ptr<ArcSegment>>(m, "ArcSegment",
                                                               "Circular arc (eq. 14) about the unit normal, angle > 0.")
      .def(py::init([](const py::object& c, const py::object& s, const py::object& n, double angle) {
             return std::make_shared<ArcSegment>(vec3_arg(c, "ArcSegment: centre"), vec3_arg(s, "ArcSegment: start"),
                                                 vec3_arg(n, "ArcSegment: normal"), angle);
           }),
           py::arg("centre"), py::arg("start"), py::arg("normal"), py::arg("angle"),
           "centre, start (3,) [m], normal (3,), angle [rad].")
      .def_property_readonly("centre", &ArcSegment::centre)
      .def_property_readonly("radius", &ArcSegment::radius)
      .def_property_readonly("angle", &ArcSegment::angle)
      .def_property_readonly("normal", &ArcSegment::normal);

  py::class_<Orientation, std::shared_ptr<Orientation>>(m, "Orientation", "Tool orientation law along the path.")
      .def("kind", &Orientation::kind);
  py::class_<ConstantOrientation, Orientation, std::shared_ptr<ConstantOrientation>>(m, "ConstantOrientation")
      .def(py::init([](const py::object& R) {
             return std::make_shared<ConstantOrientation>(mat3_arg(R, "ConstantOrientation: R"));
           }),
           py::arg("R"), "R (3,3), a rotation matrix.")
      .def_property_readonly("R", &ConstantOrientation::rotation);

  py::class_<PathSample>(m, "PathSample", "Position, orientation and their s-derivatives at s on a segment.")
      .def_readonly("s", &PathSample::s)
      .def_readonly("segment", &PathSample::segment)
      .def_property_readonly("p", [](const PathSample& x) { return x.point.p; })
      .def_property_readonly("dp", [](const PathSample& x) { return x.point.dp; })
      .def_property_readonly("ddp", [](const PathSample& x) { return x.point.ddp; })
      .def_property_readonly("R", [](const PathSample& x) { return x.orientation.R; })
      .def_property_readonly("w1", [](const PathSample& x) { return x.orientation.w1; })
      .def_property_readonly("w2", [](const PathSample& x) { return x.orientation.w2; });

  py::class_<Path>(m, "Path", "Tangent-continuous chain of segments with an orientation law; s is arc length [m].")
      .def(py::init([](const std::vector<std::shared_ptr<Segment>>& segs, std::shared_ptr<Orientation> ori) {
             return Path(std::vector<std::shared_ptr<const Segment>>(segs.begin(), segs.end()), std::move(ori));
           }),
           py::arg("segments"), py::arg("orientation"))
      .def_static("rounded_polygon",
                  [](const py::object& corners_arg, double radius, bool closed, std::shared_ptr<Orientation> ori) {
                    const RowMatrixX corners = rows_arg(corners_arg, "rounded_polygon: corners", 3);
                    std::vector<Vector3> c;
                    for (Eigen::Index i = 0; i < corners.rows(); ++i) c.emplace_back(corners.row(i).transpose());
                    return Path::rounded_polygon(c, radius, closed, std::move(ori));
                  },
                  py::arg("corners"), py::arg("radius"), py::arg("closed") = true, py::arg("orientation"),
                  "Polygon (k,3) [m] with corners rounded by tangent arcs of `radius` [m]; a closed one starts at "
                  "the tangent point after corners[0] (the paper's P11).")
      .def_property_readonly("length", &Path::length)
      .def_property_readonly("num_segments", &Path::num_segments)
      .def_property_readonly("boundaries", &Path::boundaries)
      .def("segment", [](const Path& p, int k) { return &p.segment(k); }, py::arg("k"),
           py::return_value_policy::reference_internal)
      .def("segment_index", &Path::segment_index, py::arg("s"))
      .def("eval", &Path::eval, py::arg("s"))
      .def("eval_on", &Path::eval_on, py::arg("segment"), py::arg("s"), "One-sided at the segment's ends.");

  py::class_<ProfileState>(m, "ProfileState")
      .def_readonly("s", &ProfileState::s)
      .def_readonly("sd", &ProfileState::sd)
      .def_readonly("sdd", &ProfileState::sdd)
      .def_readonly("sddd", &ProfileState::sddd)
      .def_readonly("phase", &ProfileState::phase);
  py::class_<Profile>(m, "Profile", "Eq. (6)-(8): 7-phase jerk-continuous path acceleration from x = [t_f, t_u, t_a].")
      .def(py::init<double, double, double, double>(), py::arg("t_f"), py::arg("t_u"), py::arg("t_a"), py::arg("s_e"))
      .def_static("check", &Profile::check, py::arg("t_f"), py::arg("t_u"), py::arg("t_a"), py::arg("s_e"),
                  "Empty string when valid, else the reason.")
      .def_property_readonly("t_f", &Profile::t_f)
      .def_property_readonly("t_u", &Profile::t_u)
      .def_property_readonly("t_a", &Profile::t_a)
      .def_property_readonly("t_b", &Profile::t_b)
      .def_property_readonly("s_e", &Profile::s_e)
      .def_property_readonly("sdd_max", &Profile::sdd_max)
      .def_property_readonly("sd_max", &Profile::sd_max)
      .def_property_readonly("switching_times", &Profile::switching_times)
      .def("at", &Profile::at, py::arg("t"))
      .def("at_phase", &Profile::at_phase, py::arg("phase"), py::arg("t"))
      .def("phase_index", &Profile::phase_index, py::arg("t"))
      .def("time_at", &Profile::time_at, py::arg("s"))
      .def("evaluate", [](const Profile& p, const py::object& t) { return p.evaluate(vecx_arg(t, "Profile.evaluate: t")); },
           py::arg("t"), "(K,) times -> (K,4) [s, sd, sdd, sddd].");
}

}  // namespace tetraj::python
