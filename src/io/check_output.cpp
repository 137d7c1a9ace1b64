// The output of `precon check` (docs/constraints.md): a CheckReport as JSON
// and in words.
#include "precon/io/check_output.hpp"

#include "precon/io/json.hpp"
#include "precon/util/strings.hpp"

namespace precon {

nlohmann::json check_json(const CheckReport& r) {
  nlohmann::json out = {{"mode", std::string(to_string(r.mode))},
                        {"steps", r.steps},
                        {"ok", r.consistent && r.complete},
                        {"consistent", r.consistent},
                        {"complete", r.complete},
                        {"notes", r.notes}};
  out["first_error"] = r.first_error ? nlohmann::json(*r.first_error) : nlohmann::json();
  if (r.mode == Mode::imitate) {
    out["followed"] = r.followed;
    out["demonstrations"] = {{"count", r.demonstrations},
                             {"first", r.first_demonstrations}};
    out["leaves"] = r.leaves.empty() ? nlohmann::json() : nlohmann::json(r.leaves);
    return out;
  }
  nlohmann::json broken = nlohmann::json::array();
  for (const auto& b : r.broken) {
    broken.push_back({{"kind", std::string(to_string(b.kind))},
                      {"constraint", b.constraint},
                      {"step", b.step},
                      {"message", b.message},
                      {"strength", std::round(b.strength * 10000) / 10000}});
  }
  nlohmann::json extra = nlohmann::json::array();
  for (const auto& [what, step] : r.extra)
    extra.push_back({{"instance", what}, {"step", step}});
  nlohmann::json amounts = nlohmann::json::array();
  for (const auto& a : r.amounts) {
    amounts.push_back({{"instance", a.instance},
                       {"behavior", a.behavior},
                       {"target", amount_json(a.target)},
                       {"actual", amount_json(a.actual)},
                       {"step", a.step},
                       {"pending", a.pending}});
  }
  out["broken"] = broken;
  out["missing"] = r.missing;
  out["extra"] = extra;
  out["amounts"] = amounts;
  return out;
}

std::string check_text(const CheckReport& r) {
  // Appended to one string (check --file writes one of these per line).
  std::string_view verdict = !r.consistent ? "inconsistent"
                             : r.complete  ? "consistent and complete"
                                           : "consistent so far (a prefix: not complete)";
  std::string out(to_string(r.mode));
  out += " check of ";
  out += std::to_string(r.steps);
  out += " steps: ";
  out += verdict;
  out += '\n';
  if (r.first_error)
    out += "first error at step " + std::to_string(*r.first_error) + "\n";
  if (r.mode == Mode::imitate) {
    // "follows demonstrations 1, 2, 4 for 5 steps"; past the first few,
    // "follows demonstrations 1, 3, 6, 7, 9 and 41867 more for 5 steps".
    std::string demos;
    for (auto d : r.first_demonstrations)
      demos += (demos.empty() ? "" : ", ") + std::to_string(d);
    if (r.demonstrations > r.first_demonstrations.size()) {
      demos += " and " +
               std::to_string(r.demonstrations - r.first_demonstrations.size()) + " more";
    }
    out += "follows " + plural(r.demonstrations, "demonstration") + " " +
           (r.demonstrations == 0 ? "none" : demos) + " for " +
           std::to_string(r.followed) + " steps\n";
    if (!r.leaves.empty()) out += "leaves them at " + r.leaves + "\n";
  }
  for (const auto& b : r.broken) {
    out += "broken: " + b.constraint + " at step " + std::to_string(b.step) + ": " +
           b.message + "\n";
  }
  for (const auto& [what, step] : r.extra) {
    out += "extra: " + what + " at step " + std::to_string(step) + "\n";
  }
  for (const auto& a : r.amounts) {
    out += "amount: " + a.instance +
           (a.instance == a.behavior ? "" : " (" + a.behavior + ")") + " is " +
           a.actual.to_string() + ", target " + a.target.to_string() + " (step " +
           std::to_string(a.step) + ")" +
           (a.pending ? ", may still be in progress" : "") + "\n";
  }
  if (!r.missing.empty()) {
    out += r.consistent ? "still to do:" : "missing:";
    for (const auto& m : r.missing) {
      out += ' ';
      out += m;
    }
    out += '\n';
  }
  for (const auto& n : r.notes) {
    out += "note: ";
    out += n;
    out += '\n';
  }
  return out;
}

}  // namespace precon
