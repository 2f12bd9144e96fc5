#include "tetraj/path.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "tetraj/clothoid.hpp"

namespace tetraj {
namespace {

// Geometry messages print computed lengths and angles (an arc's need, the largest radius that fits):
// 10 digits read 0.1, where format_number() would show the round-off, 0.10000000000000002.
// Matrices the caller gave are shown exactly, with format_matrix().
std::string fmt(const Vector3& v) {
  std::ostringstream o;
  o.precision(10);
  o << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return o.str();
}

std::string num(double v) { return format_number(v, 10); }

// v next to a number it must be told apart from (a need beside the length it exceeds, the largest
// radius beside the one refused): 10 digits, or more until the two texts differ.
std::string num_apart(double v, const std::string& other) {
  for (int digits = 10; digits < 17; ++digits)
    if (format_number(v, digits) != other) return format_number(v, digits);
  return format_number(v);
}

constexpr double kPi = 3.14159265358979323846;

// The message reads "<subject>: <detail>" (docs/errors.md quotes it); field() names the argument or
// member at fault, e.g. "ArcSegment.angle" or "rounded_polygon.corners[2]".
[[noreturn]] void bad(const std::string& field, const std::string& subject, const std::string& detail) {
  throw InputError(field, detail, subject + ": " + detail);
}

// The same, for a detail that reads after the name of the value: the message reads
// "<subject>: <name> <detail>", the error's detail is <detail> alone (the caller names the value).
[[noreturn]] void bad_value(const std::string& field, const std::string& subject, const std::string& name,
                            const std::string& detail) {
  throw InputError(field, detail, subject + ": " + name + " " + detail);
}

}  // namespace

LineSegment::LineSegment(const Vector3& start, const Vector3& end) : start_(start), end_(end) {
  if (!start.allFinite() || !end.allFinite())
    bad(start.allFinite() ? "LineSegment.end" : "LineSegment.start", "LineSegment",
        "expected finite points, got start " + fmt(start) + ", end " + fmt(end));
  length_ = (end - start).norm();
  if (!(length_ > 1e-12))
    bad("LineSegment.end", "LineSegment",
        "start and end coincide at " + fmt(start) + " (expected a length > 1e-12 m)");
  dir_ = (end - start) / length_;
}

PathPoint LineSegment::eval(double u) const {
  u = std::clamp(u, 0.0, length_);
  return PathPoint{start_ + u * dir_, dir_, Vector3::Zero()};
}

ArcSegment::ArcSegment(const Vector3& centre, const Vector3& start, const Vector3& normal, double angle)
    : centre_(centre), angle_(angle) {
  if (!centre.allFinite() || !start.allFinite() || !normal.allFinite())
    bad(!centre.allFinite()  ? "ArcSegment.centre"
        : !start.allFinite() ? "ArcSegment.start"
                             : "ArcSegment.normal",
        "ArcSegment", "expected finite centre, start and normal");
  radius_ = (start - centre).norm();
  if (!(radius_ > 1e-12))
    bad("ArcSegment.start", "ArcSegment", "radius |start - centre| expected > 1e-12 m, got " + num(radius_));
  if (!(normal.norm() > 1e-12))
    bad_value("ArcSegment.normal", "ArcSegment", "normal", "expected non-zero, got " + fmt(normal));
  if (!(angle > 0.0 && angle <= 2.0 * kPi + 1e-12))
    bad_value("ArcSegment.angle", "ArcSegment", "angle", "expected in (0, 2 pi] rad, got " + num(angle));
  u_ = (start - centre) / radius_;
  w_ = normal.normalized();
  if (std::abs(u_.dot(w_)) > 1e-9)
    bad("ArcSegment.normal", "ArcSegment",
        "normal " + fmt(normal) + " is not perpendicular to start - centre " + fmt(start - centre));
  w_ = (w_ - w_.dot(u_) * u_).normalized();
  v_ = w_.cross(u_);
}

PathPoint ArcSegment::eval(double u) const {
  u = std::clamp(u, 0.0, length());
  const double th = u / radius_;
  const double c = std::cos(th), s = std::sin(th);
  const Vector3 radial = c * u_ + s * v_;
  const Vector3 tangent = -s * u_ + c * v_;
  return PathPoint{centre_ + radius_ * radial, tangent, -radial / radius_, -tangent / (radius_ * radius_)};
}

ArcSegment ArcSegment::through(const Vector3& p0, const Vector3& p1, const Vector3& p2) {
  if (!p0.allFinite() || !p1.allFinite() || !p2.allFinite())
    bad(!p0.allFinite()   ? "ArcSegment.through.start"
        : !p1.allFinite() ? "ArcSegment.through.via"
                          : "ArcSegment.through.end",
        "ArcSegment.through", "expected finite points, got " + fmt(p0) + ", " + fmt(p1) + ", " + fmt(p2));
  const double d01 = (p1 - p0).norm(), d12 = (p2 - p1).norm(), d02 = (p2 - p0).norm();
  if (!(d01 > 1e-9) || !(d12 > 1e-9) || !(d02 > 1e-9))
    bad(!(d01 > 1e-9) ? "ArcSegment.through.via" : "ArcSegment.through.end", "ArcSegment.through",
        "start " + fmt(p0) + ", via " + fmt(p1) + " and end " + fmt(p2) +
            " expected 3 distinct points (> 1e-9 m apart), got |via - start| = " + num(d01) +
            " m, |end - via| = " + num(d12) + " m, |end - start| = " + num(d02) + " m");
  const Vector3 n = (p1 - p0).cross(p2 - p1);
  const double sin_at_via = n.norm() / (d01 * d12);
  if (!(sin_at_via > 1e-9))
    bad("ArcSegment.through.via", "ArcSegment.through",
        "start " + fmt(p0) + ", via " + fmt(p1) + " and end " + fmt(p2) +
            " are collinear (sin of the turn at via = " + num(sin_at_via) +
            ", expected > 1e-9): no circle passes through them; use a line");
  // Circumcentre of the triangle.
  const Vector3 a = p0 - p2, b = p1 - p2, axb = a.cross(b);
  const Vector3 centre =
      p2 + (a.squaredNorm() * b - b.squaredNorm() * a).cross(axb) / (2.0 * axb.squaredNorm());
  const Vector3 w = n.normalized();
  const Vector3 u = p0 - centre, e = p2 - centre;
  double angle = std::atan2(w.dot(u.cross(e)), u.dot(e));
  if (angle <= 0.0) angle += 2.0 * kPi;
  return ArcSegment(centre, p0, w, angle);
}

ConstantOrientation::ConstantOrientation(const Matrix3& R) {
  if (!is_rotation(R))
    bad("ConstantOrientation.R", "ConstantOrientation: R",
        "expected a rotation matrix (orthonormal to 1e-9, det +1), got " + format_matrix(R));
  // Re-orthonormalise so that FK/IK residuals can reach 1e-12.
  Eigen::JacobiSVD<Matrix3> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  point_.R = svd.matrixU() * svd.matrixV().transpose();
}

InterpolatedOrientation::InterpolatedOrientation(std::vector<double> s, std::vector<Matrix3> R)
    : s_(std::move(s)), R_(std::move(R)) {
  const std::string who = "InterpolatedOrientation";
  if (s_.empty()) bad(who + ".keys", who, "keys expected at least 1, got none");
  if (s_.size() != R_.size())
    bad(who + ".R", who,
        "expected one rotation per key arc length, got " + std::to_string(s_.size()) + " arc lengths and " +
            std::to_string(R_.size()) + " rotations");
  for (size_t i = 0; i < s_.size(); ++i) {
    const std::string key = who + ": key " + std::to_string(i);
    const std::string field = who + ".keys[" + std::to_string(i) + "]";
    if (!(s_[i] >= 0.0) || !std::isfinite(s_[i]))
      bad_value(field + ".s", key, "s", "expected a finite arc length >= 0 m, got " + num(s_[i]));
    // (The key, not its s alone: keys may be placed by a fraction of the length or a waypoint.)
    if (i > 0 && !(s_[i] > s_[i - 1] + 1e-9))
      bad(field, key,
          "s = " + num(s_[i]) + " m expected > s of key " + std::to_string(i - 1) + " = " + num(s_[i - 1]) +
              " m (key arc lengths must increase)");
    const Matrix3& Ri = R_[i];
    if (!is_rotation(Ri))
      bad(field + ".R", key + ": R",
          "expected a rotation matrix (orthonormal to 1e-9, det +1), got " + format_matrix(Ri));
    Eigen::JacobiSVD<Matrix3> svd(Ri, Eigen::ComputeFullU | Eigen::ComputeFullV);
    R_[i] = svd.matrixU() * svd.matrixV().transpose();
  }
  for (size_t i = 0; i + 1 < s_.size(); ++i) {
    const Eigen::AngleAxisd rel(R_[i].transpose() * R_[i + 1]);
    if (rel.angle() > kPi - 1e-6)
      bad(who + ".keys[" + std::to_string(i + 1) + "]",
          who,  // (the pair, not R alone: keys may be given as rpy)
          "keys " + std::to_string(i) + " and " + std::to_string(i + 1) + " are " + num(rel.angle()) +
              " rad apart (expected < pi - 1e-6: the shortest rotation between them is "
              "ambiguous; insert an intermediate key)");
    axis_.push_back(R_[i] * (rel.angle() * rel.axis()));
  }
}

std::vector<double> InterpolatedOrientation::key_angles() const {
  std::vector<double> out;
  for (const Vector3& a : axis_) out.push_back(a.norm());
  return out;
}

OrientationPoint InterpolatedOrientation::eval(double s, int) const {
  OrientationPoint out;
  if (s_.size() == 1 || s <= s_.front()) {
    out.R = R_.front();
    return out;
  }
  if (s >= s_.back()) {
    out.R = R_.back();
    return out;
  }
  const size_t i = static_cast<size_t>(std::upper_bound(s_.begin(), s_.end(), s) - s_.begin()) - 1;
  const double ds = s_[i + 1] - s_[i];
  const double x = (s - s_[i]) / ds;
  // Quintic smoothstep: lambda(0) = 0, lambda(1) = 1, lambda' and lambda'' zero at both ends.
  const double lam = x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
  const double dlam = 30.0 * x * x * (1.0 - x) * (1.0 - x);
  const double ddlam = 60.0 * x * (1.0 - x) * (1.0 - 2.0 * x);
  const double dddlam = 60.0 * (1.0 - 6.0 * x + 6.0 * x * x);
  const Vector3& a = axis_[i];
  const double angle = a.norm();
  // R_i Exp(lambda phi_i) = Exp(lambda a_i) R_i: a rotation about the fixed base-frame axis a_i.
  out.R = angle > 0.0 ? Matrix3(Eigen::AngleAxisd(lam * angle, a / angle).toRotationMatrix() * R_[i]) : R_[i];
  out.w1 = a * (dlam / ds);
  out.w2 = a * (ddlam / (ds * ds));
  out.w3 = a * (dddlam / (ds * ds * ds));
  return out;
}

std::vector<SegmentJoint> tangent_continuity(const std::vector<std::shared_ptr<const Segment>>& segments) {
  std::vector<SegmentJoint> out;
  double s = 0.0;
  for (size_t k = 0; k < segments.size(); ++k) {
    if (!segments[k])
      bad("tangent_continuity.segments[" + std::to_string(k) + "]", "tangent_continuity",
          "segments[" + std::to_string(k) + "] is empty");
    s += segments[k]->length();
    if (k + 1 == segments.size()) break;
    if (!segments[k + 1])
      bad("tangent_continuity.segments[" + std::to_string(k + 1) + "]", "tangent_continuity",
          "segments[" + std::to_string(k + 1) + "] is empty");
    const PathPoint a = segments[k]->eval(segments[k]->length());
    const PathPoint b = segments[k + 1]->eval(0.0);
    SegmentJoint j;
    j.index = static_cast<int>(k);
    j.s = s;
    j.gap = (a.p - b.p).norm();
    j.angle = std::atan2(a.dp.cross(b.dp).norm(), a.dp.dot(b.dp));
    j.curvature_jump = (a.ddp - b.ddp).norm();
    out.push_back(j);
  }
  return out;
}

namespace {

// The keys of an interpolated orientation lie on the path: s in [0, length].
void check_keys_on_path(const Orientation& orientation, double length) {
  const auto* keyed = dynamic_cast<const InterpolatedOrientation*>(&orientation);
  if (!keyed) return;
  const std::vector<double>& s = keyed->key_s();
  for (size_t i = 0; i < s.size(); ++i)
    if (s[i] > length + 1e-9)
      bad_value("InterpolatedOrientation.keys[" + std::to_string(i) + "].s",
                "InterpolatedOrientation: key " + std::to_string(i), "s",
                "expected an arc length in [0, " + num(length) + "] m (the path's length), got " + num(s[i]));
}

}  // namespace

Path::Path(std::vector<std::shared_ptr<const Segment>> segments,
           std::shared_ptr<const Orientation> orientation)
    : segments_(std::move(segments)), orientation_(std::move(orientation)) {
  if (segments_.empty()) bad("Path.segments", "Path", "segments expected at least one segment, got none");
  if (!orientation_) bad("Path.orientation", "Path", "orientation expected, got none");
  boundaries_.assign(1, 0.0);
  for (size_t k = 0; k < segments_.size(); ++k) {
    if (!segments_[k])
      bad("Path.segments[" + std::to_string(k) + "]", "Path", "segments[" + std::to_string(k) + "] is empty");
    boundaries_.push_back(boundaries_.back() + segments_[k]->length());
  }
  for (const SegmentJoint& j : tangent_continuity(segments_)) {
    if (accepted(j)) continue;
    const size_t k = static_cast<size_t>(j.index);
    // (printed labels are 1-based, as in every other message and in `tetraj check`; the field keeps
    // the 0-based index of the argument list)
    const std::string names = "segment " + std::to_string(k + 1) + " (" + segments_[k]->kind() +
                              ") and segment " + std::to_string(k + 2) + " (" + segments_[k + 1]->kind() +
                              ")";
    if (j.gap > kPathMaxGap) {
      const Vector3 a = segments_[k]->eval(segments_[k]->length()).p, b = segments_[k + 1]->eval(0.0).p;
      bad("Path.segments[" + std::to_string(k + 1) + "]", "Path",
          "segment " + std::to_string(k + 1) + " ends at " + fmt(a) + " but segment " +
              std::to_string(k + 2) + " starts at " + fmt(b) + " (gap " + num(j.gap) +
              " m, expected <= 1e-9 m; joint " + names + ", tangent angle " + num(j.angle) + " rad)");
    }
    if (j.angle > kPathMaxTurn)
      bad("Path.segments[" + std::to_string(k + 1) + "]", "Path",
          "the tangent turns by " + num(j.angle) + " rad (" + num(j.angle * 180.0 / kPi) + " deg) between " +
              names + " at s = " + num(j.s) + " m (gap " + num(j.gap) +
              " m; expected a tangent-continuous path, angle <= 1e-6 rad: a corner needs infinite "
              "joint acceleration; round it, e.g. with waypoints and a blend radius > 0)");
  }
  check_keys_on_path(*orientation_, length());
}

namespace {

// The rounded polyline of blend_waypoints(), in stages: check the input, the edges, round each
// corner, check that the arcs fit, assemble the segments. `who` and `pts` name the function and its
// points in the messages; a non-empty `one_radius` names the single radius of every corner
// (rounded_polygon's corner_radius, from_waypoints' radius): radii then holds that one value.
class Blend {
 public:
  Blend(const std::vector<Vector3>& corners, std::vector<double> radii, bool closed, const std::string& who,
        const std::string& pts, const std::string& one_radius, const CornerBlend& blend)
      : blend_(blend),
        corners_(corners),
        radii_(std::move(radii)),
        closed_(closed),
        who_(who),
        pts_(pts),
        one_radius_(one_radius),
        k_(static_cast<int>(corners.size())),
        edges_(closed ? k_ : k_ - 1) {}

