// `precon explain`: the constraint model (learn/constraints.hpp) in plain
// words and as JSON (docs/constraints.md).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "precon/learn/fwd.hpp"

namespace precon {

// Plain words, one finding per line, grouped by generalization class.
[[nodiscard]] std::string explain_text(const Model& model, const Constraints& c);
// {"class", "removed", "units", "instances", "precedence", "fixed_positions",
//  "dropped", ...}; docs/constraints.md.
[[nodiscard]] nlohmann::json explain_json(const Model& model, const Constraints& c);

// The same, with what was learned of parameters, the world and "all of
// them" (learn/parameters.hpp) for a task that has any (Model::
// has_parameters): a section `parameters, the world and "all of them":`
// after the rest, and "parameters" in the JSON (docs/parameters.md). For a
// task without, what the two above give.
[[nodiscard]] std::string explain_text(const Model& model, const Constraints& c,
                                       const ParameterModel& parameters);
[[nodiscard]] nlohmann::json explain_json(const Model& model, const Constraints& c,
                                          const ParameterModel& parameters);

}  // namespace precon
