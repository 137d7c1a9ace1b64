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

}  // namespace precon
