#include "precon/task/parameters.hpp"

#include <algorithm>

#include "task/step_reading.hpp"
#include "util/ascii.hpp"
#include "util/strings.hpp"

namespace precon {

std::optional<Amount> attribute_number(std::string_view value) {
  return Amount::parse(value);
}

namespace {

const WorldObject* declared(const std::vector<WorldObject>& objects, std::string_view name) {
  for (const auto& object : objects) {
    if (object.name == name) return &object;
  }
  return nullptr;
}

// An object entering the world: its declared attributes, then what was recorded.
void overlay(WorldState& world, const std::vector<WorldObject>& objects,
             const ObjectState& recorded) {
  auto it = world.find(recorded.object);
  if (it == world.end()) {
    const WorldObject* object = declared(objects, recorded.object);
    it = world.emplace(recorded.object, object ? object->attributes : Attributes{}).first;
  }
  for (const auto& [key, value] : recorded.attributes) it->second[key] = value;
}

}  // namespace

WorldState initial_state(const std::vector<WorldObject>& objects,
                         const std::vector<StepState>& states) {
  WorldState world;
  if (!states.empty() && states.front().step == 0) {
    for (const auto& recorded : states.front().objects) overlay(world, objects, recorded);
    return world;
  }
  for (const auto& object : objects) world.emplace(object.name, object.attributes);
  return world;
}

void apply_state(WorldState& world, const std::vector<WorldObject>& objects,
                 const StepState& state) {
  for (const auto& recorded : state.objects) overlay(world, objects, recorded);
}

WorldState state_before(const std::vector<WorldObject>& objects,
                        const std::vector<StepState>& states, std::size_t step) {
  WorldState world = initial_state(objects, states);
  for (const auto& state : states) {
    if (state.step == 0) continue;  // the scene: initial_state read it
    if (state.step > step) break;
    apply_state(world, objects, state);
  }
  return world;
}

const std::string* attribute_of(const WorldState& world, std::string_view object,
                                std::string_view attribute) {
  auto it = world.find(object);
  if (it == world.end()) return nullptr;
  auto value = it->second.find(attribute);
  return value == it->second.end() ? nullptr : &value->second;
}

bool matches(const Attributes& attributes, const Attributes& category) {
  for (const auto& [key, value] : category) {
    auto it = attributes.find(key);
    if (it == attributes.end() || it->second != value) return false;
  }
  return true;
}

bool is_valid_object_name(std::string_view name) {
  if (name.empty() || !detail::is_id_start(name.front())) return false;
  for (char c : name) {
    if (!detail::is_id_char(c)) return false;
  }
  return true;
}

bool is_valid_attribute_value(std::string_view value) {
  if (value.empty()) return false;
  for (char c : value) {
    if (!detail::is_id_char(c) && c != '.' && c != '/' && c != '+' && c != '-') return false;
  }
  return true;
}

namespace {

std::size_t identifier_end(std::string_view text, std::size_t pos) {
  if (pos >= text.size() || !detail::is_id_start(text[pos])) return pos;
  while (pos < text.size() && detail::is_id_char(text[pos])) ++pos;
  return pos;
}

// One item "OBJ" or "OBJ.ATTR=VALUE" at text[begin, end) into `out`.
void read_state_item(std::string_view text, std::size_t begin, std::size_t end,
                     const Location& start, std::vector<ObjectState>& out) {
  const std::string_view item = text.substr(begin, end - begin);
  auto fail = [&](std::size_t at, const std::string& message) {
    throw InputError(message, detail::shifted(start, begin + at));
  };
  const std::size_t name_end = identifier_end(item, 0);
  if (name_end == 0)
    fail(0, "expected an object's name (a letter, then letters, digits or '_') in the "
            "state, found '" + character_at(item, 0) + "'");
  const std::string_view object = item.substr(0, name_end);
  // An object's items are usually side by side ("t1.empty=true t1.size=2"):
  // the last object first, then the others.
  auto known = !out.empty() && out.back().object == object
                   ? out.end() - 1
                   : std::find_if(out.begin(), out.end(), [&](const ObjectState& o) {
                       return o.object == object;
                     });
  if (known == out.end()) {
    // Made in place: a temporary moved in was one more ObjectState an object.
    ObjectState& added = out.emplace_back();
    added.object.assign(object);
    added.where = detail::shifted(start, begin);
    known = out.end() - 1;
  }
  if (name_end == item.size()) return;
  if (item[name_end] != '.')
    fail(name_end, "expected '.' and an attribute (" + std::string(object) +
                       ".ATTR=VALUE) or a space after the object's name, found '" +
                       character_at(item, name_end) + "'");
  const std::size_t attribute_end = identifier_end(item, name_end + 1);
  if (attribute_end == name_end + 1)
    fail(name_end + 1, "expected an attribute's name after '" + std::string(object) + ".'");
  const std::string_view attribute =
      item.substr(name_end + 1, attribute_end - name_end - 1);
  if (attribute_end == item.size() || item[attribute_end] != '=')
    fail(attribute_end, "expected '=' and a value after '" + std::string(object) + "." +
                            std::string(attribute) + "'");
  const std::string_view value = item.substr(attribute_end + 1);
  if (!is_valid_attribute_value(value))
    fail(attribute_end + 1,
         "invalid value '" + printable(value) + "' for " + std::string(object) + "." +
             std::string(attribute) +
             ": expected letters, digits or '_ . / + -' (true, blue, 0.4, box)");
  // One walk of the map: where the attribute is, or goes.
  const auto place = known->attributes.lower_bound(attribute);
  if (place != known->attributes.end() && place->first == attribute)
    fail(0, std::string(object) + "." + std::string(attribute) +
                " is given twice in one state");
  known->attributes.emplace_hint(place, std::string(attribute), std::string(value));
}

// The objects a state's text names, at most when its items are apart by
// one space each (as format_state writes them): its items. Room for them up
// front, so that no ObjectState (a string, a map and a location) is moved as
// the vector grows (callgrind: the moves were a sixth of reading a state).
// The spaces are counted by one vectorized pass: a loop that told one
// object's items apart, exact, cost more than the moves. Other spacing only
// makes it a guess, never wrong; the room left over is at most an
// ObjectState for each attribute after an object's first, beside the map
// node that attribute holds anyway. An item and its space take two bytes:
// a text of spaces gets no more room than one of one-letter objects.
std::size_t objects_at_most(std::string_view text) {
  const auto spaces = static_cast<std::size_t>(std::count(text.begin(), text.end(), ' '));
  return std::min(spaces + 1, text.size() / 2 + 1);
}

}  // namespace

std::vector<ObjectState> parse_state(std::string_view text, const Location& start) {
  std::vector<ObjectState> out;
  out.reserve(objects_at_most(text));
  std::size_t pos = 0;
  while (true) {
    while (pos < text.size() && detail::is_space(text[pos])) ++pos;
    if (pos >= text.size()) break;
    std::size_t end = pos;
    while (end < text.size() && !detail::is_space(text[end])) ++end;
    read_state_item(text, pos, end, start, out);
    pos = end;
  }
  return out;
}

std::vector<ObjectState> parse_told_state(std::string_view text, const Location& start) {
  const std::size_t first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos || text[first] != '[') return parse_state(text, start);
  const std::size_t close = text.rfind(']');
  if (close == std::string_view::npos || close < first ||
      text.find_first_not_of(" \t", close + 1) != std::string_view::npos)
    throw InputError("expected the state to end with ']'", Location{start.file, start.line, 0});
  return parse_state(text.substr(first + 1, close - first - 1),
                     detail::shifted(start, first + 1));
}

std::string format_state(const std::vector<ObjectState>& objects) {
  std::string out;
  for (const auto& object : objects) {
    if (object.attributes.empty()) {
      if (!out.empty()) out += ' ';
      out += object.object;
      continue;
    }
    for (const auto& [key, value] : object.attributes) {
      if (!out.empty()) out += ' ';
      out += object.object;
      out += '.';
      out += key;
      out += '=';
      out += value;
    }
  }
  return out;
}

}  // namespace precon
