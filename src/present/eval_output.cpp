// The output of `precon eval` (docs/cli.md): an EvaluationReport as text and
// JSON. Demonstrations are numbered from 1 here, as the user counts them.
#include "present/eval_output.hpp"

#include <algorithm>

#include "util/strings.hpp"

namespace precon {
namespace {

// Text lists at most this many reasons per mode and demonstrations per
// reason; JSON has them all.
constexpr std::size_t kTextReasons = 10;
constexpr std::size_t kTextDemonstrations = 10;

constexpr Mode kModes[] = {Mode::imitate, Mode::generalize};

std::vector<std::size_t> one_based(const std::vector<std::size_t>& demonstrations) {
  std::vector<std::size_t> out(demonstrations);
  for (auto& d : out) ++d;
  return out;
}

// "1, 21, 41, ..." with at most `limit` numbers (1-based).
std::string numbers(const std::vector<std::size_t>& demonstrations, std::size_t limit) {
  std::vector<std::string> parts;
  for (std::size_t i = 0; i < demonstrations.size() && i < limit; ++i)
    parts.push_back(std::to_string(demonstrations[i] + 1));
  if (demonstrations.size() > limit) parts.emplace_back("...");
  return join(parts, ", ");
}

nlohmann::json reason_json(const Rejection& r) {
  nlohmann::json out = {{"kind", std::string(to_string(r.kind))},
                        {"constraint", r.constraint}};
  if (!r.did.empty()) out["did"] = r.did;
  return out;
}

nlohmann::json verdict_json(const Verdict& v) {
  nlohmann::json reasons = nlohmann::json::array();
  for (const auto& r : v.reasons) reasons.push_back(reason_json(r));
  return {
      {"accepted", v.accepted},
      {"first_error", v.first_error ? nlohmann::json(*v.first_error) : nlohmann::json()},
      {"reasons", reasons}};
}

nlohmann::json summary_json(const ModeSummary& s) {
  nlohmann::json rejected = nlohmann::json::array();
  for (const auto& r : s.rejected_by) {
    nlohmann::json j = reason_json(r.reason);
    j["demonstrations"] = one_based(r.demonstrations);
    rejected.push_back(std::move(j));
  }
  return {{"accepted", s.accepted}, {"of", s.of}, {"rejected_by", rejected}};
}

nlohmann::json details_json(const ConstraintCounts& c) {
  return {{"precedence", c.precedence},
          {"fixed_positions", c.fixed_positions},
          {"generalized", c.generalized}};
}

nlohmann::json point_json(const CurvePoint& p) {
  nlohmann::json out = {{"demonstrations", p.demonstrations},
                        {"checked", one_based(p.checked)},
                        {"constraints", p.constraints.total()},
                        {"constraint_details", details_json(p.constraints)}};
  for (Mode mode : kModes) {
    out[std::string(to_string(mode))] = {{"accepted", p.accepted[mode]},
                                         {"of", p.checked.size()}};
  }
  return out;
}

// "Sa before E", "missing CC", "extra X", ...: what rejected them.
std::string reason_label(const Rejection& r) {
  switch (r.kind) {
    case RejectionKind::missing:
      return "missing " + r.constraint;
    case RejectionKind::extra:
      return "extra " + r.constraint;
    default:
      return r.constraint;
  }
}

std::string fraction_text(std::size_t k, std::size_t n) {
  return std::to_string(k) + "/" + std::to_string(n) + " " +
         percent(static_cast<std::int64_t>(k), static_cast<std::int64_t>(n));
}

std::string headline(const EvaluationReport& r) {
  std::string out = "leave-one-out over ";
  if (r.sampled()) {
    std::vector<std::size_t> held;
    for (const auto& h : r.held_out) held.push_back(h.demonstration);
    out += std::to_string(r.held_out.size()) + " of " + std::to_string(r.demonstrations) +
           " demonstrations, evenly spaced (" + numbers(held, 4) + ")";
  } else {
    out += std::to_string(r.demonstrations) + " demonstrations";
  }
  const ModeSummary& g = r.modes.generalize;
  const ModeSummary& i = r.modes.imitate;
  return out + ": generalize accepts " + std::to_string(g.accepted) + " of " +
         std::to_string(g.of) + ", imitate accepts " + std::to_string(i.accepted) +
         " of " + std::to_string(i.of) + "\n";
}

std::string rejections_text(const ModeSummary& s, Mode mode) {
  if (s.rejected_by.empty()) return "";
  std::string out =
      std::string(to_string(mode)) + " rejected held-out demonstrations for:\n";
  for (std::size_t k = 0; k < s.rejected_by.size() && k < kTextReasons; ++k) {
    const RejectionCount& c = s.rejected_by[k];
    std::string which = std::to_string(c.demonstrations.size()) + " held-out " +
                        plural(c.demonstrations.size(), "demonstration") + " (" +
                        numbers(c.demonstrations, kTextDemonstrations) + ")";
    // The check's message has colons of its own: it goes last.
    out += c.reason.kind == RejectionKind::diverged
               ? "  left the demonstrated histories in " + which + ": " +
                     c.reason.constraint + "\n"
               : "  " + reason_label(c.reason) + ": rejected " + which + "\n";
  }
  if (s.rejected_by.size() > kTextReasons) {
    out += "  ... and " + std::to_string(s.rejected_by.size() - kTextReasons) +
           " more (the JSON output lists them all)\n";
  }
  return out;
}

std::string pad(std::string text, std::size_t width) {
  if (text.size() < width) text.append(width - text.size(), ' ');
  return text;
}

std::string pad_left(std::string text, std::size_t width) {
  if (text.size() < width) text.insert(0, width - text.size(), ' ');
  return text;
}

std::string curve_text(const EvaluationReport& r) {
  if (r.curve.empty()) return "";
  std::string out = "learning curve (learned from the first n, checked on later ones):\n";
  std::vector<std::vector<std::string>> rows = {
      {"n", "imitate", "generalize", "constraints"}};
  for (const auto& p : r.curve) {
    rows.push_back({std::to_string(p.demonstrations),
                    fraction_text(p.accepted.imitate, p.checked.size()),
                    fraction_text(p.accepted.generalize, p.checked.size()),
                    std::to_string(p.constraints.total())});
  }
  rows.push_back({std::to_string(r.demonstrations), "-", "-",
                  std::to_string(r.constraints.total()) + " (all)"});
  std::vector<std::size_t> width(rows[0].size(), 0);
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c)
      width[c] = std::max(width[c], row[c].size());
  }
  for (const auto& row : rows) {
    std::string line = "  " + pad_left(row[0], width[0]);
    for (std::size_t c = 1; c < row.size(); ++c) line += "  " + pad(row[c], width[c]);
    line.erase(line.find_last_not_of(' ') + 1);
    out += line + "\n";
  }
  return out;
}

