// Beyond the thesis (its Chapter 5, issue 36): behaviors with parameters,
// the objects of the world they are about, and the state of that world
// before each step (docs/parameters.md).
//
//   behaviors:
//     Clean: {parameters: {toy: object}}
//     Push:  {parameters: {chair: object, distance: {number: cm}}}
//   objects:
//     blue_toy: {kind: toy, color: blue}
//   demonstrations:
//     - Clean(toy=blue_toy) Push(chair=chair_1, distance=10)
//
// A task without parameters, objects or states has every field below empty,
// and everything precon writes for it is what it wrote before these existed.
//
// Private: include "precon/task/task.hpp", which includes this
// (docs/development.md, "The public API").
#pragma once
// IWYU pragma: private, include "precon/task/task.hpp"

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "precon/task/amount.hpp"
#include "precon/util/error.hpp"

namespace precon {

// An object's attributes, "color: blue", "empty: true", "in: box",
// "distance: 0.4": by key, each one value. A relation ("toy_2 in box") is an
// attribute whose value names another object. A value that reads as an
// Amount (0.4, 1/2) also compares as a number (attribute_number).
using Attributes = std::map<std::string, std::string, std::less<>>;

// The number an attribute's value reads as (exact, non-negative: a
// distance, a count), or nullopt.
[[nodiscard]] std::optional<Amount> attribute_number(std::string_view value);

// One argument of a step: "toy=blue_toy", "distance=10". `value` is the text
// as written (an object's name or a number); `number` is the number it
// reads as, for a number parameter (set by validate(), from the text).
struct Argument {
  std::string name;
  std::string value;
  std::optional<Amount> number{};
  Location where{};  // for messages; not compared

  friend bool operator==(const Argument& a, const Argument& b) {
    return a.name == b.name && a.value == b.value;
  }
};

enum class ParameterKind {
  object,  // the value names one of the task's objects
  number,  // the value is a number in the parameter's unit
};

// A parameter a behavior takes, declared in the catalogue:
//   toy: object                      any object
//   toy: {object: {kind: toy}}       an object whose attributes include these
//   distance: {number: cm}           a number in centimetres
struct ParameterSpec {
  std::string name;
  ParameterKind kind = ParameterKind::object;
  Attributes category{};  // object: what every value's attributes include
  std::string unit{};     // number: its unit (may be empty)
  Location where{};
};

// One of the task's objects, `objects:` in the task file: what it is, with
// the attributes that do not change (kind, color).
struct WorldObject {
  std::string name;
  Attributes attributes{};
  Location where{};
};

// What was sensed or told of one object before a step: these attributes
// replace the ones it had (others stay).
struct ObjectState {
  std::string object;
  Attributes attributes{};
  Location where{};
};

// The state recorded before step `step` of a demonstration. The one before
// step 0 is the demonstration's scene: when it is given, the objects present
// are exactly those it lists (with their declared attributes under these);
// without it, every object of the task is present.
struct StepState {
  std::size_t step = 0;
  std::vector<ObjectState> objects{};
  Location where{};
};

// The world at one moment: the objects present, each with its attributes
// (declared ones overlaid by the states recorded so far).
using WorldState = std::map<std::string, Attributes, std::less<>>;

// The world before step 0 of a demonstration with these states (sorted by
// step), over the task's objects.
[[nodiscard]] WorldState initial_state(const std::vector<WorldObject>& objects,
                                       const std::vector<StepState>& states);

// Applies what was recorded before one step: each object's attributes
// replaced by the given ones (an object not present yet becomes present,
// with its declared attributes under them).
void apply_state(WorldState& world, const std::vector<WorldObject>& objects,
                 const StepState& state);

// The world before step `step` (0 ≤ step ≤ step count): the initial state with
// every state recorded up to and including the one before `step` applied.
[[nodiscard]] WorldState state_before(const std::vector<WorldObject>& objects,
                                      const std::vector<StepState>& states,
                                      std::size_t step);

// The value of `object`'s `attribute` in `world`, or nullptr.
[[nodiscard]] const std::string* attribute_of(const WorldState& world,
                                              std::string_view object,
                                              std::string_view attribute);

// Whether `attributes` include every pair of `category`.
[[nodiscard]] bool matches(const Attributes& attributes, const Attributes& category);

// The state notation (docs/formats.md), without its brackets:
// "t1 t2 box.open=true bowl_2.empty=false". Items are separated by spaces;
// `OBJ` alone says the object is present, `OBJ.ATTR=VALUE` gives one of its
// attributes. The items of one object make one ObjectState, in the order
// objects are first named. `start` is where the text begins in its file;
// errors (InputError) point at the offending item.
[[nodiscard]] std::vector<ObjectState> parse_state(std::string_view text,
                                                   const Location& start = {});
// A state told on its own (run --world, serve's observe, Python's
// observe): the notation with its brackets or without them, "[t1
// box.open=true]" or "t1 box.open=true". An unclosed '[' is an InputError
// "expected the state to end with ']'" (no column); the items' errors are
// parse_state's, their columns in `text`.
[[nodiscard]] std::vector<ObjectState> parse_told_state(std::string_view text,
                                                        const Location& start = {});
// What parse_state reads back: each object in order, as `OBJ` when it has no
// attribute, else as `OBJ.ATTR=VALUE` for each attribute.
[[nodiscard]] std::string format_state(const std::vector<ObjectState>& objects);

// Whether `name` is an object's or an attribute's name: a letter, then
// letters, digits or '_'.
[[nodiscard]] bool is_valid_object_name(std::string_view name);
// Whether `value` can be an attribute's value in the state notation: one or
// more letters, digits or `_ . / + -`.
[[nodiscard]] bool is_valid_attribute_value(std::string_view value);

}  // namespace precon
