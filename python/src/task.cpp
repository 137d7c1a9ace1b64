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
    // Arguments and states, checked as a task file's are (nothing to do
    // without them).
    validate_parameters(out.task);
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
  out.task.parameters = parameters_of(task);
  return out;
}

std::shared_ptr<const Model> learn_task(const LoggedTask& task) {
  LoggedTask copy = task;
  py::gil_scoped_release release;
  return std::make_shared<const Model>(Model::learn(std::move(copy)));
}

bool has_parameters(const LoggedTask& task) {
  if (!task.parameters.empty() || !task.header.objects.empty()) return true;
  const auto& behaviors = task.header.catalogue.behaviors();
  return std::any_of(behaviors.begin(), behaviors.end(),
                     [](const BehaviorSpec& b) { return !b.parameters.empty(); });
}

py::list demonstrations_list(const LoggedTask& task) {
  const Task& header = task.header;
  const EventLog& log = task.log;
  if (!task.parameters.empty()) {
    // The steps with their arguments: the log's symbols have none.
    py::list out;
    for (const Demonstration& demo : task_of(task).demonstrations) out.append(py::cast(demo.steps));
    return out;
  }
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

py::dict objects_dict(const std::vector<WorldObject>& objects) {
  py::dict out;
  for (const WorldObject& object : objects)
    out[py::str(object.name)] = attributes_dict(object.attributes);
  return out;
}

// Per demonstration, {step: {object: {attribute: value}}}: the states
// recorded before its steps (an object named alone has {}).
py::list states_list(const LoggedTask& task) {
  std::vector<const std::vector<StepState>*> by_demonstration(task.log.demonstration_count(),
                                                               nullptr);
  for (const auto& s : task.parameters.states) by_demonstration.at(s.demonstration) = &s.states;
  py::list out;
  for (const auto* states : by_demonstration) {
    py::dict demo;
    if (states != nullptr) {
      for (const StepState& state : *states) {
        py::dict objects;
        for (const ObjectState& object : state.objects)
          objects[py::str(object.object)] = attributes_dict(object.attributes);
        demo[py::int_(state.step)] = objects;
      }
    }
    out.append(demo);
  }
  return out;
}

// The world before step `step` of demonstration `demonstration` (its scene
// and the states recorded up to that step, over the declared objects).
py::dict world_before(const LoggedTask& task, std::size_t demonstration, std::size_t step) {
  const std::size_t count = task.log.demonstration_count();
  if (demonstration >= count)
    throw py::index_error("demonstration " + std::to_string(demonstration) + ": the task has " +
                          std::to_string(count));
  const std::size_t steps = task.log.demonstration(demonstration).size();
  if (step > steps)
    throw py::index_error("step " + std::to_string(step) + ": demonstration " +
                          std::to_string(demonstration) + " has " + std::to_string(steps) +
                          " steps");
  static const std::vector<StepState> kNoStates;
  const std::vector<StepState>* states = &kNoStates;
  for (const auto& s : task.parameters.states)
    if (s.demonstration == demonstration) states = &s.states;
  return world_dict(state_before(task.header.objects, *states, step));
}

// What the binary task format has none of yet (parameters.hpp): the
// behaviors' declared parameters, the objects, and each demonstration with
// arguments or states in the plain-text notation, as JSON (the model file's
// "parameters", docs/formats.md).
std::string parameters_text(const LoggedTask& task) {
  nlohmann::json behaviors = nlohmann::json::object();
  for (const auto& spec : task.header.catalogue.behaviors()) {
    if (spec.parameters.empty()) continue;
    nlohmann::json list = nlohmann::json::array();
    for (const ParameterSpec& p : spec.parameters) {
      nlohmann::json item = {{"name", p.name},
                             {"kind", p.kind == ParameterKind::object ? "object" : "number"},
                             {"unit", p.unit},
                             {"category", p.category}};
      list.push_back(std::move(item));
    }
    behaviors[spec.id] = std::move(list);
  }
  nlohmann::json objects = nlohmann::json::array();
  for (const WorldObject& object : task.header.objects)
    objects.push_back({{"name", object.name}, {"attributes", object.attributes}});
  std::vector<std::size_t> which;
  for (const auto& a : task.parameters.arguments) which.push_back(a.demonstration);
  for (const auto& s : task.parameters.states) which.push_back(s.demonstration);
  std::sort(which.begin(), which.end());
  which.erase(std::unique(which.begin(), which.end()), which.end());
  nlohmann::json demonstrations = nlohmann::json::array();
  if (!which.empty()) {
    const Task whole = task_of(task);
    for (std::size_t d : which)
      demonstrations.push_back({d, format_demonstration(whole.demonstrations.at(d))});
  }
  return nlohmann::json{{"behaviors", std::move(behaviors)},
                        {"objects", std::move(objects)},
                        {"demonstrations", std::move(demonstrations)}}
      .dump();
}

// Gives `task` (read from the binary format) what parameters_text wrote, and
// checks it as a task's parameters are checked.
void apply_parameters_text(LoggedTask& task, std::string_view text) {
  auto malformed = [](const std::string& what) {
    return InputError("malformed Task pickle: " + what);
  };
  try {
    const nlohmann::json value = nlohmann::json::parse(text);
    Catalogue catalogue;
    const nlohmann::json& behaviors = value.at("behaviors");
    for (BehaviorSpec spec : task.header.catalogue.behaviors()) {
      if (behaviors.contains(spec.id)) {
        for (const auto& p : behaviors.at(spec.id)) {
          ParameterSpec parameter;
          parameter.name = p.at("name").get<std::string>();
          parameter.kind = p.at("kind").get<std::string>() == "number" ? ParameterKind::number
                                                                       : ParameterKind::object;
          parameter.unit = p.at("unit").get<std::string>();
          for (const auto& [key, v] : p.at("category").items())
            parameter.category[key] = v.get<std::string>();
          spec.parameters.push_back(std::move(parameter));
        }
      }
      catalogue.add(std::move(spec));
    }
    task.header.catalogue = std::move(catalogue);
    for (const auto& o : value.at("objects")) {
      WorldObject object{o.at("name").get<std::string>(), {}, {}};
      for (const auto& [key, v] : o.at("attributes").items())
        object.attributes[key] = v.get<std::string>();
      task.header.objects.push_back(std::move(object));
    }
    for (const auto& entry : value.at("demonstrations")) {
      const std::size_t d = entry.at(0).get<std::size_t>();
      if (d >= task.log.demonstration_count())
        throw malformed("no demonstration " + std::to_string(d));
      Demonstration demo = parse_demonstration(entry.at(1).get<std::string>());
      if (demo.steps.size() != task.log.demonstration(d).size())
        throw malformed("demonstration " + std::to_string(d) + " has other steps");
      for (std::size_t i = 0; i < demo.steps.size(); ++i) {
        if (!demo.steps[i].arguments.empty())
          task.parameters.arguments.push_back({d, i, std::move(demo.steps[i].arguments)});
      }
      if (!demo.states.empty()) task.parameters.states.push_back({d, std::move(demo.states)});
    }
  } catch (const nlohmann::json::exception& e) {
    throw malformed(e.what());
  }
  validate_parameters(task);
}

// A Task pickles as the binary format (src/formats/binary/): its header and
// event log; one with parameters, objects or states as a pair of those bytes
// and parameters_text, which the binary format has no room for yet.
py::object task_pickle(const LoggedTask& task) {
  py::bytes bytes =
      pickled([&](detail::BinaryWriter& w) { detail::write_task_binary(w, task); });
  if (!has_parameters(task)) return bytes;
  return py::make_tuple(bytes, py::str(parameters_text(task)));
}

// `objects_checked_later`: the parameters text follows, and the told
// objects of parameters the bytes keep are checked once it is applied.
LoggedTask task_of_bytes(const py::handle& bytes, bool objects_checked_later) {
  std::string_view view = bytes_view(py::reinterpret_borrow<py::bytes>(bytes));
  py::gil_scoped_release release;
  return detail::load_task_binary(view, objects_checked_later);
}

// The told objects (fits, does_not_fit) checked as a task file's are, now
// that the task has its parameters and objects.
void check_told_objects(const LoggedTask& task) {
  if (!task.header.told.has_objects()) return;
  try {
    validate_told(task.header.told, task.header.catalogue);
    validate_told_objects(task.header.told, task.header.objects);
  } catch (const InputError& e) {
    throw InputError(std::string("malformed Task pickle: told facts the task refuses: ") +
                     e.what());
  }
}

LoggedTask task_unpickle(const py::object& state) {
  if (py::isinstance<py::tuple>(state)) {
    auto pair = py::reinterpret_borrow<py::tuple>(state);
    if (pair.size() != 2 || !py::isinstance<py::bytes>(pair[0]) ||
        !py::isinstance<py::str>(pair[1]))
      throw InputError("malformed Task pickle: expected (bytes, str)");
    LoggedTask task = task_of_bytes(pair[0], true);
    apply_parameters_text(task, pair[1].cast<std::string>());
    check_told_objects(task);
    return task;
  }
  if (!py::isinstance<py::bytes>(state))
    throw InputError("malformed Task pickle: expected bytes");
  return task_of_bytes(state, false);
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
          "demonstrations", [](const PyTask& t) { return demonstrations_list(t.task); },
          "The demonstrations as lists of Steps (with their arguments).")
      .def_property_readonly(
          "objects", [](const PyTask& t) { return objects_dict(t.task.header.objects); },
          R"doc(The task's objects (its `objects:`), each with the attributes declared:
{"blue_toy": {"kind": "toy", "color": "blue"}}; {} for a task without them
(docs/parameters.md).)doc")
      .def_property_readonly(
          "states", [](const PyTask& t) { return states_list(t.task); },
          R"doc(Per demonstration, the states recorded before its steps: {step: {object:
{attribute: value}}} (step 0's is the demonstration's scene); {} where none was.)doc")
      .def(
          "world_before",
          [](const PyTask& t, std::size_t demonstration, std::size_t step) {
            return world_before(t.task, demonstration, step);
          },
          py::arg("demonstration"), py::arg("step") = 0,
          R"doc(The world before step ``step`` (0-based) of demonstration ``demonstration``:
{object: {attribute: value}}, the objects present with their declared attributes
overlaid by the states recorded up to that step. IndexError out of range.)doc")
      .def(
          "tell",
          [](const PyTask& t, const PreconditionsArg& preconditions,
             const BehaviorsArg& required, const BehaviorsArg& optional,
             const GroupsArg& alternatives, const GroupsArg& not_alternatives,
             const ToldObjectsArg& fits, const ToldObjectsArg& does_not_fit) {
            PyTask out = t;
            out.task.header.told = merge_told(
                t.task.header.told,
                told_of(t.task.header.catalogue, preconditions, required, optional,
                        alternatives, not_alternatives, fits, does_not_fit));
            validate_told(out.task.header.told, out.task.header.catalogue);
            validate_told_objects(out.task.header.told, out.task.header.objects);
            return out;
          },
          py::kw_only(), py::arg("preconditions") = py::none(),
          py::arg("required") = py::none(), py::arg("optional") = py::none(),
          py::arg("alternatives") = py::none(), py::arg("not_alternatives") = py::none(),
          py::arg("fits") = py::none(), py::arg("does_not_fit") = py::none(),
          R"doc(A new Task: this one with the teacher's answers added to its told facts.

The same arguments and errors as Model.tell; learn() then uses them.)doc")
      .def_property_readonly(
          "told", [](const PyTask& t) { return told_dict(t.task.header.told); },
          R"doc(The told facts: {"preconditions": {behavior: [needs]}, "required": [...],
"optional": [...], "alternatives": [[...]], "not_alternatives": [[...]]}, in the
order told; "fits" and "does_not_fit" ({"Clean.toy": [objects]}) only when told.)doc")
      .def_property_readonly(
          "event_count", [](const PyTask& t) { return t.task.log.step_count(); },
          "The number of steps (events) in all demonstrations.")
      .def("__len__", [](const PyTask& t) { return t.task.log.demonstration_count(); })
      .def(py::pickle(
          [](const PyTask& t) { return task_pickle(t.task); },
          [](const py::object& state) { return PyTask{task_unpickle(state)}; }))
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