// "0% learned from the first 1, 100% from the first 2": the two rows of the
// curve the trend is read from.
std::string trend(const EvaluationReport& r) {
  auto at = [](const CurvePoint& p) {
    return percent(static_cast<std::int64_t>(p.accepted.generalize),
                   static_cast<std::int64_t>(p.checked.size()));
  };
  const CurvePoint& half = r.curve[r.half];
  const CurvePoint& last = r.curve.back();
  return at(half) + " learned from the first " + std::to_string(half.demonstrations) +
         ", " + at(last) + " from the first " + std::to_string(last.demonstrations);
}

std::string trend_text(const EvaluationReport& r) {
  switch (r.trend) {
    case Trend::rises:
      return "generalize acceptance still rises along the curve (" + trend(r) + ")";
    case Trend::flat:
      return "generalize acceptance no longer rises along the curve (" + trend(r) + ")";
    case Trend::falls:
      return "generalize acceptance falls along the curve (" + trend(r) + ")";
  }
  return "";
}

// Text names at most this many rejected demonstrations in the verdict.
constexpr std::size_t kVerdictDemonstrations = 3;

// "demonstration 3 does St before F, demonstration 4 does x": what the
// rejected ones did (generalize), each by its first reason.
std::string what_they_did(const EvaluationReport& r) {
  std::vector<std::string> parts;
  std::size_t rejected = 0;
  for (const auto& h : r.held_out) {
    const Verdict& v = h.verdicts.generalize;
    if (v.accepted || v.reasons.empty()) continue;
    if (++rejected <= kVerdictDemonstrations) {
      parts.push_back("demonstration " + std::to_string(h.demonstration + 1) + " " +
                      v.reasons.front().did);
    }
  }
  if (rejected > kVerdictDemonstrations) parts.emplace_back("...");
  return join(parts, ", ");
}

std::string rejected_text(const EvaluationReport& r) {
  const ModeSummary& g = r.modes.generalize;
  const std::size_t rejected = g.of - g.accepted;
  return std::to_string(rejected) + " of " + std::to_string(g.of) +
         " held-out demonstrations " + (rejected == 1 ? "is" : "are") +
         " not what the others taught (" + what_they_did(r) + ")";
}

// Why one more demonstration may still change the model.
std::vector<std::string> open_questions(const EvaluationReport& r) {
  std::vector<std::string> out;
  const ModeSummary& g = r.modes.generalize;
  if (g.accepted < g.of) out.push_back(rejected_text(r));
  if (r.still_rising) out.push_back(trend_text(r));
  if (r.changed_by_last) {
    out.push_back("the last demonstration changed the constraints (" +
                  std::to_string(r.curve.back().constraints.total()) + " → " +
                  std::to_string(r.constraints.total()) + ")");
  }
  return out;
}

