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
  if (q.kind == QuestionKind::required || q.kind == QuestionKind::alternatives) {
    out["demonstrations"] = q.demonstrations;
    out["of"] = q.of;
  }
  if (q.kind == QuestionKind::alternatives) {
    nlohmann::json options = nlohmann::json::array();
    for (std::size_t i = 0; i < q.options.size(); ++i)
      options.push_back({{"behavior", q.options[i]},
                         {"instance", q.option_instances[i]},
                         {"demonstrations", q.option_demonstrations[i]}});
    out["options"] = std::move(options);
    out["choice"] = q.learned_choice;
    out["probability"] = rounded_strength(q.probability);
  }
  if (q.kind == QuestionKind::category) {
    out["parameter"] = q.parameter;
    out["object"] = q.object;
    out["seen"] = q.seen;
    out["probability"] = rounded_strength(q.probability);
    nlohmann::json hypotheses = nlohmann::json::array();
    for (std::size_t h = 0; h < q.hypotheses.size(); ++h)
      hypotheses.push_back({{"category", q.hypotheses[h]},
                            {"probability", rounded_strength(q.hypothesis_weights[h])},
                            {"takes", static_cast<bool>(q.hypothesis_takes[h])}});
    out["hypotheses"] = std::move(hypotheses);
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
           (q.kind == QuestionKind::preconditions ? " candidate order" : " constraint") +
           (q.decides == 1 ? "" : "s") + ")\n";
    for (const auto& line : q.evidence()) out += "   " + line + "\n";
  }
  if (out.empty())
    out =
        "Nothing to ask: the demonstrations and the told facts decide every candidate.\n";
  return out;
}

}  // namespace precon
