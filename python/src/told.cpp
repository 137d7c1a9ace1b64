// Told facts (issue 31) as Python values: what Model.tell and Task.tell
// read, what Model.told and Task.told give back, and Model.questions, the
// questions whose answers they are (docs/python.md, "Asking and telling").
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "present/questions.hpp"

namespace precon::python {

namespace {

// A list of behavior IDs (any iterable of str, not a str itself).
std::vector<ToldName> told_names(const py::handle& value, const std::string& what,
                                 int& answer) {
  if (PyUnicode_Check(value.ptr()))
    throw py::type_error(what + ": expected a list of behavior IDs, got a string");
  std::vector<ToldName> out;
  for (py::handle item : py::iter(value)) {
    if (!PyUnicode_Check(item.ptr()))
      throw py::type_error(what + ": behavior IDs are strings, got " +
                           py::repr(item).cast<std::string>());
    out.push_back(ToldName{item.cast<std::string>(), Location{"<told>", ++answer, 0}});
  }
  return out;
}

// A list of groups of behavior IDs: [["Ha", "Tu"]].
std::vector<ToldGroup> told_groups(const py::handle& value, const std::string& what,
                                   int& answer) {
  if (PyUnicode_Check(value.ptr()))
    throw py::type_error(what + ": expected a list of lists of behavior IDs, got a string");
  std::vector<ToldGroup> out;
  for (py::handle item : py::iter(value)) {
    ToldGroup group;
    group.where = Location{"<told>", answer + 1, 0};
    group.behaviors = told_names(item, what, answer);
    out.push_back(std::move(group));
  }
  return out;
}

// fits / does_not_fit: {"Clean.toy": ["red_toy"]}, as the task file's keys.
std::vector<ToldObjects> told_objects(const py::handle& value, const std::string& what,
                                      int& answer) {
  if (!py::isinstance<py::dict>(value))
    throw py::type_error(what +
                         ": expected a dict {BEHAVIOR.PARAMETER: [objects]}, such as "
                         "{'Clean.toy': ['red_toy']}");
  std::vector<ToldObjects> out;
  for (auto [key, objects] : py::reinterpret_borrow<py::dict>(value)) {
    if (!PyUnicode_Check(key.ptr()))
      throw py::type_error(what + ": keys are BEHAVIOR.PARAMETER strings, got " +
                           py::repr(key).cast<std::string>());
    ToldObjects told;
    told.parameter = ToldName{key.cast<std::string>(), Location{"<told>", ++answer, 0}};
    const std::string of = what + "['" + told.parameter.id + "']";
    if (PyUnicode_Check(objects.ptr()))
      throw py::type_error(of + ": expected a list of objects, got a string");
    for (py::handle item : py::iter(objects)) {
      if (!PyUnicode_Check(item.ptr()))
        throw py::type_error(of + ": objects are named by strings, got " +
                             py::repr(item).cast<std::string>());
      told.objects.push_back(
          ToldName{item.cast<std::string>(), Location{"<told>", ++answer, 0}});
    }
    out.push_back(std::move(told));
  }
  return out;
}

py::list id_list(const std::vector<ToldName>& names) {
  py::list out;
  for (const auto& n : names) out.append(n.id);
  return out;
}

}  // namespace

ToldFacts told_of(const Catalogue& catalogue, const py::object& preconditions,
                  const py::object& required, const py::object& optional,
                  const py::object& alternatives, const py::object& not_alternatives,
                  const py::object& fits, const py::object& does_not_fit) {
  ToldFacts told;
  int answer = 0;  // the place of each fact: "<told>:N", N counting every ID given
  if (!preconditions.is_none()) {
    if (!py::isinstance<py::dict>(preconditions))
      throw py::type_error(
          "preconditions: expected a dict {behavior: [behaviors before it]}");
    for (auto [key, value] : py::reinterpret_borrow<py::dict>(preconditions)) {
      if (!PyUnicode_Check(key.ptr()))
        throw py::type_error("preconditions: behavior IDs are strings, got " +
                             py::repr(key).cast<std::string>());
      ToldPreconditions p;
      p.behavior = ToldName{key.cast<std::string>(), Location{"<told>", ++answer, 0}};
      p.needs = told_names(value, "preconditions['" + p.behavior.id + "']", answer);
      told.preconditions.push_back(std::move(p));
    }
  }
  if (!required.is_none()) told.required = told_names(required, "required", answer);
  if (!optional.is_none()) told.optional = told_names(optional, "optional", answer);
  if (!alternatives.is_none())
    told.alternatives = told_groups(alternatives, "alternatives", answer);
  if (!not_alternatives.is_none())
    told.not_alternatives = told_groups(not_alternatives, "not_alternatives", answer);
  if (!fits.is_none()) told.fits = told_objects(fits, "fits", answer);
  if (!does_not_fit.is_none())
    told.does_not_fit = told_objects(does_not_fit, "does_not_fit", answer);
  // On their own, as a task file's: B told twice is an error.
  validate_told(told, catalogue);
  return told;
}

py::dict told_dict(const ToldFacts& told) {
  py::dict preconditions;
  for (const auto& p : told.preconditions)
    preconditions[py::str(p.behavior.id)] = id_list(p.needs);
  py::dict out;
  out["preconditions"] = preconditions;
  out["required"] = id_list(told.required);
  out["optional"] = id_list(told.optional);
  auto groups = [](const std::vector<ToldGroup>& list) {
    py::list g;
    for (const auto& group : list) g.append(id_list(group.behaviors));
    return g;
  };
  out["alternatives"] = groups(told.alternatives);
  out["not_alternatives"] = groups(told.not_alternatives);
  // Only when told (issue 36): {"Clean.toy": ["red_toy"]}.
  auto objects = [](const ToldList<ToldObjects>& list) {
    py::dict d;
    for (const auto& entry : list) d[py::str(entry.parameter.id)] = id_list(entry.objects);
    return d;
  };
  if (!told.fits.empty()) out["fits"] = objects(told.fits);
  if (!told.does_not_fit.empty()) out["does_not_fit"] = objects(told.does_not_fit);
  return out;
}

py::object questions_of(PyModel& m, const py::object& max,
                        const py::object& order_support, const py::object& confidence) {
  std::size_t limit = 0;  // all
  if (!max.is_none()) {
    if (PyBool_Check(max.ptr()) || !PyLong_Check(max.ptr()))
      throw py::type_error("max: expected an int or None, got " +
                           py::repr(max).cast<std::string>());
    auto n = max.cast<long long>();
    if (n < 1)
      throw InputError("max: expected a positive number of questions or None, got " +
                       std::to_string(n));
    limit = static_cast<std::size_t>(n);
  }
  ConstraintOptions options = constraint_options(order_support, confidence);
  std::vector<Question> asked;
  {
    py::gil_scoped_release release;
    asked = m.task->questions(options);
  }
  return json_to_python(questions_json(asked, limit));
}

}  // namespace precon::python
