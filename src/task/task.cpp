#include "precon/task/task.hpp"

#include <algorithm>
#include <map>

#include "precon/util/error.hpp"
#include "task/step_reading.hpp"
#include "util/short_hash.hpp"
#include "util/strings.hpp"

namespace precon {
namespace {

std::string allowed_list(const BehaviorSpec& spec) {
  std::string out;
  for (const auto& amount : spec.amounts) {
    if (!out.empty()) out += ", ";
    out += amount.to_string();
  }
  return out;
}

std::string names_of(const std::vector<ParameterSpec>& parameters) {
  std::string out;
  for (const auto& parameter : parameters) out += (out.empty() ? "" : ", ") + parameter.name;
  return out;
}

// "kind: toy, color: blue".
std::string category_text(const Attributes& category) {
  std::string out;
  for (const auto& [key, value] : category) {
    if (!out.empty()) out += ", ";
    out += key + ": " + value;
  }
  return out;
}

const ParameterSpec* parameter_named(const BehaviorSpec& spec, std::string_view name) {
  for (const auto& parameter : spec.parameters) {
    if (parameter.name == name) return &parameter;
  }
  return nullptr;
}

// The task's objects by name, for the checks of arguments and states.
class ObjectIndex {
 public:
  explicit ObjectIndex(const std::vector<WorldObject>& objects) : objects_(objects) {
    std::size_t size = 16;
    while (size < 2 * objects.size()) size *= 2;
    slots_.resize(size);
    for (const auto& object : objects) {
      const std::uint64_t hash = detail::short_string_hash(object.name);
      Slot& slot = slots_[slot_of(object.name, hash)];
      if (slot.object != nullptr)
        throw InputError("object '" + object.name + "' is declared twice", object.where);
      slot = Slot{hash, &object};
    }
  }
  // Whether the task declares its objects (`objects:`): then every value and
  // state names one of them.
  [[nodiscard]] bool given() const { return !objects_.empty(); }
  [[nodiscard]] const WorldObject* find(std::string_view name) const {
    return slots_[slot_of(name, detail::short_string_hash(name))].object;
  }
  [[nodiscard]] std::string unknown(std::string_view name, const char* where) const {
    std::string known;
    std::size_t listed = 0;
    for (const auto& object : objects_) {
      if (listed++ == kListed) {
        known += ", ...";
        break;
      }
      known += (known.empty() ? "" : ", ") + object.name;
    }
    return "unknown object '" + std::string(name) + "'" + where + " (the task's objects: " +
           known + ")";
  }

 private:
  // An open-addressed table (linear probing, at most half full): every
  // state's object and every object argument is looked up, and a hash map's
  // node and division per lookup cost more than the lookup (perf,
  // BM_ReadAndLearnParameterized).
  struct Slot {
    std::uint64_t hash = 0;
    const WorldObject* object = nullptr;
  };
  // The slot of `name`: its own, or the empty one where it would go.
  [[nodiscard]] std::size_t slot_of(std::string_view name, std::uint64_t hash) const {
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t at = hash & mask;; at = (at + 1) & mask) {
      const Slot& slot = slots_[at];
      if (slot.object == nullptr || (slot.hash == hash && slot.object->name == name))
        return at;
    }
  }

  static constexpr std::size_t kListed = 12;
  const std::vector<WorldObject>& objects_;
  std::vector<Slot> slots_;
};

void check_twice(const std::vector<Argument>& arguments) {
  for (std::size_t i = 0; i < arguments.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (arguments[j].name == arguments[i].name)
        throw InputError("argument '" + arguments[i].name + "' is given twice",
                         arguments[i].where);
    }
  }
}

// One argument against its declared parameter: the kind, the object's
// existence and category. Sets the number of a number parameter.
void check_argument(Argument& argument, const ParameterSpec& parameter,
                    const BehaviorSpec& spec, const ObjectIndex& objects) {
  std::optional<Amount> number = Amount::parse(argument.value);
  if (parameter.kind == ParameterKind::number) {
    if (!number)
      throw InputError(spec.id + "'s " + parameter.name + " is a number" +
                           (parameter.unit.empty() ? "" : " (" + parameter.unit + ")") +
                           ", got '" + argument.value + "'",
                       argument.where);
    argument.number = number;
    return;
  }
  if (number)
    throw InputError(spec.id + "'s " + parameter.name + " is an object, got the number '" +
                         argument.value + "'",
                     argument.where);
  if (!objects.given()) return;
  const WorldObject* object = objects.find(argument.value);
  if (object == nullptr) throw InputError(objects.unknown(argument.value, ""), argument.where);
  if (!matches(object->attributes, parameter.category))
    throw InputError(argument.value + " is not " + category_text(parameter.category) + " (" +
                         spec.id + "'s " + parameter.name + " is an object with " +
                         category_text(parameter.category) + ")",
                     argument.where);
}

