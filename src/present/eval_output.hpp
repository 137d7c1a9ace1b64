// The output of `precon eval`: an EvaluationReport (exec/evaluate.hpp) in
// words and as JSON (docs/cli.md, "precon eval").
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "exec/evaluate.hpp"
#include "exec/evaluate_parameters.hpp"

namespace precon {

// A summary line, what rejected held-out demonstrations, the learning curve
// as a table, and a one-line verdict.
[[nodiscard]] std::string eval_text(const EvaluationReport& report);
// {"demonstrations", "sampled", "held_out", "modes", "learning_curve",
//  "constraints", "constraint_details", "verdict", "advice", ...}.
[[nodiscard]] nlohmann::json eval_json(const EvaluationReport& report);

// For a task with parameters (docs/parameters.md, "How eval judges the
// rules"): a line per parameter, quantifier and behavior choice, "predicted
// X of Y held-out choices (most frequent value: Z)", then the sums by kind;
// "" when `parameters` is empty.
[[nodiscard]] std::string eval_parameters_text(const ParameterEvaluation& parameters);
// {"held_out", "predictions": [{"kind", "subject", "behavior", "parameter",
// "options", "of", "predicted", "most_frequent"}], "by_kind": {KIND: {"of",
// "predicted", "most_frequent"}}}: eval's JSON "parameters".
[[nodiscard]] nlohmann::json eval_parameters_json(const ParameterEvaluation& parameters);

}  // namespace precon
