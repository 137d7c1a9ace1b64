#include "present/questions.hpp"

#include <cmath>

#include "util/strings.hpp"

namespace precon {
namespace {}  // namespace

nlohmann::json question_json(const Question& q) {
  nlohmann::json candidates = nlohmann::json::array();
  for (const auto& c : q.candidates) {
    candidates.push_back({{"behavior", c.behavior},
                          {"instance", c.instance},
                          {"holds", c.holds},
                          {"together", c.together},
                          {"strength", rounded_strength(c.strength)},
                          {"required", c.required}});
  }
  nlohmann::json out = {{"kind", question_kind_name(q.kind)},
                        {"behavior", q.behavior},
                        {"instance", q.instance},
                        {"text", q.text()},
                        {"score", rounded_strength(q.score)},
                        {"decides", q.decides},
                        {"candidates", candidates},
                        {"evidence", q.evidence()}};
  if (q.kind == QuestionKind::required) {
    out["demonstrations"] = q.demonstrations;
    out["of"] = q.of;
  }
  return out;
}

nlohmann::json questions_json(const std::vector<Question>& questions, std::size_t max) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < questions.size() && (max == 0 || i < max); ++i)
    out.push_back(question_json(questions[i]));
  return out;
}

std::string questions_text(const std::vector<Question>& questions, std::size_t max) {
  std::string out;
  for (std::size_t i = 0; i < questions.size() && (max == 0 || i < max); ++i) {
    const Question& q = questions[i];
    out += std::to_string(i + 1) + ". " + q.text() + " (decides " +
           std::to_string(q.decides) +
           (q.kind == QuestionKind::required ? " constraint" : " candidate order") +
           (q.decides == 1 ? "" : "s") + ")\n";
    for (const auto& line : q.evidence()) out += "   " + line + "\n";
  }
  if (out.empty())
    out =
        "Nothing to ask: the demonstrations and the told facts decide every candidate.\n";
  return out;
}

}  // namespace precon
