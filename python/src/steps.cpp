// Step and ExecutedStep: a step as Python sees it (a pair, a triple).
#include <pybind11/stl.h>

#include "bindings.hpp"

namespace precon::python {

namespace {

void bind_step(py::module_& mod) {
  py::class_<Step>(mod, "Step",
                   R"doc(One primitive step: a behavior done once with an amount.

``Step("E", 2)``, ``Step("F", "1/2")``, ``Step("F", Fraction(1, 2))``. Unpacks as
``behavior, amount = step``; ``str(step)`` is the step notation ``E(2)``; equal to
another Step, or to a ``(behavior, amount)`` tuple, with the same behavior and amount.)doc")
      .def(py::init([](const std::string& behavior, const py::object& amount,
                       const py::object& arguments) {
             Step step = to_step(py::make_tuple(behavior, amount), Location{});
             step.arguments = to_arguments(arguments, step.behavior);
             return step;
           }),
           py::arg("behavior"), py::arg("amount") = 1, py::arg("arguments") = py::none())
      .def_readonly("behavior", &Step::behavior, "The behavior's ID (\"E\").")
      .def_property_readonly(
          "amount", [](const Step& s) { return to_fraction(s.amount); },
          "The amount, exact (fractions.Fraction).")
      .def_property_readonly(
          "arguments", [](const Step& s) { return arguments_dict(s.arguments); },
          "The behavior's parameters given values, in the order written: {name: "
          "value}, an object's name (str) or a number (fractions.Fraction); {} for a "
          "behavior without parameters (docs/parameters.md).")
      .def("__str__", [](const Step& s) { return format_steps({s}); })
      .def("__repr__",
           [](const Step& s) {
             std::string out = "Step('" + s.behavior + "', " +
                               (s.amount.is_integer() ? s.amount.to_string()
                                                      : "'" + s.amount.to_string() + "'");
             if (!s.arguments.empty())
               out += ", " + py::repr(arguments_dict(s.arguments)).cast<std::string>();
             return out + ")";
           })
      .def("__eq__",
           [](const Step& s, const py::object& other) {
             if (py::isinstance<Step>(other)) return s == other.cast<const Step&>();
             if (PyTuple_Check(other.ptr())) {
               try {
                 return s == to_step(other, Location{});
               } catch (const std::exception&) {
                 return false;
               }
             }
             return false;
           })
      .def("__hash__",
           [](const Step& s) {
             if (s.arguments.empty())
               return py::hash(py::make_tuple(s.behavior, to_fraction(s.amount)));
             py::list pairs;
             for (const auto& a : s.arguments) pairs.append(py::make_tuple(a.name, a.value));
             return py::hash(
                 py::make_tuple(s.behavior, to_fraction(s.amount), py::tuple(pairs)));
           })
      .def("__len__", [](const Step&) { return 2; })
      .def("__getitem__",
           [](const Step& s, int i) -> py::object {
             if (i == 0 || i == -2) return py::str(s.behavior);
             if (i == 1 || i == -1) return to_fraction(s.amount);
             throw py::index_error("a Step is (behavior, amount)");
           })
      .def(py::pickle(
          [](const Step& s) {
            if (s.arguments.empty()) return py::make_tuple(s.behavior, s.amount.to_string());
            py::list pairs;
            for (const auto& a : s.arguments) pairs.append(py::make_tuple(a.name, a.value));
            return py::make_tuple(s.behavior, s.amount.to_string(), pairs);
          },
          [](const py::tuple& t) {
            Step step = to_step(py::make_tuple(t[0], t[1]), Location{});
            if (t.size() > 2) {
              for (py::handle pair : t[2]) {
                auto item = py::reinterpret_borrow<py::tuple>(pair);
                step.arguments.push_back(
                    Argument{item[0].cast<std::string>(), item[1].cast<std::string>()});
              }
            }
            return step;
          }));
}

void bind_executed_step(py::module_& mod) {
  py::class_<ExecutedStep>(mod, "ExecutedStep",
                           R"doc(A step of an execution: what was done, by whom.

Unpacks as ``behavior, amount, actor = step``.)doc")
      .def_readonly("behavior", &ExecutedStep::behavior, "The behavior's ID.")
      .def_property_readonly(
          "amount", [](const ExecutedStep& s) { return to_fraction(s.amount); },
          "The amount done, exact (fractions.Fraction).")
      .def_property_readonly(
          "actor", [](const ExecutedStep& s) { return std::string(to_string(s.actor)); },
          "\"robot\" or \"helper\".")
      .def_readonly("ignored", &ExecutedStep::ignored,
                    "True for a removed or unknown behavior the model did not place.")
      .def_property_readonly(
          "arguments", [](const ExecutedStep& s) { return arguments_dict(s.arguments); },
          "What it was done with, as Step.arguments: {name: value}; {} for a behavior "
          "without parameters.")
      .def("__len__", [](const ExecutedStep&) { return 3; })
      .def("__getitem__",
           [](const ExecutedStep& s, int i) -> py::object {
             if (i < 0) i += 3;
             if (i == 0) return py::str(s.behavior);
             if (i == 1) return to_fraction(s.amount);
             if (i == 2) return py::str(std::string(to_string(s.actor)));
             throw py::index_error("an ExecutedStep is (behavior, amount, actor)");
           })
      .def("__str__",
           [](const ExecutedStep& s) {
             std::string text = format_step(s.behavior, s.amount);
             return s.actor == Actor::helper ? "[" + text + "]" : text;
           })
      .def("__repr__", [](const ExecutedStep& s) {
        return "ExecutedStep('" + s.behavior + "', '" + s.amount.to_string() + "', '" +
               std::string(to_string(s.actor)) + "')";
      });
}

}  // namespace

void bind_steps(py::module_& mod) {
  bind_step(mod);
  bind_executed_step(mod);
}

}  // namespace precon::python
