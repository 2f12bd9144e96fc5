#include "tetraj/orientation.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "path_text.hpp"

namespace tetraj {

using detail::fail;
using detail::kOptionDigits;
using detail::kPi;
using detail::num;

namespace {

// The nearest rotation matrix (re-orthonormalised so that FK/IK residuals can reach 1e-12).
Matrix3 orthonormal(const Matrix3& R) {
  Eigen::JacobiSVD<Matrix3> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose();
}

const char* const kRotation = "expected a rotation matrix (orthonormal to 1e-9, det +1), got ";

}  // namespace

ConstantOrientation::ConstantOrientation(const Matrix3& R) {
  if (!is_rotation(R)) fail("ConstantOrientation.R", kRotation + format_matrix(R));
  point_.R = orthonormal(R);
}

InterpolatedOrientation::InterpolatedOrientation(std::vector<double> s, std::vector<Matrix3> R)
    : s_(std::move(s)), R_(std::move(R)) {
  const std::string who = "InterpolatedOrientation";
  if (s_.empty()) fail(who + ".keys", "expected at least 1 key, got none");
  if (s_.size() != R_.size())
    fail(who + ".R", "expected one rotation per key arc length, got " + std::to_string(s_.size()) +
                         " arc lengths and " + std::to_string(R_.size()) + " rotations");
  for (size_t i = 0; i < s_.size(); ++i) {
    const std::string field = who + ".keys[" + std::to_string(i) + "]";
    if (!(s_[i] >= 0.0) || !std::isfinite(s_[i]))
      fail(field + ".s", "expected a finite arc length >= 0 m, got " + num(s_[i]));
    // (The key, not its s alone: keys may be placed by a fraction of the length or a waypoint.)
    if (i > 0 && !(s_[i] > s_[i - 1] + 1e-9))
      fail(field, detail::expected("an arc length > s of key " + std::to_string(i - 1) + " = " +
                                       num(s_[i - 1], kOptionDigits) + " m (key arc lengths must increase)",
                                   num(s_[i], kOptionDigits) + " m"));
    if (!is_rotation(R_[i])) fail(field + ".R", kRotation + format_matrix(R_[i]));
    R_[i] = orthonormal(R_[i]);
  }
  for (size_t i = 0; i + 1 < s_.size(); ++i) {
    const Eigen::AngleAxisd rel(R_[i].transpose() * R_[i + 1]);
    // (the pair, not R alone: keys may be given as rpy)
    if (rel.angle() > kPi - 1e-6)
      fail(who + ".keys[" + std::to_string(i + 1) + "]",
           detail::expected("keys " + std::to_string(i) + " and " + std::to_string(i + 1) +
                                " less than pi - 1e-6 rad apart (the shortest rotation between them is "
                                "ambiguous otherwise; insert an intermediate key)",
                            num(rel.angle(), kOptionDigits) + " rad"));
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

}  // namespace tetraj