// A step's arguments against its behavior's declared parameters: each one
// declared, none twice, and (a demonstration's step, `complete`) none left out.
void check_arguments(Step& step, const BehaviorSpec& spec, const ObjectIndex& objects,
                     bool complete = true) {
  check_twice(step.arguments);
  for (auto& argument : step.arguments) {
    const ParameterSpec* parameter = parameter_named(spec, argument.name);
    if (parameter == nullptr) {
      throw InputError("behavior '" + spec.id + "' has no parameter '" + argument.name +
                           "' (" +
                           (spec.parameters.empty()
                                ? std::string("it declares none")
                                : "its parameters: " + names_of(spec.parameters)) +
                           ")",
                       argument.where);
    }
    check_argument(argument, *parameter, spec, objects);
  }
  if (!complete) return;
  for (const auto& parameter : spec.parameters) {
    bool given = std::any_of(step.arguments.begin(), step.arguments.end(),
                             [&](const Argument& a) { return a.name == parameter.name; });
    if (!given)
      throw InputError(step.behavior + " leaves out its parameter '" + parameter.name +
                           "' (every step of " + step.behavior + " gives " +
                           names_of(spec.parameters) + ")",
                       step.where);
  }
}

// Without a catalogue, a behavior's parameters are the argument names its
// steps gave, in the order first seen; a parameter is a number when every
// value given to it is one (as the amounts seen are its allowed amounts).
void infer_parameters(Task& task) {
  std::map<std::string, std::vector<ParameterSpec>, std::less<>> inferred;
  bool any = false;
  for (const auto& demo : task.demonstrations) {
    for (const auto& step : demo.steps) {
      if (step.arguments.empty()) continue;
      any = true;
      auto& parameters = inferred[step.behavior];
      for (const auto& argument : step.arguments) {
        auto it = std::find_if(parameters.begin(), parameters.end(),
                               [&](const ParameterSpec& p) { return p.name == argument.name; });
        const ParameterKind kind = Amount::parse(argument.value) ? ParameterKind::number
                                                                 : ParameterKind::object;
        if (it == parameters.end()) {
          parameters.push_back(ParameterSpec{argument.name, kind, {}, {}, argument.where});
        } else if (kind == ParameterKind::object) {
          it->kind = ParameterKind::object;
        }
      }
    }
  }
  if (!any) return;
  for (auto& [id, parameters] : inferred) task.catalogue.set_parameters(id, std::move(parameters));
}

// Arguments of a task without a catalogue: against the inferred parameters,
// only their kinds and objects (a step may leave one out, as it may do an
// amount never seen).
void check_inferred_arguments(Step& step, const BehaviorSpec& spec,
                              const ObjectIndex& objects) {
  check_twice(step.arguments);
  for (auto& argument : step.arguments) {
    const ParameterSpec* parameter = parameter_named(spec, argument.name);
    if (parameter != nullptr) check_argument(argument, *parameter, spec, objects);
  }
}

void check_states(const Demonstration& demo, const ObjectIndex& objects) {
  std::size_t previous = 0;
  for (std::size_t i = 0; i < demo.states.size(); ++i) {
    const StepState& state = demo.states[i];
    if (state.step > demo.steps.size() || (i > 0 && state.step <= previous))
      throw InputError("a state recorded before step " + std::to_string(state.step + 1) +
                           " is out of order or past the demonstration's " +
                           count_noun(demo.steps.size(), "step"),
                       state.where);
    previous = state.step;
    for (const auto& object : state.objects) {
      if (!is_valid_object_name(object.object))
        throw InputError("invalid object name '" + printable(object.object) + "' in a state",
                         object.where);
      for (const auto& [key, value] : object.attributes) {
        if (!is_valid_object_name(key) || !is_valid_attribute_value(value))
          throw InputError("invalid attribute " + object.object + "." + printable(key) + "=" +
                               printable(value) +
                               ": expected a name, then letters, digits or '_ . / + -'",
                           object.where);
      }
      if (objects.given() && objects.find(object.object) == nullptr)
        throw InputError(objects.unknown(object.object, " in the state"), object.where);
    }
  }
}

}  // namespace

