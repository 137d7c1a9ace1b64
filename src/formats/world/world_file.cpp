// Reading a world file (world_file.hpp).
#include "formats/world/world_file.hpp"

#include <yaml-cpp/yaml.h>

#include <string>
#include <utility>
#include <vector>

#include "formats/task_file/yaml_checks.hpp"
#include "formats/task_file/yaml_support.hpp"
#include "precon/task/demonstration.hpp"
#include "precon/util/error.hpp"
#include "util/files.hpp"
#include "util/text_checks.hpp"

namespace precon {
namespace {

using detail::fail_at;
using detail::location_of;
using detail::scalar_of;

// An object the world names must be one of the task's, when it declares any.
void check_declared(const Task& header, const std::string& object,
                    const Location& where) {
  if (!is_valid_object_name(object))
    throw InputError(
        "'" + object +
            "' is not an object name (letters, digits and '_', starting with "
            "a letter)",
        where);
  if (header.objects.empty()) return;
  for (const WorldObject& declared : header.objects)
    if (declared.name == object) return;
  throw InputError("unknown object '" + object +
                       "' (the task's objects are declared in its "
                       "`objects:`)",
                   where);
}

ObjectState& state_of(StepState& scene, const std::string& object,
                      const Location& where) {
  for (ObjectState& state : scene.objects)
    if (state.object == object) return state;
  return scene.objects.emplace_back(ObjectState{object, {}, where});
}

// The place of byte `offset` of `text`, which starts at line 1, column 1.
Location place_of(std::string_view text, std::size_t offset, const std::string& file) {
  Location at{file, 1, 1};
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++at.line;
      at.column = 1;
    } else {
      ++at.column;
    }
  }
  return at;
}

// "[t1 t2 box.open=true]": the state notation (parse_state) in brackets.
StepState state_notation(std::string_view text, const std::string& file,
                         const Task& header) {
  const std::size_t open = text.find('[');
  const std::size_t close = text.find(']', open);
  if (close == std::string_view::npos)
    throw InputError("expected ']' to end the state", place_of(text, text.size(), file));
  if (text.find_first_not_of(" \t\r\n", close + 1) != std::string_view::npos)
    throw InputError("expected nothing after the state's ']'",
                     place_of(text, text.find_first_not_of(" \t\r\n", close + 1), file));
  StepState scene;
  scene.where = place_of(text, open, file);
  scene.objects = parse_state(text.substr(open + 1, close - open - 1),
                              place_of(text, open + 1, file));
  for (const ObjectState& object : scene.objects)
    check_declared(header, object.object, object.where);
  return scene;
}

// {blue_toy: {color: blue}, box: }: each key an object present.
StepState yaml_world(std::string_view text, const std::string& file, const Task& header) {
  detail::check_nesting(text, file);
  detail::check_yaml_structure(text, file);
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw detail::yaml_syntax_error(e, text, file);
  }
  if (!root.IsMap())
    fail_at(root, file,
            "expected a world: a mapping of the objects present to their attributes "
            "(blue_toy: {color: blue}), or a state in brackets ([blue_toy box])");
  StepState scene;
  scene.where = location_of(root, file);
  for (const auto& entry : root) {
    std::string object = scalar_of(entry.first, file, "an object's name");
    Location at = location_of(entry.first, file);
    check_declared(header, object, at);
    ObjectState& state = state_of(scene, object, at);
    const YAML::Node& attributes = entry.second;
    if (attributes.IsNull()) continue;
    if (!attributes.IsMap())
      fail_at(attributes, file,
              "expected the attributes of '" + object +
                  "' as a mapping (color: blue), or nothing");
    for (const auto& attribute : attributes) {
      std::string key = scalar_of(attribute.first, file, "an attribute's name");
      if (!is_valid_object_name(key))
        fail_at(attribute.first, file, "'" + key + "' is not an attribute name");
      if (attribute.second.IsNull())
        fail_at(attribute.second, file,
                "attribute '" + key + "' of '" + object + "' has no value");
      state.attributes[key] = scalar_of(attribute.second, file, "an attribute's value");
    }
  }
  return scene;
}

bool is_state_notation(std::string_view text) {
  std::size_t first = text.find_first_not_of(" \t\r\n");
  return first != std::string_view::npos && text[first] == '[';
}

}  // namespace

StepState parse_world(std::string_view text, const std::string& file,
                      const Task& header) {
  detail::check_text(text, file);
  text = detail::without_bom(text);
  return is_state_notation(text) ? state_notation(text, file, header)
                                 : yaml_world(text, file, header);
}

StepState load_world(const std::string& path, const Task& header) {
  return parse_world(read_file(path), path, header);
}

WorldState world_of(const Task& header, const std::optional<StepState>& scene) {
  if (!scene) return initial_state(header.objects, {});
  return initial_state(header.objects, {*scene});
}

}  // namespace precon
