#include "tetraj/clothoid.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <string>

#include "path_text.hpp"

namespace tetraj {
namespace {

using detail::fail;
using detail::kMessageDigits;
using detail::num;
using detail::require;

// 10-point Gauss-Legendre on [-1, 1]: nodes +-x[i], weights w[i].
constexpr double kGlX[5] = {0.1488743389816312108848260, 0.4333953941292471907992659,
                            0.6794095682990244062343274, 0.8650633666889845107320967,
                            0.9739065285171717200779640};
constexpr double kGlW[5] = {0.2955242247147528701738930, 0.2692667193099963550912269,
                            0.2190863625159820439955349, 0.1494513491505805931457763,
                            0.0666713443086881375935688};

// int_0^u (cos, sin)(k0 v + c v^2 / 2) dv, composite Gauss-Legendre: one panel per 0.5 rad of heading
// change (the integrand's Taylor remainder over a panel is then < 0.5^20 / 20!).
std::pair<double, double> heading_integrals(double k0, double c, double u) {
  if (!(u > 0.0)) return {0.0, 0.0};
  const double turn = std::abs(k0) * u + 0.5 * std::abs(c) * u * u;
  const int panels = std::max(1, static_cast<int>(std::ceil(turn / 0.5)));
  const double h = u / panels;
  double X = 0.0, Y = 0.0;
  for (int p = 0; p < panels; ++p) {
    const double mid = (p + 0.5) * h;
    for (int i = 0; i < 5; ++i) {
      for (const double sgn : {-1.0, 1.0}) {
        const double v = mid + sgn * 0.5 * h * kGlX[i];
        const double phi = k0 * v + 0.5 * c * v * v;
        X += kGlW[i] * std::cos(phi);
        Y += kGlW[i] * std::sin(phi);
      }
    }
  }
  return {0.5 * h * X, 0.5 * h * Y};
}

}  // namespace

ClothoidSegment::ClothoidSegment(const Vector3& start, const Vector3& tangent, const Vector3& normal,
                                 double kappa0, double rate, double length)
    : start_(start), t_(tangent), n_(normal), kappa0_(kappa0), rate_(rate), length_(length) {
  require(start.allFinite(), "ClothoidSegment.start",
          [&] { return detail::expected("a finite point [m]", format_vector(start)); });
  require(tangent.allFinite() && std::abs(tangent.norm() - 1.0) <= 1e-9, "ClothoidSegment.tangent",
          [&] { return detail::expected("a unit tangent", "norm " + num(tangent.norm(), kMessageDigits)); });
  require(normal.allFinite() && std::abs(normal.norm() - 1.0) <= 1e-9, "ClothoidSegment.normal",
          [&] { return detail::expected("a unit normal", "norm " + num(normal.norm(), kMessageDigits)); });
  require(std::abs(tangent.dot(normal)) <= 1e-9, "ClothoidSegment.normal", [&] {
    return detail::expected("a normal perpendicular to the tangent",
                            "cos " + num(tangent.dot(normal), kMessageDigits));
  });
  require(std::isfinite(kappa0), "ClothoidSegment.kappa0",
          [&] { return detail::expected("a finite curvature [1/m]", num(kappa0)); });
  require(std::isfinite(rate), "ClothoidSegment.rate",
          [&] { return detail::expected("a finite curvature rate [1/m^2]", num(rate)); });
  require(length > 1e-12 && std::isfinite(length), "ClothoidSegment.length",
          [&] { return detail::expected("a length > 1e-12 m", num(length)); });
  t_.normalize();
  n_ = (n_ - n_.dot(t_) * t_).normalized();
}

ClothoidSegment ClothoidSegment::reversed() const {
  const PathPoint e = eval(length_);
  const Vector3 w = t_.cross(n_);
  return ClothoidSegment(e.p, -e.dp, w.cross(e.dp), curvature(length_), -rate_, length_);
}

double ClothoidSegment::curvature(double u) const { return kappa0_ + rate_ * std::clamp(u, 0.0, length_); }

PathPoint ClothoidSegment::eval(double u) const {
  u = std::clamp(u, 0.0, length_);
  const auto [X, Y] = heading_integrals(kappa0_, rate_, u);
  const double phi = kappa0_ * u + 0.5 * rate_ * u * u;
  const double kappa = kappa0_ + rate_ * u;
  const double c = std::cos(phi), s = std::sin(phi);
  PathPoint out;
  out.p = start_ + X * t_ + Y * n_;
  out.dp = c * t_ + s * n_;
  const Vector3 N = -s * t_ + c * n_;
  out.ddp = kappa * N;
  out.dddp = rate_ * N - kappa * kappa * out.dp;
  return out;
}

std::pair<double, double> unit_clothoid_end(double theta) { return heading_integrals(0.0, theta, 1.0); }

ClothoidCorner clothoid_corner(const Vector3& corner, const Vector3& din, const Vector3& dout,
                               double tangent_length, double deviation) {
  const double theta = std::atan2(din.cross(dout).norm(), din.dot(dout));
  const auto [fc, fs] = unit_clothoid_end(theta);
  const double half = 0.5 * theta;
  const double L =
      tangent_length > 0.0 ? tangent_length / (fc + fs * std::tan(half)) : deviation * std::cos(half) / fs;
  const Vector3 inward = (dout - dout.dot(din) * din).normalized();
  ClothoidCorner out;
  out.info.kind = CornerBlendKind::g2;
  out.info.turn = theta;
  out.info.tangent_length = L * (fc + fs * std::tan(half));
  out.info.deviation = L * fs / std::cos(half);
  out.info.max_curvature = theta / L;
  out.info.length = 2.0 * L;
  const Vector3 a = corner - out.info.tangent_length * din;
  auto first = std::make_shared<ClothoidSegment>(a, din, inward, 0.0, theta / (L * L), L);
  const PathPoint mid = first->eval(L);
  const Vector3 n_mid = -std::sin(half) * din + std::cos(half) * inward;
  out.second = std::make_shared<ClothoidSegment>(mid.p, mid.dp, n_mid, theta / L, -theta / (L * L), L);
  out.first = std::move(first);
  return out;
}

namespace {

// The two-clothoid transition in the junction's plane frame: x along the travel on the line, y towards
// the circle's centre (0, R), the junction at the origin, the transition from (-a, 0).
struct Transition {
  double L = 0.0, km = 0.0, beta = 0.0;
};

// End conditions of a transition (L, km, beta): end point minus the circle's point at beta (over a), and
// end heading minus beta.
Vector3 transition_residual(double a, double R, double L, double km, double beta) {
  const auto [x1, y1] = heading_integrals(0.0, km / L, L);
  const double phi1 = 0.5 * km * L;
  const auto [x2, y2] = heading_integrals(km, (1.0 / R - km) / L, L);
  const double c = std::cos(phi1), s = std::sin(phi1);
  const double ex = -a + x1 + c * x2 - s * y2, ey = y1 + s * x2 + c * y2;
  const double heading = phi1 + km * L + 0.5 * (1.0 / R - km) * L;
  return Vector3((ex - R * std::sin(beta)) / a, (ey - R * (1.0 - std::cos(beta))) / a, heading - beta);
}

// Newton's method on the three end conditions, in the scaled unknowns (L / a, km R, beta), with a
// central-difference Jacobian; from the small-length solution.
Transition solve_transition(double a, double R) {
  Vector3 v(0.634, -0.0773, 0.268 * a / R);
  auto F = [&](const Vector3& x) { return transition_residual(a, R, x(0) * a, x(1) / R, x(2)); };
  Vector3 f = F(v);
  for (int it = 0; it < 40 && f.cwiseAbs().maxCoeff() > 1e-15; ++it) {
    Eigen::Matrix3d Jm;
    for (int j = 0; j < 3; ++j) {
      const double h = 1e-7 * std::max(1.0, std::abs(v(j)));
      Vector3 vp = v, vm = v;
      vp(j) += h;
      vm(j) -= h;
      Jm.col(j) = (F(vp) - F(vm)) / (2.0 * h);
    }
    const Vector3 step = Jm.partialPivLu().solve(f);
    if (!step.allFinite()) break;
    v -= step;
    f = F(v);
  }
  if (!(f.cwiseAbs().maxCoeff() < 1e-12) || !(v(0) > 0.0) || !(v(2) > 0.0))
    fail("JunctionBlend.length", "expected a transition length small against the arc's radius " +
                                     num(R, kMessageDigits) + " m, got " + num(a) +
                                     " m (no transition found)");
  return {v(0) * a, v(1) / R, v(2)};
}

// Largest distance of the transition's points from the line (through J along the travel) and the circle.
double transition_deviation(const Segment& first, const Segment& second, const Vector3& J, const Vector3& t,
                            const Vector3& centre, double R) {
  double dev = 0.0;
  for (const Segment* seg : {&first, &second}) {
    for (int i = 0; i <= 64; ++i) {
      const Vector3 p = seg->eval(seg->length() * i / 64.0).p;
      const Vector3 d = p - J;
      const double to_line = (d - d.dot(t) * t).norm();
      const double to_circle = std::abs((p - centre).norm() - R);
      dev = std::max(dev, std::min(to_line, to_circle));
    }
  }
  return dev;
}

// How much of each segment the transitions take: from its start and from its end ([m] for lines, [rad]
// for arcs).
struct Trim {
  double start = 0.0, end = 0.0;
};

[[noreturn]] void does_not_fit(double length, const std::string& where, const std::string& need) {
  fail("JunctionBlend.length",
       num(length) + " m does not fit on " + where + ": the transitions at its two ends need " + need);
}

std::shared_ptr<const Segment> trimmed(const std::shared_ptr<const Segment>& seg, const Trim& tr,
                                       double length) {
  if (tr.start == 0.0 && tr.end == 0.0) return seg;
  if (const auto* line = dynamic_cast<const LineSegment*>(seg.get())) {
    const double L = line->length();
    if (!(tr.start + tr.end < L - 1e-12))
      does_not_fit(length,
                   "the line " + detail::vec(line->start()) + " -> " + detail::vec(line->end()) +
                       " (length " + num(L, kMessageDigits) + " m)",
                   num(tr.start + tr.end, kMessageDigits) + " m");
    const Vector3 dir = (line->end() - line->start()) / L;
    return std::make_shared<LineSegment>(line->start() + tr.start * dir, line->end() - tr.end * dir);
  }
  const auto* arc = dynamic_cast<const ArcSegment*>(seg.get());
  if (!(tr.start + tr.end < arc->angle() - 1e-12))
    does_not_fit(length,
                 "the arc about " + detail::vec(arc->centre()) + " (radius " +
                     num(arc->radius(), kMessageDigits) + " m, angle " + num(arc->angle(), kMessageDigits) +
                     " rad)",
                 num(tr.start + tr.end, kMessageDigits) + " rad");
  const Vector3 start = arc->eval(arc->radius() * tr.start).p;
  return std::make_shared<ArcSegment>(arc->centre(), start, arc->normal(), arc->angle() - tr.start - tr.end);
}

}  // namespace

std::vector<std::shared_ptr<const Segment>> blend_line_arc_junctions(
    const std::vector<std::shared_ptr<const Segment>>& segments, double length,
    std::vector<JunctionBlendInfo>* info) {
  require(length > 0.0 && std::isfinite(length), "JunctionBlend.length",
          [&] { return detail::expected("a finite length > 0 m", num(length)); });
  const size_t n = segments.size();
  std::vector<Trim> trim(n);
  std::vector<std::vector<std::shared_ptr<const Segment>>> after(n);  // transitions after segment k
  if (info) info->clear();
  for (const SegmentJoint& j : tangent_continuity(segments)) {
    const size_t k = static_cast<size_t>(j.index);
    const auto* line_a = dynamic_cast<const LineSegment*>(segments[k].get());
    const auto* line_b = dynamic_cast<const LineSegment*>(segments[k + 1].get());
    const auto* arc_a = dynamic_cast<const ArcSegment*>(segments[k].get());
    const auto* arc_b = dynamic_cast<const ArcSegment*>(segments[k + 1].get());
    const bool line_arc = line_a && arc_b, arc_line = arc_a && line_b;
    if (!accepted(j) || j.curvature_jump <= 1e-9 || !(line_arc || arc_line)) continue;
    const ArcSegment& arc = line_arc ? *arc_b : *arc_a;
    const Vector3 J = segments[k]->eval(segments[k]->length()).p;
    const Vector3 d = segments[k]->eval(segments[k]->length()).dp;  // travel direction at the junction
    const Vector3 t = line_arc ? d : Vector3(-d);                   // along the transition's own travel
    const double R = arc.radius();
    const Vector3 nrm = (arc.centre() - J) / R;
    const Transition tr = solve_transition(length, R);
    auto first = std::make_shared<ClothoidSegment>(J - length * t, t, nrm, 0.0, tr.km / tr.L, tr.L);
    const PathPoint mid = first->eval(tr.L);
    auto second = std::make_shared<ClothoidSegment>(mid.p, mid.dp, t.cross(nrm).cross(mid.dp), tr.km,
                                                    (1.0 / R - tr.km) / tr.L, tr.L);
    if (info)
      info->push_back({static_cast<int>(k), length, tr.beta, tr.km,
                       transition_deviation(*first, *second, J, t, arc.centre(), R)});
    if (line_arc) {
      trim[k].end += length;
      trim[k + 1].start += tr.beta;
      after[k] = {first, second};
    } else {
      trim[k].end += tr.beta;
      trim[k + 1].start += length;
      after[k] = {std::make_shared<ClothoidSegment>(second->reversed()),
                  std::make_shared<ClothoidSegment>(first->reversed())};
    }
  }
  std::vector<std::shared_ptr<const Segment>> out;
  for (size_t k = 0; k < n; ++k) {
    out.push_back(trimmed(segments[k], trim[k], length));
    for (const auto& seg : after[k]) out.push_back(seg);
  }
  return out;
}

}  // namespace tetraj