std::string advice(const EvaluationReport& r) {
  switch (r.sufficiency) {
    case Sufficiency::enough:
      return "enough demonstrations: a model learned from the others accepts each one "
             "held out (generalize), and the last one changed no constraint";
    case Sufficiency::show_more:
      return "show more demonstrations: " + join(open_questions(r), "; ");
    case Sufficiency::plateau:
      return "more of the same will not settle it: " + rejected_text(r) + ", but " +
             trend_text(r) + "; they vary in ways the others do not (above)";
  }
  return "";
}

std::string prediction_text(const PredictionCount& c) {
  const bool count = c.kind == PredictionKind::quantifier;
  return "predicted " + std::string(count ? "the count in " : "") + std::to_string(c.predicted) +
         " of " + std::to_string(c.of) + " held-out " +
         (count ? plural(c.of, "demonstration") : plural(c.of, "choice")) +
         " (most frequent " + (count ? "count" : "value") + ": " +
         std::to_string(c.baseline) + ")";
}

nlohmann::json prediction_figures(const PredictionCount& c) {
  return {{"of", c.of}, {"predicted", c.predicted}, {"most_frequent", c.baseline}};
}

}  // namespace

std::string eval_parameters_text(const ParameterEvaluation& p) {
  if (p.empty()) return "";
  std::string out =
      "parameters, predicted in each held-out demonstration's world by what the others "
      "taught:\n";
  for (const auto& c : p.counts) {
    out += "  " + c.subject() + " (" + std::string(to_string(c.kind)) +
           "): " + prediction_text(c) + "\n";
  }
  std::vector<std::string> kinds;
  for (const auto& c : p.by_kind) {
    kinds.push_back(std::string(to_string(c.kind)) + " " + std::to_string(c.predicted) + "/" +
                    std::to_string(c.of) + " (most frequent " + std::to_string(c.baseline) +
                    "/" + std::to_string(c.of) + ")");
  }
  out += "  by kind: " + join(kinds, ", ") + "\n";
  return out;
}

nlohmann::json eval_parameters_json(const ParameterEvaluation& p) {
  nlohmann::json predictions = nlohmann::json::array();
  for (const auto& c : p.counts) {
    nlohmann::json j = prediction_figures(c);
    j["kind"] = std::string(to_string(c.kind));
    j["subject"] = c.subject();
    if (!c.behavior.empty()) j["behavior"] = c.behavior;
    if (!c.parameter.empty()) j["parameter"] = c.parameter;
    if (!c.options.empty()) j["options"] = c.options;
    predictions.push_back(std::move(j));
  }
  nlohmann::json by_kind = nlohmann::json::object();
  for (const auto& c : p.by_kind) by_kind[std::string(to_string(c.kind))] = prediction_figures(c);
  return {{"held_out", one_based(p.held_out)},
          {"predictions", predictions},
          {"by_kind", by_kind}};
}

std::string eval_text(const EvaluationReport& r) {
  std::string out = headline(r);
  out += rejections_text(r.modes.generalize, Mode::generalize);
  out += rejections_text(r.modes.imitate, Mode::imitate);
  out += curve_text(r);
  out += "verdict: " + advice(r) + "\n";
  return out;
}

nlohmann::json eval_json(const EvaluationReport& r) {
  nlohmann::json held = nlohmann::json::array();
  for (const auto& h : r.held_out) {
    nlohmann::json j = {{"index", h.demonstration + 1}};
    for (Mode mode : kModes)
      j[std::string(to_string(mode))] = verdict_json(h.verdicts[mode]);
    held.push_back(std::move(j));
  }
  nlohmann::json modes = nlohmann::json::object();
  for (Mode mode : kModes)
    modes[std::string(to_string(mode))] = summary_json(r.modes[mode]);
  nlohmann::json curve = nlohmann::json::array();
  for (const auto& p : r.curve) curve.push_back(point_json(p));
  return {{"demonstrations", r.demonstrations},
          {"sampled", r.sampled()},
          {"held_out", held},
          {"modes", modes},
          {"learning_curve", curve},
          {"constraints", r.constraints.total()},
          {"constraint_details", details_json(r.constraints)},
          {"half", r.curve[r.half].demonstrations},
          {"still_rising", r.still_rising},
          {"trend", std::string(to_string(r.trend))},
          {"changed_by_last", r.changed_by_last},
          {"verdict", std::string(to_string(r.sufficiency))},
          {"advice", advice(r)}};
}

}  // namespace precon
