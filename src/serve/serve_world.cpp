// The world and the arguments over `precon serve` (issue 36; docs/protocol.md,
// "Parameters and the world"): a step's arguments in requests and replies,
// a scene or a sensed state as JSON or in the state notation, and the
// `observe` op that gives the session its world.
#include <string>
#include <utility>
#include <vector>

#include "formats/json/json.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/task.hpp"
#include "serve/serve_ops.hpp"

namespace precon {
namespace {

using nlohmann::json;

std::string quoted(const std::string& text) {
  return json(text).dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string dumped(const json& value) {
  return value.dump(-1, ' ', false, json::error_handler_t::replace);
}

// An InputError of a field's text as the protocol says it: the field, the
// message and the column (the text is one line).
ProtocolError field_error(const std::string& key, const Error& e) {
  const std::string column =
      e.where().column > 0 ? " (column " + std::to_string(e.where().column) + ")" : "";
  return ProtocolError(quoted(key) + ": " + e.message() + column);
}

// An object a request names must be one of the task's, when it declares any
// (as a world file's must).
void check_object(const std::string& key, const Task& header, const std::string& object) {
  if (!is_valid_object_name(object))
    throw ProtocolError(quoted(key) + ": " + quoted(object) +
                        " is not an object name (letters, digits and '_', starting with "
                        "a letter)");
  if (header.objects.empty()) return;
  for (const WorldObject& declared : header.objects)
    if (declared.name == object) return;
  throw ProtocolError(quoted(key) + ": unknown object " + quoted(object) +
                      " (the task's objects are declared in its `objects:`)");
}

// An attribute's value as JSON gives it: a string, a number, true or false.
std::string attribute_value(const std::string& key, const std::string& object,
                            const std::string& attribute, const json& value) {
  std::string text;
  if (value.is_string()) {
    text = value.get<std::string>();
  } else if (value.is_boolean()) {
    text = value.get<bool>() ? "true" : "false";
  } else if (value.is_number()) {
    text = value.dump();
  }
  if (text.empty() || !is_valid_attribute_value(text))
    throw ProtocolError(quoted(key) + ": " + object + "." + attribute +
                        ": expected a value (a word, a number, true or false), got " +
                        dumped(value));
  return text;
}

// {"blue_toy": {"color": "blue"}, "box": null}: the objects named, in the
// order of their names (JSON objects have no order), each with the
// attributes given.
std::vector<ObjectState> mapping_objects(const std::string& key, const Task& header,
                                         const json& mapping) {
  std::vector<ObjectState> objects;
  for (const auto& [object, attributes] : mapping.items()) {
    check_object(key, header, object);
    ObjectState state{object, {}, {}};
    if (!attributes.is_null()) {
      if (!attributes.is_object())
        throw ProtocolError(quoted(key) + ": expected the attributes of " + quoted(object) +
                            " as an object {\"color\": \"blue\"}, or null, got " +
                            dumped(attributes));
      for (const auto& [attribute, value] : attributes.items()) {
        if (!is_valid_object_name(attribute))
          throw ProtocolError(quoted(key) + ": " + quoted(attribute) +
                              " is not an attribute name");
        state.attributes[attribute] = attribute_value(key, object, attribute, value);
      }
    }
    objects.push_back(std::move(state));
  }
  return objects;
}

// The state notation, with its brackets or without them: "[t1 box.open=true]"
// or "t1 box.open=true".
std::vector<ObjectState> notation_objects(const std::string& key, const Task& header,
                                          const std::string& text) {
  std::vector<ObjectState> objects;
  try {
    objects = parse_told_state(text, Location{"", 1, 1});
  } catch (const Error& e) {
    throw field_error(key, e);
  }
  for (const ObjectState& object : objects) check_object(key, header, object.object);
  return objects;
}

const std::string kStateExample =
    "such as \"[blue_toy box.open=true]\" or {\"blue_toy\": {\"color\": \"blue\"}}";

std::vector<ObjectState> request_objects(const json& request, const std::string& key,
                                         const Task& header) {
  const json& value = request_field(request, key);
  if (value.is_string()) return notation_objects(key, header, value.get<std::string>());
  if (value.is_object()) return mapping_objects(key, header, value);
  throw ProtocolError(quoted(key) + ": expected a state " + kStateExample + ", got " +
                      dumped(value));
}

// An argument's value as JSON gives it: an object's name, or a number (as a
// JSON number or a string such as "1/2").
Argument request_argument(const std::string& key, const std::string& name,
                          const json& value) {
  if (!is_valid_behavior_id(name))
    throw ProtocolError(quoted(key) + ": " + quoted(name) +
                        " is not a parameter's name (a letter, then letters, digits or "
                        "'_')");
  Argument argument{name, {}};
  if (value.is_number()) {
    try {
      argument.number = amount_from_json(value);
    } catch (const Error& e) {
      throw ProtocolError(quoted(key) + ": " + name + ": " + e.message());
    }
    argument.value = argument.number->to_string();
    return argument;
  }
  if (value.is_string()) {
    argument.value = value.get<std::string>();
    argument.number = Amount::parse(argument.value);
    if (argument.number || is_valid_object_name(argument.value)) return argument;
  }
  throw ProtocolError(quoted(key) + ": " + name +
                      ": expected an object's name or a number, got " + dumped(value));
}

}  // namespace

std::vector<Argument> request_arguments(const json& step, const std::string& key) {
  std::vector<Argument> arguments;
  const json& value = request_field(step, "arguments");
  if (!value.is_object())
    throw ProtocolError(quoted(key) +
                        ": expected \"arguments\" as an object such as {\"toy\": "
                        "\"blue_toy\", \"distance\": 10}, got " +
                        dumped(value));
  for (const auto& [name, item] : value.items())
    arguments.push_back(request_argument(key, name, item));
  return arguments;
}

json arguments_json(const std::vector<Argument>& arguments) {
  json out = json::object();
  for (const Argument& a : arguments) {
    std::optional<Amount> number = a.number ? a.number : Amount::parse(a.value);
    out[a.name] = number ? amount_json(*number) : json(a.value);
  }
  return out;
}

StepState request_state(const json& request, const std::string& key, const Task& header) {
  StepState state;
  state.objects = request_objects(request, key, header);
  return state;
}

json world_json(const WorldState& world) {
  json out = json::object();
  for (const auto& [object, attributes] : world) {
    json fields = json::object();
    for (const auto& [key, value] : attributes) fields[key] = value;
    out[object] = std::move(fields);
  }
  return out;
}

}  // namespace precon

namespace precon::detail {

using nlohmann::json;

// {"op": "observe", "world": SCENE} or {"op": "observe", "state": STATE}:
// the session's world becomes the scene (exactly the objects it names
// present, each with its declared attributes under the ones given), or has
// the state applied over it (as a state recorded before a step is: each
// object named gets the attributes given, the others stay). The reply is
// the world now.
json op_observe(ServeSession& serve, const json& request) {
  const Task& header = serve.model().header();
  const bool scene = request.contains("world");
  if (scene == request.contains("state"))
    throw ProtocolError("observe: expected \"world\" (the objects present) or \"state\" "
                        "(what changed), one of them");
  StepState given = request_state(request, scene ? "world" : "state", header);
  WorldState world;
  if (scene) {
    world = initial_state(header.objects, {given});
  } else {
    world = std::as_const(serve).session().world();
    apply_state(world, header.objects, given);
  }
  serve.session().observe(std::move(world));
  return {{"world", world_json(std::as_const(serve).session().world())}};
}

}  // namespace precon::detail
