#include "tetraj/path.hpp"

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

ConstantOrientation::ConstantOrientation(const Matrix3& R) {
  if (!R.allFinite() || (R.transpose() * R - Matrix3::Identity()).norm() > 1e-9 || R.determinant() < 0)
    throw std::invalid_argument("ConstantOrientation: R expected a rotation matrix (orthonormal to 1e-9, det +1)");
  // Re-orthonormalise so that FK/IK residuals can reach 1e-12.
  Eigen::JacobiSVD<Matrix3> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  point_.R = svd.matrixU() * svd.matrixV().transpose();
}

Path::Path(std::vector<std::shared_ptr<const Segment>> segments, std::shared_ptr<const Orientation> orientation)
    : segments_(std::move(segments)), orientation_(std::move(orientation)) {
  if (segments_.empty()) throw std::invalid_argument("Path: segments expected at least one segment, got none");
  if (!orientation_) throw std::invalid_argument("Path: orientation expected, got none");
  boundaries_.assign(1, 0.0);
  for (size_t k = 0; k < segments_.size(); ++k) {
    if (!segments_[k]) throw std::invalid_argument("Path: segments[" + std::to_string(k) + "] is empty");
    boundaries_.push_back(boundaries_.back() + segments_[k]->length());
    if (k == 0) continue;
    const PathPoint a = segments_[k - 1]->eval(segments_[k - 1]->length());
    const PathPoint b = segments_[k]->eval(0.0);
    const double gap = (a.p - b.p).norm();
    if (gap > 1e-9)
      throw std::invalid_argument("Path: segments[" + std::to_string(k - 1) + "] ends at " + fmt(a.p) + " but segments[" +
                                  std::to_string(k) + "] starts at " + fmt(b.p) + " (gap " + num(gap) +
                                  " m, expected <= 1e-9 m)");
    const double turn = std::atan2(a.dp.cross(b.dp).norm(), a.dp.dot(b.dp));
    if (turn > 1e-6)
      throw std::invalid_argument("Path: the tangent turns by " + num(turn) + " rad between segments[" +
                                  std::to_string(k - 1) + "] and segments[" + std::to_string(k) + "] at s = " +
                                  num(boundaries_[k]) +
                                  " m (expected a tangent-continuous path: a corner needs infinite joint "
                                  "acceleration; round it, e.g. with rounded_polygon and a corner radius > 0)");
  }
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
  for (int i = 0; i < k; ++i)
    if (!corners[static_cast<size_t>(i)].allFinite())
      throw std::invalid_argument("rounded_polygon: corners[" + std::to_string(i) + "] is not finite");

  const int edges = closed ? k : k - 1;
  std::vector<Vector3> dir(static_cast<size_t>(edges));
  std::vector<double> len(static_cast<size_t>(edges));
  for (int e = 0; e < edges; ++e) {
    const Vector3 d = corners[static_cast<size_t>((e + 1) % k)] - corners[static_cast<size_t>(e)];
    len[static_cast<size_t>(e)] = d.norm();
    if (!(len[static_cast<size_t>(e)] > 1e-9))
      throw std::invalid_argument("rounded_polygon: corners[" + std::to_string(e) + "] and corners[" +
                                  std::to_string((e + 1) % k) + "] coincide at " + fmt(corners[static_cast<size_t>(e)]));
    dir[static_cast<size_t>(e)] = d / len[static_cast<size_t>(e)];
  }

  // Corner i joins edge i-1 (in) and edge i (out); rounded corners are 1..k-2 (open) or 0..k-1 (closed).
  struct Corner {
    bool rounded = false;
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
    Corner& ci = c[static_cast<size_t>(i)];
    if (turn < 1e-9) {
      // Three collinear corners: the middle one is no corner, most likely a typing mistake.
      throw std::invalid_argument("rounded_polygon: corners[" + std::to_string(i) + "] " +
                                  fmt(corners[static_cast<size_t>(i)]) + " is collinear with its neighbours corners[" +
                                  std::to_string((i - 1 + k) % k) + "] and corners[" + std::to_string((i + 1) % k) +
                                  "] (expected a turn of more than 1e-9 rad; remove the point)");
    }
    if (turn > kPi - 1e-6)
      throw std::invalid_argument("rounded_polygon: the polygon reverses at corners[" + std::to_string(i) + "] " +
                                  fmt(corners[static_cast<size_t>(i)]) + " (expected a turn < pi)");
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
    const double used = c[static_cast<size_t>(e)].tangent + c[static_cast<size_t>((e + 1) % k)].tangent;
    if (used > len[static_cast<size_t>(e)] + 1e-12)
      throw std::invalid_argument("rounded_polygon: corner_radius " + num(radius) + " m does not fit on the edge corners[" +
                                  std::to_string(e) + "] -> corners[" + std::to_string((e + 1) % k) + "] (length " +
                                  num(len[static_cast<size_t>(e)]) + " m, the two arcs need " + num(used) + " m)");
  }

  std::vector<std::shared_ptr<const Segment>> segs;
  auto add_line = [&](const Vector3& from, const Vector3& to) {
    if ((to - from).norm() > 1e-12) segs.push_back(std::make_shared<LineSegment>(from, to));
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
    const Corner& next = c[static_cast<size_t>((e + 1) % k)];
    if (next.rounded) segs.push_back(next.arc);
  }
  return Path(std::move(segs), std::move(orientation));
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
