// Task: demonstrations and a catalogue, made from Python values; the
// catalogues and thresholds every constructor reads.
#include <pybind11/stl.h>

#include <algorithm>

#include "bindings.hpp"
#include "event_log.hpp"
#include "signatures.hpp"
#include "task/log_reader.hpp"

namespace precon::python {

py::dict catalogue_dict(const Catalogue& catalogue) {
  py::dict out;
  for (const auto& b : catalogue.behaviors()) {
    py::list amounts;
    for (const auto& a : b.amounts) amounts.append(to_fraction(a));
    py::dict spec;
    spec["name"] = b.name;
    spec["amounts"] = amounts;
    spec["unit"] = b.unit;
    out[py::str(b.id)] = spec;
  }
  return out;
}

Catalogue catalogue_of(const py::dict& specs) {
  Catalogue catalogue;
  for (auto [key, value] : specs) {
    if (!PyUnicode_Check(key.ptr()))
      throw py::type_error("catalogue: behavior IDs are strings, got " +
                           py::repr(key).cast<std::string>());
    BehaviorSpec spec;
    spec.id = key.cast<std::string>();
    std::string what = "catalogue '" + spec.id + "'";
    py::object amounts;
    if (py::isinstance<py::dict>(value)) {
      auto d = py::reinterpret_borrow<py::dict>(value);
      for (auto [k, v] : d) {
        auto name = py::str(k).cast<std::string>();
        if (name == "name") {
          spec.name = v.cast<std::string>();
        } else if (name == "unit") {
          spec.unit = v.cast<std::string>();
        } else if (name == "amounts") {
          amounts = py::reinterpret_borrow<py::object>(v);
        } else {
          throw InputError(what + ": unknown key '" + name +
                           "' (expected name, amounts, unit)");
        }
      }
    } else {
      amounts = py::reinterpret_borrow<py::object>(value);  // just the amounts
    }
    if (!amounts || amounts.is_none()) {
      spec.amounts = {Amount(1)};
    } else {
      for (py::handle a : py::iter(amounts)) spec.amounts.push_back(to_amount(a, what));
      std::sort(spec.amounts.begin(), spec.amounts.end());
      spec.amounts.erase(std::unique(spec.amounts.begin(), spec.amounts.end()),
                         spec.amounts.end());
      if (spec.amounts.empty()) throw InputError(what + ": no amounts");
    }
    catalogue.add(std::move(spec));
  }
  return catalogue;
}

Amount threshold_of(const py::object& value) {
  std::optional<Amount> t;
  if (PyUnicode_Check(value.ptr())) {
    t = Amount::parse(value.cast<std::string>());
  } else if (!PyBool_Check(value.ptr()) && value.equal(py::int_(0))) {
    t = Amount(0);
  } else {
    t = to_amount(value, "threshold");
  }
  if (!t || Amount(1) < *t) {
    throw InputError("threshold must be a number from 0 to 1, got '" +
                     py::str(value).cast<std::string>() + "'");
  }
  return *t;
}

namespace {

PyTask make_task(const py::object& demonstrations, const py::object& catalogue,
                 const py::object& threshold, const std::string& name) {
  Task task;
  task.name = name;
  task.threshold = threshold_of(threshold);
  if (!catalogue.is_none()) {
    if (!py::isinstance<py::dict>(catalogue))
      throw py::type_error(
          "catalogue: expected a dict {behavior: {name, amounts, unit}}");
    task.catalogue = catalogue_of(py::reinterpret_borrow<py::dict>(catalogue));
    task.catalogue_given = true;
  }
  if (PyUnicode_Check(demonstrations.ptr()))
    throw py::type_error(
        "demonstrations: expected a list of demonstrations, got a string");
  py::list demos(demonstrations);
  bool all_text = demos.size() > 0;
  std::string buffer;
  std::vector<std::pair<std::size_t, std::size_t>> spans;
  for (py::handle demo : demos) {
    if (!PyUnicode_Check(demo.ptr())) {
      all_text = false;
      break;
    }
    auto text = demo.cast<std::string_view>();
    if (text.find('\n') != std::string_view::npos) {
      all_text = false;
      break;
    }
    spans.emplace_back(buffer.size(), text.size());
    buffer.append(text);
    buffer += '\n';
  }
  if (all_text) {
    // Step strings only: read straight into the event log, each distinct
    // step text parsed once (as a text file is), with validate()'s checks.
    buffer.append(16, '\0');  // the step reader may look a word past a step
    PyTask out;
    out.task.header = std::move(task);
    LogReader reader(out.task);
    py::gil_scoped_release release;
    for (std::size_t i = 0; i < spans.size(); ++i) {
      Location where{"<demonstrations>", static_cast<int>(i + 1), 1};
      if (!reader.read(std::string_view(buffer).substr(spans[i].first, spans[i].second),
                       where))
        throw InputError("empty demonstration", where);
    }
    return out;
  }
  int index = 0;
  for (py::handle demo : demos) {
    ++index;
    Location where{"<demonstrations>", index, 1};
    task.demonstrations.push_back(Demonstration{to_steps(demo, where), where});
  }
  validate(task);
  PyTask out;
  out.task.header = header_of(task);
  out.task.log = event_log_of(task);
  return out;
}

std::shared_ptr<const Model> learn_task(const LoggedTask& task) {
  LoggedTask copy = task;
  py::gil_scoped_release release;
  return std::make_shared<const Model>(Model::learn(std::move(copy)));
}

py::list demonstrations_list(const Task& header, const EventLog& log) {
  py::list out;
  const auto& behaviors = header.catalogue.behaviors();
  for (std::size_t d = 0; d < log.demonstration_count(); ++d) {
    py::list demo;
    for (std::uint32_t s : log.demonstration(d)) {
      const Symbol& symbol = log.symbol(s);
      demo.append(py::cast(Step{behaviors[symbol.behavior].id, symbol.amount, {}}));
    }
    out.append(demo);
  }
  return out;
}

// A Task pickles as the binary format (src/formats/binary/): its header and
// event log.
py::bytes task_pickle(const LoggedTask& task) {
  return pickled([&](detail::BinaryWriter& w) { detail::write_task_binary(w, task); });
}

LoggedTask task_unpickle(const py::bytes& bytes) {
  std::string_view view = bytes_view(bytes);
  py::gil_scoped_release release;
  return detail::load_task_binary(view);
}

}  // namespace

void bind_task(py::module_& mod) {
  py::class_<PyTask>(mod, "Task",
                     R"doc(A task as the teacher gave it: demonstrations and a catalogue.

``Task(demonstrations=["F(2) St(1)", [("St", 3), ("F", "1/2")]],
catalogue={"F": {"name": "Add Flour", "amounts": [Fraction(1, 2), 1, 2], "unit": "cup"},
"St": [1, 2, 3]}, threshold=Fraction(1, 2), name="dough")``

A demonstration is a string in step notation or a list of steps (Step,
"E(1)", or (behavior, amount)). The catalogue is optional: without it every
behavior seen is declared with the amounts seen. Amounts are exact: int,
Fraction, or strings such as "1/4"; a float only when it is exactly the decimal it
prints as (0.5 yes, 0.1 no: TypeError). Bad input raises InputError with the
place (file "<demonstrations>", line = the demonstration's position, 1-based).)doc")
      .def(py::init(&make_task), py::arg("demonstrations"),
           py::arg("catalogue") = py::none(),
           py::arg("threshold") = py::module_::import("fractions").attr("Fraction")(1, 2),
           py::arg("name") = "")
      .def(
          "learn", [](const PyTask& t) { return PyModel(learn_task(t.task)); },
          "Learns the task (Chapter 3): a Model.")
      .def_property_readonly(
          "name", [](const PyTask& t) { return t.task.header.name; }, "The task's name.")
      .def_property_readonly(
          "threshold",
          [](const PyTask& t) { return to_fraction(t.task.header.threshold); },
          "The relevance threshold (a Fraction; default 1/2).")
      .def_property_readonly(
          "catalogue",
          [](const PyTask& t) { return catalogue_dict(t.task.header.catalogue); },
          "{behavior: {\"name\", \"amounts\" (Fractions), \"unit\"}}, given or built.")
      .def_property_readonly(
          "catalogue_given",
          [](const PyTask& t) { return t.task.header.catalogue_given; },
          "Whether the catalogue was given (else built from the demonstrations).")
      .def_property_readonly(
          "demonstrations",
          [](const PyTask& t) { return demonstrations_list(t.task.header, t.task.log); },
          "The demonstrations as lists of Steps.")
      .def(
          "tell",
          [](const PyTask& t, const PreconditionsArg& preconditions,
             const BehaviorsArg& required, const BehaviorsArg& optional,
             const GroupsArg& alternatives, const GroupsArg& not_alternatives) {
            PyTask out = t;
            out.task.header.told = merge_told(
                t.task.header.told,
                told_of(t.task.header.catalogue, preconditions, required, optional,
                        alternatives, not_alternatives));
            validate_told(out.task.header.told, out.task.header.catalogue);
            return out;
          },
          py::kw_only(), py::arg("preconditions") = py::none(),
          py::arg("required") = py::none(), py::arg("optional") = py::none(),
          py::arg("alternatives") = py::none(), py::arg("not_alternatives") = py::none(),
          R"doc(A new Task: this one with the teacher's answers added to its told facts.

The same arguments and errors as Model.tell; learn() then uses them.)doc")
      .def_property_readonly(
          "told", [](const PyTask& t) { return told_dict(t.task.header.told); },
          R"doc(The told facts: {"preconditions": {behavior: [needs]}, "required": [...],
"optional": [...], "alternatives": [[...]], "not_alternatives": [[...]]}, in the
order told.)doc")
      .def_property_readonly(
          "event_count", [](const PyTask& t) { return t.task.log.step_count(); },
          "The number of steps (events) in all demonstrations.")
      .def("__len__", [](const PyTask& t) { return t.task.log.demonstration_count(); })
      .def(
          py::pickle([](const PyTask& t) { return task_pickle(t.task); },
                     [](const py::bytes& bytes) { return PyTask{task_unpickle(bytes)}; }))
      .def(
          "_log_columns",
          [](const PyTask& t) {
            return log_columns(t.task.log, t.task.header.catalogue);
          },
          "Internal: the event log as columns (to_dataframe).")
      .def("__repr__", [](const PyTask& t) {
        return "<precon.Task '" + t.task.header.name +
               "': " + std::to_string(t.task.log.demonstration_count()) +
               " demonstrations, " + std::to_string(t.task.log.step_count()) + " steps>";
      });
}

}  // namespace precon::python