namespace detail {

void check_against_catalogue(const Step& step, const Catalogue& catalogue) {
  const BehaviorSpec* spec = catalogue.find(step.behavior);
  if (spec == nullptr) {
    std::string known;
    for (const auto& b : catalogue.behaviors())
      known += (known.empty() ? "" : ", ") + b.id;
    throw InputError(
        "unknown behavior '" + step.behavior + "' (the catalogue has: " + known + ")",
        step.where);
  }
  // The spec found above: one lookup of the behavior a step.
  if (!spec->allows(step.amount)) {
    throw InputError("behavior '" + step.behavior + "' cannot do " +
                         step.amount.to_string() +
                         " in one step (allowed: " + allowed_list(*spec) + ")",
                     step.where);
  }
}

}  // namespace detail

void validate(Task& task) {
  if (task.demonstrations.empty()) {
    throw InputError("the task has no demonstrations", Location{task.source, 0, 0});
  }
  const ObjectIndex objects(task.objects);
  // A task of the thesis (no argument, state or parameter) is checked as it
  // always was, in one pass.
  bool parameterized = std::any_of(
      task.catalogue.behaviors().begin(), task.catalogue.behaviors().end(),
      [](const BehaviorSpec& spec) { return !spec.parameters.empty(); });
  for (const auto& demo : task.demonstrations) {
    if (demo.steps.empty()) throw InputError("empty demonstration", demo.where);
    parameterized = parameterized || !demo.states.empty();
    for (const auto& step : demo.steps) {
      parameterized = parameterized || !step.arguments.empty();
      if (task.catalogue_given) {
        detail::check_against_catalogue(step, task.catalogue);
      } else {
        task.catalogue.allow(step.behavior, step.amount);
      }
    }
  }
  if (!parameterized) {
    validate_told(task.told, task.catalogue);
    return;
  }
  if (!task.catalogue_given) infer_parameters(task);
  for (auto& demo : task.demonstrations) {
    for (auto& step : demo.steps) {
      const BehaviorSpec& spec = *task.catalogue.find(step.behavior);
      if (step.arguments.empty() && spec.parameters.empty()) continue;
      if (task.catalogue_given) {
        check_arguments(step, spec, objects);
      } else {
        check_inferred_arguments(step, spec, objects);
      }
    }
    check_states(demo, objects);
  }
  validate_told(task.told, task.catalogue);
  validate_told_objects(task.told, task.objects);
}

void validate_told_objects(const ToldFacts& told, const std::vector<WorldObject>& objects) {
  if (!told.has_objects()) return;
  std::vector<std::string> declared;
  for (const auto& object : objects) declared.push_back(object.name);
  std::sort(declared.begin(), declared.end());
  validate_told_objects(told, declared);
}

std::optional<std::string> validate_step(const Task& task, const Step& step) {
  if (task.catalogue_given) {
    detail::check_against_catalogue(step, task.catalogue);
    const BehaviorSpec& declared = *task.catalogue.find(step.behavior);
    if (!step.arguments.empty() || !declared.parameters.empty()) {
      Step checked = step;
      check_arguments(checked, declared, ObjectIndex(task.objects), false);
    }
    return std::nullopt;
  }
  const BehaviorSpec* spec = task.catalogue.find(step.behavior);
  if (spec != nullptr && !step.arguments.empty()) {
    Step checked = step;
    check_inferred_arguments(checked, *spec, ObjectIndex(task.objects));
  }
  if (spec == nullptr || task.catalogue.allows(step.behavior, step.amount))
    return std::nullopt;
  const std::string text = format_step(step.behavior, step.amount);
  return text + ": the demonstrations did " + step.behavior + " only in steps of " +
         allowed_list(*spec) + "; the task declares no catalogue (behaviors:), so " +
         text + " is taken as given";
}

Task header_of(const Task& task) {
  Task header;
  header.name = task.name;
  header.threshold = task.threshold;
  header.catalogue = task.catalogue;
  header.catalogue_given = task.catalogue_given;
  header.told = task.told;
  header.objects = task.objects;
  header.source = task.source;
  return header;
}

}  // namespace precon
