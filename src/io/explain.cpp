// precon explain: the constraint model in words and as JSON.
#include "precon/io/explain.hpp"

#include <algorithm>
#include <set>

#include "precon/io/json.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/learn/normalize.hpp"
#include "precon/learn/unit_log.hpp"
#include "precon/task/decompose.hpp"
#include "precon/task/demonstration.hpp"
#include "precon/util/strings.hpp"

namespace precon {
namespace {

// "5 times", "2.5 cups", "1 tsp": abbreviations (no vowel) stay as they are.
std::string quantity(const Amount& amount, const std::string& unit) {
  if (unit.empty()) return amount.to_string();
  bool word = unit.find_first_of("aeiouAEIOU") != std::string::npos && unit.size() >= 3;
  bool plural = word && amount != Amount(1) && unit.back() != 's';
  return amount.to_string() + " " + unit + (plural ? "s" : "");
}

std::string decomposition_text(const Model& model, const std::string& behavior,
                               const Amount& total) {
  Decomposition plan = decompose(total, model.allowed_amounts(behavior));
  std::string out;
  for (const auto& part : plan.parts)
    out += (out.empty() ? "" : " ") + format_step(behavior, part);
  return out;
}

std::string class_line(const Constraints& c) {
  if (c.task_class() == "1.1") {
    return "class 1.1: every demonstration is the same sequence, so that order is "
           "required\n";
  }
  if (c.task_class() == "1.2") {
    return "class 1.2: no order is required: the steps can be done in any order\n";
  }
  std::string parts;
  for (const auto& p : c.class_parts()) parts += (parts.empty() ? "" : ", ") + p;
  return "class 1.3: some orders are required (" + parts + ")\n";
}

std::string precedence_line(const Constraints& c, const Precedence& p) {
  std::string out = c.instance(p.before).id;
  std::string of = std::to_string(p.holds) + " of " + std::to_string(p.together);
  if (p.holds == p.together) {
    out += " always before " + c.instance(p.after).id + " (" + of + ")";
  } else {
    out += " before " + c.instance(p.after).id + " in " + of + " (" +
           percent(static_cast<std::int64_t>(p.holds),
                   static_cast<std::int64_t>(p.together)) +
           ")";
  }
  if (p.adjacent == 0) {
    out += ", never immediately before";
  } else if (p.adjacent == p.together) {
    out += ", always immediately before";
  } else {
    out += ", immediately before in " + std::to_string(p.adjacent);
  }
  return out;
}

std::string repeat_line(const Model& model, const Constraints& c, UnitId u) {
  const Unit& unit = model.unit(u);
  const std::string& behavior = unit.members.front();
  const BehaviorSpec* spec = model.catalogue().find(behavior);
  std::string measure = spec != nullptr ? spec->unit : "";
  std::vector<InstanceId> ids;
  for (std::size_t k = 1; k <= c.count(u); ++k) ids.push_back(*c.instance_of(u, k));
  bool same = std::all_of(ids.begin(), ids.end(), [&](InstanceId i) {
    return c.instance(i).totals == c.instance(ids.front()).totals;
  });
  std::string out = unit.id + " done " + times_word(ids.size());
  if (unit.members.size() > 1) return out;
  if (same) {
    const Amount& total = c.instance(ids.front()).totals.front();
    out += ", " + quantity(total, measure) + (ids.size() > 1 ? " each" : " in total") +
           ": executed as " + decomposition_text(model, behavior, total);
    return out;
  }
  out += ":";
  for (InstanceId i : ids) {
    const Amount& total = c.instance(i).totals.front();
    out += " " + c.instance(i).id + " " + quantity(total, measure) + " (" +
           decomposition_text(model, behavior, total) + ")";
  }
  return out;
}

void section(std::string& out, const std::string& title,
             const std::vector<std::string>& lines) {
  out += title + "\n";
  if (lines.empty()) out += "  none\n";
  for (const auto& line : lines) out += "  " + line + "\n";
}

}  // namespace

std::string explain_text(const Model& model, const Constraints& c) {
  std::string out = class_line(c);
  std::vector<std::string> lines;
  for (const auto& p : c.reduction()) lines.push_back(precedence_line(c, p));
  section(out, "1.3.1 precedence (what must come before what):", lines);
  lines.clear();
  for (const auto& unit : model.units()) {
    if (unit.members.size() < 2) continue;
    std::string chain;
    for (const auto& m : unit.members) chain += (chain.empty() ? "" : " → ") + m;
    lines.push_back(chain + " always consecutive: one generalized behavior");
  }
  section(out, "1.3.2 strict sequences:", lines);
  lines.clear();
  for (const auto& f : c.fixed_positions()) {
    lines.push_back(c.instance(f.instance).id + " always " + ordinal(f.position));
  }
  section(out, "1.3.3 fixed positions:", lines);
  lines.clear();
  const Amount& threshold = model.task().threshold;
  for (const auto& r : model.normalized().removed) {
    auto k = static_cast<std::int64_t>(r.demonstrations);
    auto n = static_cast<std::int64_t>(r.of);
    lines.push_back(r.behavior + " dropped: in " + std::to_string(r.demonstrations) +
                    " of " + std::to_string(r.of) + " demonstrations (" + percent(k, n) +
                    " < " + percent(threshold.num(), threshold.den()) + ")");
  }
  section(out, "2 irrelevant steps:", lines);
  lines.clear();
  std::set<std::string> repeated;
  for (const auto& r : model.normalized().repeats) repeated.insert(r.behavior);
  for (UnitId u = 0; u < model.units().size(); ++u) {
    bool shown = c.count(u) > 1 || (model.unit(u).members.size() == 1 &&
                                    repeated.count(model.unit(u).members.front()) != 0);
    if (shown) lines.push_back(repeat_line(model, c, u));
  }
  section(out, "3 repeated steps:", lines);
  if (!c.dropped().empty()) {
    lines.clear();
    for (const auto& p : c.dropped()) {
      lines.push_back(c.describe(p) + " dropped to break a cycle (" +
                      std::to_string(p.holds) + " of " + std::to_string(p.together) +
                      ")");
    }
    section(out, "cycles broken:", lines);
  }
  return out;
}

namespace {

nlohmann::json pair_json(const Constraints& c, const Precedence& p) {
  return nlohmann::json::array({c.instance(p.before).id, c.instance(p.after).id});
}

nlohmann::json precedence_detail(const Constraints& c, const Precedence& p) {
  return {{"before", c.instance(p.before).id},
          {"after", c.instance(p.after).id},
          {"holds", p.holds},
          {"together", p.together},
          {"adjacent", p.adjacent}};
}

}  // namespace

nlohmann::json explain_json(const Model& model, const Constraints& c) {
  nlohmann::json units = nlohmann::json::array();
  for (UnitId u = 0; u < model.units().size(); ++u) {
    units.push_back({{"id", model.unit(u).id},
                     {"members", model.unit(u).members},
                     {"count", c.count(u)}});
  }
  nlohmann::json instances = nlohmann::json::array();
  for (const auto& i : c.instances()) {
    nlohmann::json totals = nlohmann::json::array();
    for (const auto& t : i.totals) totals.push_back(amount_json(t));
    instances.push_back({{"id", i.id},
                         {"unit", model.unit(i.unit).id},
                         {"occurrence", i.occurrence},
                         {"count", c.count(i.unit)},
                         {"total", totals.size() == 1 ? totals[0] : totals},
                         {"totals", totals},
                         {"demonstrations", i.demonstrations}});
  }
  nlohmann::json precedence = nlohmann::json::array();
  nlohmann::json details = nlohmann::json::array();
  for (const auto& p : c.reduction()) {
    precedence.push_back(pair_json(c, p));
    details.push_back(precedence_detail(c, p));
  }
  nlohmann::json fixed = nlohmann::json::array();
  for (const auto& f : c.fixed_positions()) {
    fixed.push_back({{"instance", c.instance(f.instance).id}, {"position", f.position}});
  }
  nlohmann::json dropped = nlohmann::json::array();
  for (const auto& p : c.dropped()) dropped.push_back(precedence_detail(c, p));
  nlohmann::json out = {{"class", c.task_class()},
                        {"class_parts", c.class_parts()},
                        {"units", units},
                        {"instances", instances},
                        {"precedence", precedence},
                        {"precedence_details", details},
                        {"fixed_positions", fixed},
                        {"dropped", dropped},
                        {"order_support", amount_json(c.order_support())}};
  add_removed_json(out, model);
  return out;
}

}  // namespace precon
