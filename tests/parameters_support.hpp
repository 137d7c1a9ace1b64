// Building parameter specs in code, for the tests of issue 36 (learning,
// execution, exports) that build their tasks without the notation.
#pragma once

#include <string>
#include <utility>

#include <vector>

#include "precon/task/catalogue.hpp"
#include "precon/learn/parameters.hpp"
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

// The widenings by one step of `category` that could take in an object of
// attributes `a`, as docs/parameters.md ("Asking the teacher") states them:
// its narrowed attribute taken to a's value too; an attribute of its shared
// ones taken to its value and a's (when none is narrowed), or dropped. The
// oracle of the tests of the category questions.
inline std::vector<Category> widened_by_one_step(const Category& category,
                                                 const Attributes& a) {
  std::vector<Category> out;
  if (!category.varying.empty() && a.count(category.varying) != 0) {
    Category c = category;
    c.values.push_back(a.at(category.varying));
    out.push_back(c);
  }
  for (const auto& [key, value] : category.shared) {
    Category dropped = category;
    dropped.shared.erase(key);
    if (category.varying.empty() && a.count(key) != 0) {
      Category c = dropped;
      c.varying = key;
      c.values = {value, a.at(key)};
      out.push_back(c);
    }
    out.push_back(dropped);
  }
  return out;
}

}  // namespace precon::test
