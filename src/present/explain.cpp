// precon explain: the constraint model in words and as JSON.
#include "precon/present/explain.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "formats/json/json.hpp"
#include "learn/normalize.hpp"
#include "learn/unit_log.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/learn/questions.hpp"
#include "precon/task/catalogue.hpp"
#include "precon/task/demonstration.hpp"
#include "precon/task/event_log.hpp"
#include "present/describe.hpp"
#include "present/questions.hpp"
#include "task/decompose.hpp"
#include "util/strings.hpp"

namespace precon {
namespace {

std::string decomposition_text(const Model& model, const std::string& behavior,
                               const Amount& total) {
  Decomposition plan = decompose(total, model.allowed_amounts(behavior));
  std::string out;
  for (const auto& part : plan.parts)
    out += (out.empty() ? "" : " ") + format_step(behavior, part);
  return out;
}

// The generalization class (Section 3.2); a model with no behavior left has
// none: its demonstrations are not "the same sequence", they were all dropped.
std::string class_line(const Model& model, const Constraints& c) {
  if (std::string why = nothing_learned_text(model); !why.empty())
    return "no class: " + why + "\n";
  if (c.task_class() == "1.1") {
    return "class 1.1: every demonstration is the same sequence\n";
  }
  if (c.task_class() == "1.2") {
    return "class 1.2: no order is required: the steps can be done in any order\n";
  }
  std::string parts;
  for (const auto& p : c.class_parts()) parts += (parts.empty() ? "" : ", ") + p;
  return "class 1.3: some orders are required (" + parts + ")\n";
}

// "Br#1 always 1st" or "B always 2nd, E always 5th": the fixed positions
// that imply an order.
std::string positions_implying(const Constraints& c, const Precedence& p) {
  auto at = [&](InstanceId i) {
    return c.instance(i).id + " always " + ordinal(*c.fixed_position(i));
  };
  if (c.fixed_position(p.before) == 1) return at(p.before);
  return at(p.before) + ", " + at(p.after);
}

// "likely required (0.97)" or "habitual (0.62)": the evidence of an order.
std::string verdict(const Constraints& c, const Precedence& p) {
  bool within_unit = c.instance(p.before).unit == c.instance(p.after).unit;
  if (within_unit) return "by definition";
  if (p.told) return "told";
  const Instance& after = c.instance(p.after);
  if (after.preconditions_told && p.strength < c.confidence().to_double())
    return "a habit (" + after.id + "'s preconditions were told)";
  bool required = p.strength >= c.confidence().to_double();
  std::string out = std::string(required ? "likely required (" : "habitual (") +
                    strength_text(p.strength);
  if (p.by_position) out += ", " + positions_implying(c, p);
  return out + ")";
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
  return out + ": " + verdict(c, p);
}

// "Bo before T: kept in 3 of 3, but ... (why it is weak); to tell whether Bo
// must come before T, demonstrate T before Bo once".
std::string settle_line(const Constraints& c, const Precedence& p) {
  const std::string& x = c.instance(p.before).id;
  const std::string& y = c.instance(p.after).id;
  return x + " before " + y + ": " + c.why_habit(p) + "; to tell whether " + x +
         " must come before " + y + ", demonstrate " + y + " before " + x + " once";
}

// "M optional: in 3 of 5 demonstrations, done by the planner".
std::string optional_line(const Constraints& c, const Instance& i) {
  std::string out = i.id + " optional" + (i.required_told ? " (told)" : "") + ": in " +
                    std::to_string(i.demonstrations) + " of " +
                    std::to_string(c.demonstrations().size()) + " demonstrations";
  return out + (i.planned ? ", done by the planner" : ", not done by the planner");
}

std::string choice_line(const Constraints& c, const Choice& choice) {
  std::string out = c.describe(choice) + (choice.told
                                              ? " (told): one of them, never two ("
                                              : ": never together, in the same place (");
  for (std::size_t k = 0; k < choice.options.size(); ++k) {
    const Instance& i = c.instance(choice.options[k]);
    out += (k == 0 ? "" : ", ") + i.id + " in " + std::to_string(i.demonstrations);
  }
  out += " of " + std::to_string(c.demonstrations().size()) + ")";
  return out + (choice.required ? "; one of them is required" : "");
}

// Back-to-back repeats of one behavior (St(1) St(1) St(1)), read from the
// event log as the normalizer reads it (removed behaviors skipped): in how
// many demonstrations, and how many steps in a row.
struct RepeatEvidence {
  std::size_t demonstrations = 0;
  std::size_t fewest = 0;  // steps in a row, over the runs of 2 or more
  std::size_t most = 0;
};

std::vector<RepeatEvidence> repeat_evidence(const Model& model) {
  const Catalogue& catalogue = model.catalogue();
  const EventLog& log = model.event_log();
  std::vector<char> removed(catalogue.behaviors().size(), 0);
  for (const auto& r : model.removed()) {
    if (auto at = catalogue.index_of(r.behavior)) removed[*at] = 1;
  }
  std::vector<RepeatEvidence> out(catalogue.behaviors().size());
  std::vector<std::size_t> counted_in(out.size(), static_cast<std::size_t>(-1));
  for (std::size_t d = 0; d < log.demonstration_count(); ++d) {
    std::uint32_t behavior = 0;
    std::size_t run = 0;
    auto close = [&] {
      if (run < 2) return;
      RepeatEvidence& e = out[behavior];
      if (counted_in[behavior] != d) {
        counted_in[behavior] = d;
        ++e.demonstrations;
      }
      e.fewest = e.fewest == 0 ? run : std::min(e.fewest, run);
      e.most = std::max(e.most, run);
    };
    for (std::uint32_t s : log.demonstration(d)) {
      std::uint32_t b = log.symbol(s).behavior;
      if (removed[b] != 0) continue;
      if (run > 0 && b == behavior) {
        ++run;
        continue;
      }
      close();
      behavior = b;
      run = 1;
    }
    close();
  }
  return out;
}

// "St repeated back to back in 3 of 3 demonstrations (2 to 4 steps in a row)".
std::string evidence_line(const Model& model, const std::string& behavior,
                          const RepeatEvidence& e) {
  std::string rows = e.fewest == e.most
                         ? std::to_string(e.most)
                         : std::to_string(e.fewest) + " to " + std::to_string(e.most);
  return behavior + " repeated back to back in " + std::to_string(e.demonstrations) +
         " of " + std::to_string(model.demonstration_count()) + " demonstrations (" +
         rows + " steps in a row): each run is one step, its amounts added";
}

// " (the demonstrations do it 1 to 2 times)" when the count varies.
std::string count_range(const Constraints& c, UnitId u) {
  if (c.min_count(u) == c.max_count(u)) return "";
  return " (the demonstrations do it " + std::to_string(c.min_count(u)) + " to " +
         std::to_string(c.max_count(u)) + " times)";
}

std::vector<InstanceId> instances_of(const Constraints& c, UnitId u) {
  std::vector<InstanceId> ids;
  for (std::size_t k = 1; k <= c.count(u); ++k) ids.push_back(*c.instance_of(u, k));
  return ids;
}

// Whether member `m`'s total differs between the instances or the
// demonstrations.
bool total_varies(const Constraints& c, const std::vector<InstanceId>& ids,
                  std::size_t m) {
  for (InstanceId i : ids) {
    const Instance& instance = c.instance(i);
    if (instance.lowest[m] != instance.highest[m] ||
        instance.totals[m] != c.instance(ids.front()).totals[m])
      return true;
  }
  return false;
}

// One member's count and totals: "St done twice, 5 times each: executed as
// St(4) St(1)"; inside a generalized behavior "St (in Su+St) done once, ...".
std::string repeat_line(const Model& model, const Constraints& c, UnitId u,
                        std::size_t m) {
  const Unit& unit = model.unit(u);
  const std::string& behavior = unit.members[m];
  const BehaviorSpec* spec = model.catalogue().find(behavior);
  std::string measure = spec != nullptr ? spec->unit : "";
  std::string name = behavior + (unit.members.size() > 1 ? " (in " + unit.id + ")" : "");
  std::vector<InstanceId> ids = instances_of(c, u);
  if (ids.empty()) return name + " not done by the planner" + count_range(c, u);
  bool same = std::all_of(ids.begin(), ids.end(), [&](InstanceId i) {
    return c.instance(i).totals[m] == c.instance(ids.front()).totals[m];
  });
  std::string out = name + " done " + times_word(ids.size()) + count_range(c, u);
  if (same) {
    const Amount& total = c.instance(ids.front()).totals[m];
    out += ", " + format_quantity(total, measure) +
           (ids.size() > 1 ? " each" : " in total") + ": executed as " +
           decomposition_text(model, behavior, total);
    const Instance& first = c.instance(ids.front());
    if (first.lowest[m] != first.highest[m]) {
      out += " (seen " + format_quantity(first.lowest[m], measure) + " to " +
             format_quantity(first.highest[m], measure) + ")";
    }
    return out;
  }
  out += ":";
  for (InstanceId i : ids) {
    const Amount& total = c.instance(i).totals[m];
    out += " " + c.instance(i).id + " " + format_quantity(total, measure) + " (" +
           decomposition_text(model, behavior, total) + ")";
  }
  return out;
}

// Section 3: every unit done more than once (or a varying number of times),
// and every behavior, inside generalized behaviors too, that some
// demonstration repeats back to back or whose total varies; each repeated
// behavior with its evidence.
std::vector<std::string> repeat_lines(const Model& model, const Constraints& c) {
  std::vector<RepeatEvidence> evidence = repeat_evidence(model);
  auto evidence_of = [&](const std::string& behavior) -> const RepeatEvidence* {
    auto at = model.catalogue().index_of(behavior);
    if (!at || evidence[*at].demonstrations == 0) return nullptr;
    return &evidence[*at];
  };
  std::vector<std::string> lines;
  for (UnitId u = 0; u < model.units().size(); ++u) {
    const Unit& unit = model.unit(u);
    std::vector<InstanceId> ids = instances_of(c, u);
    bool several = c.count(u) > 1 || c.min_count(u) != c.max_count(u);
    if (unit.members.size() > 1 && several) {
      lines.push_back(unit.id + " done " + times_word(ids.size()) + count_range(c, u));
    }
    for (std::size_t m = 0; m < unit.members.size(); ++m) {
      const RepeatEvidence* e = evidence_of(unit.members[m]);
      bool varies = !ids.empty() && total_varies(c, ids, m);
      bool shown = e != nullptr || varies || (unit.members.size() == 1 && several);
      if (!shown) continue;
      lines.push_back(repeat_line(model, c, u, m));
      if (e != nullptr) lines.push_back(evidence_line(model, unit.members[m], *e));
    }
  }
  return lines;
}

// What the teacher told, as told: "P needs Bo and T (told)".
std::vector<std::string> told_lines(const Model& model) {
  const ToldFacts& told = model.told();
  std::vector<std::string> lines;
  for (const auto& p : told.preconditions) lines.push_back(describe(p));
  auto list = [&](const std::vector<ToldName>& names, const char* what) {
    if (names.empty()) return;
    std::string line;
    for (const auto& n : names) line += (line.empty() ? "" : ", ") + n.id;
    lines.push_back(line + " " + what + " (told)");
  };
  list(told.required, "needed every time");
  list(told.optional, "may be left out");
  for (const auto& g : told.alternatives)
    lines.push_back(describe_alternatives(g) + ": one of them, never two");
  for (const auto& g : told.not_alternatives) lines.push_back(describe_not_alternatives(g));
  for (const auto& o : told.fits) lines.push_back(describe_objects(o, true));
  for (const auto& o : told.does_not_fit) lines.push_back(describe_objects(o, false));
  return lines;
}

constexpr std::size_t kQuestionsShown = 3;

void section(std::string& out, const std::string& title,
             const std::vector<std::string>& lines) {
  out += title + "\n";
  if (lines.empty()) out += "  none\n";
  for (const auto& line : lines) out += "  " + line + "\n";
}

}  // namespace

std::string explain_text(const Model& model, const Constraints& c) {
  std::string out = class_line(model, c);
  std::vector<std::string> lines = told_lines(model);
  if (!lines.empty()) section(out, "told by the teacher:", lines);
  lines.clear();
  for (const auto& p : c.reduction()) lines.push_back(precedence_line(c, p));
  section(out,
          "1.3.1 precedence (what must come before what, at confidence " +
              strength_text(c.confidence().to_double()) + "):",
          lines);
  lines.clear();
  for (const auto& p : c.habitual()) {
    if (c.instance(p.before).unit != c.instance(p.after).unit)
      lines.push_back(precedence_line(c, p));
  }
  if (!lines.empty())
    section(out, "habits (kept by the demonstrations, not required):", lines);
  lines.clear();
  for (const auto& p : c.uncertain()) lines.push_back(settle_line(c, p));
  if (!lines.empty()) section(out, "least sure:", lines);
  lines.clear();
  // The questions that would settle the most (docs/constraints.md, "Questions").
  std::vector<Question> asked = questions(model, c);
  for (std::size_t i = 0; i < asked.size() && i < kQuestionsShown; ++i)
    lines.push_back(
        asked[i].text() + " (precon ask; it decides " +
        count_noun(asked[i].decides,
                   asked[i].kind == QuestionKind::preconditions ? "order" : "constraint") +
        ")");
  if (!lines.empty()) section(out, "or ask the teacher:", lines);
  lines.clear();
  for (const auto& i : c.instances()) {
    if (!i.required && !i.choice) lines.push_back(optional_line(c, i));
  }
  for (const auto& choice : c.choices()) lines.push_back(choice_line(c, choice));
  if (!lines.empty()) section(out, "optional steps and choices:", lines);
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
  const Amount& threshold = model.threshold();
  for (const auto& r : model.removed()) {
    auto k = static_cast<std::int64_t>(r.demonstrations);
    auto n = static_cast<std::int64_t>(r.of);
    lines.push_back(r.behavior + " dropped: in " + std::to_string(r.demonstrations) +
                    " of " + std::to_string(r.of) + " demonstrations (" + percent(k, n) +
                    " < " + percent(threshold.num(), threshold.den()) + ")");
  }
  section(out, "2 irrelevant steps:", lines);
  lines = repeat_lines(model, c);
  section(out, "3 repeated steps:", lines);
  if (!c.dropped().empty()) {
    lines.clear();
    for (const auto& p : c.dropped()) {
      lines.push_back(c.describe(p) + " dropped (" + std::to_string(p.holds) + " of " +
                      std::to_string(p.together) + ")");
    }
    section(out, "left out (they conflict with stronger orders):", lines);
  }
  return out;
}

namespace {

nlohmann::json pair_json(const Constraints& c, const Precedence& p) {
  return nlohmann::json::array({c.instance(p.before).id, c.instance(p.after).id});
}

// Four decimals: the same text on every machine.

nlohmann::json precedence_detail(const Constraints& c, const Precedence& p) {
  return {{"before", c.instance(p.before).id},
          {"after", c.instance(p.after).id},
          {"holds", p.holds},
          {"together", p.together},
          {"adjacent", p.adjacent},
          {"strength", rounded_strength(p.strength)},
          {"told", p.told}};
}

nlohmann::json amounts_json(const std::vector<Amount>& amounts) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& a : amounts) out.push_back(amount_json(a));
  return out;
}

}  // namespace

