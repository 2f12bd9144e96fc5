// Private: conversions between tetraj (Eigen) and KDL types. KDL never appears in public headers.
#pragma once

#include <kdl/frames.hpp>

#include "tetraj/types.hpp"

namespace tetraj::detail {

inline KDL::Vector to_kdl(const Vector3& v) { return KDL::Vector(v.x(), v.y(), v.z()); }
inline Vector3 from_kdl(const KDL::Vector& v) { return Vector3(v.x(), v.y(), v.z()); }
inline KDL::Rotation to_kdl(const Matrix3& R) {
  return KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
}
inline Matrix3 from_kdl(const KDL::Rotation& R) {
  Matrix3 M;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) M(i, j) = R(i, j);
  return M;
}
inline KDL::Frame to_kdl(const Pose& P) { return KDL::Frame(to_kdl(P.R), to_kdl(P.p)); }
inline Pose from_kdl(const KDL::Frame& F) { return Pose{from_kdl(F.M), from_kdl(F.p)}; }

}  // namespace tetraj::detail
