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
    out["demonstrations"] = r.demonstrations;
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
  std::string verdict = !r.consistent ? "inconsistent"
                        : r.complete  ? "consistent and complete"
                                      : "consistent so far (a prefix: not complete)";
  std::string out = std::string(to_string(r.mode)) + " check of " +
                    std::to_string(r.steps) + " steps: " + verdict + "\n";
  if (r.first_error)
    out += "first error at step " + std::to_string(*r.first_error) + "\n";
  if (r.mode == Mode::imitate) {
    std::string demos;
    for (auto d : r.demonstrations)
      demos += (demos.empty() ? "" : ", ") + std::to_string(d);
    out += "follows " + plural(r.demonstrations.size(), "demonstration") + " " +
           (demos.empty() ? "none" : demos) + " for " + std::to_string(r.followed) +
           " steps\n";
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
    std::string missing;
    for (const auto& m : r.missing) missing += (missing.empty() ? "" : " ") + m;
    out += (r.consistent ? "still to do: " : "missing: ") + missing + "\n";
  }
  for (const auto& n : r.notes) out += "note: " + n + "\n";
  return out;
}

}  // namespace precon