  // The segments, the arc length of each waypoint in *waypoint_s and the corners in *info (when given).
  std::vector<std::shared_ptr<const Segment>> run(std::vector<double>* waypoint_s,
                                                  std::vector<CornerBlendInfo>* info) {
    blend_.validate();
    check_input();
    measure_edges();
    c_.assign(static_cast<size_t>(k_), Corner{});
    for (int i = 0; i < k_; ++i) {
      if (!closed_ && (i == 0 || i == k_ - 1)) continue;
      round_corner(i);
    }
    for (int e = 0; e < edges_; ++e) check_fit(e);
    if (info) {
      info->clear();
      for (int e = 0; e < edges_; ++e) {
        const Corner& ci = c_[static_cast<size_t>((e + 1) % k_)];
        if (ci.rounded) info->push_back(ci.info);
      }
    }
    return assemble(waypoint_s);
  }

 private:
  struct Corner {
    bool rounded = false;
    double radius = 0.0;
    double turn = 0.0;
    double tangent = 0.0;                               // distance from the corner to the tangent points
    Vector3 a, b;                                       // tangent points on the incoming and outgoing edges
    std::vector<std::shared_ptr<const Segment>> parts;  // the arc, or the two clothoids
    CornerBlendInfo info;
  };

  const Vector3& P(int i) const { return corners_[static_cast<size_t>(i)]; }
  std::string pt(int i) const { return pts_ + "[" + std::to_string(i) + "]"; }
  // Index into radii of corner i.
  int rix(int i) const { return closed_ ? i : i - 1; }
  std::string rname(int i) const {
    return one_radius_.empty() ? "radii[" + std::to_string(rix(i)) + "]" : one_radius_;
  }
  [[noreturn]] void fail(const std::string& field, const std::string& detail) const {
    bad(who_ + "." + field, who_, detail);
  }

