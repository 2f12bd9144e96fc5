#include "tetraj/segment.hpp"

#include <algorithm>
#include <cmath>

#include "path_text.hpp"

namespace tetraj {

using detail::fail;
using detail::kOptionDigits;
using detail::kPi;
using detail::num;

LineSegment::LineSegment(const Vector3& start, const Vector3& end) : start_(start), end_(end) {
  if (!start.allFinite() || !end.allFinite())
    fail(start.allFinite() ? "LineSegment.end" : "LineSegment.start",
         "expected finite points, got start " + format_vector(start) + ", end " + format_vector(end));
  length_ = (end - start).norm();
  if (!(length_ > 1e-12))
    fail("LineSegment.end",
         "start and end coincide at " + format_vector(start) + " (expected a length > 1e-12 m)");
  dir_ = (end - start) / length_;
}

PathPoint LineSegment::eval(double u) const {
  u = std::clamp(u, 0.0, length_);
  return PathPoint{start_ + u * dir_, dir_, Vector3::Zero()};
}

ArcSegment::ArcSegment(const Vector3& centre, const Vector3& start, const Vector3& normal, double angle)
    : centre_(centre), angle_(angle) {
  if (!centre.allFinite() || !start.allFinite() || !normal.allFinite())
    fail(!centre.allFinite()  ? "ArcSegment.centre"
         : !start.allFinite() ? "ArcSegment.start"
                              : "ArcSegment.normal",
         "expected finite centre, start and normal");
  radius_ = (start - centre).norm();
  if (!(radius_ > 1e-12))
    fail("ArcSegment.start",
         "radius |start - centre| expected > 1e-12 m, got " + num(radius_, kOptionDigits));
  if (!(normal.norm() > 1e-12)) fail("ArcSegment.normal", "expected non-zero, got " + format_vector(normal));
  if (!(angle > 0.0 && angle <= 2.0 * kPi + 1e-12))
    fail("ArcSegment.angle", "expected in (0, 2 pi] rad, got " + num(angle));
  u_ = (start - centre) / radius_;
  w_ = normal.normalized();
  if (std::abs(u_.dot(w_)) > 1e-9)
    fail("ArcSegment.normal", "normal " + format_vector(normal) + " is not perpendicular to start - centre " +
                                  detail::vec(start - centre));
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

namespace {

// ArcSegment::through's refusals: a non-finite point, two that coincide, three on a line.
void check_through(const Vector3& p0, const Vector3& p1, const Vector3& p2) {
  const std::string points = format_vector(p0) + ", " + format_vector(p1) + ", " + format_vector(p2);
  if (!p0.allFinite() || !p1.allFinite() || !p2.allFinite())
    fail(!p0.allFinite()   ? "ArcSegment.through.start"
         : !p1.allFinite() ? "ArcSegment.through.via"
                           : "ArcSegment.through.end",
         "expected finite points, got " + points);
  const double d01 = (p1 - p0).norm(), d12 = (p2 - p1).norm(), d02 = (p2 - p0).norm();
  const std::string named =
      "start " + format_vector(p0) + ", via " + format_vector(p1) + " and end " + format_vector(p2);
  if (!(d01 > 1e-9) || !(d12 > 1e-9) || !(d02 > 1e-9))
    fail(!(d01 > 1e-9) ? "ArcSegment.through.via" : "ArcSegment.through.end",
         named + " expected 3 distinct points (> 1e-9 m apart), got |via - start| = " +
             num(d01, kOptionDigits) + " m, |end - via| = " + num(d12, kOptionDigits) +
             " m, |end - start| = " + num(d02, kOptionDigits) + " m");
  const double sin_at_via = (p1 - p0).cross(p2 - p1).norm() / (d01 * d12);
  if (!(sin_at_via > 1e-9))
    fail("ArcSegment.through.via",
         named + " are collinear (sin of the turn at via = " + num(sin_at_via, kOptionDigits) +
             ", expected > 1e-9): no circle passes through them; use a line");
}

}  // namespace

ArcSegment ArcSegment::through(const Vector3& p0, const Vector3& p1, const Vector3& p2) {
  check_through(p0, p1, p2);
  const Vector3 n = (p1 - p0).cross(p2 - p1);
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

std::vector<SegmentJoint> tangent_continuity(const std::vector<std::shared_ptr<const Segment>>& segments) {
  std::vector<SegmentJoint> out;
  double s = 0.0;
  for (size_t k = 0; k < segments.size(); ++k) {
    if (!segments[k])
      fail("tangent_continuity.segments[" + std::to_string(k) + "]",
           "segments[" + std::to_string(k) + "] is empty");
    s += segments[k]->length();
    if (k + 1 == segments.size()) break;
    if (!segments[k + 1])
      fail("tangent_continuity.segments[" + std::to_string(k + 1) + "]",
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

}  // namespace tetraj
