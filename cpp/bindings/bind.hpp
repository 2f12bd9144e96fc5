// Shared declarations of the binding files (bind_<area>.cpp, one per area of the core).
#pragma once

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "tetraj/enum_names.hpp"

namespace tetraj::python {
namespace py = pybind11;
void bind_robot(py::module_& m);
void bind_urdf(py::module_& m);
void bind_path(py::module_& m);
void bind_problem(py::module_& m);
void bind_pso(py::module_& m);
void bind_timing(py::module_& m);
void bind_topp(py::module_& m);
void bind_bound(py::module_& m);

// ---- array arguments -------------------------------------------------------------------------
// Arguments that take arrays are declared as py::object and converted here, so that a wrong shape or
// dtype raises a ValueError naming the argument (tetraj::InputError -> _core.InputError) instead of
// pybind11's TypeError listing C++ signatures. Integer arrays are accepted and converted; booleans,
// strings, objects and complex numbers are refused. Values (finiteness, sizes that depend on the
// robot) are checked by the C++ core.

/// The argument as a C-contiguous float64 array, or a tetraj::InputError naming `name`
/// ("<function or class>: <argument>"; field() "<function or class>.<argument>").
py::array_t<double, py::array::c_style | py::array::forcecast> real_array(const py::handle& obj,
                                                                          const std::string& name,
                                                                          const std::string& expected);
/// A (3,) vector.
Eigen::Vector3d vec3_arg(const py::handle& obj, const std::string& name);
/// A (k,) vector of any length (the core checks it against the robot).
Eigen::VectorXd vecx_arg(const py::handle& obj, const std::string& name);
/// A (3, 3) matrix.
Eigen::Matrix3d mat3_arg(const py::handle& obj, const std::string& name);
/// A (k, cols) matrix, row-major.
Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows_arg(const py::handle& obj,
                                                                                const std::string& name,
                                                                                int cols);

/// Scalar arguments, declared py::object and converted here for the same reason: a wrong type is a
/// one-line InputError naming the argument, and nothing is coerced. An integer: a Python or numpy
/// integer in the range of int (no bool, no float: 2.7 is not truncated to 2).
int int_arg(const py::handle& obj, const std::string& name);
/// A real number: a Python or numpy integer or float, or a 0-d real array (no bool, str, complex).
double real_arg(const py::handle& obj, const std::string& name);
/// A str.
std::string str_arg(const py::handle& obj, const std::string& name);

/// A (k, 3) array of points as a list of (3,) vectors.
std::vector<Eigen::Vector3d> points_arg(const py::handle& obj, const std::string& name);

// ---- plain structs: fields and keyword construction --------------------------------------------
// Option and data structs are bound with their fields (def_readwrite, or def_vector3 / def_matrix3
// for the ones that take arrays) and constructed by keyword_init: the defaults live only in the C++
// headers, and a keyword is set exactly as the attribute of the same name would be.

/// Sets the fields of `self` (an instance of a bound struct): the positional arguments in the order of
/// `positional` (the field names), then each keyword, in the given order, exactly as attributes are set.
/// Too many positional arguments, a field given twice, or a keyword that names no field is a
/// tetraj::InputError naming it.
void set_fields(const py::handle& self, const std::vector<std::string>& positional, const py::args& args,
                const py::kwargs& kwargs);

/// Sets one attribute of a bound struct (its __setattr__): a value of the wrong type is a one-line
/// tetraj::InputError naming "<Class>.<field>" and the type expected, not pybind11's TypeError listing
/// C++ signatures.
void set_field(const py::handle& self, const py::str& name, const py::object& value);

/// Binds T(*args, **fields): a default-constructed T with its fields set by set_fields. `positional`
/// lists the fields a positional argument may set, in order (none: keywords only).
template <class T, class... Options>
py::class_<T, Options...>& keyword_init(py::class_<T, Options...>& cls,
                                        std::vector<std::string> positional = {}) {
  std::string doc = "Keywords: any of the fields; the others keep their defaults.";
  if (!positional.empty()) {
    doc += " Positional:";
    for (const std::string& name : positional) doc += " " + name;
    doc += ".";
  }
  cls.def("__setattr__", &set_field, py::arg("name"), py::arg("value"));
  return cls.def(py::init([positional](const py::args& args, const py::kwargs& kwargs) {
                   T value{};
                   set_fields(py::cast(&value, py::return_value_policy::reference), positional, args, kwargs);
                   return value;
                 }),
                 doc.c_str());
}

/// A (3,) field: assigning converts with vec3_arg (an InputError naming "<Class>: <field>").
template <class C, class... Options>
py::class_<C, Options...>& def_vector3(py::class_<C, Options...>& cls, const char* name,
                                       Eigen::Vector3d C::* member, const char* doc = "") {
  const std::string label = std::string(py::str(cls.attr("__name__"))) + ": " + name;
  return cls.def_property(
      name, [member](const C& c) -> const Eigen::Vector3d& { return c.*member; },
      [member, label](C& c, const py::object& v) { c.*member = vec3_arg(v, label); },
      py::return_value_policy::reference_internal, doc);
}

/// A (3, 3) field: assigning converts with mat3_arg.
template <class C, class... Options>
py::class_<C, Options...>& def_matrix3(py::class_<C, Options...>& cls, const char* name,
                                       Eigen::Matrix3d C::* member, const char* doc = "") {
  const std::string label = std::string(py::str(cls.attr("__name__"))) + ": " + name;
  return cls.def_property(
      name, [member](const C& c) -> const Eigen::Matrix3d& { return c.*member; },
      [member, label](C& c, const py::object& v) { c.*member = mat3_arg(v, label); },
      py::return_value_policy::reference_internal, doc);
}
// ---- option enums ------------------------------------------------------------------------------

/// Binds an option enum from its EnumTable (tetraj/enum_names.hpp): one Python value per entry, named
/// as the table names it; E(name) converts a name (an unknown one is the core's InputError, naming the
/// table's field and the accepted names); str(value) is the name; the class attribute `names` lists the
/// accepted names in table order (the configuration schema's choices).
template <class E>
py::enum_<E> bind_enum(py::handle scope, const char* name, const char* doc) {
  py::enum_<E> cls(scope, name, doc);
  py::list names;
  for (const auto& [value, entry] : EnumTable<E>::entries) {
    cls.value(entry, value);
    names.append(entry);
  }
  cls.def(py::init([](const std::string& n) { return from_string<E>(n); }), py::arg("name"),
          "The value named `name` (one of `names`).");
  cls.def("__str__", [](E value) { return std::string(to_string(value)); });
  cls.attr("names") = py::tuple(names);
  return cls;
}

}  // namespace tetraj::python