  // A failure about the value called `name`: the message reads "<who>: <name> <detail>".
  [[noreturn]] void fail_value(const std::string& field, const std::string& name,
                               const std::string& detail) const {
    bad_value(who_ + "." + field, who_, name, detail);
  }

  void check_input() {
    const int min_corners = closed_ ? 3 : 2;
    if (k_ < min_corners)
      fail_value(pts_, pts_,
                 "expected at least " + std::to_string(min_corners) + (closed_ ? " (closed)" : " (open)") +
                     ", got " + std::to_string(k_));
    const int num_corners = closed_ ? k_ : k_ - 2;
    check_radius_or_tolerance(num_corners);
    if (!one_radius_.empty()) radii_.assign(static_cast<size_t>(num_corners), radii_.at(0));
    if (static_cast<int>(radii_.size()) != num_corners)
      fail_value("radii", "radii",
                 "expected one blend radius per corner, " + std::to_string(num_corners) +
                     (closed_ ? " (closed: one per point)"
                              : " (open: one per inner point, " + pts_ + "[1].." + pts_ + "[" +
                                    std::to_string(k_ - 2) + "])") +
                     ", got " +
                     (radii_.empty() ? std::string("none (or no radii and a corner_tolerance > 0 m)")
                                     : std::to_string(radii_.size())));
    for (int i = 0; i < k_; ++i)
      if (!P(i).allFinite()) fail(pt(i), pt(i) + " is not finite: " + fmt(P(i)));
    for (size_t c = 0; c < radii_.size(); ++c) {
      const int i = closed_ ? static_cast<int>(c) : static_cast<int>(c) + 1;
      if (!(radii_[c] >= 0.0) || !std::isfinite(radii_[c]))
        fail_value(rname(i), rname(i),
                   "expected a finite radius >= 0 m" +
                       std::string(one_radius_.empty() ? " (corner at " + pt(i) + ")" : "") + ", got " +
                       num(radii_[c]));
    }
  }

