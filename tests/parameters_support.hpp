// Building parameter specs in code, for the tests of issue 36 (learning,
// execution, exports) that build their tasks without the notation.
#pragma once

#include <string>
#include <utility>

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

}  // namespace precon::test
