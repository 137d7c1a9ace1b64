// Execution: what model.run() or session.state() did.
#include <pybind11/stl.h>

#include <optional>
#include <vector>

#include "bindings.hpp"
#include "formats/json/json.hpp"
#include "present/describe.hpp"

namespace precon::python {

namespace {

// A step's arguments as serve's replies have them ({"toy": "duck"}, a
// number as the JSON's amounts are): docs/protocol.md.
nlohmann::json arguments_object(const std::vector<Argument>& arguments) {
  nlohmann::json out = nlohmann::json::object();
  for (const Argument& a : arguments) {
    std::optional<Amount> number = a.number ? a.number : Amount::parse(a.value);
    out[a.name] = number ? amount_json(*number) : nlohmann::json(a.value);
  }
  return out;
}

// to_json()'s object, each step with arguments carrying them.
nlohmann::json execution_dict_json(const Execution& e) {
  nlohmann::json out = execution_json(e.state);
  out["seed"] = e.seed;
  out["mode"] = e.mode;
  for (std::size_t i = 0; i < e.state.steps.size(); ++i) {
    const auto& arguments = e.state.steps[i].arguments;
    if (!arguments.empty()) out["steps"][i]["arguments"] = arguments_object(arguments);
  }
  return out;
}

std::string execution_json_text(const Execution& e) {
  nlohmann::json out = execution_json(e.state);
  out["seed"] = e.seed;
  out["mode"] = e.mode;
  return out.dump(2) + "\n";
}

}  // namespace

void bind_execution(py::module_& mod) {
  py::class_<Execution>(
      mod, "Execution",
      R"doc(What an execution did: ``model.run()`` or ``session.state()``.

``outcome`` is "done", "diverged", "stuck" or "in_progress"; ``steps`` the steps
done (robot and helper); ``to_json()`` is exactly what ``precon run --format json``
prints.)doc")
      .def_property_readonly(
          "outcome",
          [](const Execution& e) { return std::string(to_string(e.state.outcome)); },
          "\"done\", \"diverged\", \"stuck\" or \"in_progress\".")
      .def_property_readonly(
          "steps", [](const Execution& e) { return e.state.steps; },
          "The steps done, in order: ExecutedStep(behavior, amount, actor).")
      .def_property_readonly(
          "warnings", [](const Execution& e) { return e.state.warnings; },
          "What the user should know (helper events never reached, relaxed constraints).")
      .def_property_readonly(
          "divergence",
          [](const Execution& e) -> py::object {
            if (!e.state.divergence) return py::none();
            py::dict d;
            d["step"] = e.state.divergence->step;
            d["message"] = e.state.divergence->message;
            return d;
          },
          "None, or {\"step\": index into steps, \"message\": what was expected}.")
      .def_property_readonly(
          "history", [](const Execution& e) { return e.state.history; },
          "The units completed, as positions in Model.units.")
      .def_readonly("seed", &Execution::seed, "The seed of the tie-breaks.")
      .def_readonly("mode", &Execution::mode, "\"imitate\" or \"generalize\".")
      .def("to_json", &execution_json_text,
           "The execution as JSON text, byte for byte ``precon run --format json``.")
      .def(
          "to_dict",
          [](const Execution& e) { return json_to_python(execution_dict_json(e)); },
          "The JSON of to_json() as a dict (amounts as the JSON has them); a step with "
          "arguments has them too: \"arguments\": {\"toy\": \"duck\"}, as serve's "
          "replies have them.")
      .def_property_readonly(
          "text", [](const Execution& e) { return execution_text(e.state); },
          "What ``precon run`` prints: the sequence ([X] = helper), outcome, warnings.")
      .def("__str__",
           [](const Execution& e) { return format_execution(e.state.steps, true); })
      .def("__repr__", [](const Execution& e) {
        return "<precon.Execution " + std::string(to_string(e.state.outcome)) + ": " +
               format_execution(e.state.steps, true) + ">";
      });
}

}  // namespace precon::python
