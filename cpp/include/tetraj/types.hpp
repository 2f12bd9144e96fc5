/// @file types.hpp
/// Common types and the exceptions of tetraj.
///
/// Conventions (everywhere in tetraj):
///  - SI units: metres, seconds, kilograms, newton-metres; angles in radians.
///  - Modified (Craig 1989) Denavit-Hartenberg parameters.
///  - Trajectories are samples x joints, row-major (C-contiguous in numpy).
///  - Twists and Jacobians stack linear over angular: [v; w], expressed in the base frame,
///    reference point at the tool point.
#pragma once

#include <Eigen/Dense>
#include <stdexcept>
#include <string>

namespace tetraj {

using Vector3 = Eigen::Vector3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix3 = Eigen::Matrix3d;
using VectorX = Eigen::VectorXd;
using MatrixX = Eigen::MatrixXd;
/// Samples x columns, row-major so that it maps onto a C-contiguous numpy array.
using RowMatrixX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Matrix6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// A rigid transform: rotation R and translation p (x_parent = R x_child + p).
struct Pose {
  Matrix3 R = Matrix3::Identity();  ///< rotation matrix (orthonormal, det +1)
  Vector3 p = Vector3::Zero();      ///< translation [m]
};

/// Base class of the errors tetraj reports for a well-formed request that cannot be carried out
/// (an unreachable pose, a singular Jacobian on the path, a position limit crossed by the path).
/// Bad arguments are reported as std::invalid_argument instead.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The path cannot be followed: a pose is unreachable, the Jacobian is singular, or a joint
/// position limit is crossed. Carries where it happened.
class PathError : public Error {
 public:
  PathError(const std::string& what, double s, int segment, int joint = -1)
      : Error(what), s(s), segment(segment), joint(joint) {}
  double s;     ///< arc length where the failure happened [m]
  int segment;  ///< path segment index (0-based)
  int joint;    ///< joint index (0-based), -1 when not joint-specific
};

/// Bad input: a value outside what the core accepts. Every check of the core that concerns one
/// field throws this, so that a caller (the Python configuration layer) can name the field in its
/// own terms without parsing the message.
///  - field(): a structured path in C++ names, e.g. "RobotSpec.links[2].inertia",
///    "RobotSpec.joints[0].qd_max", "TimingBox.alpha2", "IkOptions.ds", "ProblemOptions.samples";
///    for a function argument, the function and the argument, e.g. "evaluate.samples".
///  - detail(): what was given and what was expected, without the field, e.g.
///    "expected 16 ... 1e6 quadrature intervals, got 5".
///  - what(): field() + ": " + detail() (detail() alone when the field is empty).
/// Checks that concern no single field (sizes that must agree, geometry) may throw a plain
/// std::invalid_argument; the Python binding maps both to tetraj.InputError.
class InputError : public std::invalid_argument {
 public:
  InputError(const std::string& field, const std::string& detail)
      : std::invalid_argument(field.empty() ? detail : field + ": " + detail),
        field_(field),
        detail_(detail) {}
  const std::string& field() const noexcept { return field_; }
  const std::string& detail() const noexcept { return detail_; }

 private:
  std::string field_;
  std::string detail_;
};

/// A long computation stopped because the host asked it to (Ctrl-C in Python: the binding raises
/// KeyboardInterrupt). Nothing the computation was building is returned.
class Interrupted : public Error {
 public:
  Interrupted() : Error("interrupted") {}
};

/// The host's test for "stop now" (the Python binding: Ctrl-C, on the main thread only). Called by
/// check_interrupt() on whichever thread runs a long loop, at most every kInterruptPollMs per thread;
/// returns true to stop (it may also throw, e.g. the Python error of a signal handler). nullptr: none.
using InterruptCheck = bool (*)();
/// How often each thread asks the host's InterruptCheck [ms] (the latency of Ctrl-C in a long loop).
inline constexpr int kInterruptPollMs = 20;
/// Installs the host's check (thread-safe; the last one installed wins).
void set_interrupt_check(InterruptCheck check);
/// Called inside every C++ loop that can run longer than ~0.1 s (IK grid, sweeps, sampling, timing
/// sweeps, the swarm): throws Interrupted once the host's check has asked to stop, on any thread
/// (the first thread to see it sets a flag all the others read). Costs an atomic load and a clock read
/// (~25 ns): call it per sample, node or interval, not in an inner loop of a few nanoseconds.
void check_interrupt();
/// Forgets a stop request (the bindings call it when they have reported one to the host).
void clear_interrupt();

/// Rotation about x, y, z [rad].
Matrix3 rot_x(double angle);
Matrix3 rot_y(double angle);
Matrix3 rot_z(double angle);
/// Roll-pitch-yaw as in KDL/ROS: R = Rz(yaw) * Ry(pitch) * Rx(roll).
Matrix3 rpy(double roll, double pitch, double yaw);
/// The inverse of rpy(): [roll, pitch, yaw] with pitch in [-pi/2, pi/2] and roll, yaw in (-pi, pi], so
/// that rpy(roll, pitch, yaw) = R for a rotation R (at pitch = +-pi/2 only roll -+ yaw is defined; the
/// split is whatever atan2 gives).
Vector3 rpy_angles(const Matrix3& R);

/// Composition: (a * b) maps a frame-b point into a's parent frame, x = a.R (b.R x + b.p) + a.p.
Pose operator*(const Pose& a, const Pose& b);

/// True when R is a rotation matrix: finite, |R^T R - I| <= 1e-9 (Frobenius norm) and det R >= 0.
/// The one test of every rotation the core accepts (tool, joint frames, path orientations).
bool is_rotation(const Matrix3& R);

/// The shortest decimal text that reads back as exactly v (0.8 -> "0.8", not 0.80000000000000004;
/// 1e20 -> "1e+20"; "nan", "inf", "-inf"). Every number in the core's messages is printed with it.
std::string format_number(double v);
/// v with at most `digits` significant digits (the stream's default float format): for computed
/// values (a bound, a residual, a time), whose shortest exact form would show round-off.
std::string format_number(double v, int digits);
/// A count as text: a bound that is one digit times a power of ten >= 1e5 as "1e6", "2e7"; any other
/// count in full ("1000", "123456"). The size bounds in messages are printed with it.
std::string format_count(double count);
/// A matrix as nested rows of format_number() values, "[[1, 2, 3], [4, 5, 6], [7, 8, 9]]".
std::string format_matrix(const Matrix3& M);
/// A vector as "[x, y, z]" of format_number() values.
std::string format_vector(const Vector3& v);

}  // namespace tetraj
