// Reading YAML nodes with precise error locations (1-based line and column).
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

#include "precon/util/error.hpp"

namespace precon::detail {

inline Location location_of(const YAML::Node& node, const std::string& file) {
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return Location{file, 0, 0};
  return Location{file, mark.line + 1, mark.column + 1};
}

[[noreturn]] inline void fail_at(const YAML::Node& node, const std::string& file,
                                 const std::string& message) {
  throw InputError(message, location_of(node, file));
}

// The node's text; an error naming `what` when it is a list or a mapping.
inline std::string scalar_of(const YAML::Node& node, const std::string& file,
                             const std::string& what) {
  if (!node.IsScalar()) fail_at(node, file, "expected " + what + " as a single value");
  return node.Scalar();
}

}  // namespace precon::detail
