// The output of `precon eval`: an EvaluationReport (exec/evaluate.hpp) in
// words and as JSON (docs/cli.md, "precon eval").
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "exec/evaluate.hpp"

namespace precon {

// A summary line, what rejected held-out demonstrations, the learning curve
// as a table, and a one-line verdict.
[[nodiscard]] std::string eval_text(const EvaluationReport& report);
// {"demonstrations", "sampled", "held_out", "modes", "learning_curve",
//  "constraints", "constraint_details", "verdict", "advice", ...}.
[[nodiscard]] nlohmann::json eval_json(const EvaluationReport& report);

}  // namespace precon