  // A blend is sized either by a radius or by the tolerance (its deviation from the corner), not both:
  // with a tolerance > 0 the single radius must be 0 (none given) and the list of radii empty; the
  // corners then get radius 0 (unused).
  void check_radius_or_tolerance(int num_corners) {
    if (!(blend_.tolerance > 0.0)) return;
    const bool one = !one_radius_.empty();
    const bool given = one ? radii_.at(0) != 0.0 : !radii_.empty();
    if (given)
      fail_value(one ? one_radius_ : "radii", one ? one_radius_ : "radii",
                 "expected no radius with corner_tolerance = " + num(blend_.tolerance) +
                     " m (a corner blend is sized either by a radius or by its deviation from the corner; "
                     "remove one of them), got " +
                     (one ? num(radii_.at(0)) + " m" : std::to_string(radii_.size()) + " radii"));
    radii_.assign(static_cast<size_t>(num_corners), 0.0);
  }

  void measure_edges() {
    dir_.resize(static_cast<size_t>(edges_));
    len_.resize(static_cast<size_t>(edges_));
    for (int e = 0; e < edges_; ++e) {
      const Vector3 d = P((e + 1) % k_) - P(e);
      const size_t ue = static_cast<size_t>(e);
      len_[ue] = d.norm();
      if (!(len_[ue] > 1e-9))
        fail(pt((e + 1) % k_), pt(e) + " and " + pt((e + 1) % k_) + " coincide at " + fmt(P(e)) +
                                   " (distance " + num(len_[ue]) +
                                   " m, expected > 1e-9 m: remove the repeated point)");
      dir_[ue] = d / len_[ue];
    }
  }

