#include "convert.hpp"

#include <cerrno>
#include <limits>
#include <stdexcept>

#include "precon/formats/event_log.hpp"
#include "precon/learn/constraints.hpp"
#include "util/strings.hpp"

namespace precon::python {
namespace {

// The classes are looked up once, on first use, and live as long as the
// interpreter (a leaked reference: nothing to release at exit).
py::handle cached(const char* module, const char* name) {
  static auto* table = new std::vector<std::pair<std::string, PyObject*>>();
  std::string key = std::string(module) + "." + name;
  for (const auto& [k, v] : *table) {
    if (k == key) return v;
  }
  py::object object = py::module_::import(module).attr(name);
  table->emplace_back(key, object.release().ptr());
  return table->back().second;
}

py::handle fraction_class() {
  static py::handle c = cached("fractions", "Fraction");
  return c;
}

[[noreturn]] void bad_amount(const std::string& what, const std::string& text,
                             const Location& where) {
  throw InputError(what + ": invalid amount '" + text + "'", where);
}

// A Python int as int64, or InputError when it does not fit.
std::int64_t to_int64(py::handle value, const std::string& what, const Location& where) {
  int overflow = 0;
  long long v = PyLong_AsLongLongAndOverflow(value.ptr(), &overflow);
  if (overflow != 0) bad_amount(what, py::str(value).cast<std::string>(), where);
  if (v == -1 && PyErr_Occurred()) throw py::error_already_set();
  return v;
}

Amount from_parts(std::int64_t num, std::int64_t den, const std::string& what,
                  const std::string& text, const Location& where) {
  if (den <= 0 || num < 0) bad_amount(what, text, where);
  if (num == 0) throw InputError(what + ": amount must be greater than 0", where);
  return Amount(num, den);
}

}  // namespace

Amount to_amount(py::handle value, const std::string& what, const Location& where) {
  if (PyBool_Check(value.ptr())) {
    throw py::type_error(what +
                         ": expected an amount (int, Fraction or a string such "
                         "as \"1/4\"), got a bool");
  }
  if (PyLong_Check(value.ptr())) {
    std::int64_t v = to_int64(value, what, where);
    return from_parts(v, 1, what, std::to_string(v), where);
  }
  if (PyUnicode_Check(value.ptr())) {
    auto text = value.cast<std::string>();
    auto parsed = Amount::parse(text);
    if (!parsed) bad_amount(what, text, where);
    if (parsed->is_zero())
      throw InputError(what + ": amount must be greater than 0", where);
    return *parsed;
  }
  if (PyFloat_Check(value.ptr())) {
    // Exactly the decimal it prints as, or refused: 0.1 is not 1/10.
    double d = PyFloat_AsDouble(value.ptr());
    auto text = py::repr(value).cast<std::string>();
    auto parsed = Amount::parse(text);
    bool exact = false;
    if (parsed) {
      py::tuple ratio = value.attr("as_integer_ratio")();
      exact = py::int_(ratio[0]).equal(py::int_(parsed->num())) &&
              py::int_(ratio[1]).equal(py::int_(parsed->den()));
    }
    if (!exact || d <= 0) {
      throw py::type_error(what + ": the float " + text +
                           " is not an exact amount; give a Fraction, an int or a "
                           "string such as \"" +
                           text + "\" or \"1/4\" (amounts are exact rationals)");
    }
    return *parsed;
  }
  if (py::isinstance(value, cached("numbers", "Rational"))) {
    std::int64_t num = to_int64(value.attr("numerator"), what, where);
    std::int64_t den = to_int64(value.attr("denominator"), what, where);
    return from_parts(num, den, what, py::str(value).cast<std::string>(), where);
  }
  if (py::isinstance(value, cached("decimal", "Decimal"))) {
    auto text = py::str(value).cast<std::string>();
    auto parsed = Amount::parse(text);
    if (!parsed) bad_amount(what, text, where);
    if (parsed->is_zero())
      throw InputError(what + ": amount must be greater than 0", where);
    return *parsed;
  }
  throw py::type_error(
      what +
      ": expected an amount (int, Fraction or a string such as "
      "\"1/4\"), got " +
      py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>());
}

py::object to_fraction(const Amount& amount) {
  return fraction_class()(amount.num(), amount.den());
}

Step to_step(py::handle value, const Location& where) {
  if (py::isinstance<Step>(value)) {
    Step step = value.cast<const Step&>();
    step.where = where;
    return step;
  }
  if (PyUnicode_Check(value.ptr())) return parse_step(value.cast<std::string>(), where);
  if (PyTuple_Check(value.ptr()) || PyList_Check(value.ptr())) {
    py::sequence pair = py::reinterpret_borrow<py::sequence>(value);
    if (pair.size() == 0 || pair.size() > 2) {
      throw py::type_error("a step is a (behavior, amount) pair, got " +
                           py::repr(value).cast<std::string>());
    }
    if (!PyUnicode_Check(pair[0].ptr())) {
      throw py::type_error("a step's behavior is a string, got " +
                           py::repr(pair[0]).cast<std::string>());
    }
    Step step;
    step.behavior = pair[0].cast<std::string>();
    step.where = where;
    if (!is_valid_behavior_id(step.behavior)) {
      throw InputError("invalid behavior ID '" + step.behavior +
                           "' (letters, digits and '_', starting with a letter)",
                       where);
    }
    step.amount = pair.size() == 2
                      ? to_amount(pair[1], "behavior '" + step.behavior + "'", where)
                      : Amount(1);
    return step;
  }
  throw py::type_error(
      "expected a step: a precon.Step, a string such as \"E(1)\" or a "
      "(behavior, amount) pair, got " +
      py::repr(value).cast<std::string>());
}

std::vector<Argument> to_arguments(py::handle value, const std::string& behavior) {
  std::vector<Argument> out;
  if (value.is_none()) return out;
  if (!PyDict_Check(value.ptr())) {
    throw py::type_error("Step('" + behavior +
                         "', ...): arguments are a dict {name: value}, got " +
                         py::repr(value).cast<std::string>());
  }
  for (auto [key, item] : py::reinterpret_borrow<py::dict>(value)) {
    if (!PyUnicode_Check(key.ptr()) || !is_valid_behavior_id(key.cast<std::string>())) {
      throw py::value_error("Step('" + behavior + "', ...): a parameter's name is an ID " +
                            "(letters, digits and '_', starting with a letter), got " +
                            py::repr(key).cast<std::string>());
    }
    Argument argument{key.cast<std::string>(), {}};
    if (PyUnicode_Check(item.ptr())) {
      argument.value = item.cast<std::string>();
      argument.number = Amount::parse(argument.value);
      if (!argument.number && !is_valid_behavior_id(argument.value)) {
        throw py::value_error("Step('" + behavior + "', ...): " + argument.name +
                              "'s value is an object's name (letters, digits and '_', " +
                              "starting with a letter) or a number, got " +
                              py::repr(item).cast<std::string>());
      }
    } else {
      argument.number = to_amount(item, behavior + "'s " + argument.name, Location{});
      argument.value = argument.number->to_string();
    }
    for (const auto& seen : out) {
      if (seen.name == argument.name)
        throw py::value_error("Step('" + behavior + "', ...): " + argument.name + " twice");
    }
    out.push_back(std::move(argument));
  }
  return out;
}

py::dict arguments_dict(const std::vector<Argument>& arguments) {
  py::dict out;
  for (const auto& a : arguments) {
    std::optional<Amount> number = a.number ? a.number : Amount::parse(a.value);
    if (number) {
      out[py::str(a.name)] = to_fraction(*number);
    } else {
      out[py::str(a.name)] = py::str(a.value);
    }
  }
  return out;
}

py::dict attributes_dict(const Attributes& attributes) {
  py::dict out;
  for (const auto& [key, value] : attributes) out[py::str(key)] = value;
  return out;
}

py::dict world_dict(const WorldState& world) {
  py::dict out;
  for (const auto& [object, attributes] : world)
    out[py::str(object)] = attributes_dict(attributes);
  return out;
}

namespace {

// An object a scene names must be one of the task's, when it declares any.
void check_scene_object(const std::string& object, const Task& header) {
  if (!is_valid_object_name(object))
    throw InputError("world: '" + object +
                     "' is not an object name (letters, digits and '_', starting with a "
                     "letter)");
  if (header.objects.empty()) return;
  for (const WorldObject& declared : header.objects)
    if (declared.name == object) return;
  throw InputError("world: unknown object '" + object +
                   "' (the task's objects are declared in its `objects:`)");
}

// An attribute's value: a str, a bool (true, false) or a number.
std::string scene_value(const std::string& object, const std::string& attribute,
                        py::handle value) {
  std::string text;
  if (PyBool_Check(value.ptr())) {
    text = value.ptr() == Py_True ? "true" : "false";
  } else if (PyUnicode_Check(value.ptr())) {
    text = value.cast<std::string>();
  } else if (PyLong_Check(value.ptr()) || py::isinstance(value, cached("numbers", "Rational"))) {
    text = py::str(value).cast<std::string>();
  }
  if (text.empty() || !is_valid_attribute_value(text))
    throw InputError("world: " + object + "." + attribute +
                     ": expected a value (a word, a number, True or False), got " +
                     py::repr(value).cast<std::string>());
  return text;
}

}  // namespace

StepState to_scene(const py::object& value, const Task& header) {
  StepState scene;
  if (PyUnicode_Check(value.ptr())) {
    std::string text = value.cast<std::string>();
    scene.objects = parse_told_state(text, Location{"<world>", 1, 1});
    for (const ObjectState& object : scene.objects) check_scene_object(object.object, header);
    return scene;
  }
  if (!PyDict_Check(value.ptr()))
    throw py::type_error(
        "world: expected a dict {object: {attribute: value}} or a str such as "
        "\"[duck box.open=true]\", got " +
        py::repr(value).cast<std::string>());
  for (auto [key, attributes] : py::reinterpret_borrow<py::dict>(value)) {
    if (!PyUnicode_Check(key.ptr()))
      throw py::type_error("world: objects are named by str, got " +
                           py::repr(key).cast<std::string>());
    ObjectState state{key.cast<std::string>(), {}, {}};
    check_scene_object(state.object, header);
    if (!attributes.is_none()) {
      if (!PyDict_Check(attributes.ptr()))
        throw py::type_error("world: the attributes of '" + state.object +
                             "' are a dict {attribute: value} or None, got " +
                             py::repr(attributes).cast<std::string>());
      for (auto [name, item] : py::reinterpret_borrow<py::dict>(attributes)) {
        std::string attribute = py::str(name).cast<std::string>();
        if (!PyUnicode_Check(name.ptr()) || !is_valid_object_name(attribute))
          throw InputError("world: " + state.object + ": " +
                           py::repr(name).cast<std::string>() + " is not an attribute name");
        state.attributes[attribute] = scene_value(state.object, attribute, item);
      }
    }
    scene.objects.push_back(std::move(state));
  }
  return scene;
}

std::vector<Step> to_steps(py::handle value, const Location& where) {
  if (PyUnicode_Check(value.ptr())) return parse_steps(value.cast<std::string>(), where);
  std::vector<Step> steps;
  Location at = where;
  for (py::handle item : py::iter(value)) {
    steps.push_back(to_step(item, at));
    if (at.column > 0) ++at.column;  // the step's position in the list, 1-based
  }
  return steps;
}

std::vector<HelperEvent> to_helpers(py::handle value) {
  std::vector<HelperEvent> events;
  if (value.is_none()) return events;
  if (PyUnicode_Check(value.ptr()))
    throw py::type_error(
        "helpers: expected a list of \"K: STEP\" or (K, step), got a string");
  std::size_t index = 0;
  for (py::handle item : py::iter(value)) {
    ++index;
    std::string what = "helper " + std::to_string(index);
    if (PyUnicode_Check(item.ptr())) {
      const std::string text = item.cast<std::string>();
      try {
        events.push_back(parse_helper_event(text));
      } catch (const InputError& e) {
        throw InputError(what + ": " + e.message(), e.where());
      }
      // Where a later error about the step (the catalogue's) says it is, as
      // the program's --helper "K: STEP" does.
      events.back().step.where = Location{what + " \"" + text + "\"", 0, 0};
      continue;
    }
    py::sequence pair = py::reinterpret_borrow<py::sequence>(item);
    if (!(PyTuple_Check(item.ptr()) || PyList_Check(item.ptr())) || pair.size() != 2 ||
        !PyLong_Check(pair[0].ptr()) || PyBool_Check(pair[0].ptr())) {
      throw py::type_error(what +
                           ": expected \"K: STEP\" or a (K, step) pair with K an "
                           "int, got " +
                           py::repr(item).cast<std::string>());
    }
    int overflow = 0;
    long long after = PyLong_AsLongLongAndOverflow(pair[0].ptr(), &overflow);
    if (overflow != 0 || after < 0) {
      throw InputError(what + ": expected a whole number of steps from 0, got " +
                       py::str(pair[0]).cast<std::string>());
    }
    HelperEvent event;
    event.after = static_cast<std::size_t>(after);
    try {
      event.step = to_step(pair[1], Location{what, 0, 0});
    } catch (const InputError& e) {
      throw InputError(what + ": " + e.message(), e.where());
    }
    events.push_back(std::move(event));
  }
  return events;
}

namespace {

// The keyword argument of load() and load_task() for each option the
// readers' errors name (InputError::field()).
std::string_view keyword_of(LogOption option) {
  switch (option) {
    case LogOption::input_format:
      return "input_format=";
    case LogOption::amount_key:
      return "amount_key=";
    case LogOption::sort_by_time:
      return "sort_by_time=True";
    case LogOption::lifecycle:
      return "lifecycle=";
    case LogOption::case_column:
      return "case=";
    case LogOption::activity_column:
      return "activity=";
    case LogOption::timestamp_column:
      return "timestamp=";
    case LogOption::amount_column:
      return "amount=";
    case LogOption::actor_column:
      return "actor=";
  }
  return "";
}

// The keyword argument that sets the field an InputError names; "" where
// the field's name is already how Python spells it ("mode", "confidence").
std::string keyword_of_field(std::string_view field) {
  if (auto option = parse_log_option(field)) return std::string(keyword_of(*option));
  if (field == kOrderSupportField) return "order_support";
  return "";
}

// `e` with every field it names spelled as Python's keyword argument.
InputError in_python_terms(const InputError& e) {
  return e.respelled_by(keyword_of_field);
}

}  // namespace

void register_errors() {
  py::register_exception_translator([](std::exception_ptr p) {
    if (!p) return;
    try {
      std::rethrow_exception(p);
    } catch (const SystemError& e) {
      py::object cls = py::reinterpret_borrow<py::object>(
          cached("precon._errors", "PreconSystemError"));
      py::object error = cls(e.code().value(), e.what(), e.path());
      PyErr_SetObject(cls.ptr(), error.ptr());
    } catch (const InputError& raised) {
      InputError e = in_python_terms(raised);
      py::object cls =
          py::reinterpret_borrow<py::object>(cached("precon._errors", "InputError"));
      const Location& at = e.where();
      py::object error =
          cls(e.what(), e.message(),
              at.file.empty() ? py::object(py::none()) : py::str(at.file),
              at.line > 0 ? py::object(py::int_(at.line)) : py::none(),
              at.column > 0 ? py::object(py::int_(at.column)) : py::none());
      PyErr_SetObject(cls.ptr(), error.ptr());
    } catch (const Error& e) {
      // InternalError, and any other kind: a bug in precon, never the input's.
      py::object cls =
          py::reinterpret_borrow<py::object>(cached("precon._errors", "InternalError"));
      PyErr_SetObject(cls.ptr(), cls(e.what()).ptr());
    }
  });
}

}  // namespace precon::python
