// CheckResult: what model.check(steps) found.
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "formats/json/json.hpp"
#include "present/check_output.hpp"
#include "present/describe.hpp"
#include "signatures.hpp"

namespace precon::python {

void bind_checker(py::module_& mod) {
  py::class_<Check>(mod, "CheckResult", R"doc(What ``model.check(steps)`` found.

``ok`` (consistent and complete), ``consistent`` (nothing broken: a prefix may
be fine), ``complete``, ``first_error`` (1-based step, or None); ``to_json()`` is
exactly ``precon check --format json``, ``to_dict()`` the same parsed, ``text``
what ``precon check`` prints.)doc")
      .def_property_readonly(
          "ok", [](const Check& c) { return c.report.consistent && c.report.complete; },
          "Consistent and complete.")
      .def_property_readonly(
          "consistent", [](const Check& c) { return c.report.consistent; },
          "Nothing broken (a prefix in progress may be consistent).")
      .def_property_readonly(
          "complete", [](const Check& c) { return c.report.complete; },
          "A whole execution, nothing missing.")
      .def_property_readonly(
          "first_error", [](const Check& c) { return c.report.first_error; },
          "The first step (1-based) that broke something, or None.")
      .def_property_readonly(
          "mode", [](const Check& c) { return std::string(to_string(c.report.mode())); },
          "What it was checked against: \"imitate\" or \"generalize\".")
      .def(
          "to_json", [](const Check& c) { return check_json(c.report).dump(2) + "\n"; },
          "As JSON text, byte for byte ``precon check --format json``.")
      .def(
          "to_dict",
          [](const Check& c) { return JsonDict(json_to_python(check_json(c.report))); },
          "The JSON as a dict: broken constraints, missing, extra, amounts, notes...")
      .def_property_readonly(
          "text", [](const Check& c) { return check_text(c.report); },
          "What ``precon check`` prints.")
      .def("__bool__",
           [](const Check& c) { return c.report.consistent && c.report.complete; })
      .def("__repr__", [](const Check& c) {
        return std::string("<precon.CheckResult ") +
               (c.report.consistent && c.report.complete ? "ok" : "not ok") + ": " +
               check_text(c.report).substr(0, check_text(c.report).find('\n')) + ">";
      });
}

}  // namespace precon::python
