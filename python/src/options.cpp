// The arguments every binding reads the same way (bindings.hpp): modes,
// seeds and the constraint options, as the program reads them.
#include <limits>

#include "bindings.hpp"
#include "util/strings.hpp"

namespace precon::python {

namespace {

// A command-line option's text: a string as it is, an amount written out.
std::string option_text(const py::object& value, const char* what) {
  if (PyUnicode_Check(value.ptr())) return value.cast<std::string>();
  return to_amount(value, what).to_string();
}

}  // namespace

Mode mode_of(const std::string& mode) { return mode_from_name(mode); }

std::uint64_t seed_of(const py::int_& seed) {
  if (PyBool_Check(seed.ptr())) throw py::type_error("seed: expected an int, got a bool");
  int overflow = 0;
  unsigned long long v = PyLong_AsUnsignedLongLong(seed.ptr());
  if (PyErr_Occurred()) {
    PyErr_Clear();
    overflow = 1;
  }
  if (overflow != 0) {
    throw InputError("seed: expected a whole number from 0 to " +
                     std::to_string(std::numeric_limits<std::uint64_t>::max()) +
                     ", got " + "'" + py::str(py::handle(seed)).cast<std::string>() +
                     "'");
  }
  return v;
}

ConstraintOptions constraint_options(const py::object& order_support,
                                     const py::object& confidence) {
  ConstraintOptions options;
  options.order_support =
      parse_order_support(option_text(order_support, "order_support"));
  if (!confidence.is_none())
    options.confidence = parse_confidence(option_text(confidence, "confidence"));
  return options;
}

ConstraintOptions graph_constraint_options(const py::object& order_support,
                                           const py::object& confidence) {
  ConstraintOptions options = constraint_options(order_support, confidence);
  if (confidence.is_none()) options.confidence = kGraphConfidence;
  return options;
}

std::shared_ptr<const Policy> policy_of(PyModel& m, const std::string& mode,
                                        const py::object& order_support,
                                        const py::object& confidence) {
  Mode parsed = mode_of(mode);
  ConstraintOptions options = constraint_options(order_support, confidence);
  py::gil_scoped_release release;
  return m.task->policy(parsed, options);
}

std::shared_ptr<const Constraints> constraints_of(PyModel& m,
                                                  const ConstraintOptions& options) {
  py::gil_scoped_release release;
  return m.task->constraints(options);
}

py::object json_to_python(const nlohmann::json& value) {
  static py::handle loads =
      py::object(py::module_::import("json").attr("loads")).release();
  return loads(value.dump());
}

std::string_view bytes_view(const py::bytes& b) {
  char* data = nullptr;
  Py_ssize_t size = 0;
  if (PyBytes_AsStringAndSize(b.ptr(), &data, &size) != 0) throw py::error_already_set();
  return {data, static_cast<std::size_t>(size)};
}

}  // namespace precon::python
