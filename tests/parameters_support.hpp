// Building parameter specs in code, for the tests of issue 36 (learning,
// execution, exports) that build their tasks without the notation.
#pragma once

#include <string>
#include <utility>

#include <vector>

#include "precon/task/catalogue.hpp"
#include "precon/task/parameters.hpp"

namespace precon::test {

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
