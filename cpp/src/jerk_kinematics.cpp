// The first and second time derivatives of the tool twist of a revolute chain, from its geometric
// Jacobian alone: what g'' and the analytic g''' need (joint_rates_at(), joint_derivatives_at()).
#include <Eigen/Geometry>

#include "ik_detail.hpp"

namespace tetraj::detail {

// Column i of J (tool point, base frame) is [z_i x r_i; z_i] with z_i the unit axis of joint i and r_i
// the tool point seen from the axis. r_i = -z_i x (z_i x r_i) is the perpendicular from the axis, so
// o_i = p - r_i is a point on the axis. d_i = o_i+1 - o_i = r_i - r_i+1 (i < n) and d_n = r_n are fixed
// in link i (both ends lie on axes fixed in it), z_i is fixed in link i-1, and p = o_1 + sum d_i. With
// a vector e fixed in a link of angular velocity w, acceleration al and jerk ze (base frame):
// e' = w x e, e'' = al x e + w x e', e''' = ze x e + 2 al x e' + w x e''; and for the links
// w_i = w_i-1 + qd_i z_i, al_i = al_i-1 + qdd_i z_i + qd_i z_i', ze_i = ze_i-1 + qddd_i z_i +
// 2 qdd_i z_i' + qd_i z_i''. The recursion gives [p'''; ze_n] with qddd = 0 (the bias) in *jerk and
// [p''; al_n] (qdd's part included) in *accel. Without Jerk only *accel at qdd = 0 (twist_accel_bias):
// the jerk terms and qdd's share dropped, the same operations as the full recursion with qdd = 0.
namespace {

template <bool Jerk, class V1, class V2>
void twist_bias(const Matrix6X& J, const V1& qd, const V2& qdd, Vector6* jerk, Vector6* accel) {
  const int n = static_cast<int>(J.cols());
  Vector3 w = Vector3::Zero(), al = Vector3::Zero(), ze = Vector3::Zero();
  Vector3 p2 = Vector3::Zero(), p3 = Vector3::Zero();
  // r_i, the perpendicular from axis i to the tool point (r_i+1 is kept for the next joint).
  auto perpendicular = [&J](int i) {
    return Vector3(-Vector3(J.block<3, 1>(3, i)).cross(Vector3(J.block<3, 1>(0, i))));
  };
  Vector3 r = n > 0 ? perpendicular(0) : Vector3::Zero();
  for (int i = 0; i < n; ++i) {
    const Vector3 z = J.block<3, 1>(3, i);
    // Axis i is fixed in the previous link (w, al before this joint's contribution).
    const Vector3 z1 = w.cross(z);
    if constexpr (Jerk) {
      const Vector3 z2 = al.cross(z) + w.cross(z1);
      ze += 2.0 * qdd(i) * z1 + qd(i) * z2;
      al += qdd(i) * z + qd(i) * z1;
    } else {
      al += qd(i) * z1;
    }
    w += qd(i) * z;
    Vector3 d = r;
    if (i + 1 < n) {
      r = perpendicular(i + 1);
      d -= r;
    }
    const Vector3 d1 = w.cross(d);
    const Vector3 d2 = al.cross(d) + w.cross(d1);
    p2 += d2;
    if constexpr (Jerk) p3 += ze.cross(d) + 2.0 * al.cross(d1) + w.cross(d2);
  }
  if (accel) *accel << p2, al;
  if (jerk) *jerk << p3, ze;
}

}  // namespace

Vector6 twist_jerk_bias(const Matrix6X& J, const VectorX& qd, const VectorX& qdd, Vector6* accel) {
  Vector6 out;
  twist_bias<true>(J, qd, qdd, &out, accel);
  return out;
}

Vector6 twist_accel_bias(const Matrix6X& J, const Vector6& qd) {
  Vector6 out;
  twist_bias<false>(J, qd, qd, nullptr, &out);
  return out;
}

}  // namespace tetraj::detail
