#include "precon/formats/task_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>

#include "formats/task_file/plain_demonstrations.hpp"
#include "formats/task_file/yaml_checks.hpp"
#include "formats/task_file/yaml_support.hpp"
#include "precon/util/error.hpp"
#include "task/log_reader.hpp"
#include "util/files.hpp"
#include "util/strings.hpp"
#include "util/text_checks.hpp"

namespace precon {
namespace {

using detail::fail_at;
using detail::location_of;
using detail::scalar_of;

// Where the text of a scalar starts: after the opening quote when quoted.
Location text_start(const YAML::Node& node, const std::string& file) {
  Location where = location_of(node, file);
  if (node.Tag() == "!" && where.column > 0) ++where.column;
  return where;
}

Amount parse_amount_node(const YAML::Node& node, const std::string& file) {
  std::string text = scalar_of(node, file, "an amount");
  auto amount = Amount::parse(text);
  if (!amount) {
    fail_at(
        node, file,
        "invalid amount '" + text + "': expected a decimal (0.5) or a fraction (1/4)");
  }
  if (amount->is_zero()) fail_at(node, file, "amount must be greater than 0");
  return *amount;
}

// An attribute's value in a mapping: `color: blue`, `empty: true`, `distance: 0.4`.
std::string attribute_value(const YAML::Node& node, const std::string& key,
                            const std::string& file) {
  std::string value = scalar_of(node, file, "the value of '" + key + "'");
  if (!is_valid_attribute_value(value))
    fail_at(node, file,
            "invalid value '" + printable(value) + "' for '" + key +
                "': expected letters, digits or '_ . / + -' (true, blue, 0.4, box)");
  return value;
}

// {kind: toy, color: blue}: an object's attributes, or a category.
Attributes parse_attributes(const YAML::Node& node, const std::string& file,
                            const std::string& what) {
  Attributes out;
  if (node.IsNull()) return out;
  if (!node.IsMap())
    fail_at(node, file, "expected " + what + " as a mapping such as {kind: toy, color: blue}");
  for (const auto& entry : node) {
    std::string key = scalar_of(entry.first, file, "an attribute's name");
    if (!is_valid_object_name(key))
      fail_at(entry.first, file,
              "invalid attribute name '" + printable(key) +
                  "': expected a letter, then letters, digits or '_'");
    if (out.count(key) != 0) fail_at(entry.first, file, "attribute '" + key + "' is given twice");
    out.emplace(key, attribute_value(entry.second, key, file));
  }
  return out;
}

// One parameter: `object`, `number`, `{object: {kind: toy}}`, `{number: cm}`.
ParameterSpec parse_parameter(const YAML::Node& key, const YAML::Node& value,
                              const std::string& behavior, const std::string& file) {
  ParameterSpec spec;
  spec.name = scalar_of(key, file, "a parameter's name");
  spec.where = location_of(key, file);
  if (!is_valid_object_name(spec.name))
    fail_at(key, file,
            "invalid parameter name '" + printable(spec.name) +
                "': expected a letter, then letters, digits or '_'");
  const std::string expected =
      "expected " + behavior + "'s parameter '" + spec.name +
      "' as object, {object: {kind: toy}}, number or {number: cm}";
  if (value.IsScalar()) {
    if (value.Scalar() == "object") return spec;
    if (value.Scalar() == "number") {
      spec.kind = ParameterKind::number;
      return spec;
    }
    fail_at(value, file, expected);
  }
  if (!value.IsMap() || value.size() != 1) fail_at(value, file, expected);
  const auto entry = *value.begin();
  const std::string kind = entry.first.IsScalar() ? entry.first.Scalar() : "";
  if (kind == "object") {
    spec.category = parse_attributes(entry.second, file, "the category of '" + spec.name + "'");
  } else if (kind == "number") {
    spec.kind = ParameterKind::number;
    if (!entry.second.IsNull()) spec.unit = scalar_of(entry.second, file, "a unit");
  } else {
    fail_at(entry.first, file, expected);
  }
  return spec;
}

std::vector<ParameterSpec> parse_parameters(const YAML::Node& node, const std::string& behavior,
                                            const std::string& file) {
  std::vector<ParameterSpec> out;
  if (node.IsNull()) return out;
  if (!node.IsMap())
    fail_at(node, file,
            "expected " + behavior +
                "'s parameters as a mapping such as {toy: object, distance: {number: cm}}");
  for (const auto& entry : node) {
    ParameterSpec spec = parse_parameter(entry.first, entry.second, behavior, file);
    for (const auto& other : out) {
      if (other.name == spec.name)
        fail_at(entry.first, file,
                behavior + "'s parameter '" + spec.name + "' is declared twice");
    }
    out.push_back(std::move(spec));
  }
  return out;
}

// objects: {blue_toy: {kind: toy, color: blue}, box: {kind: container}}.
// An object's name as a mapping's key ("blue_toy:"), checked where it is.
std::string object_name_of(const YAML::Node& key, const std::string& file) {
  std::string name = scalar_of(key, file, "an object's name");
  if (!is_valid_object_name(name))
    fail_at(key, file,
            "invalid object name '" + printable(name) +
                "': expected a letter, then letters, digits or '_'");
  return name;
}

std::vector<WorldObject> parse_objects(const YAML::Node& node, const std::string& file) {
  std::vector<WorldObject> out;
  if (!node.IsMap())
    fail_at(node, file,
            "expected 'objects' as a mapping of names to attributes, such as "
            "{blue_toy: {kind: toy, color: blue}}");
  for (const auto& entry : node) {
    WorldObject object;
    object.name = object_name_of(entry.first, file);
    object.where = location_of(entry.first, file);
    object.attributes =
        parse_attributes(entry.second, file, "the attributes of '" + object.name + "'");
    out.push_back(std::move(object));
  }
  return out;
}

BehaviorSpec parse_behavior(const YAML::Node& key, const YAML::Node& value,
                            const std::string& file) {
  BehaviorSpec spec;
  spec.id = scalar_of(key, file, "a behavior ID");
  if (!is_valid_behavior_id(spec.id)) {
    fail_at(key, file,
            "invalid behavior ID '" + spec.id +
                "': expected a letter, then letters, digits or '_'");
  }
  if (value.IsNull()) {
    spec.amounts = {Amount(1)};
    return spec;
  }
  if (!value.IsMap()) {
    fail_at(value, file,
            "expected {name: ..., amounts: [...], unit: ..., parameters: {...}} for '" +
                spec.id + "'");
  }
  bool has_amounts = false;
  for (const auto& field : value) {
    std::string name = scalar_of(field.first, file, "a key");
    if (name == "name") {
      spec.name = scalar_of(field.second, file, "a name");
    } else if (name == "unit") {
      spec.unit = scalar_of(field.second, file, "a unit");
    } else if (name == "parameters") {
      spec.parameters = parse_parameters(field.second, spec.id, file);
    } else if (name == "amounts") {
      has_amounts = true;
      const YAML::Node& list = field.second;
      // A scalar is rejected, not read as a list of one: `amounts: 1` may
      // as well be a misspelt total as a list.
      if (list.IsSequence() && list.size() > 0) {
        for (const auto& item : list)
          spec.amounts.push_back(parse_amount_node(item, file));
      } else {
        fail_at(list, file, "expected a non-empty list of amounts, such as [0.5, 1, 2]");
      }
    } else {
      fail_at(field.first, file,
              "unknown key '" + name + "' for behavior '" + spec.id +
                  "' (expected name, amounts, unit or parameters)");
    }
  }
  if (!has_amounts) spec.amounts = {Amount(1)};
  return spec;
}

// Every place a demonstration names (its steps', arguments', states') moved by `place`.
template <class Place>
void move_places(Demonstration& demo, const Place& place) {
  for (Step& step : demo.steps) {
    step.where = place(step.where);
    for (Argument& argument : step.arguments) argument.where = place(argument.where);
  }
  for (StepState& state : demo.states) {
    state.where = place(state.where);
    for (ObjectState& object : state.objects) object.where = place(object.where);
  }
}

// The steps (and states in brackets) of a demonstration written as one
// scalar. A plain scalar that goes on over several lines is one line to the
// step reader: each place it names (a step's, an error's) is moved to its
// own line and column, and an error on a line after the first says that
// YAML read that line as more of the demonstration (an indentation mistake,
// mostly: "   - B A" under "  - A B").
Demonstration parse_scalar_demonstration(const YAML::Node& node, std::string_view text,
                                         const std::string& file) {
  const Location start = text_start(node, file);
  const std::string& value = node.Scalar();
  const YAML::Mark mark = node.Mark();
  if (node.Tag() == "!" || mark.pos < 0 || static_cast<std::size_t>(mark.pos) > text.size())
    return parse_demonstration(value, start);
  // Folded where the file and the value first differ at a line's end.
  const std::string_view source = text.substr(static_cast<std::size_t>(mark.pos));
  std::size_t same = 0;
  while (same < value.size() && same < source.size() && source[same] == value[same]) ++same;
  const bool folded = same < value.size() && same < source.size() &&
                      (source[same] == '\n' || source[same] == ' ' ||
                       source[same] == '\t' || source[same] == '\r');
  if (!folded) return parse_demonstration(value, start);
  auto place = [&](const Location& where) {
    if (where.line != start.line || where.column < start.column) return where;
    auto offset = static_cast<std::size_t>(where.column - start.column);
    if (offset < value.size()) return detail::plain_scalar_place(text, mark, offset, file);
    Location end = detail::plain_scalar_place(text, mark, value.size() - 1, file);
    ++end.column;
    return end;
  };
  try {
    Demonstration demo = parse_demonstration(value, start);
    move_places(demo, place);
    return demo;
  } catch (const InputError& e) {
    const Location where = place(e.where());
    if (where.line == start.line) throw InputError(e.message(), where);
    throw InputError(e.message() + " (line " + std::to_string(where.line) +
                         " goes on with the demonstration of line " +
                         std::to_string(start.line) +
                         ": a new one starts with '- ' in the column of the others)",
                     where);
  }
}

// A state: a mapping {bowl_1: {empty: false}, box: null} or the state
// notation "bowl_1.empty=false box".
std::vector<ObjectState> parse_state_node(const YAML::Node& node, const std::string& file) {
  if (node.IsScalar()) return parse_state(node.Scalar(), text_start(node, file));
  if (!node.IsMap())
    fail_at(node, file,
            "expected a state as a mapping such as {bowl_1: {empty: false}} or as text "
            "such as \"bowl_1.empty=false box\"");
  std::vector<ObjectState> out;
  for (const auto& entry : node) {
    ObjectState object;
    object.object = object_name_of(entry.first, file);
    object.where = location_of(entry.first, file);
    object.attributes =
        parse_attributes(entry.second, file, "the state of '" + object.object + "'");
    out.push_back(std::move(object));
  }
  return out;
}

StepState state_at(const YAML::Node& node, std::size_t step, const std::string& file) {
  return StepState{step, parse_state_node(node, file), location_of(node, file)};
}

// One item of a demonstration's step list: "Take(bowl=bowl_1)", or
// {step: Fill(bowl=bowl_1), state: {...}} with the state before it.
void parse_step_item(const YAML::Node& item, const std::string& file, Demonstration& demo) {
  if (!item.IsMap()) {
    std::string step_text = scalar_of(item, file, "a step");
    demo.steps.push_back(parse_step(step_text, text_start(item, file)));
    return;
  }
  // Nodes are handles: kept by value, past the iteration that gave them.
  std::optional<YAML::Node> step;
  std::optional<YAML::Node> state;
  for (const auto& entry : item) {
    const std::string key = scalar_of(entry.first, file, "a key");
    if (key == "step") {
      step = entry.second;
    } else if (key == "state") {
      state = entry.second;
    } else {
      fail_at(entry.first, file,
              "unknown key '" + printable(key) + "' in a step (expected step and state)");
    }
  }
  if (!step) fail_at(item, file, "expected {step: STEP, state: {...}}");
  if (state && !state->IsNull())
    demo.states.push_back(state_at(*state, demo.steps.size(), file));
  demo.steps.push_back(parse_step(scalar_of(*step, file, "a step"), text_start(*step, file)));
}

void parse_steps_node(const YAML::Node& node, std::string_view text, const std::string& file,
                      Demonstration& demo) {
  if (node.IsScalar()) {
    Demonstration read = parse_scalar_demonstration(node, text, file);
    demo.steps = std::move(read.steps);
    demo.states = std::move(read.states);
  } else if (node.IsSequence()) {
    for (const auto& item : node) parse_step_item(item, file, demo);
  } else {
    fail_at(node, file, "expected a demonstration such as \"F(2) Sa(1) St(1)\"");
  }
}

// {steps: ..., state: {...}}: the steps with the scene before step 0.
void parse_demonstration_mapping(const YAML::Node& node, std::string_view text,
                                 const std::string& file, Demonstration& demo) {
  std::optional<YAML::Node> steps;
  std::optional<YAML::Node> state;
  for (const auto& entry : node) {
    const std::string key = scalar_of(entry.first, file, "a key");
    if (key == "steps") {
      steps = entry.second;
    } else if (key == "state") {
      state = entry.second;
    } else {
      fail_at(entry.first, file,
              "unknown key '" + printable(key) +
                  "' in a demonstration (expected steps and state)");
    }
  }
  if (!steps) fail_at(node, file, "expected {steps: STEPS, state: {...}}");
  parse_steps_node(*steps, text, file, demo);
  if (!state || state->IsNull()) return;
  if (!demo.states.empty() && demo.states.front().step == 0)
    fail_at(*state, file,
            "two states before step 1: the demonstration's state and the first step's");
  demo.states.insert(demo.states.begin(), state_at(*state, 0, file));
}

Demonstration parse_demonstration_node(const YAML::Node& node, std::string_view text,
                                       const std::string& file) {
  Demonstration demo;
  demo.where = location_of(node, file);
  if (node.IsMap()) {
    parse_demonstration_mapping(node, text, file, demo);
  } else {
    parse_steps_node(node, text, file, demo);
  }
  if (demo.steps.empty())
    fail_at(node, file, "empty demonstration: expected at least one step");
  return demo;
}

Amount parse_threshold(const YAML::Node& node, const std::string& file) {
  std::string text = scalar_of(node, file, "a threshold");
  auto value = Amount::parse(text);
  if (!value || *value > Amount(1)) {
    fail_at(node, file, "threshold must be a number from 0 to 1, got '" + text + "'");
  }
  return *value;
}

ToldName told_name(const YAML::Node& node, const std::string& file) {
  return ToldName{scalar_of(node, file, "a behavior ID"), text_start(node, file)};
}

std::vector<ToldName> told_list(const YAML::Node& node, const std::string& file,
                                const char* key) {
  std::vector<ToldName> out;
  if (node.IsNull()) return out;
  if (!node.IsSequence())
    fail_at(
        node, file,
        std::string("expected '") + key + "' as a list of behavior IDs, such as [P, T]");
  for (const auto& item : node) out.push_back(told_name(item, file));
  return out;
}

// alternatives: [[Ha, Tu], [L, M, N]]: groups of behavior IDs.
std::vector<ToldGroup> told_groups(const YAML::Node& node, const std::string& file,
                                   const char* key) {
  std::vector<ToldGroup> out;
  if (node.IsNull()) return out;
  auto expected = [&](const YAML::Node& at) {
    fail_at(at, file,
            std::string("expected '") + key +
                "' as a list of groups of behavior IDs, such as [[Ha, Tu]]");
  };
  if (!node.IsSequence()) expected(node);
  for (const auto& group : node) {
    if (!group.IsSequence()) expected(group);
    ToldGroup g;
    g.where = text_start(group, file);
    for (const auto& item : group) g.behaviors.push_back(told_name(item, file));
    out.push_back(std::move(g));
  }
  return out;
}

// Y's needs: [Bo, T], [] (or none, or nothing) for none.
std::vector<ToldName> told_needs(const YAML::Node& needs, const std::string& behavior,
                                 const std::string& file) {
  std::vector<ToldName> out;
  if (needs.IsSequence()) {
    for (const auto& item : needs) out.push_back(told_name(item, file));
  } else if (needs.IsDefined() && !needs.IsNull() &&
             !(needs.IsScalar() && needs.Scalar() == "none")) {
    fail_at(needs, file,
            "expected the behaviors that must come before '" + behavior +
                "' as a list, such as [Bo, T] (or [] for none)");
  }
  return out;
}

// [{behavior: P, needs: [Bo, T]}]: the layout of precon's JSON (the model
// file's, explain's and serve's "told"), so that a saved reply is a --told
// file.
ToldPreconditions told_precondition_entry(const YAML::Node& entry,
                                          const std::string& file) {
  if (!entry.IsMap() || !entry["behavior"] || !entry["behavior"].IsScalar())
    fail_at(entry, file,
            "expected 'preconditions' as a mapping of behavior IDs to lists, such as "
            "{P: [Bo, T], T: []}, or as a list of entries such as {behavior: P, needs: "
            "[Bo, T]}");
  for (const auto& key : entry) {
    const std::string name = key.first.IsScalar() ? key.first.Scalar() : "";
    if (name != "behavior" && name != "needs")
      fail_at(key.first, file,
              "unknown key '" + printable(name) +
                  "' in a 'preconditions' entry: expected behavior and needs");
  }
  ToldPreconditions p{told_name(entry["behavior"], file), {}};
  p.needs = told_needs(entry["needs"], p.behavior.id, file);
  return p;
}

// preconditions: {P: [Bo, T], T: []}: each behavior with everything that
// must come before it (docs/formats.md, "Told facts"); or precon's JSON
// layout, a list of {behavior, needs}.
std::vector<ToldPreconditions> told_preconditions(const YAML::Node& node,
                                                  const std::string& file) {
  std::vector<ToldPreconditions> out;
  if (node.IsNull()) return out;
  if (node.IsSequence()) {
    for (const auto& entry : node) out.push_back(told_precondition_entry(entry, file));
    return out;
  }
  if (!node.IsMap())
    fail_at(node, file,
            "expected 'preconditions' as a mapping of behavior IDs to lists, such as "
            "{P: [Bo, T], T: []}");
  for (const auto& entry : node) {
    ToldPreconditions p{told_name(entry.first, file), {}};
    p.needs = told_needs(entry.second, p.behavior.id, file);
    out.push_back(std::move(p));
  }
  return out;
}

// fits: {Clean.toy: [red_toy, blue_toy]}: for each object parameter, the
// objects told (docs/formats.md, "Told facts").
std::vector<ToldObjects> told_objects(const YAML::Node& node, const std::string& file,
                                      const char* key) {
  std::vector<ToldObjects> out;
  if (node.IsNull()) return out;
  auto expected = [&](const YAML::Node& at) {
    fail_at(at, file,
            std::string("expected '") + key +
                "' as a mapping of BEHAVIOR.PARAMETER to lists of objects, such as "
                "{Clean.toy: [red_toy]}");
  };
  auto entry_of = [&](const YAML::Node& name, const YAML::Node& objects) {
    ToldObjects told{
        ToldName{scalar_of(name, file, "BEHAVIOR.PARAMETER"), text_start(name, file)}, {}};
    if (!objects.IsSequence()) expected(objects.IsDefined() ? objects : name);
    for (const auto& item : objects)
      told.objects.push_back(
          ToldName{scalar_of(item, file, "an object's name"), text_start(item, file)});
    out.push_back(std::move(told));
  };
  if (node.IsSequence()) {  // precon's JSON layout: [{parameter, objects}]
    for (const auto& entry : node) {
      if (!entry.IsMap() || !entry["parameter"]) expected(entry);
      for (const auto& field : entry) {
        const std::string name = field.first.IsScalar() ? field.first.Scalar() : "";
        if (name != "parameter" && name != "objects")
          fail_at(field.first, file,
                  "unknown key '" + printable(name) + "' in a '" + key +
                      "' entry: expected parameter and objects");
      }
      entry_of(entry["parameter"], entry["objects"]);
    }
    return out;
  }
  if (!node.IsMap()) expected(node);
  for (const auto& entry : node) entry_of(entry.first, entry.second);
  return out;
}

// One of the told-fact keys into `told`; false for any other key.
bool read_told_key(const std::string& key, const YAML::Node& value,
                   const std::string& file, ToldFacts& told) {
  if (key == "preconditions") {
    told.preconditions = told_preconditions(value, file);
  } else if (key == "required") {
    told.required = told_list(value, file, "required");
  } else if (key == "optional") {
    told.optional = told_list(value, file, "optional");
  } else if (key == "alternatives") {
    told.alternatives = told_groups(value, file, "alternatives");
  } else if (key == "not_alternatives") {
    told.not_alternatives = told_groups(value, file, "not_alternatives");
  } else if (key == "fits") {
    told.fits = told_objects(value, file, "fits");
  } else if (key == "does_not_fit") {
    told.does_not_fit = told_objects(value, file, "does_not_fit");
  } else {
    return false;
  }
  return true;
}

YAML::Node load_checked_yaml(std::string_view text, const std::string& file) {
  detail::check_text(text, file);
  detail::check_nesting(text, file);
  detail::check_yaml_structure(text, file);
  try {
    return YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw detail::yaml_syntax_error(e, text, file);
  }
}

}  // namespace

ToldFacts parse_told_yaml(std::string_view text, const std::string& file) {
  YAML::Node root = load_checked_yaml(text, file);
  ToldFacts told;
  if (root.IsNull() || !root.IsDefined()) return told;
  if (!root.IsMap())
    throw InputError(
        "expected told facts: a mapping with preconditions, required, optional, "
        "alternatives, not_alternatives, fits, does_not_fit",
        location_of(root, file));
  try {
    for (const auto& entry : root) {
      std::string key = scalar_of(entry.first, file, "a key");
      if (!read_told_key(key, entry.second, file, told))
        fail_at(entry.first, file,
                "unknown key '" + key + "' (expected preconditions, required, optional, alternatives, "
                "not_alternatives, fits, does_not_fit)");
    }
  } catch (const YAML::Exception& e) {
    throw InputError("invalid told facts: " + e.msg,
                     Location{file, e.mark.line + 1, e.mark.column + 1});
  }
  return told;
}

ToldFacts load_told(const std::string& path) {
  return parse_told_yaml(read_file(path), path);
}

// The items of the plain list (plain_demonstrations.hpp) as demonstrations,
// where yaml-cpp would have put them.
void detail::add_plain_demonstrations(const detail::PlainDemonstrations& plain,
                                      const std::string& file, Task& task) {
  task.demonstrations.reserve(plain.items.size());
  for (const detail::PlainItem& item : plain.items) {
    Demonstration demo =
        parse_demonstration(item.text, Location{file, item.line, item.column});
    // The demonstration is where its node is: at the quote when quoted.
    demo.where.column = item.column - (item.quoted ? 1 : 0);
    if (demo.steps.empty())
      throw InputError("empty demonstration: expected at least one step", demo.where);
    task.demonstrations.push_back(std::move(demo));
  }
}

namespace {

// The task of a YAML document; with `plain`, the document is its `rest` and
// the list is its items: nullopt when the document does not have the list's
// key where the split put it (then the text is read whole).
// With `header_only`, the plain list's items are left to the caller and the
// task is not validated (parse_logged_yaml reads them into an event log).
// `text` is the document `root` was read from (a demonstration's places
// are found in it).
std::optional<Task> task_of_yaml(const YAML::Node& root, std::string_view text,
                                 const std::string& file, TaskUse use,
                                 const detail::PlainDemonstrations* plain,
                                 bool header_only = false) {
  if (!root.IsMap()) {
    if (plain != nullptr) return std::nullopt;
    throw InputError(
        "expected a task: a mapping with 'demonstrations' (and optionally name, "
        "threshold, behaviors)",
        root.IsDefined() && !root.IsNull() ? location_of(root, file)
                                           : Location{file, 1, 1});
  }
  Task task;
  task.source = file;
  bool has_demonstrations = false;
  bool has_scene = false;  // sensing needs no demonstrations (docs/sensing.md)
  try {
    for (const auto& entry : root) {
      std::string key = scalar_of(entry.first, file, "a key");
      const YAML::Node& value = entry.second;
      if (key == "name") {
        task.name = scalar_of(value, file, "a name");
      } else if (key == "threshold") {
        task.threshold = parse_threshold(value, file);
      } else if (key == "behaviors") {
        if (!value.IsMap()) fail_at(value, file, "expected a mapping of behavior IDs");
        for (const auto& behavior : value) {
          BehaviorSpec spec = parse_behavior(behavior.first, behavior.second, file);
          if (task.catalogue.find(spec.id) != nullptr) {
            fail_at(behavior.first, file, "behavior '" + spec.id + "' is declared twice");
          }
          task.catalogue.add(std::move(spec));
        }
        task.catalogue_given = true;
      } else if (key == "demonstrations") {
        has_demonstrations = true;
        if (plain != nullptr) {
          if (!value.IsSequence() || value.size() != 0 ||
              entry.first.Mark().line + 1 != plain->key_line)
            return std::nullopt;
          if (!header_only) detail::add_plain_demonstrations(*plain, file, task);
          continue;
        }
        if (!value.IsSequence() || value.size() == 0) {
          fail_at(value, file, "expected a non-empty list of demonstrations");
        }
        for (const auto& item : value) {
          task.demonstrations.push_back(parse_demonstration_node(item, text, file));
        }
      } else if (key == "objects") {
        task.objects = parse_objects(value, file);
      } else if (key == "thesis" || key == "scene") {
        has_scene = has_scene || key == "scene";
        // Read by `precon demo` and the tests (thesis) and by sensing (scene).
      } else if (!read_told_key(key, value, file, task.told)) {
        fail_at(entry.first, file,
                "unknown key '" + key +
                    "' (expected name, threshold, behaviors, objects, demonstrations, "
                    "preconditions, required, optional, alternatives, not_alternatives, "
                    "fits, does_not_fit)");
      }
    }
  } catch (const YAML::Exception& e) {
    throw InputError("invalid task file: " + e.msg,
                     Location{file, e.mark.line + 1, e.mark.column + 1});
  }
  if (plain != nullptr && !has_demonstrations) return std::nullopt;
  if (header_only) return task;
  if (!has_demonstrations && has_scene && use == TaskUse::sensing) return task;
  if (!has_demonstrations) {
    throw InputError(has_scene ? "the task has no 'demonstrations' list (its 'scene' is "
                                 "enough for reading tracking logs, not for this)"
                               : "the task has no 'demonstrations' list",
                     Location{file, 1, 1});
  }
  validate(task);
  return task;
}

}  // namespace

namespace {

// `read` of the plain list when the text has one (plain_demonstrations.hpp):
// nullopt when it has none, or when it is not the document's list, or when
// reading it failed in a text small enough for yaml-cpp to say what its
// reading says (the same error where the split and the document agree:
// every file but a contrived one); beyond that size the error stands.
template <class Read>
auto read_plain(std::string_view text, const std::string& file, Read read)
    -> decltype(read(std::declval<const detail::PlainDemonstrations&>())) {
  std::optional<detail::PlainDemonstrations> plain = detail::split_plain_demonstrations(text);
  if (!plain) return std::nullopt;
  detail::check_text(text, file);  // the lines the list held too
  try {
    return read(*plain);
  } catch (const InputError&) {
    if (text.size() > detail::kMaxYamlTreeBytes) throw;
    return std::nullopt;
  }
}

// Whether a task's header declares parameters or objects, which its
// demonstrations' steps are checked against.
bool declares_parameters(const Task& header) {
  if (!header.objects.empty()) return true;
  const auto& behaviors = header.catalogue.behaviors();
  return std::any_of(behaviors.begin(), behaviors.end(),
                     [](const BehaviorSpec& spec) { return !spec.parameters.empty(); });
}

// Whether some item gives arguments or states (`=` and `[` are nowhere else
// in a plain item).
bool has_parameters(const detail::PlainDemonstrations& plain) {
  return std::any_of(plain.items.begin(), plain.items.end(), [](const detail::PlainItem& item) {
    return item.text.find_first_of("=[") != std::string_view::npos;
  });
}

// parameters_of(task) (event_log.hpp) with the arguments and states moved
// out of `task`, which is not read again: copying each and freeing both was
// a tenth of reading a parameterized file (perf, BM_ReadAndLearnParameterized).
LogParameters take_parameters(Task& task) {
  LogParameters out;
  for (std::size_t d = 0; d < task.demonstrations.size(); ++d) {
    Demonstration& demo = task.demonstrations[d];
    for (std::size_t i = 0; i < demo.steps.size(); ++i) {
      if (!demo.steps[i].arguments.empty())
        out.arguments.push_back(
            LogParameters::StepArguments{d, i, std::move(demo.steps[i].arguments)});
    }
    if (!demo.states.empty())
      out.states.push_back(LogParameters::DemonstrationStates{d, std::move(demo.states)});
  }
  return out;
}

// A validated task as an event log with its arguments and states, `task`
// left without them.
LoggedTask logged_of(Task& task) {
  LoggedTask out;
  out.log = event_log_of(task);
  out.parameters = take_parameters(task);
  out.header = header_of(task);
  return out;
}

// The text through yaml-cpp's node tree, within the size that is read so.
Task tree_task(std::string_view text, const std::string& file, TaskUse use) {
  if (text.size() > detail::kMaxYamlTreeBytes)
    throw InputError(
        "a YAML task file of more than " + byte_size_text(detail::kMaxYamlTreeBytes) +
            " whose demonstrations are not a plain list (one `- STEPS` or "
            "`- \"STEPS\"` a line): write them so, or use the text form or an event log "
            "(docs/formats.md)",
        Location{file, 1, 1});
  return detail::parse_task_yaml_tree(text, file, use);
}

// task_of_yaml of a plain list's header: `plain.rest` without the empty
// lines its items left after the last line that holds something. yaml-cpp
// and the structure check read each of those lines (perf: a thousand of
// them were a tenth of reading a parameterized task), and no line before
// them moves. Should the shorter text be refused, the whole one is read,
// so that an error is the one it always was, at the same place.
std::optional<Task> header_of_plain(const detail::PlainDemonstrations& plain,
                                    const std::string& file, TaskUse use,
                                    bool header_only) {
  const std::string_view rest = plain.rest;
  std::string_view header = rest;
  while (header.size() > 1 && header.back() == '\n' && header[header.size() - 2] == '\n')
    header.remove_suffix(1);
  if (header.size() < rest.size()) {
    try {
      return task_of_yaml(load_checked_yaml(header, file), header, file, use, &plain,
                          header_only);
    } catch (const InputError&) {
      // Read again below, whole.
    }
  }
  return task_of_yaml(load_checked_yaml(rest, file), rest, file, use, &plain, header_only);
}

}  // namespace

Task parse_task_yaml(std::string_view text, const std::string& file, TaskUse use) {
  std::optional<Task> task = read_plain(text, file, [&](const auto& plain) {
    return header_of_plain(plain, file, use, false);
  });
  return task ? std::move(*task) : tree_task(text, file, use);
}

LoggedTask parse_logged_yaml(std::string_view text, const std::string& file) {
  std::optional<LoggedTask> logged =
      read_plain(text, file, [&](const auto& plain) -> std::optional<LoggedTask> {
        std::optional<Task> header = header_of_plain(plain, file, TaskUse::learning, true);
        if (!header) return std::nullopt;
        LoggedTask out;
        if (declares_parameters(*header) || has_parameters(plain)) {
          // Steps that must give arguments: read as Steps, located to the column.
          Task task = std::move(*header);
          detail::add_plain_demonstrations(plain, file, task);
          validate(task);
          return logged_of(task);
        }
        out.header = std::move(*header);
        // A step takes at least two bytes; an item is a demonstration.
        std::size_t bytes = 0;
        for (const detail::PlainItem& item : plain.items) bytes += item.text.size();
        out.log.reserve_steps(bytes / 2 + 1, plain.items.size());
        LogReader reader(out);
        for (const detail::PlainItem& item : plain.items)
          reader.read(item.text, Location{file, item.line, item.column});
        validate_told(out.header.told, out.header.catalogue);
        return out;
      });
  if (logged) return std::move(*logged);
  Task task = tree_task(text, file, TaskUse::learning);
  return logged_of(task);
}

Task detail::parse_task_yaml_tree(std::string_view text, const std::string& file,
                                  TaskUse use) {
  return *task_of_yaml(load_checked_yaml(text, file), text, file, use, nullptr);
}

Task parse_task_text(std::string_view text, const std::string& file) {
  return detail::read_text_task(text, file);
}

bool has_yaml_extension(std::string_view path) {
  return path.ends_with(".yaml") || path.ends_with(".yml");
}

Task parse_task(std::string_view text, const std::string& file) {
  return has_yaml_extension(file) ? parse_task_yaml(text, file)
                                  : parse_task_text(text, file);
}

Task load_task(const std::string& path) { return parse_task(read_file(path), path); }

Task load_sensing_task(const std::string& path) {
  if (!has_yaml_extension(path)) {
    // A model file (JSON) or a plain-text task would be read as step
    // notation and fail on its first character: say what is needed instead.
    bool model = path.ends_with(".json");
    if (!model) {
      std::string text = read_file(path);
      std::size_t first = text.find_first_not_of(" \t\r\n");
      model = first != std::string::npos && text[first] == '{';
    }
    throw InputError(
        std::string(model ? "this is a model file" : "this is a plain-text task") +
            "; sensing needs the YAML task (.yaml or .yml) with a 'scene:' block "
            "(docs/sensing.md)",
        Location{path, 0, 0});
  }
  return parse_task_yaml(read_file(path), path, TaskUse::sensing);
}

}  // namespace precon
