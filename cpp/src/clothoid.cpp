#include "tetraj/clothoid.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace tetraj {
namespace {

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

[[noreturn]] void bad(const std::string& field, const std::string& detail) {
  throw InputError("ClothoidSegment." + field, detail, "ClothoidSegment: " + detail);
}

}  // namespace

ClothoidSegment::ClothoidSegment(const Vector3& start, const Vector3& tangent, const Vector3& normal,
                                 double kappa0, double rate, double length)
    : start_(start), t_(tangent), n_(normal), kappa0_(kappa0), rate_(rate), length_(length) {
  if (!start.allFinite()) bad("start", "expected a finite start point");
  if (!tangent.allFinite() || std::abs(tangent.norm() - 1.0) > 1e-9)
    bad("tangent", "expected a unit tangent, got norm " + format_number(tangent.norm()));
  if (!normal.allFinite() || std::abs(normal.norm() - 1.0) > 1e-9)
    bad("normal", "expected a unit normal, got norm " + format_number(normal.norm()));
  if (std::abs(tangent.dot(normal)) > 1e-9)
    bad("normal",
        "expected a normal perpendicular to the tangent, got cos " + format_number(tangent.dot(normal)));
  if (!std::isfinite(kappa0)) bad("kappa0", "expected a finite curvature, got " + format_number(kappa0));
  if (!std::isfinite(rate)) bad("rate", "expected a finite curvature rate, got " + format_number(rate));
  if (!(length > 1e-12) || !std::isfinite(length))
    bad("length", "expected a length > 1e-12 m, got " + format_number(length));
  t_.normalize();
  n_ = (n_ - n_.dot(t_) * t_).normalized();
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
  out.info.kind = "g2";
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

}  // namespace tetraj
