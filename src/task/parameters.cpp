#include "precon/task/parameters.hpp"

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

}  // namespace precon