  // Corner i joins edge i-1 (in) and edge i (out); rounded corners are 1..k-2 (open) or 0..k-1 (closed).
  void round_corner(int i) {
    const Vector3& din = dir_[static_cast<size_t>((i - 1 + edges_) % edges_)];
    const Vector3& dout = dir_[static_cast<size_t>(i % edges_)];
    const double turn = std::atan2(din.cross(dout).norm(), din.dot(dout));
    const double radius = radii_[static_cast<size_t>(rix(i))];
    Corner& ci = c_[static_cast<size_t>(i)];
    ci.turn = turn;
    ci.radius = radius;
    if (turn < 1e-9) {
      // Three collinear corners of a polygon: the middle one is no corner, most likely a typing
      // mistake. (A waypoint polyline may pass straight through a point, with radius 0.)
      if (who_ == "rounded_polygon")
        fail(pt(i), pt(i) + " " + fmt(P(i)) + " is collinear with its neighbours " + pt((i - 1 + k_) % k_) +
                        " and " + pt((i + 1) % k_) +
                        " (expected a turn of more than 1e-9 rad; remove the point)");
      return;  // collinear: no corner to round
    }
    if (turn > kPi - 1e-6)
      fail(pt(i), "the path reverses at " + pt(i) + " " + fmt(P(i)) + " (turn " + num(turn) +
                      " rad, expected < pi - 1e-6: no arc can round it)");
    if (!(radius > 0.0) && !(blend_.tolerance > 0.0))
      fail_value(rname(i), rname(i),
                 "expected > 0 m at " + pt(i) + " " + fmt(P(i)) + ", where the path turns by " + num(turn) +
                     " rad (a sharp corner needs infinite joint acceleration; 0 is allowed only where "
                     "the points are collinear; or no radius and a corner_tolerance > 0 m), got 0");
    ci.rounded = true;
    if (blend_.kind == "g2") {
      const double tangent = blend_.tolerance > 0.0 ? 0.0 : radius * std::tan(0.5 * turn);
      ClothoidCorner cc = clothoid_corner(P(i), din, dout, tangent, blend_.tolerance);
      ci.parts = {cc.first, cc.second};
      ci.info = cc.info;
    } else {
      round_with_arc(ci, P(i), din, dout);
    }
    ci.info.waypoint = i;
    ci.tangent = ci.info.tangent_length;
    ci.a = P(i) - ci.tangent * din;
    ci.b = P(i) + ci.tangent * dout;
  }

