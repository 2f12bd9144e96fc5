#include "tetraj/path.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace tetraj {
namespace {

std::string fmt(const Vector3& v) {
  std::ostringstream o;
  o.precision(10);
  o << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return o.str();
}

std::string num(double v) {
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

constexpr double kPi = 3.14159265358979323846;

}  // namespace

LineSegment::LineSegment(const Vector3& start, const Vector3& end) : start_(start), end_(end) {
  if (!start.allFinite() || !end.allFinite())
    throw std::invalid_argument("LineSegment: expected finite points, got start " + fmt(start) + ", end " + fmt(end));
  length_ = (end - start).norm();
  if (!(length_ > 1e-12))
    throw std::invalid_argument("LineSegment: start and end coincide at " + fmt(start) + " (expected a length > 1e-12 m)");
  dir_ = (end - start) / length_;
}

PathPoint LineSegment::eval(double u) const {
  u = std::clamp(u, 0.0, length_);
  return PathPoint{start_ + u * dir_, dir_, Vector3::Zero()};
}

ArcSegment::ArcSegment(const Vector3& centre, const Vector3& start, const Vector3& normal, double angle)
    : centre_(centre), angle_(angle) {
  if (!centre.allFinite() || !start.allFinite() || !normal.allFinite())
    throw std::invalid_argument("ArcSegment: expected finite centre, start and normal");
  radius_ = (start - centre).norm();
  if (!(radius_ > 1e-12))
    throw std::invalid_argument("ArcSegment: radius |start - centre| expected > 1e-12 m, got " + num(radius_));
  if (!(normal.norm() > 1e-12)) throw std::invalid_argument("ArcSegment: normal expected non-zero, got " + fmt(normal));
  if (!(angle > 0.0 && angle <= 2.0 * kPi + 1e-12))
    throw std::invalid_argument("ArcSegment: angle expected in (0, 2 pi] rad, got " + num(angle));
  u_ = (start - centre) / radius_;
  w_ = normal.normalized();
  if (std::abs(u_.dot(w_)) > 1e-9)
    throw std::invalid_argument("ArcSegment: normal " + fmt(normal) + " is not perpendicular to start - centre " +
                                fmt(start - centre));
  w_ = (w_ - w_.dot(u_) * u_).normalized();
  v_ = w_.cross(u_);
}

PathPoint ArcSegment::eval(double u) const {
  u = std::clamp(u, 0.0, length());
  const double th = u / radius_;
  const double c = std::cos(th), s = std::sin(th);
  const Vector3 radial = c * u_ + s * v_;
  return PathPoint{centre_ + radius_ * radial, -s * u_ + c * v_, -radial / radius_};
}

ArcSegment ArcSegment::through(const Vector3& p0, const Vector3& p1, const Vector3& p2) {
  if (!p0.allFinite() || !p1.allFinite() || !p2.allFinite())
    throw std::invalid_argument("ArcSegment.through: expected finite points, got " + fmt(p0) + ", " +
                                fmt(p1) + ", " + fmt(p2));
  const double d01 = (p1 - p0).norm(), d12 = (p2 - p1).norm(), d02 = (p2 - p0).norm();
  if (!(d01 > 1e-9) || !(d12 > 1e-9) || !(d02 > 1e-9))
    throw std::invalid_argument(
        "ArcSegment.through: start " + fmt(p0) + ", via " + fmt(p1) + " and end " + fmt(p2) +
        " expected 3 distinct points (> 1e-9 m apart), got |via - start| = " + num(d01) +
        " m, |end - via| = " + num(d12) + " m, |end - start| = " + num(d02) + " m");
  const Vector3 n = (p1 - p0).cross(p2 - p1);
  const double sin_at_via = n.norm() / (d01 * d12);
  if (!(sin_at_via > 1e-9))
    throw std::invalid_argument("ArcSegment.through: start " + fmt(p0) + ", via " + fmt(p1) + " and end " +
                                fmt(p2) + " are collinear (sin of the turn at via = " + num(sin_at_via) +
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
  if (!R.allFinite() || (R.transpose() * R - Matrix3::Identity()).norm() > 1e-9 || R.determinant() < 0)
    throw std::invalid_argument("ConstantOrientation: R expected a rotation matrix (orthonormal to 1e-9, det +1)");
  // Re-orthonormalise so that FK/IK residuals can reach 1e-12.
  Eigen::JacobiSVD<Matrix3> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  point_.R = svd.matrixU() * svd.matrixV().transpose();
}

InterpolatedOrientation::InterpolatedOrientation(std::vector<double> s, std::vector<Matrix3> R)
    : s_(std::move(s)), R_(std::move(R)) {
  if (s_.empty()) throw std::invalid_argument("InterpolatedOrientation: keys expected at least 1, got none");
  if (s_.size() != R_.size())
    throw std::invalid_argument("InterpolatedOrientation: expected one rotation per key arc length, got " +
                                std::to_string(s_.size()) + " arc lengths and " + std::to_string(R_.size()) +
                                " rotations");
  for (size_t i = 0; i < s_.size(); ++i) {
    const std::string key = "InterpolatedOrientation: key " + std::to_string(i);
    if (!std::isfinite(s_[i])) throw std::invalid_argument(key + ": s expected finite, got " + num(s_[i]));
    if (i > 0 && !(s_[i] > s_[i - 1] + 1e-9))
      throw std::invalid_argument(key + ": s = " + num(s_[i]) + " m expected > s of key " +
                                  std::to_string(i - 1) + " = " + num(s_[i - 1]) +
                                  " m (key arc lengths must increase)");
    const Matrix3& Ri = R_[i];
    if (!Ri.allFinite() || (Ri.transpose() * Ri - Matrix3::Identity()).norm() > 1e-9 || Ri.determinant() < 0)
      throw std::invalid_argument(key + ": R expected a rotation matrix (orthonormal to 1e-9, det +1)");
    Eigen::JacobiSVD<Matrix3> svd(Ri, Eigen::ComputeFullU | Eigen::ComputeFullV);
    R_[i] = svd.matrixU() * svd.matrixV().transpose();
  }
  for (size_t i = 0; i + 1 < s_.size(); ++i) {
    const Eigen::AngleAxisd rel(R_[i].transpose() * R_[i + 1]);
    if (rel.angle() > kPi - 1e-6)
      throw std::invalid_argument("InterpolatedOrientation: keys " + std::to_string(i) + " and " +
                                  std::to_string(i + 1) + " are " + num(rel.angle()) +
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
  const Vector3& a = axis_[i];
  const double angle = a.norm();
  // R_i Exp(lambda phi_i) = Exp(lambda a_i) R_i: a rotation about the fixed base-frame axis a_i.
  out.R = angle > 0.0 ? Matrix3(Eigen::AngleAxisd(lam * angle, a / angle).toRotationMatrix() * R_[i]) : R_[i];
  out.w1 = a * (dlam / ds);
  out.w2 = a * (ddlam / (ds * ds));
  return out;
}

std::vector<SegmentJoint> tangent_continuity(const std::vector<std::shared_ptr<const Segment>>& segments) {
  std::vector<SegmentJoint> out;
  double s = 0.0;
  for (size_t k = 0; k < segments.size(); ++k) {
    if (!segments[k])
      throw std::invalid_argument("tangent_continuity: segments[" + std::to_string(k) + "] is empty");
    s += segments[k]->length();
    if (k + 1 == segments.size()) break;
    if (!segments[k + 1])
      throw std::invalid_argument("tangent_continuity: segments[" + std::to_string(k + 1) + "] is empty");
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

Path::Path(std::vector<std::shared_ptr<const Segment>> segments, std::shared_ptr<const Orientation> orientation)
    : segments_(std::move(segments)), orientation_(std::move(orientation)) {
  if (segments_.empty()) throw std::invalid_argument("Path: segments expected at least one segment, got none");
  if (!orientation_) throw std::invalid_argument("Path: orientation expected, got none");
  boundaries_.assign(1, 0.0);
  for (size_t k = 0; k < segments_.size(); ++k) {
    if (!segments_[k]) throw std::invalid_argument("Path: segments[" + std::to_string(k) + "] is empty");
    boundaries_.push_back(boundaries_.back() + segments_[k]->length());
  }
  for (const SegmentJoint& j : tangent_continuity(segments_)) {
    const size_t k = static_cast<size_t>(j.index);
    const std::string names = "segments[" + std::to_string(k) + "] (" + segments_[k]->kind() +
                              ") and segments[" + std::to_string(k + 1) + "] (" + segments_[k + 1]->kind() +
                              ")";
    if (j.gap > kPathMaxGap) {
      const Vector3 a = segments_[k]->eval(segments_[k]->length()).p, b = segments_[k + 1]->eval(0.0).p;
      throw std::invalid_argument("Path: segments[" + std::to_string(k) + "] ends at " + fmt(a) +
                                  " but segments[" + std::to_string(k + 1) + "] starts at " + fmt(b) +
                                  " (gap " + num(j.gap) + " m, expected <= 1e-9 m; joint " + names +
                                  ", tangent angle " + num(j.angle) + " rad)");
    }
    if (j.angle > kPathMaxTurn)
      throw std::invalid_argument(
          "Path: the tangent turns by " + num(j.angle) + " rad (" + num(j.angle * 180.0 / kPi) +
          " deg) between " + names + " at s = " + num(j.s) + " m (gap " + num(j.gap) +
          " m; expected a tangent-continuous path, angle <= 1e-6 rad: a corner needs infinite "
          "joint acceleration; round it, e.g. with waypoints and a blend radius > 0)");
  }
}

namespace {

// The rounded polyline of blend_waypoints(), and the arc length of each waypoint. `who`, `pts` and
// `rad` name the function and its arguments in the messages (rounded_polygon keeps its own names).
std::vector<std::shared_ptr<const Segment>> blend(const std::vector<Vector3>& corners,
                                                  const std::vector<double>& radii, bool closed,
                                                  const std::string& who, const std::string& pts,
                                                  bool one_radius, std::vector<double>* waypoint_s) {
  const int k = static_cast<int>(corners.size());
  const int min_corners = closed ? 3 : 2;
  if (k < min_corners)
    throw std::invalid_argument(who + ": " + pts + " expected at least " + std::to_string(min_corners) +
                                (closed ? " (closed)" : " (open)") + ", got " + std::to_string(k));
  const int num_corners = closed ? k : k - 2;
  if (static_cast<int>(radii.size()) != num_corners)
    throw std::invalid_argument(who + ": expected one blend radius per corner, " +
                                std::to_string(num_corners) +
                                (closed ? " (closed: one per point)" : " (open: one per inner point)") +
                                ", got " + std::to_string(radii.size()));
  auto pt = [&](int i) { return pts + "[" + std::to_string(i) + "]"; };
  // Radius of corner i (index into radii).
  auto rix = [&](int i) { return closed ? i : i - 1; };
  auto rname = [&](int i) {
    return one_radius ? std::string("corner_radius") : "radii[" + std::to_string(rix(i)) + "]";
  };
  for (int i = 0; i < k; ++i)
    if (!corners[static_cast<size_t>(i)].allFinite())
      throw std::invalid_argument(who + ": " + pt(i) +
                                  " is not finite: " + fmt(corners[static_cast<size_t>(i)]));
  for (size_t c = 0; c < radii.size(); ++c) {
    const int i = closed ? static_cast<int>(c) : static_cast<int>(c) + 1;
    if (!(radii[c] >= 0.0) || !std::isfinite(radii[c]))
      throw std::invalid_argument(who + ": " + rname(i) + " (corner at " + pt(i) +
                                  ") expected a finite radius >= 0 m, got " + num(radii[c]));
  }

  const int edges = closed ? k : k - 1;
  std::vector<Vector3> dir(static_cast<size_t>(edges));
  std::vector<double> len(static_cast<size_t>(edges));
  for (int e = 0; e < edges; ++e) {
    const Vector3 d = corners[static_cast<size_t>((e + 1) % k)] - corners[static_cast<size_t>(e)];
    len[static_cast<size_t>(e)] = d.norm();
    if (!(len[static_cast<size_t>(e)] > 1e-9))
      throw std::invalid_argument(who + ": " + pt(e) + " and " + pt((e + 1) % k) + " coincide at " +
                                  fmt(corners[static_cast<size_t>(e)]) + " (distance " +
                                  num(len[static_cast<size_t>(e)]) +
                                  " m, expected > 1e-9 m: remove the repeated point)");
    dir[static_cast<size_t>(e)] = d / len[static_cast<size_t>(e)];
  }

  // Corner i joins edge i-1 (in) and edge i (out); rounded corners are 1..k-2 (open) or 0..k-1 (closed).
  struct Corner {
    bool rounded = false;
    double radius = 0.0;
    double turn = 0.0;
    double tangent = 0.0;  // distance from the corner to the tangent points
    Vector3 a, b;          // tangent points on the incoming and outgoing edges
    std::shared_ptr<const Segment> arc;
  };
  std::vector<Corner> c(static_cast<size_t>(k));
  for (int i = 0; i < k; ++i) {
    if (!closed && (i == 0 || i == k - 1)) continue;
    const Vector3& din = dir[static_cast<size_t>((i - 1 + edges) % edges)];
    const Vector3& dout = dir[static_cast<size_t>(i % edges)];
    const double turn = std::atan2(din.cross(dout).norm(), din.dot(dout));
    const double radius = radii[static_cast<size_t>(rix(i))];
    Corner& ci = c[static_cast<size_t>(i)];
    ci.turn = turn;
    ci.radius = radius;
    if (turn < 1e-9) {
      // Three collinear corners of a polygon: the middle one is no corner, most likely a typing
      // mistake. (A waypoint polyline may pass straight through a point, with radius 0.)
      if (who == "rounded_polygon")
        throw std::invalid_argument("rounded_polygon: corners[" + std::to_string(i) + "] " +
                                    fmt(corners[static_cast<size_t>(i)]) + " is collinear with its neighbours corners[" +
                                    std::to_string((i - 1 + k) % k) + "] and corners[" + std::to_string((i + 1) % k) +
                                    "] (expected a turn of more than 1e-9 rad; remove the point)");
      continue;  // collinear: no corner to round
    }
    if (turn > kPi - 1e-6)
      throw std::invalid_argument(who + ": the path reverses at " + pt(i) + " " +
                                  fmt(corners[static_cast<size_t>(i)]) + " (turn " + num(turn) +
                                  " rad, expected < pi - 1e-6: no arc can round it)");
    if (!(radius > 0.0))
      throw std::invalid_argument(who + ": " + rname(i) + " = 0 m at " + pt(i) + " " +
                                  fmt(corners[static_cast<size_t>(i)]) + ", where the path turns by " +
                                  num(turn) +
                                  " rad (expected a radius > 0 m: a sharp corner needs infinite joint "
                                  "acceleration; 0 is allowed only where the points are collinear)");
    ci.rounded = true;
    ci.tangent = radius * std::tan(0.5 * turn);
    const Vector3& P = corners[static_cast<size_t>(i)];
    ci.a = P - ci.tangent * din;
    ci.b = P + ci.tangent * dout;
    const Vector3 inward = (dout - dout.dot(din) * din).normalized();
    const Vector3 centre = ci.a + radius * inward;
    ci.arc = std::make_shared<ArcSegment>(centre, ci.a, din.cross(dout), turn);
  }
  for (int e = 0; e < edges; ++e) {
    const Corner& c0 = c[static_cast<size_t>(e)];
    const Corner& c1 = c[static_cast<size_t>((e + 1) % k)];
    const double used = c0.tangent + c1.tangent;
    const double L = len[static_cast<size_t>(e)];
    if (used > L + 1e-12) {
      const double f = L / used;  // scaling both radii by f makes them fit exactly
      std::string what;
      if (one_radius) {
        what = "corner_radius " + num(c0.rounded ? c0.radius : c1.radius) + " m does not fit on the edge " +
               pt(e) + " -> " + pt((e + 1) % k) + " (length " + num(L) + " m, the two arcs need " +
               num(used) + " m; the largest radius that fits is " +
               num(f * (c0.rounded ? c0.radius : c1.radius)) + " m)";
      } else {
        auto part = [&](const Corner& ci, int i) {
          return ci.rounded
                     ? rname(i) + " = " + num(ci.radius) + " m at " + pt(i) +
                           " needs r tan(theta/2) = " + num(ci.tangent) + " m (turn " + num(ci.turn) + " rad)"
                     : pt(i) + " needs 0 m";
        };
        what = "the blend radii do not fit on the edge " + pt(e) + " -> " + pt((e + 1) % k) + " (length " +
               num(L) + " m): " + part(c0, e) + ", " + part(c1, (e + 1) % k) + ", together " + num(used) +
               " m (expected <= the edge length; scaling these radii by " + num(f) +
               " or less makes them fit)";
      }
      throw std::invalid_argument(who + ": " + what);
    }
  }

  std::vector<std::shared_ptr<const Segment>> segs;
  double s = 0.0;
  std::vector<double> ws(static_cast<size_t>(k), 0.0);
  auto add_line = [&](const Vector3& from, const Vector3& to) {
    if ((to - from).norm() > 1e-12) {
      segs.push_back(std::make_shared<LineSegment>(from, to));
      s += segs.back()->length();
    }
  };
  auto start_of_edge = [&](int e) {
    const Corner& ce = c[static_cast<size_t>(e)];
    return ce.rounded ? ce.b : corners[static_cast<size_t>(e)];
  };
  auto end_of_edge = [&](int e) {
    const Corner& ce = c[static_cast<size_t>((e + 1) % k)];
    return ce.rounded ? ce.a : corners[static_cast<size_t>((e + 1) % k)];
  };
  for (int e = 0; e < edges; ++e) {
    add_line(start_of_edge(e), end_of_edge(e));
    const int i = (e + 1) % k;
    const Corner& next = c[static_cast<size_t>(i)];
    if (next.rounded) {
      segs.push_back(next.arc);
      ws[static_cast<size_t>(i)] = s + 0.5 * next.arc->length();
      s += next.arc->length();
    } else if (i != 0) {
      ws[static_cast<size_t>(i)] = s;  // a straight corner, or the end of an open path
    }
  }
  if (waypoint_s) *waypoint_s = std::move(ws);
  return segs;
}

}  // namespace

std::vector<std::shared_ptr<const Segment>> blend_waypoints(const std::vector<Vector3>& points,
                                                            const std::vector<double>& radii, bool closed) {
  return blend(points, radii, closed, "blend_waypoints", "points", false, nullptr);
}

Path Path::from_waypoints(const std::vector<Vector3>& points, const std::vector<double>& radii, bool closed,
                          std::shared_ptr<const Orientation> orientation) {
  std::vector<double> ws;
  Path path(blend(points, radii, closed, "from_waypoints", "points", false, &ws), std::move(orientation));
  path.waypoint_s_ = std::move(ws);
  return path;
}

Path Path::rounded_polygon(const std::vector<Vector3>& corners, double radius, bool closed,
                           std::shared_ptr<const Orientation> orientation) {
  const int k = static_cast<int>(corners.size());
  const int min_corners = closed ? 3 : 2;
  if (k < min_corners)
    throw std::invalid_argument("rounded_polygon: corners expected at least " + std::to_string(min_corners) +
                                (closed ? " (closed)" : " (open)") + ", got " + std::to_string(k));
  if (!(radius > 0.0) || !std::isfinite(radius))
    throw std::invalid_argument("rounded_polygon: corner_radius expected > 0 m, got " + num(radius));
  std::vector<double> ws;
  const std::vector<double> radii(static_cast<size_t>(closed ? k : k - 2), radius);
  Path path(blend(corners, radii, closed, "rounded_polygon", "corners", true, &ws), std::move(orientation));
  path.waypoint_s_ = std::move(ws);
  return path;
}

Path Path::with_orientation(std::shared_ptr<const Orientation> orientation) const {
  if (!orientation) throw std::invalid_argument("Path.with_orientation: orientation expected, got none");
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
    throw std::invalid_argument("Path.eval_on: segment expected in [0, " + std::to_string(num_segments() - 1) + "], got " +
                                std::to_string(segment));
  if (std::isnan(s)) throw std::invalid_argument("Path.eval_on: s = nan: expected an arc length [m]");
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
