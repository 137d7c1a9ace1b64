// What was learned of parameters, the world and "all of them" as JSON
// (explain --format json's "parameters"; docs/parameters.md).
#pragma once

#include <nlohmann/json.hpp>

#include "precon/learn/parameters.hpp"

namespace precon::detail {

// {"lines": [describe_parameters' words], "parameters": [...], "quantifiers":
// [...], "choices": [...]}: every rule with its evidence numbers.
[[nodiscard]] nlohmann::json parameters_json(const ParameterModel& model, const Task& header);

}  // namespace precon::detail