  // The tangent arc of corner ci (its radius, or the one whose deviation is the tolerance).
  void round_with_arc(Corner& ci, const Vector3& corner, const Vector3& din, const Vector3& dout) const {
    const double c = std::cos(0.5 * ci.turn);
    const double r = blend_.tolerance > 0.0 ? blend_.tolerance * c / (1.0 - c) : ci.radius;
    ci.radius = r;
    ci.info.kind = "arc";
    ci.info.turn = ci.turn;
    ci.info.tangent_length = r * std::tan(0.5 * ci.turn);
    ci.info.deviation = r * (1.0 / c - 1.0);
    ci.info.max_curvature = 1.0 / r;
    ci.info.length = r * ci.turn;
    const Vector3 a = corner - ci.info.tangent_length * din;
    const Vector3 inward = (dout - dout.dot(din) * din).normalized();
    ci.parts = {std::make_shared<ArcSegment>(a + r * inward, a, din.cross(dout), ci.turn)};
  }

  // The arcs at both ends of edge e must fit on it.
  void check_fit(int e) const {
    const int e1 = (e + 1) % k_;
    const Corner& c0 = c_[static_cast<size_t>(e)];
    const Corner& c1 = c_[static_cast<size_t>(e1)];
    const double used = c0.tangent + c1.tangent;
    const double L = len_[static_cast<size_t>(e)];
    if (!(used > L + 1e-12)) return;
    const double f = L / used;  // scaling both radii by f makes them fit exactly
    if (blend_.tolerance > 0.0)
      bad_value("CornerBlend.tolerance", who_, "corner_tolerance",
                num(blend_.tolerance) + " m does not fit on the edge " + pt(e) + " -> " + pt(e1) +
                    " (length " + num(L) + " m, the two blends need " + num(used) +
                    " m; the largest tolerance that fits is " + num(f * blend_.tolerance) + " m)");
    if (!one_radius_.empty()) {
      const double r = c0.rounded ? c0.radius : c1.radius;
      // (the radius as given, exactly; the computed numbers with the digits that tell them apart)
      const std::string given = format_number(r), length = num(L);
      fail_value(one_radius_, one_radius_,
                 given + " m does not fit on the edge " + pt(e) + " -> " + pt(e1) + " (length " + length +
                     " m, the two arcs need " + num_apart(used, length) +
                     " m; the largest radius that fits is " + num_apart(f * r, given) + " m)");
    }
    auto part = [&](const Corner& ci, int i) {
      return ci.rounded
                 ? rname(i) + " = " + num(ci.radius) + " m at " + pt(i) +
                       " needs r tan(theta/2) = " + num(ci.tangent) + " m (turn " + num(ci.turn) + " rad)"
                 : pt(i) + " needs 0 m";
    };
    // (Named after the larger of the two: the likelier mistake.)
    fail(rname(c0.tangent >= c1.tangent ? e : e1),
         "the blend radii do not fit on the edge " + pt(e) + " -> " + pt(e1) + " (length " + num(L) +
             " m): " + part(c0, e) + ", " + part(c1, e1) + ", together " + num_apart(used, num(L)) +
             " m (expected <= the edge length; scaling these radii by " + num(f) +
             " or less makes them fit)");
  }

