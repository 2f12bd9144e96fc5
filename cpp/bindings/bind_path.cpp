#include "bind.hpp"
#include "tetraj/clothoid.hpp"
#include "tetraj/ik.hpp"
#include "tetraj/path.hpp"
#include "tetraj/pose_path.hpp"
#include "tetraj/profile.hpp"

namespace tetraj::python {
namespace {

// Python holds segments as shared_ptr<Segment>; the core's paths share them as const.
using Segments = std::vector<std::shared_ptr<Segment>>;
using ConstSegments = std::vector<std::shared_ptr<const Segment>>;

// A CornerBlend of the Python arguments: the kind by its name (InputError "CornerBlend.kind" otherwise).
CornerBlend corner_blend_of(const std::string& kind, double tolerance) {
  return CornerBlend{from_string<CornerBlendKind>(kind), tolerance};
}

// The option enums of the path and the IK (each from its EnumTable); IkOptions (bind_problem.cpp) also
// takes the names of its enums.
void bind_path_enums(py::module_& m) {
  bind_enum<CornerBlendKind>(m, "CornerBlendKind",
                             "How corners are blended: arc (tangent arcs), g2 (clothoid pairs).");
  bind_enum<PoseRotation>(m, "PoseRotation", "The rotation columns of a pose file: quaternion or rpy.");
  bind_enum<IkTask>(m, "IkTask", "What the tool follows: pose (6-D) or tool_axis (5-D, free about tool z).");
  bind_enum<RedundancyObjective>(m, "RedundancyObjective",
                                 "Secondary objective of a redundant robot: rest_posture, joint_limits, "
                                 "manipulability or none.");
  bind_enum<IkBranch>(m, "IkBranch",
                      "The IK branch chosen without a seed: auto (best joint-limit margin), elbow_up, "
                      "elbow_down, wrist_positive or wrist_negative (docs/robots.md).");
  py::implicitly_convertible<std::string, IkTask>();
  py::implicitly_convertible<std::string, IkBranch>();
  py::implicitly_convertible<std::string, RedundancyObjective>();
}

ConstSegments to_const(const Segments& segs) { return ConstSegments(segs.begin(), segs.end()); }

Segments to_mutable(const ConstSegments& segs) {
  Segments out;
  for (const auto& seg : segs) out.push_back(std::const_pointer_cast<Segment>(seg));
  return out;
}

// Segments: lines and arcs, parameterised by arc length.
void bind_segments(py::module_& m) {
  py::class_<PathPoint>(m, "PathPoint", "P(s) [m], P'(s), P''(s) [1/m], P'''(s) [1/m^2].")
      .def_readonly("p", &PathPoint::p)
      .def_readonly("dp", &PathPoint::dp)
      .def_readonly("ddp", &PathPoint::ddp)
      .def_readonly("dddp", &PathPoint::dddp);

  py::class_<Segment, std::shared_ptr<Segment>>(m, "Segment",
                                                "A path segment parameterised by its arc length u [m].")
      .def("length", &Segment::length)
      .def("eval", &Segment::eval, py::arg("u"))
      .def("kind", &Segment::kind);
  py::class_<LineSegment, Segment, std::shared_ptr<LineSegment>>(m, "LineSegment", "Straight line (eq. 13).")
      .def(py::init([](const py::object& a, const py::object& b) {
             return std::make_shared<LineSegment>(vec3_arg(a, "LineSegment: start"),
                                                  vec3_arg(b, "LineSegment: end"));
           }),
           py::arg("start"), py::arg("end"), "start, end (3,) [m].")
      .def_property_readonly("start", &LineSegment::start)
      .def_property_readonly("end", &LineSegment::end);
  py::class_<ArcSegment, Segment, std::shared_ptr<ArcSegment>>(
      m, "ArcSegment", "Circular arc (eq. 14) about the unit normal, angle > 0.")
      .def(py::init([](const py::object& c, const py::object& s, const py::object& n, double angle) {
             return std::make_shared<ArcSegment>(vec3_arg(c, "ArcSegment: centre"),
                                                 vec3_arg(s, "ArcSegment: start"),
                                                 vec3_arg(n, "ArcSegment: normal"), angle);
           }),
           py::arg("centre"), py::arg("start"), py::arg("normal"), py::arg("angle"),
           "centre, start (3,) [m], normal (3,), angle [rad].")
      .def_static(
          "through",
          [](const py::object& a, const py::object& v, const py::object& e) {
            return ArcSegment::through(vec3_arg(a, "ArcSegment.through: start"),
                                       vec3_arg(v, "ArcSegment.through: via"),
                                       vec3_arg(e, "ArcSegment.through: end"));
          },
          py::arg("start"), py::arg("via"), py::arg("end"),
          "The arc from `start` through `via` to `end` (points (3,) [m]) on their circumscribed circle; "
          "ValueError for coincident or collinear points.")
      .def_property_readonly("centre", &ArcSegment::centre)
      .def_property_readonly("radius", &ArcSegment::radius)
      .def_property_readonly("angle", &ArcSegment::angle)
      .def_property_readonly("normal", &ArcSegment::normal);
  py::class_<ClothoidSegment, Segment, std::shared_ptr<ClothoidSegment>>(
      m, "ClothoidSegment",
      "Clothoid (Euler spiral): curvature kappa0 + rate u along its arc length u, in the plane of the unit "
      "tangent and normal at its start.")
      .def(py::init([](const py::object& s, const py::object& t, const py::object& n, double k0, double rate,
                       double length) {
             return std::make_shared<ClothoidSegment>(
                 vec3_arg(s, "ClothoidSegment: start"), vec3_arg(t, "ClothoidSegment: tangent"),
                 vec3_arg(n, "ClothoidSegment: normal"), k0, rate, length);
           }),
           py::arg("start"), py::arg("tangent"), py::arg("normal"), py::arg("kappa0"), py::arg("rate"),
           py::arg("length"),
           "start (3,) [m], unit tangent and normal (3,), kappa0 [1/m], rate [1/m^2], length [m].")
      .def_property_readonly("kappa0", &ClothoidSegment::kappa0)
      .def_property_readonly("rate", &ClothoidSegment::rate)
      .def("curvature", &ClothoidSegment::curvature, py::arg("u"), "kappa0 + rate u [1/m].");
  py::class_<JunctionBlendInfo>(m, "JunctionBlendInfo",
                                "One G2 line/arc transition (blend_line_arc_junctions).")
      .def_readonly("junction", &JunctionBlendInfo::junction, "k: between input segments k and k+1")
      .def_readonly("length", &JunctionBlendInfo::length, "of line replaced [m]")
      .def_readonly("beta", &JunctionBlendInfo::beta, "of arc replaced [rad]")
      .def_readonly("kappa_min", &JunctionBlendInfo::kappa_min, "curvature between the two clothoids [1/m]")
      .def_readonly("deviation", &JunctionBlendInfo::deviation,
                    "largest distance from the line and circle [m] (sampled)");
  m.def(
      "blend_line_arc_junctions",
      [](const Segments& segs, double length) {
        std::vector<JunctionBlendInfo> info;
        const ConstSegments out = blend_line_arc_junctions(to_const(segs), length, &info);
        return py::make_tuple(to_mutable(out), info);
      },
      py::arg("segments"), py::arg("length"),
      "(segments, infos): every tangent line/arc junction with a curvature jump replaced by two clothoids "
      "(curvature-continuous) that leave the line `length` [m] before it.");
  py::class_<CornerBlendInfo>(m, "CornerBlendInfo", "One blended corner (Path.corner_blends).")
      .def_readonly("waypoint", &CornerBlendInfo::waypoint, "index of the corner point")
      .def_property_readonly(
          "kind", [](const CornerBlendInfo& c) { return std::string(to_string(c.kind)); }, "'arc' or 'g2'")
      .def_readonly("turn", &CornerBlendInfo::turn, "turn angle [rad]")
      .def_readonly("tangent_length", &CornerBlendInfo::tangent_length,
                    "from the corner point to where the blend leaves each edge [m]")
      .def_readonly("deviation", &CornerBlendInfo::deviation, "from the corner point to the blend [m]")
      .def_readonly("max_curvature", &CornerBlendInfo::max_curvature, "[1/m]")
      .def_readonly("length", &CornerBlendInfo::length, "arc length of the blend [m]");
}

// Orientation laws and what they return.
void bind_orientations(py::module_& m) {
  py::class_<OrientationPoint>(m, "OrientationPoint",
                               "R (3,3), w1 = omega'(s) [rad/m], w2 = omega''(s) [rad/m^2].")
      .def_readonly("R", &OrientationPoint::R)
      .def_readonly("w1", &OrientationPoint::w1)
      .def_readonly("w2", &OrientationPoint::w2)
      .def_readonly("w3", &OrientationPoint::w3);

  py::class_<Orientation, std::shared_ptr<Orientation>>(m, "Orientation",
                                                        "Tool orientation law along the path.")
      .def("kind", &Orientation::kind);
  py::class_<ConstantOrientation, Orientation, std::shared_ptr<ConstantOrientation>>(m, "ConstantOrientation")
      .def(py::init([](const py::object& R) {
             return std::make_shared<ConstantOrientation>(mat3_arg(R, "ConstantOrientation: R"));
           }),
           py::arg("R"), "R (3,3), a rotation matrix.")
      .def_property_readonly("R", &ConstantOrientation::rotation);

  py::class_<InterpolatedOrientation, Orientation, std::shared_ptr<InterpolatedOrientation>>(
      m, "InterpolatedOrientation",
      "Orientation interpolated between keys: on [s_i, s_i+1], R = Exp(lambda(sigma) a_i) R_i about the "
      "fixed base-frame axis a_i = R_i Log(R_i^T R_i+1), lambda the quintic smoothstep (C2; w1 = w2 = 0 "
      "at the keys); constant before the first and after the last key.")
      .def(py::init([](const std::vector<double>& s, const std::vector<Matrix3>& R) {
             return InterpolatedOrientation(s, R);
           }),
           py::arg("s"), py::arg("R"),
           "s: (m,) increasing key arc lengths [m]; R: m rotation matrices (3,3).")
      .def_property_readonly("key_s", &InterpolatedOrientation::key_s)
      .def_property_readonly("key_rotations", &InterpolatedOrientation::key_rotations)
      .def_property_readonly("key_angles", &InterpolatedOrientation::key_angles,
                             "Rotation angle between consecutive keys [rad], (m-1,).")
      .def("eval", &InterpolatedOrientation::eval, py::arg("s"), py::arg("segment") = 0,
           "R, w1 = omega'(s) [rad/m], w2 = omega''(s) [rad/m^2] at arc length s [m].");
}

// How segments meet, and the blended polylines.
void bind_segment_joints(py::module_& m) {
  py::class_<SegmentJoint>(m, "SegmentJoint", "How segments k and k+1 meet (see tangent_continuity).")
      .def_readonly("index", &SegmentJoint::index, "k (0-based)")
      .def_readonly("s", &SegmentJoint::s, "arc length of the joint [m]")
      .def_readonly("gap", &SegmentJoint::gap, "distance between the end of k and the start of k+1 [m]")
      .def_readonly("angle", &SegmentJoint::angle, "angle between the tangents [rad]")
      .def_property_readonly("ok", &accepted,
                             "whether Path accepts this joint (gap <= PATH_MAX_GAP, angle <= PATH_MAX_TURN)")
      .def_readonly("curvature_jump", &SegmentJoint::curvature_jump,
                    "|P''(end of k) - P''(start of k+1)| [1/m]");
  m.attr("PATH_MAX_GAP") = kPathMaxGap;
  m.attr("PATH_MAX_TURN") = kPathMaxTurn;
  m.def(
      "tangent_continuity", [](const Segments& segs) { return tangent_continuity(to_const(segs)); },
      py::arg("segments"),
      "One SegmentJoint per consecutive pair (len(segments) - 1); Path refuses gap > PATH_MAX_GAP [m] or "
      "angle > PATH_MAX_TURN [rad].");
  m.def(
      "blend_waypoints",
      [](const py::object& points, const std::vector<double>& radii, bool closed, const std::string& blend,
         double tolerance) {
        return to_mutable(blend_waypoints(points_arg(points, "blend_waypoints: points"), radii, closed,
                                          corner_blend_of(blend, tolerance)));
      },
      py::arg("points"), py::arg("radii"), py::arg("closed") = false, py::arg("corner_blend") = "arc",
      py::arg("corner_tolerance") = 0.0,
      "Lines and corner blends of a polyline (k,3) [m]; radii [m]: one per corner (k-2 open, k "
      "closed), 0 allowed at straight corners; corner_blend 'arc' (tangent arcs) or 'g2' (clothoid "
      "pairs); corner_tolerance > 0 [m]: every blend deviates this much from its corner (radii unused).");
  m.def(
      "blend_waypoints",
      [](const py::object& points, double radius, bool closed, const std::string& blend, double tolerance) {
        return to_mutable(blend_waypoints(points_arg(points, "blend_waypoints: points"), radius, closed,
                                          corner_blend_of(blend, tolerance)));
      },
      py::arg("points"), py::arg("radius"), py::arg("closed") = false, py::arg("corner_blend") = "arc",
      py::arg("corner_tolerance") = 0.0, "The same with one blend radius [m] for every corner.");
}

// Path and its samples.
void bind_path_class(py::module_& m) {
  py::class_<PathSample>(m, "PathSample", "Position, orientation and their s-derivatives at s on a segment.")
      .def_readonly("s", &PathSample::s)
      .def_readonly("segment", &PathSample::segment)
      .def_property_readonly("p", [](const PathSample& x) { return x.point.p; })
      .def_property_readonly("dp", [](const PathSample& x) { return x.point.dp; })
      .def_property_readonly("ddp", [](const PathSample& x) { return x.point.ddp; })
      .def_property_readonly("R", [](const PathSample& x) { return x.orientation.R; })
      .def_property_readonly("w1", [](const PathSample& x) { return x.orientation.w1; })
      .def_property_readonly("w2", [](const PathSample& x) { return x.orientation.w2; })
      .def_property_readonly("dddp", [](const PathSample& x) { return x.point.dddp; })
      .def_property_readonly("w3", [](const PathSample& x) { return x.orientation.w3; });

  py::class_<Path>(m, "Path",
                   "Tangent-continuous chain of segments with an orientation law; s is arc length [m].")
      .def(py::init([](const Segments& segs, std::shared_ptr<Orientation> ori) {
             return Path(to_const(segs), std::move(ori));
           }),
           py::arg("segments"), py::arg("orientation"))
      .def_static(
          "rounded_polygon",
          [](const py::object& corners, double radius, bool closed, std::shared_ptr<Orientation> ori,
             const std::string& blend, double tolerance) {
            return Path::rounded_polygon(points_arg(corners, "rounded_polygon: corners"), radius, closed,
                                         std::move(ori), corner_blend_of(blend, tolerance));
          },
          py::arg("corners"), py::arg("radius"), py::arg("closed"), py::arg("orientation"),
          py::arg("corner_blend") = "arc", py::arg("corner_tolerance") = 0.0,
          "Polygon (k,3) [m] with corners rounded by tangent arcs of `radius` [m]; a closed one starts at "
          "the tangent point after corners[0] (the paper's P11).")
      .def_static(
          "from_waypoints",
          [](const py::object& points, const std::vector<double>& radii, bool closed,
             std::shared_ptr<Orientation> ori, const std::string& blend, double tolerance) {
            return Path::from_waypoints(points_arg(points, "from_waypoints: points"), radii, closed,
                                        std::move(ori), corner_blend_of(blend, tolerance));
          },
          py::arg("points"), py::arg("radii"), py::arg("closed"), py::arg("orientation"),
          py::arg("corner_blend") = "arc", py::arg("corner_tolerance") = 0.0,
          "3-D polyline (k,3) [m] with a tangent arc per corner; radii [m]: one per corner (k-2 open, k "
          "closed), 0 allowed at straight corners.")
      .def_static(
          "from_waypoints",
          [](const py::object& points, double radius, bool closed, std::shared_ptr<Orientation> ori,
             const std::string& blend, double tolerance) {
            return Path::from_waypoints(points_arg(points, "from_waypoints: points"), radius, closed,
                                        std::move(ori), corner_blend_of(blend, tolerance));
          },
          py::arg("points"), py::arg("radius"), py::arg("closed"), py::arg("orientation"),
          py::arg("corner_blend") = "arc", py::arg("corner_tolerance") = 0.0,
          "The same with one blend radius [m] for every corner.")
      .def(
          "with_orientation",
          [](const Path& p, std::shared_ptr<Orientation> ori) { return p.with_orientation(std::move(ori)); },
          py::arg("orientation"), "The same geometry with another orientation law.")
      .def("with_leads", &Path::with_leads, py::arg("lead_in"), py::arg("lead_out"),
           "This path (the seam) with a lead-in and a lead-out: each a length [m] (a line tangent to the "
           "seam's end; 0: none) or a list of segments ending at the seam's start / starting at its end, "
           "tangent to it; the tool orientation held on them.")
      .def_property_readonly("seam_begin", &Path::seam_begin,
                             "s at the start of the seam [m] (0 without leads)")
      .def_property_readonly("seam_end", &Path::seam_end,
                             "s at the end of the seam [m] (length without leads)")
      .def_property_readonly(
          "waypoint_s", &Path::waypoint_s,
          "Arc length of each waypoint [m] (paths from waypoints / rounded_polygon; else empty).")
      .def_property_readonly("corner_blends", &Path::corner_blends,
                             "The blended corners in path order, with the deviation and largest curvature "
                             "used (paths from waypoints / rounded_polygon; else empty).")
      .def(
          "segments", [](const Path& p) { return to_mutable(p.segments()); },
          "The segments (shared with the path).")
      .def_property_readonly(
          "orientation", [](const Path& p) { return &p.orientation(); },
          py::return_value_policy::reference_internal, "The orientation law.")
      .def_property_readonly("length", &Path::length)
      .def_property_readonly("num_segments", &Path::num_segments)
      .def_property_readonly("boundaries", &Path::boundaries)
      .def(
          "segment", [](const Path& p, int k) { return &p.segment(k); }, py::arg("k"),
          py::return_value_policy::reference_internal)
      .def("segment_index", &Path::segment_index, py::arg("s"))
      .def("eval", &Path::eval, py::arg("s"))
      .def("eval_on", &Path::eval_on, py::arg("segment"), py::arg("s"), "One-sided at the segment's ends.");
}

// The 7-phase profile of eq. (6)-(7).
void bind_profile(py::module_& m) {
  py::class_<ProfileState>(m, "ProfileState")
      .def_readonly("s", &ProfileState::s)
      .def_readonly("sd", &ProfileState::sd)
      .def_readonly("sdd", &ProfileState::sdd)
      .def_readonly("sddd", &ProfileState::sddd)
      .def_readonly("phase", &ProfileState::phase);
  py::class_<Profile>(m, "Profile",
                      "Eq. (6)-(8): 7-phase jerk-continuous path acceleration from x = [t_f, t_u, t_a].")
      .def(py::init<double, double, double, double>(), py::arg("t_f"), py::arg("t_u"), py::arg("t_a"),
           py::arg("s_e"))
      .def_static("check", &Profile::check, py::arg("t_f"), py::arg("t_u"), py::arg("t_a"), py::arg("s_e"),
                  "Empty string when valid, else the reason.")
      .def_property_readonly("t_f", &Profile::t_f)
      .def_property_readonly("t_u", &Profile::t_u)
      .def_property_readonly("t_a", &Profile::t_a)
      .def_property_readonly("t_b", &Profile::t_b)
      .def_property_readonly("s_e", &Profile::s_e)
      .def_property_readonly("sdd_max", &Profile::sdd_max)
      .def_property_readonly("sd_max", &Profile::sd_max)
      .def_property_readonly("uniform_length", &Profile::uniform_length, "sd_max t_u [m]")
      .def_property_readonly("uniform_share", &Profile::uniform_share, "uniform_length / s_e")
      .def_property_readonly("switching_times", &Profile::switching_times)
      .def("at", &Profile::at, py::arg("t"))
      .def("at_phase", &Profile::at_phase, py::arg("phase"), py::arg("t"))
      .def("phase_index", &Profile::phase_index, py::arg("t"))
      .def("time_at", &Profile::time_at, py::arg("s"))
      .def(
          "evaluate",
          [](const Profile& p, const py::object& t) {
            return p.evaluate(vecx_arg(t, "Profile.evaluate: t"));
          },
          py::arg("t"), "(K,) times -> (K,4) [s, sd, sdd, sddd].");
}

// Pose files (CAM paths): the rows and the path through them.
void bind_pose_files(py::module_& m) {
  py::class_<PoseRow>(m, "PoseRow", "One tool pose of a pose file and its 1-based line.")
      .def_readonly("pose", &PoseRow::pose)
      .def_readonly("line", &PoseRow::line)
      .def_readonly("at", &PoseRow::at, "where it is in the file, e.g. \"rows[2], line 9 of seam.json\"");
  py::class_<PoseTable>(m, "PoseTable", "The rows of a pose file (see parse_pose_csv).")
      .def_readonly("source", &PoseTable::source)
      .def_property_readonly(
          "rotation", [](const PoseTable& t) { return std::string(to_string(t.rotation)); },
          "\"quaternion\" or \"rpy\"")
      .def_readonly("rows", &PoseTable::rows);
  // (the units as two keywords: pose_units(length_unit, angle_unit), "" as the file declares)
  m.def(
      "parse_pose_csv",
      [](const std::string& text, const std::string& source, const std::string& length_unit,
         const std::string& angle_unit) {
        return parse_pose_csv(text, source, pose_units(length_unit, angle_unit));
      },
      py::arg("text"), py::arg("source") = "the pose text", py::arg("length_unit") = "",
      py::arg("angle_unit") = "",
      "CSV text of tool poses (header x, y, z and qw, qx, qy, qz or roll, pitch, yaw; m and rad unless "
      "'# units: length = mm, angle = deg' or length_unit / angle_unit say otherwise).");
  m.def(
      "read_pose_csv",
      [](const std::string& path, const std::string& length_unit, const std::string& angle_unit) {
        return read_pose_csv(path, pose_units(length_unit, angle_unit));
      },
      py::arg("path"), py::arg("length_unit") = "", py::arg("angle_unit") = "",
      "parse_pose_csv() of a file.");
  m.def(
      "parse_pose_json",
      [](const std::string& text, const std::string& source, const std::string& length_unit,
         const std::string& angle_unit) {
        return parse_pose_json(text, source, pose_units(length_unit, angle_unit));
      },
      py::arg("text"), py::arg("source") = "the pose text", py::arg("length_unit") = "",
      py::arg("angle_unit") = "",
      "JSON text of tool poses: {\"units\": {\"length\": \"m\"|\"mm\", \"angle\": \"rad\"|\"deg\"}, "
      "\"columns\": [...], \"rows\": [[...], ...]}, or rows as objects (a list, or under \"rows\").");
  m.def(
      "read_pose_file",
      [](const std::string& path, const std::string& length_unit, const std::string& angle_unit) {
        return read_pose_file(path, pose_units(length_unit, angle_unit));
      },
      py::arg("path"), py::arg("length_unit") = "", py::arg("angle_unit") = "",
      "A pose file by its extension: parse_pose_json() for .json, parse_pose_csv() otherwise; length_unit "
      "'m' | 'mm' and angle_unit 'rad' | 'deg' ('': as the file declares, else m and rad).");
  m.def(
      "path_from_poses",
      [](const PoseTable& table, double blend_radius, const std::string& corner_blend,
         double corner_tolerance, bool join_collinear) {
        return path_from_poses(table, blend_radius, corner_blend_of(corner_blend, corner_tolerance),
                               join_collinear);
      },
      py::arg("table"), py::arg("blend_radius") = 0.0, py::arg("corner_blend") = "arc",
      py::arg("corner_tolerance") = 0.0, py::arg("join_collinear") = false,
      "Lines through the rows with corner blends ('arc' or 'g2') of blend_radius [m], or of deviation "
      "corner_tolerance [m] from each row (then blend_radius 0: a radius or a tolerance), the orientation "
      "interpolated between the rows (keyed at waypoint_s); join_collinear: runs of collinear rows of one "
      "orientation as one line.");
}

}  // namespace

void bind_path(py::module_& m) {
  bind_path_enums(m);
  bind_segments(m);
  bind_orientations(m);
  bind_segment_joints(m);
  bind_path_class(m);
  bind_pose_files(m);
  bind_profile(m);
}

}  // namespace tetraj::python
