// Conversion of array arguments with errors that name the argument (see bind.hpp).
#include <sstream>
#include <stdexcept>

#include "bind.hpp"

namespace tetraj::python {
namespace {

std::string shape_of(const py::array& a) {
  std::ostringstream o;
  o << "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) o << (i ? ", " : "") << a.shape(i);
  o << (a.ndim() == 1 ? ",)" : ")");
  return o.str();
}

[[noreturn]] void refuse(const std::string& name, const std::string& expected, const std::string& got) {
  throw std::invalid_argument(name + ": expected " + expected + ", got " + got);
}

std::string short_repr(const py::handle& obj) {
  std::string r = py::repr(obj).cast<std::string>();
  if (r.size() > 60) r = r.substr(0, 57) + "...";
  return r;
}

}  // namespace

py::array_t<double, py::array::c_style | py::array::forcecast> real_array(const py::handle& obj, const std::string& name,
                                                                           const std::string& expected) {
  // np.asarray(obj) without a dtype: a ragged list or an unconvertible object gives a null array.
  py::array raw = py::array::ensure(obj);
  if (!raw) refuse(name, expected, short_repr(obj));
  const char kind = raw.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    refuse(name, expected + " of real numbers",
           "an array of dtype " + py::str(raw.dtype()).cast<std::string>() + " and shape " + shape_of(raw));
  }
  auto out = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(raw);
  if (!out) refuse(name, expected, short_repr(obj));
  return out;
}

Eigen::Vector3d vec3_arg(const py::handle& obj, const std::string& name) {
  const std::string expected = "an array of shape (3,)";
  auto a = real_array(obj, name, expected);
  if (a.ndim() != 1 || a.shape(0) != 3) refuse(name, expected, "shape " + shape_of(a));
  return Eigen::Vector3d(a.at(0), a.at(1), a.at(2));
}

Eigen::VectorXd vecx_arg(const py::handle& obj, const std::string& name) {
  const std::string expected = "a 1-D array";
  auto a = real_array(obj, name, expected);
  if (a.ndim() != 1) refuse(name, expected, "shape " + shape_of(a));
  Eigen::VectorXd v(a.shape(0));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) v(i) = a.at(i);
  return v;
}

Eigen::Matrix3d mat3_arg(const py::handle& obj, const std::string& name) {
  const std::string expected = "an array of shape (3, 3)";
  auto a = real_array(obj, name, expected);
  if (a.ndim() != 2 || a.shape(0) != 3 || a.shape(1) != 3) refuse(name, expected, "shape " + shape_of(a));
  Eigen::Matrix3d M;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) M(i, j) = a.at(i, j);
  return M;
}

Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows_arg(const py::handle& obj,
                                                                                 const std::string& name, int cols) {
  const std::string expected = "an array of shape (k, " + std::to_string(cols) + ")";
  auto a = real_array(obj, name, expected);
  if (a.ndim() != 2 || a.shape(1) != cols) refuse(name, expected, "shape " + shape_of(a));
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> M(a.shape(0), cols);
  for (py::ssize_t i = 0; i < a.shape(0); ++i)
    for (int j = 0; j < cols; ++j) M(i, j) = a.at(i, j);
  return M;
}

}  // namespace tetraj::python