  std::vector<std::shared_ptr<const Segment>> assemble(std::vector<double>* waypoint_s) const {
    std::vector<std::shared_ptr<const Segment>> segs;
    double s = 0.0;
    std::vector<double> ws(static_cast<size_t>(k_), 0.0);
    for (int e = 0; e < edges_; ++e) {
      const int i = (e + 1) % k_;
      const Corner& ce = c_[static_cast<size_t>(e)];
      const Corner& next = c_[static_cast<size_t>(i)];
      const Vector3 from = ce.rounded ? ce.b : P(e);
      const Vector3 to = next.rounded ? next.a : P(i);
      if ((to - from).norm() > 1e-12) {
        segs.push_back(std::make_shared<LineSegment>(from, to));
        s += segs.back()->length();
      }
      if (next.rounded) {
        ws[static_cast<size_t>(i)] = s + 0.5 * next.info.length;  // the blends are symmetric
        for (const auto& part : next.parts) {
          segs.push_back(part);
          s += part->length();
        }
      } else if (i != 0) {
        ws[static_cast<size_t>(i)] = s;  // a straight corner, or the end of an open path
      }
    }
    if (waypoint_s) *waypoint_s = std::move(ws);
    return segs;
  }

  const CornerBlend blend_;
  const std::vector<Vector3>& corners_;
  std::vector<double> radii_;
  const bool closed_;
  const std::string who_, pts_;
  const std::string one_radius_;
  const int k_, edges_;
  std::vector<Vector3> dir_;
  std::vector<double> len_;
  std::vector<Corner> c_;
};

std::vector<std::shared_ptr<const Segment>> blend(const std::vector<Vector3>& corners,
                                                  std::vector<double> radii, bool closed,
                                                  const std::string& who, const std::string& pts,
                                                  const std::string& one_radius, const CornerBlend& how,
                                                  std::vector<double>* waypoint_s,
                                                  std::vector<CornerBlendInfo>* info) {
  return Blend(corners, std::move(radii), closed, who, pts, one_radius, how).run(waypoint_s, info);
}

}  // namespace

void CornerBlend::validate() const {
  if (kind != "arc" && kind != "g2")
    throw InputError("CornerBlend.kind", "expected \"arc\" or \"g2\", got \"" + kind + "\"");
  if (!(tolerance >= 0.0) || !std::isfinite(tolerance))
    throw InputError("CornerBlend.tolerance",
                     "expected a finite deviation >= 0 m (0: sized by the radii), got " + num(tolerance));
}

std::vector<std::shared_ptr<const Segment>> blend_waypoints(const std::vector<Vector3>& points,
                                                            const std::vector<double>& radii, bool closed,
                                                            const CornerBlend& how) {
  return blend(points, radii, closed, "blend_waypoints", "points", "", how, nullptr, nullptr);
}

std::vector<std::shared_ptr<const Segment>> blend_waypoints(const std::vector<Vector3>& points, double radius,
                                                            bool closed, const CornerBlend& how) {
  return blend(points, {radius}, closed, "blend_waypoints", "points", "radius", how, nullptr, nullptr);
}

Path Path::blended(const std::vector<Vector3>& points, std::vector<double> radii, bool closed,
                   const char* who, const char* pts, const char* one_radius, const CornerBlend& how,
                   std::shared_ptr<const Orientation> orientation) {
  std::vector<double> ws;
  std::vector<CornerBlendInfo> info;
  Path path(blend(points, std::move(radii), closed, who, pts, one_radius, how, &ws, &info),
            std::move(orientation));
  path.waypoint_s_ = std::move(ws);
  path.corner_blends_ = std::move(info);
  return path;
}

Path Path::from_waypoints(const std::vector<Vector3>& points, const std::vector<double>& radii, bool closed,
                          std::shared_ptr<const Orientation> orientation, const CornerBlend& how) {
  return blended(points, radii, closed, "from_waypoints", "points", "", how, std::move(orientation));
}

Path Path::from_waypoints(const std::vector<Vector3>& points, double radius, bool closed,
                          std::shared_ptr<const Orientation> orientation, const CornerBlend& how) {
  return blended(points, {radius}, closed, "from_waypoints", "points", "radius", how, std::move(orientation));
}

Path Path::rounded_polygon(const std::vector<Vector3>& corners, double radius, bool closed,
                           std::shared_ptr<const Orientation> orientation, const CornerBlend& how) {
  // Every corner of a polygon turns (collinear corners are refused), so its one radius must be > 0,
  // unless the blends are sized by the tolerance (radius 0: none given; both given: refused by Blend).
  how.validate();
  if (!(radius >= 0.0) || !std::isfinite(radius))
    bad_value("rounded_polygon.corner_radius", "rounded_polygon", "corner_radius",
              "expected a finite radius > 0 m, got " + num(radius));
  if (radius == 0.0 && !(how.tolerance > 0.0))
    bad_value("rounded_polygon.corner_radius", "rounded_polygon", "corner_radius",
              "expected a radius > 0 m or a corner_tolerance > 0 m, got neither (radius 0, tolerance 0)");
  return blended(corners, {radius}, closed, "rounded_polygon", "corners", "corner_radius", how,
                 std::move(orientation));
}

Path Path::with_orientation(std::shared_ptr<const Orientation> orientation) const {
  if (!orientation)
    bad("Path.with_orientation.orientation", "Path.with_orientation", "orientation expected, got none");
  check_keys_on_path(*orientation, length());
  Path out = *this;
  out.orientation_ = std::move(orientation);
  return out;
}

int Path::segment_index(double s) const {
  const auto it = std::upper_bound(boundaries_.begin(), boundaries_.end() - 1, s);
  const int k = static_cast<int>(it - boundaries_.begin()) - 1;
  return std::clamp(k, 0, num_segments() - 1);
}

PathSample Path::eval_on(int segment, double s) const {
  if (segment < 0 || segment >= num_segments())
    bad("Path.eval_on.segment", "Path.eval_on",
        "segment expected in [0, " + std::to_string(num_segments() - 1) + "], got " +
            std::to_string(segment));
  if (std::isnan(s)) bad("Path.eval_on.s", "Path.eval_on", "s = nan: expected an arc length [m]");
  const size_t k = static_cast<size_t>(segment);
  const double u = std::clamp(s - boundaries_[k], 0.0, segments_[k]->length());
  PathSample out;
  out.s = boundaries_[k] + u;
  out.segment = segment;
  out.point = segments_[k]->eval(u);
  out.orientation = orientation_->eval(out.s, segment);
  return out;
}

}  // namespace tetraj
