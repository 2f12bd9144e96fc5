/// @file orientation.hpp
/// Tool orientation laws along a path: constant, or interpolated between key orientations.
#pragma once

#include <string>
#include <vector>

#include "tetraj/types.hpp"

namespace tetraj {

/// Tool orientation along the path and its derivatives with respect to s.
struct OrientationPoint {
  Matrix3 R = Matrix3::Identity();  ///< orientation of the tool frame in the base frame
  Vector3 w1 = Vector3::Zero();     ///< omega'(s): angular velocity per unit path speed [rad/m]
  Vector3 w2 = Vector3::Zero();     ///< omega''(s) [rad/m^2]
  Vector3 w3 = Vector3::Zero();     ///< omega'''(s) [rad/m^3] (what the joint jerk needs)
};

/// Orientation law along the path. New laws (interpolation) derive from this class.
class Orientation {
 public:
  virtual ~Orientation() = default;
  /// Orientation at global arc length s on segment `segment`.
  virtual OrientationPoint eval(double s, int segment) const = 0;
  virtual std::string kind() const = 0;
};

/// A constant orientation.
class ConstantOrientation final : public Orientation {
 public:
  /// @throws InputError if R is not a rotation matrix (to 1e-9).
  explicit ConstantOrientation(const Matrix3& R);
  OrientationPoint eval(double, int) const override { return point_; }
  std::string kind() const override { return "constant"; }
  const Matrix3& rotation() const { return point_.R; }

 private:
  OrientationPoint point_;
};

/// Tool orientation interpolated between key orientations R_i at arc lengths s_0 < s_1 < ... < s_m.
///
/// On [s_i, s_i+1]: R(s) = R_i Exp(lambda(sigma) phi_i), with phi_i = Log(R_i^T R_i+1) (the body-frame
/// rotation vector of the shortest rotation from key i to key i+1, |phi_i| < pi), sigma = (s - s_i) /
/// (s_i+1 - s_i) and the quintic smoothstep lambda = 10 sigma^3 - 15 sigma^4 + 6 sigma^5. The tool turns
/// about the fixed base-frame axis a_i = R_i phi_i, so omega'(s) = a_i lambda'(sigma) / ds_i and
/// omega''(s) = a_i lambda''(sigma) / ds_i^2 exactly. lambda' and lambda'' vanish at both ends, so R, omega'
/// and omega'' are continuous in s everywhere (C2; the tool comes to rest in rotation at every key). Before
/// s_0 and after s_m the orientation is constant (R_0, R_m).
class InterpolatedOrientation final : public Orientation {
 public:
  /// @param s  key arc lengths [m], strictly increasing, at least 1 (one key = constant orientation).
  /// @param R  key orientations (rotation matrices, orthonormal to 1e-9, det +1), one per key.
  /// @throws InputError naming the key index: sizes differ, s not finite or not increasing
  ///         (by > 1e-9 m), R not a rotation, or consecutive keys more than pi - 1e-6 rad apart (the
  ///         shortest rotation is ambiguous: insert an intermediate key).
  InterpolatedOrientation(std::vector<double> s, std::vector<Matrix3> R);
  OrientationPoint eval(double s, int segment) const override;
  std::string kind() const override { return "interpolated"; }
  const std::vector<double>& key_s() const { return s_; }
  const std::vector<Matrix3>& key_rotations() const { return R_; }
  /// Rotation angle between key i and key i+1 [rad] (size keys - 1).
  std::vector<double> key_angles() const;

 private:
  std::vector<double> s_;
  std::vector<Matrix3> R_;
  std::vector<Vector3> axis_;  // a_i = R_i phi_i (base frame) [rad]
};
}  // namespace tetraj
