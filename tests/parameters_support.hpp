// Building parameter specs in code, for the tests of issue 36 (learning,
// execution, exports) that build their tasks without the notation.
#pragma once

#include <string>
#include <utility>

#include <vector>

#include "precon/task/catalogue.hpp"
#include "precon/task/parameters.hpp"

namespace precon::test {

// Clean's toy taken twice, blue_small and yellow_big, among four toys of
// three colors and three sizes: a category the demonstrations leave
// undetermined (of the color or of the size), so precon asks about an
// object of it ("Would blue_medium do as Clean's toy?"; issue 36).
inline constexpr const char* kToysOfAnUndeterminedCategory =
    "behaviors:\n"
    "  Clean: {parameters: {toy: {object: {kind: toy}}}}\n"
    "objects:\n"
    "  blue_small: {kind: toy, color: blue, size: small}\n"
    "  yellow_big: {kind: toy, color: yellow, size: big}\n"
    "  red_small: {kind: toy, color: red, size: small}\n"
    "  blue_medium: {kind: toy, color: blue, size: medium}\n"
    "demonstrations:\n"
    "  - Clean(toy=blue_small)\n"
    "  - Clean(toy=yellow_big)\n";

inline ParameterSpec object_parameter(const std::string& name, Attributes category = {}) {
  ParameterSpec p;
  p.name = name;
  p.kind = ParameterKind::object;
  p.category = std::move(category);
  return p;
}

inline ParameterSpec number_parameter(const std::string& name, const std::string& unit) {
  ParameterSpec p;
  p.name = name;
  p.kind = ParameterKind::number;
  p.unit = unit;
  return p;
}

// A behavior that does one step of 1 and takes these parameters.
inline BehaviorSpec behavior(const std::string& id, std::vector<ParameterSpec> parameters = {}) {
  BehaviorSpec b;
  b.id = id;
  b.amounts = {Amount(1)};
  b.parameters = std::move(parameters);
  return b;
}

// One of the task's objects.
inline WorldObject object(const std::string& name, Attributes attributes) {
  WorldObject o;
  o.name = name;
  o.attributes = std::move(attributes);
  return o;
}

}  // namespace precon::test
