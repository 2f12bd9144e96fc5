// Conversion of array arguments with errors that name the argument, and keyword construction of the
// bound structs (see bind.hpp).
#include <climits>
#include <sstream>
#include <stdexcept>

#include "bind.hpp"
#include "tetraj/types.hpp"

namespace tetraj::python {
namespace {

std::string shape_of(const py::array& a) {
  std::ostringstream o;
  o << "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) o << (i ? ", " : "") << a.shape(i);
  o << (a.ndim() == 1 ? ",)" : ")");
  return o.str();
}

// `name` reads "<function or class>: <argument>"; the field (and the message's head) is
// "<function or class>.<argument>".
[[noreturn]] void refuse(const std::string& name, const std::string& expected, const std::string& got) {
  std::string field = name;
  const size_t colon = field.find(": ");
  if (colon != std::string::npos) field.replace(colon, 2, ".");
  throw InputError(field, "expected " + expected + ", got " + got);
}

std::string short_repr(const py::handle& obj) {
  std::string r = py::repr(obj).cast<std::string>();
  if (r.size() > 60) r = r.substr(0, 57) + "...";
  return r;
}

}  // namespace

py::array_t<double, py::array::c_style | py::array::forcecast> real_array(const py::handle& obj,
                                                                          const std::string& name,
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

int int_arg(const py::handle& obj, const std::string& name) {
  const bool is_bool =
      PyBool_Check(obj.ptr()) || py::isinstance(obj, py::module_::import("numpy").attr("bool_"));
  if (is_bool || !PyIndex_Check(obj.ptr()) || PyFloat_Check(obj.ptr()))
    refuse(name, "an integer", short_repr(obj));
  py::int_ value = py::reinterpret_steal<py::int_>(PyNumber_Index(obj.ptr()));
  if (!value) throw py::error_already_set();
  int overflow = 0;
  const long long v = PyLong_AsLongLongAndOverflow(value.ptr(), &overflow);
  if (overflow != 0 || v < INT_MIN || v > INT_MAX)
    refuse(name, "an integer " + std::to_string(INT_MIN) + " ... " + std::to_string(INT_MAX),
           short_repr(obj));
  return static_cast<int>(v);
}

double real_arg(const py::handle& obj, const std::string& name) {
  PyObject* o = obj.ptr();
  const bool is_bool = PyBool_Check(o) || py::isinstance(obj, py::module_::import("numpy").attr("bool_"));
  if (!is_bool && (PyFloat_Check(o) || PyLong_Check(o))) return py::cast<double>(obj);
  if (!is_bool && py::isinstance<py::array>(obj)) {
    py::array a = py::reinterpret_borrow<py::array>(obj);
    const char kind = a.dtype().kind();
    if (a.ndim() == 0 && (kind == 'f' || kind == 'i' || kind == 'u'))
      return py::cast<double>(obj.attr("item")());
  }
  if (!is_bool && !PyComplex_Check(o) && py::hasattr(obj, "dtype")) {  // a numpy scalar
    const char kind = py::dtype::from_args(obj.attr("dtype")).kind();
    if (kind == 'f' || kind == 'i' || kind == 'u') return py::cast<double>(obj.attr("item")());
  }
  refuse(name, "a real number", short_repr(obj));
}

std::string str_arg(const py::handle& obj, const std::string& name) {
  if (!PyUnicode_Check(obj.ptr())) refuse(name, "a str", short_repr(obj));
  return obj.cast<std::string>();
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
                                                                                const std::string& name,
                                                                                int cols) {
  const std::string expected = "an array of shape (k, " + std::to_string(cols) + ")";
  auto a = real_array(obj, name, expected);
  if (a.ndim() != 2 || a.shape(1) != cols) refuse(name, expected, "shape " + shape_of(a));
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> M(a.shape(0), cols);
  for (py::ssize_t i = 0; i < a.shape(0); ++i)
    for (int j = 0; j < cols; ++j) M(i, j) = a.at(i, j);
  return M;
}

std::vector<Eigen::Vector3d> points_arg(const py::handle& obj, const std::string& name) {
  const auto rows = rows_arg(obj, name, 3);
  std::vector<Eigen::Vector3d> out;
  for (Eigen::Index i = 0; i < rows.rows(); ++i) out.emplace_back(rows.row(i).transpose());
  return out;
}

namespace {

// The settable fields of a bound struct, for the message of a bad keyword.
std::string field_list(const py::handle& type) {
  const py::handle property = py::handle(reinterpret_cast<PyObject*>(&PyProperty_Type));
  const py::dict members = type.attr("__dict__");
  std::string fields;
  for (const auto& item : members) {
    if (py::isinstance(item.second, property))
      fields += (fields.empty() ? "" : ", ") + std::string(py::str(item.first));
  }
  return fields;
}

}  // namespace

void set_field(const py::handle& self, const py::str& name, const py::object& value) {
  static PyObject* const base =
      PyObject_GetAttrString(reinterpret_cast<PyObject*>(&PyBaseObject_Type), "__setattr__");
  try {
    py::reinterpret_borrow<py::object>(base)(self, name, value);
  } catch (py::error_already_set& e) {
    if (!e.matches(PyExc_TypeError)) throw;
    const std::string cls = py::str(py::type::handle_of(self).attr("__name__"));
    const py::object current = py::getattr(self, name, py::none());
    std::string expected =
        "a value of type " + std::string(py::str(py::type::handle_of(current).attr("__name__")));
    if (PyBool_Check(current.ptr()))
      expected = "True or False";
    else if (PyLong_Check(current.ptr()))
      expected = "an integer";
    else if (PyFloat_Check(current.ptr()))
      expected = "a real number";
    else if (PyUnicode_Check(current.ptr()))
      expected = "a str";
    throw InputError(cls + "." + std::string(name), "expected " + expected + ", got " + short_repr(value));
  }
}

void set_fields(const py::handle& self, const std::vector<std::string>& positional, const py::args& args,
                const py::kwargs& kwargs) {
  const py::handle type = py::type::handle_of(self);
  const std::string cls = py::str(type.attr("__name__"));
  if (args.size() > positional.size()) {
    throw InputError(cls, "expected at most " + std::to_string(positional.size()) +
                              " positional arguments (then keywords), got " + std::to_string(args.size()));
  }
  const py::handle property = py::handle(reinterpret_cast<PyObject*>(&PyProperty_Type));
  py::dict fields;
  for (size_t i = 0; i < args.size(); ++i) fields[py::str(positional[i])] = args[i];
  for (const auto& item : kwargs) {
    const std::string key = py::str(item.first);
    if (!py::isinstance(py::getattr(type, key.c_str(), py::none()), property))
      throw InputError(cls + "." + key, "unknown keyword: expected one of the fields " + field_list(type));
    if (fields.contains(item.first))
      throw InputError(cls + "." + key, "given twice (positional and keyword)");
    fields[item.first] = item.second;
  }
  for (const auto& item : fields) py::setattr(self, item.first, item.second);
}

}  // namespace tetraj::python