nlohmann::json explain_json(const Model& model, const Constraints& c) {
  nlohmann::json units = nlohmann::json::array();
  for (UnitId u = 0; u < model.units().size(); ++u) {
    units.push_back({{"id", model.unit(u).id},
                     {"members", model.unit(u).members},
                     {"count", c.count(u)},
                     {"min_count", c.min_count(u)},
                     {"max_count", c.max_count(u)}});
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
                         {"lowest", amounts_json(i.lowest)},
                         {"highest", amounts_json(i.highest)},
                         {"demonstrations", i.demonstrations},
                         {"required", i.required},
                         {"required_told", i.required_told},
                         {"preconditions_told", i.preconditions_told},
                         {"planned", i.planned}});
    if (i.choice) instances.back()["choice"] = *i.choice;
  }
  nlohmann::json choices = nlohmann::json::array();
  for (const auto& choice : c.choices()) {
    nlohmann::json options = nlohmann::json::array();
    for (InstanceId o : choice.options) options.push_back(c.instance(o).id);
    choices.push_back({{"options", options},
                       {"demonstrations", choice.demonstrations},
                       {"required", choice.required}});
    if (choice.told) choices.back()["told"] = true;
  }
  nlohmann::json habitual = nlohmann::json::array();
  for (const auto& p : c.habitual()) habitual.push_back(precedence_detail(c, p));
  nlohmann::json uncertain = nlohmann::json::array();
  for (const auto& p : c.uncertain()) uncertain.push_back(precedence_detail(c, p));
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
  std::string nothing_learned = nothing_learned_text(model);
  nlohmann::json out = {
      {"class", nothing_learned.empty() ? c.task_class() : "none"},
      {"class_parts", c.class_parts()},
      {"units", units},
      {"instances", instances},
      {"precedence", precedence},
      {"precedence_details", details},
      {"fixed_positions", fixed},
      {"dropped", dropped},
      {"order_support", amount_json(c.order_support())},
      {"confidence", amount_json(c.confidence())},
      {"choices", choices},
      {"habitual", habitual},
      {"uncertain", uncertain},
      {"told", told_json(model.told())},
      {"questions", questions_json(questions(model, c), kQuestionsShown)}};
  // Back-to-back repeats of each behavior, inside generalized behaviors too.
  nlohmann::json repeats = nlohmann::json::array();
  std::vector<RepeatEvidence> evidence = repeat_evidence(model);
  for (const auto& unit : model.units()) {
    for (const auto& member : unit.members) {
      auto at = model.catalogue().index_of(member);
      if (!at || evidence[*at].demonstrations == 0) continue;
      repeats.push_back({{"behavior", member},
                         {"unit", unit.id},
                         {"demonstrations", evidence[*at].demonstrations},
                         {"min_run", evidence[*at].fewest},
                         {"max_run", evidence[*at].most}});
    }
  }
  out["repeats"] = repeats;
  if (!nothing_learned.empty()) out["nothing_learned"] = nothing_learned;
  add_removed_json(out, model);
  return out;
}

}  // namespace precon
