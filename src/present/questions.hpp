// The teacher's questions (learn/questions.hpp) as JSON and as text: what
// `precon ask --format json`, serve's `questions` op, the web page and
// Python show (docs/constraints.md, "Questions").
// Private to precon (src/): not installed, not part of the public API.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "precon/learn/questions.hpp"

namespace precon {

// {"kind", "behavior", "instance", "text", "score", "decides",
//  "candidates": [{"behavior", "instance", "holds", "together", "strength",
//  "required"}], "demonstrations", "of", "evidence": [...]}.
[[nodiscard]] nlohmann::json question_json(const Question& q);
// The first `max` questions (all when max is 0), in rank order.
[[nodiscard]] nlohmann::json questions_json(const std::vector<Question>& questions,
                                            std::size_t max = 0);
// "1. What must be done before P? (decides 3 orders)" and its evidence,
// indented, per question.
[[nodiscard]] std::string questions_text(const std::vector<Question>& questions,
                                         std::size_t max = 0);

}  // namespace precon
