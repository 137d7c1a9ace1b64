#include "precon/constraints.hpp"

#include <algorithm>
#include <map>
#include <set>

#include "precon/decompose.hpp"
#include "precon/demonstration.hpp"
#include "precon/dot.hpp"
#include "precon/error.hpp"
#include "precon/json.hpp"

namespace precon {
namespace {

constexpr std::size_t kAbsent = static_cast<std::size_t>(-1);

// Strict reachability (paths of length >= 1) over n nodes.
std::vector<std::vector<bool>> reachability(const std::vector<std::vector<bool>>& edge) {
  const std::size_t n = edge.size();
  std::vector<std::vector<bool>> reach(n, std::vector<bool>(n, false));
  for (std::size_t s = 0; s < n; ++s) {
    std::vector<std::size_t> stack;
    for (std::size_t t = 0; t < n; ++t) {
      if (edge[s][t]) stack.push_back(t);
    }
    while (!stack.empty()) {
      std::size_t v = stack.back();
      stack.pop_back();
      if (reach[s][v]) continue;
      reach[s][v] = true;
      for (std::size_t t = 0; t < n; ++t) {
        if (edge[v][t] && !reach[s][t]) stack.push_back(t);
      }
    }
  }
  return reach;
}

}  // namespace

std::string detail::ordinal(std::size_t n) {
  std::string suffix = "th";
  if (n % 100 < 11 || n % 100 > 13) {
    if (n % 10 == 1) suffix = "st";
    if (n % 10 == 2) suffix = "nd";
    if (n % 10 == 3) suffix = "rd";
  }
  return std::to_string(n) + suffix;
}

std::string detail::times_word(std::size_t n) {
  if (n == 1) return "once";
  if (n == 2) return "twice";
  return std::to_string(n) + " times";
}

namespace {
using detail::ordinal;
using detail::times_word;

// Rounded percentage of k/n, in integers (no floating point).
std::string percent(std::int64_t k, std::int64_t n) {
  if (n == 0) return "0%";
  return std::to_string((200 * k + n) / (2 * n)) + "%";
}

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

// The most common of `seen`, ties to the earliest; empty when `seen` is.
// Counted in a map: comparing every pair is quadratic in the demonstrations.
std::vector<Amount> most_common(const std::vector<std::vector<Amount>>& seen) {
  std::map<std::vector<Amount>, std::size_t> votes;
  std::size_t best_votes = 0;
  for (const auto& candidate : seen)
    best_votes = std::max(best_votes, ++votes[candidate]);
  for (const auto& candidate : seen) {
    if (votes.at(candidate) == best_votes) return candidate;
  }
  return {};
}

}  // namespace

Amount Precedence::support() const {
  if (together == 0) return Amount{};
  return Amount(static_cast<std::int64_t>(holds), static_cast<std::int64_t>(together));
}

Amount parse_order_support(const std::string& text) {
  auto value = Amount::parse(text);
  if (!value || value->is_zero() || *value > Amount(1)) {
    throw Error(
        "--order-support: expected a fraction S with 0 < S <= 1 (such as 0.8 or "
        "4/5), got '" +
        text + "'");
  }
  return *value;
}

Constraints Constraints::learn(const Model& model, const ConstraintOptions& options) {
  if (options.order_support.is_zero() || options.order_support > Amount(1)) {
    throw Error("the order support must be in (0, 1]");
  }
  Constraints c;
  c.order_support_ = options.order_support;
  c.learn_instances(model);
  c.learn_precedence(model);
  c.break_cycles();
  c.index_precedence();
  c.learn_fixed_positions(model);
  c.classify(model);
  return c;
}

void Constraints::learn_instances(const Model& model) {
  const auto& demos = model.normalized().demonstrations;
  const std::size_t units = model.units().size();
  counts_.assign(units, 0);
  by_unit_.assign(units, {});
  unit_sizes_.clear();
  for (const auto& unit : model.units()) unit_sizes_.push_back(unit.members.size());

  // occurrences[d][u]: how many times demonstration d does unit u.
  std::vector<std::vector<std::size_t>> occurrences(demos.size(),
                                                    std::vector<std::size_t>(units, 0));
  for (std::size_t d = 0; d < demos.size(); ++d) {
    for (const auto& step : demos[d]) ++occurrences[d][step.unit];
  }
  // The most common count among the demonstrations that contain the unit;
  // ties to the smaller, so that a rare extra occurrence is not required.
  for (UnitId u = 0; u < units; ++u) {
    std::map<std::size_t, std::size_t> votes;
    for (const auto& per_demo : occurrences) {
      if (per_demo[u] > 0) ++votes[per_demo[u]];
    }
    std::size_t best = 0;
    std::size_t best_votes = 0;
    for (const auto& [count, n] : votes) {
      if (n > best_votes) {
        best = count;
        best_votes = n;
      }
    }
    counts_[u] = best;
  }
  for (UnitId u = 0; u < units; ++u) {
    const Unit& unit = model.unit(u);
    for (std::size_t k = 1; k <= counts_[u]; ++k) {
      Instance instance;
      instance.unit = u;
      instance.occurrence = k;
      instance.id = counts_[u] > 1 ? unit.id + "#" + std::to_string(k) : unit.id;
      by_unit_[u].push_back(instances_.size());
      instances_.push_back(std::move(instance));
    }
  }
  // Each demonstration as kept instances; the amounts each instance reached.
  std::vector<std::vector<std::vector<Amount>>> amounts(instances_.size());
  for (const auto& demo : demos) {
    std::vector<std::size_t> seen(units, 0);
    std::vector<InstanceId> sequence;
    for (const auto& step : demo) {
      std::size_t k = ++seen[step.unit];
      if (k > counts_[step.unit]) continue;  // an extra occurrence: no instance
      InstanceId id = by_unit_[step.unit][k - 1];
      sequence.push_back(id);
      amounts[id].push_back(step.amounts);
    }
    demonstrations_.push_back(std::move(sequence));
  }
  // Target totals: the most common; ties to the earliest demonstration.
  for (InstanceId i = 0; i < instances_.size(); ++i) {
    instances_[i].demonstrations = amounts[i].size();
    instances_[i].totals = most_common(amounts[i]);
  }
}

void Constraints::learn_precedence(const Model& model) {
  const std::size_t n = instances_.size();
  const auto& demos = model.normalized().demonstrations;
  // index[d][i]: where demonstration d has instance i in its unit sequence.
  std::vector<std::vector<std::size_t>> index(demos.size(),
                                              std::vector<std::size_t>(n, kAbsent));
  for (std::size_t d = 0; d < demos.size(); ++d) {
    std::vector<std::size_t> seen(model.units().size(), 0);
    for (std::size_t j = 0; j < demos[d].size(); ++j) {
      UnitId u = demos[d][j].unit;
      std::size_t k = ++seen[u];
      if (k <= counts_[u]) index[d][by_unit_[u][k - 1]] = j;
    }
  }
  precedes_.assign(n, std::vector<bool>(n, false));
  for (InstanceId x = 0; x < n; ++x) {
    for (InstanceId y = 0; y < n; ++y) {
      if (x == y) continue;
      Precedence p{x, y, 0, 0, 0};
      for (const auto& at : index) {
        if (at[x] == kAbsent || at[y] == kAbsent) continue;
        ++p.together;
        if (at[x] < at[y]) ++p.holds;
        if (at[x] + 1 == at[y]) ++p.adjacent;
      }
      if (p.together > 0 && p.support() >= order_support_) {
        precedence_.push_back(p);
        precedes_[x][y] = true;
      }
    }
  }
}

// Relaxed support or optional steps can make the relation cyclic; a cycle
// cannot be executed, so the weakest pair on a cycle goes until none is
// left. Pairs within one unit (U#1 before U#2) hold by definition and stay.
void Constraints::break_cycles() {
  for (;;) {
    auto reach = reachability(precedes_);
    std::optional<std::size_t> weakest;
    for (std::size_t e = 0; e < precedence_.size(); ++e) {
      const Precedence& p = precedence_[e];
      if (!reach[p.after][p.before]) continue;
      if (instances_[p.before].unit == instances_[p.after].unit) continue;
      if (!weakest) {
        weakest = e;
        continue;
      }
      const Precedence& w = precedence_[*weakest];
      auto order = p.support() <=> w.support();
      // Ties: fewer co-occurrences, then the later pair (deterministic).
      if (order < 0 || (order == 0 && p.together <= w.together)) weakest = e;
    }
    if (!weakest) return;
    const Precedence gone = precedence_[*weakest];
    precedes_[gone.before][gone.after] = false;
    precedence_.erase(precedence_.begin() + static_cast<std::ptrdiff_t>(*weakest));
    dropped_.push_back(gone);
  }
}

void Constraints::index_precedence() {
  const std::size_t n = instances_.size();
  predecessors_.assign(n, {});
  successors_.assign(n, {});
  for (InstanceId x = 0; x < n; ++x) {
    for (InstanceId y = 0; y < n; ++y) {
      if (!precedes_[x][y]) continue;
      successors_[x].push_back(y);
      predecessors_[y].push_back(x);
    }
  }
}

void Constraints::learn_fixed_positions(const Model& model) {
  const auto& demos = model.normalized().demonstrations;
  if (demos.empty()) return;
  // position[d][i]: the aggregated position of instance i in demonstration d.
  std::vector<std::vector<std::size_t>> position(
      demos.size(), std::vector<std::size_t>(instances_.size(), kAbsent));
  for (std::size_t d = 0; d < demos.size(); ++d) {
    std::vector<std::size_t> seen(model.units().size(), 0);
    std::size_t at = 1;
    for (const auto& step : demos[d]) {
      std::size_t k = ++seen[step.unit];
      if (k <= counts_[step.unit]) position[d][by_unit_[step.unit][k - 1]] = at;
      at += unit_sizes_[step.unit];
    }
  }
  for (InstanceId i = 0; i < instances_.size(); ++i) {
    std::size_t p = position[0][i];
    bool fixed = p != kAbsent;
    for (const auto& per_demo : position) fixed = fixed && per_demo[i] == p;
    if (fixed) fixed_.push_back(FixedPosition{i, p});
  }
}

void Constraints::classify(const Model& model) {
  const auto& demos = model.normalized().demonstrations;
  bool identical = true;
  for (const auto& demo : demos) {
    identical =
        identical && demo.size() == demos.front().size() &&
        std::equal(demo.begin(), demo.end(), demos.front().begin(),
                   [](const UnitStep& a, const UnitStep& b) { return a.unit == b.unit; });
  }
  if (identical) {
    class_ = "1.1";
    return;
  }
  bool ordered =
      std::any_of(precedence_.begin(), precedence_.end(), [&](const Precedence& p) {
        return instances_[p.before].unit != instances_[p.after].unit;
      });
  bool sequences = std::any_of(model.units().begin(), model.units().end(),
                               [](const Unit& u) { return u.members.size() > 1; });
  if (ordered) parts_.push_back("1.3.1");
  if (sequences) parts_.push_back("1.3.2");
  if (!fixed_.empty()) parts_.push_back("1.3.3");
  class_ = parts_.empty() ? "1.2" : "1.3";
}

std::optional<InstanceId> Constraints::instance_of(UnitId unit,
                                                   std::size_t occurrence) const {
  if (unit >= by_unit_.size() || occurrence == 0 || occurrence > by_unit_[unit].size())
    return std::nullopt;
  return by_unit_[unit][occurrence - 1];
}

std::size_t Constraints::size(InstanceId id) const {
  return unit_sizes_.at(instances_.at(id).unit);
}

bool Constraints::precedes(InstanceId before, InstanceId after) const {
  return precedes_.at(before).at(after);
}

std::optional<std::size_t> Constraints::fixed_position(InstanceId id) const {
  for (const auto& f : fixed_) {
    if (f.instance == id) return f.position;
  }
  return std::nullopt;
}

std::vector<Precedence> Constraints::reduction() const {
  auto reach = reachability(precedes_);
  std::vector<Precedence> out;
  for (const auto& p : precedence_) {
    bool implied = false;
    for (InstanceId c = 0; c < instances_.size() && !implied; ++c) {
      implied = c != p.after && precedes_[p.before][c] && reach[c][p.after];
    }
    if (!implied) out.push_back(p);
  }
  return out;
}

std::string Constraints::describe(const Precedence& p) const {
  return instances_.at(p.before).id + " before " + instances_.at(p.after).id;
}

// ---- explain ---------------------------------------------------------------

namespace {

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

// ---- the precedence graph --------------------------------------------------

namespace {

std::vector<std::pair<std::string, std::string>> task_graph_edges(const Constraints& c) {
  const std::size_t n = c.instances().size();
  auto reduced = c.reduction();
  std::vector<bool> has_pred(n, false);
  std::vector<bool> has_succ(n, false);
  for (const auto& p : reduced) {
    has_succ[p.before] = true;
    has_pred[p.after] = true;
  }
  std::vector<std::pair<std::string, std::string>> edges;
  for (InstanceId i = 0; i < n; ++i) {
    if (!has_pred[i]) edges.emplace_back("START", c.instance(i).id);
  }
  for (const auto& p : reduced)
    edges.emplace_back(c.instance(p.before).id, c.instance(p.after).id);
  for (InstanceId i = 0; i < n; ++i) {
    if (!has_succ[i]) edges.emplace_back(c.instance(i).id, "END");
  }
  if (n == 0) edges.emplace_back("START", "END");
  return edges;
}

}  // namespace

nlohmann::json precedence_graph_json(const Constraints& c) {
  nlohmann::json nodes = nlohmann::json::array({"START"});
  for (const auto& i : c.instances()) nodes.push_back(i.id);
  nodes.push_back("END");
  nlohmann::json edges = nlohmann::json::array();
  for (const auto& [a, b] : task_graph_edges(c)) edges.push_back({a, b});
  return {{"nodes", nodes}, {"edges", edges}};
}

std::string precedence_graph_dot(const Constraints& c, const std::string& title) {
  std::string out =
      "digraph " + dot_quote(title) + " {\n  rankdir=LR;\n  node [shape=box];\n";
  out += "  \"START\" [shape=circle];\n  \"END\" [shape=doublecircle];\n";
  for (const auto& i : c.instances()) {
    out += "  " + dot_quote(i.id);
    if (auto p = c.fixed_position(&i - c.instances().data())) {
      out += " [label=" + dot_quote(i.id + " (always " + ordinal(*p) + ")") + "]";
    }
    out += ";\n";
  }
  for (const auto& [a, b] : task_graph_edges(c)) {
    out += "  " + dot_quote(a) + " -> " + dot_quote(b) + ";\n";
  }
  return out + "}\n";
}

std::string precedence_graph_text(const Constraints& c) {
  std::string out;
  for (const auto& [a, b] : task_graph_edges(c)) out += a + " -> " + b + "\n";
  return out;
}

// ---- compare ---------------------------------------------------------------

std::vector<std::pair<std::string, std::string>> read_task_graph(
    const nlohmann::json& graph, const std::string& file) {
  Location where{file, 0, 0};
  if (!graph.is_object() || !graph.contains("edges") || !graph["edges"].is_array()) {
    throw Error(
        "expected a task graph {\"nodes\": [...], \"edges\": [[\"a\", \"b\"], ...]}",
        where);
  }
  std::set<std::pair<std::string, std::string>> seen;
  std::vector<std::pair<std::string, std::string>> edges;
  const auto& list = graph["edges"];
  for (std::size_t e = 0; e < list.size(); ++e) {
    const auto& edge = list[e];
    if (!edge.is_array() || edge.size() != 2 || !edge[0].is_string() ||
        !edge[1].is_string()) {
      throw Error("edges[" + std::to_string(e) + "]: expected [\"from\", \"to\"], got " +
                      edge.dump(),
                  where);
    }
    std::pair<std::string, std::string> pair{edge[0].get<std::string>(),
                                             edge[1].get<std::string>()};
    if (seen.insert(pair).second) edges.push_back(std::move(pair));
  }
  return edges;
}

GraphComparison compare_graphs(
    const std::vector<std::pair<std::string, std::string>>& learned,
    const std::vector<std::pair<std::string, std::string>>& reference) {
  std::set<std::pair<std::string, std::string>> l(learned.begin(), learned.end());
  std::set<std::pair<std::string, std::string>> r(reference.begin(), reference.end());
  GraphComparison out;
  out.learned = l.size();
  out.reference = r.size();
  for (const auto& e : l) {
    if (r.count(e) != 0) {
      ++out.matched;
    } else {
      out.extra.push_back(e);
    }
  }
  for (const auto& e : r) {
    if (l.count(e) == 0) out.missing.push_back(e);
  }
  return out;
}

namespace {
std::optional<Amount> ratio(std::size_t k, std::size_t n) {
  if (n == 0) return std::nullopt;
  return Amount(static_cast<std::int64_t>(k), static_cast<std::int64_t>(n));
}
}  // namespace

std::optional<Amount> GraphComparison::precision() const {
  return ratio(matched, learned);
}
std::optional<Amount> GraphComparison::recall() const {
  return ratio(matched, reference);
}
// 2PR/(P+R) = 2 matched / (learned + reference), exactly.
std::optional<Amount> GraphComparison::f1() const {
  return ratio(2 * matched, learned + reference);
}

}  // namespace precon
