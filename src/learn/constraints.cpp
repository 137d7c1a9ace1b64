#include "precon/learn/constraints.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "learn/order_evidence.hpp"
#include "precon/learn/model.hpp"
#include "precon/learn/normalize.hpp"
#include "precon/learn/unit_log.hpp"
#include "precon/util/error.hpp"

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

namespace {

// A flag's value in (0, 1]; `expected` names it for the message.
Amount parse_unit_fraction(const std::string& text, const std::string& flag,
                           const std::string& expected) {
  auto value = Amount::parse(text);
  if (!value || value->is_zero() || *value > Amount(1)) {
    throw InputError(flag + ": expected " + expected + ", got '" + text + "'");
  }
  return *value;
}

}  // namespace

Amount parse_order_support(const std::string& text) {
  return parse_unit_fraction(text, "--order-support",
                             "a fraction S with 0 < S <= 1 (such as 0.8 or 4/5)");
}

Amount parse_confidence(const std::string& text) {
  return parse_unit_fraction(text, "--confidence",
                             "a probability C with 0 < C <= 1 (such as 0.95 or 19/20)");
}

Constraints Constraints::learn(const Model& model, const ConstraintOptions& options) {
  if (options.order_support.is_zero() || options.order_support > Amount(1)) {
    throw InputError("the order support must be in (0, 1]");
  }
  if (options.confidence.is_zero() || options.confidence > Amount(1)) {
    throw InputError("the confidence must be in (0, 1]");
  }
  Constraints c;
  c.order_support_ = options.order_support;
  c.confidence_ = options.confidence;
  c.learn_instances(model);
  c.learn_choices(model);
  c.plan_instances();
  c.learn_precedence();
  c.weigh_evidence();
  c.index_precedence();
  c.learn_fixed_positions(model);
  c.classify(model);
  return c;
}

void Constraints::learn_instances(const Model& model) {
  const auto& demos = model.normalized().demonstrations;
  const std::size_t units = model.units().size();
  counts_.assign(units, 0);
  min_counts_.assign(units, demos.empty() ? 0 : static_cast<std::size_t>(-1));
  by_unit_.assign(units, {});
  unit_sizes_.clear();
  for (const auto& unit : model.units()) unit_sizes_.push_back(unit.members.size());

  // occurrences[d][u]: how many times demonstration d does unit u.
  std::vector<std::vector<std::size_t>> occurrences(demos.size(),
                                                    std::vector<std::size_t>(units, 0));
  for (std::size_t d = 0; d < demos.size(); ++d) {
    for (const auto& step : demos[d]) ++occurrences[d][step.unit];
  }
  std::vector<std::size_t> max_counts(units, 0);
  // The target: the most common count among the demonstrations that do the
  // unit; ties to the smaller, so that a rare extra occurrence is not planned.
  for (UnitId u = 0; u < units; ++u) {
    std::map<std::size_t, std::size_t> votes;
    for (const auto& per_demo : occurrences) {
      min_counts_[u] = std::min(min_counts_[u], per_demo[u]);
      max_counts[u] = std::max(max_counts[u], per_demo[u]);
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
  // An instance for every occurrence some demonstration has: the model
  // represents each demonstration it learned from.
  for (UnitId u = 0; u < units; ++u) {
    const Unit& unit = model.unit(u);
    for (std::size_t k = 1; k <= max_counts[u]; ++k) {
      Instance instance;
      instance.unit = u;
      instance.occurrence = k;
      instance.id = max_counts[u] > 1 ? unit.id + "#" + std::to_string(k) : unit.id;
      by_unit_[u].push_back(instances_.size());
      instances_.push_back(std::move(instance));
    }
  }
  // Each demonstration as instances; the amounts each instance reached.
  std::vector<std::vector<std::vector<Amount>>> amounts(instances_.size());
  for (const auto& demo : demos) {
    std::vector<std::size_t> seen(units, 0);
    std::vector<InstanceId> sequence;
    for (const auto& step : demo) {
      InstanceId id = by_unit_[step.unit][seen[step.unit]++];
      sequence.push_back(id);
      amounts[id].push_back(step.amounts);
    }
    demonstrations_.push_back(std::move(sequence));
  }
  // Target totals: the most common (ties to the earliest demonstration); the
  // range: the smallest and largest per member.
  for (InstanceId i = 0; i < instances_.size(); ++i) {
    Instance& instance = instances_[i];
    instance.demonstrations = amounts[i].size();
    instance.required = instance.demonstrations == demos.size();
    instance.totals = most_common(amounts[i]);
    instance.lowest = instance.totals;
    instance.highest = instance.totals;
    for (const auto& seen : amounts[i]) {
      for (std::size_t m = 0; m < seen.size() && m < instance.lowest.size(); ++m) {
        instance.lowest[m] = std::min(instance.lowest[m], seen[m]);
        instance.highest[m] = std::max(instance.highest[m], seen[m]);
      }
    }
  }
}

namespace {

// Where an instance stands in a demonstration: the required instances right
// around it (kAbsent for the start or the end).
using Place = std::pair<std::size_t, std::size_t>;

}  // namespace

// Two optional units done once, never in the same demonstration, at the
// same place: the demonstrations chose between them.
void Constraints::learn_choices(const Model& model) {
  const auto& demos = demonstrations_;
  const std::size_t n = instances_.size();
  auto single = [&](InstanceId i) {
    return !instances_[i].required && by_unit_[instances_[i].unit].size() == 1 &&
           instances_[i].demonstrations > 0;
  };
  std::vector<std::set<Place>> places(n);
  std::vector<std::vector<bool>> together(n, std::vector<bool>(n, false));
  for (const auto& demo : demos) {
    std::vector<std::size_t> previous(demo.size(), kAbsent);
    std::size_t last = kAbsent;
    for (std::size_t j = 0; j < demo.size(); ++j) {
      previous[j] = last;
      if (instances_[demo[j]].required) last = demo[j];
    }
    std::size_t following = kAbsent;
    for (std::size_t j = demo.size(); j-- > 0;) {
      if (single(demo[j])) places[demo[j]].insert({previous[j], following});
      if (instances_[demo[j]].required) following = demo[j];
    }
    for (InstanceId a : demo) {
      for (InstanceId b : demo) together[a][b] = true;
    }
  }
  auto compatible = [&](InstanceId a, InstanceId b) {
    if (together[a][b]) return false;
    return std::any_of(places[a].begin(), places[a].end(),
                       [&](const Place& p) { return places[b].count(p) != 0; });
  };
  std::vector<bool> grouped(n, false);
  for (InstanceId i = 0; i < n; ++i) {
    if (!single(i) || grouped[i]) continue;
    Choice choice;
    choice.options.push_back(i);
    for (InstanceId j = i + 1; j < n; ++j) {
      if (!single(j) || grouped[j]) continue;
      if (std::all_of(choice.options.begin(), choice.options.end(),
                      [&](InstanceId o) { return compatible(o, j); }))
        choice.options.push_back(j);
    }
    if (choice.options.size() < 2) continue;
    for (InstanceId o : choice.options) {
      grouped[o] = true;
      instances_[o].choice = choices_.size();
      choice.demonstrations += instances_[o].demonstrations;
    }
    choice.required = choice.demonstrations == model.normalized().demonstrations.size();
    choices_.push_back(std::move(choice));
  }
}

// What the planner does: every required instance; an optional one when most
// demonstrations do it (for U#k, k up to the target count of U); of a choice,
// the most common option when most demonstrations make the choice at all.
void Constraints::plan_instances() {
  const std::size_t everyone = demonstrations_.size();
  for (auto& instance : instances_) {
    const Instance& first = instances_[by_unit_[instance.unit].front()];
    instance.planned =
        instance.required || (instance.occurrence <= counts_[instance.unit] &&
                              2 * first.demonstrations > everyone && !instance.choice);
  }
  for (const auto& choice : choices_) {
    if (2 * choice.demonstrations <= everyone) continue;
    InstanceId best = choice.options.front();
    for (InstanceId o : choice.options) {
      if (instances_[o].demonstrations > instances_[best].demonstrations) best = o;
    }
    instances_[best].planned = true;
  }
}

void Constraints::learn_precedence() {
  const std::size_t n = instances_.size();
  // index[d][i]: where demonstration d has instance i.
  std::vector<std::vector<std::size_t>> index(demonstrations_.size(),
                                              std::vector<std::size_t>(n, kAbsent));
  for (std::size_t d = 0; d < demonstrations_.size(); ++d) {
    for (std::size_t j = 0; j < demonstrations_[d].size(); ++j)
      index[d][demonstrations_[d][j]] = j;
  }
  pairs_.assign(n, std::vector<Precedence>(n));
  std::vector<Precedence> candidates;
  for (InstanceId x = 0; x < n; ++x) {
    for (InstanceId y = 0; y < n; ++y) {
      Precedence& p = pairs_[x][y];
      p.before = x;
      p.after = y;
      if (x == y) continue;
      for (const auto& at : index) {
        if (at[x] == kAbsent || at[y] == kAbsent) continue;
        ++p.together;
        if (at[x] < at[y]) ++p.holds;
        if (at[x] + 1 == at[y]) ++p.adjacent;
      }
      if (p.together > 0 && p.support() >= order_support_) candidates.push_back(p);
    }
  }
  close_consistently(std::move(candidates));
}

// The candidates as one strict partial order: strongest first (within a unit,
// then support, then how many demonstrations, then how often adjacent), each
// added with what it implies unless that closes a cycle or implies an order
// the demonstrations contradict (below the support). What is left out is
// reported as dropped.
void Constraints::close_consistently(std::vector<Precedence> candidates) {
  const std::size_t n = instances_.size();
  auto same_unit = [&](const Precedence& p) {
    return instances_[p.before].unit == instances_[p.after].unit;
  };
  std::stable_sort(candidates.begin(), candidates.end(),
                   [&](const Precedence& a, const Precedence& b) {
                     if (same_unit(a) != same_unit(b)) return same_unit(a);
                     auto order = a.support() <=> b.support();
                     if (order != 0) return order > 0;
                     if (a.holds != b.holds) return a.holds > b.holds;
                     return a.adjacent > b.adjacent;
                   });
  order_.assign(n, std::vector<bool>(n, false));
  auto contradicted = [&](InstanceId a, InstanceId b) {
    const Precedence& p = pairs_[a][b];
    return p.together > 0 && p.support() < order_support_;
  };
  for (const Precedence& p : candidates) {
    if (order_[p.before][p.after]) continue;
    std::vector<InstanceId> down{p.before};
    std::vector<InstanceId> up{p.after};
    for (InstanceId a = 0; a < n; ++a) {
      if (order_[a][p.before]) down.push_back(a);
      if (order_[p.after][a]) up.push_back(a);
    }
    bool ok = !order_[p.after][p.before];
    for (std::size_t i = 0; i < down.size() && ok; ++i) {
      for (std::size_t j = 0; j < up.size() && ok; ++j) {
        ok = down[i] != up[j] && (same_unit(p) || !contradicted(down[i], up[j]));
      }
    }
    if (!ok) {
      dropped_.push_back(p);
      continue;
    }
    for (InstanceId a : down) {
      for (InstanceId b : up) order_[a][b] = true;
    }
  }
}

// Each order's strength (docs/constraints.md, "Evidence"): for a pair the
// order does not imply through others (a covering pair), the posterior that
// it is required given how often it held and how likely x would come first
// anyway in the rest of the order; for an implied pair, the strongest chain
// of covering pairs. Required: at least the confidence.
void Constraints::weigh_evidence() {
  const std::size_t n = instances_.size();
  std::vector<std::vector<double>> strength(n, std::vector<double>(n, 0));
  // The extensions of the whole order, counted once for every pair.
  const std::optional<double> extensions =
      detail::count_linear_extensions(order_, detail::kMaxDownsets);
  for (InstanceId x = 0; x < n; ++x) {
    for (InstanceId y = 0; y < n; ++y) {
      if (!order_[x][y]) continue;
      bool covering = true;
      for (InstanceId z = 0; z < n && covering; ++z)
        covering = !(order_[x][z] && order_[z][y]);
      if (!covering) continue;
      if (instances_[x].unit == instances_[y].unit) {
        strength[x][y] = 1;
        continue;
      }
      // The rest of the order: the pair taken out for the count, then back.
      order_[x][y] = false;
      double p = detail::fraction_before(order_, x, y, extensions);
      order_[x][y] = true;
      const Precedence& pair = pairs_[x][y];
      strength[x][y] = detail::order_strength(pair.holds, pair.together - pair.holds, p,
                                              order_support_);
    }
  }
  // Strongest chains: the max-min closure (Floyd-Warshall over a DAG).
  for (InstanceId z = 0; z < n; ++z) {
    for (InstanceId x = 0; x < n; ++x) {
      if (!order_[x][z]) continue;
      for (InstanceId y = 0; y < n; ++y) {
        if (order_[z][y])
          strength[x][y] =
              std::max(strength[x][y], std::min(strength[x][z], strength[z][y]));
      }
    }
  }
  const double confidence = confidence_.to_double();
  precedes_.assign(n, std::vector<bool>(n, false));
  for (InstanceId x = 0; x < n; ++x) {
    for (InstanceId y = 0; y < n; ++y) {
      if (!order_[x][y]) continue;
      pairs_[x][y].strength = strength[x][y];
      Precedence p = pairs_[x][y];
      if (p.strength >= confidence) {
        precedence_.push_back(p);
        precedes_[x][y] = true;
      } else {
        habitual_.push_back(p);
      }
    }
  }
  std::stable_sort(
      habitual_.begin(), habitual_.end(),
      [](const Precedence& a, const Precedence& b) { return a.strength > b.strength; });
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
      position[d][by_unit_[step.unit][k - 1]] = at;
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

double Constraints::pattern_strength(std::size_t kept_by) {
  return detail::order_strength(kept_by, 0, 0.5, Amount(1));
}

double Constraints::sequence_strength(UnitId unit) const {
  return pattern_strength(instances_.at(by_unit_.at(unit).front()).demonstrations);
}

double Constraints::fixed_strength() const {
  // Every fixed position is kept by every demonstration.
  return pattern_strength(demonstrations_.size());
}

std::vector<Precedence> Constraints::uncertain(std::size_t limit) const {
  const double confidence = confidence_.to_double();
  std::vector<Precedence> out;
  for (const auto& p : habitual_) {
    if (p.strength > 1 - confidence &&
        instances_[p.before].unit != instances_[p.after].unit)
      out.push_back(p);
  }
  std::stable_sort(out.begin(), out.end(), [](const Precedence& a, const Precedence& b) {
    return std::abs(a.strength - 0.5) < std::abs(b.strength - 0.5);
  });
  if (out.size() > limit) out.resize(limit);
  return out;
}

std::string Constraints::describe(const Choice& choice) const {
  std::string out;
  for (InstanceId o : choice.options)
    out += (out.empty() ? "" : " or ") + instances_.at(o).id;
  return out;
}

std::string Constraints::describe(const Precedence& p) const {
  return instances_.at(p.before).id + " before " + instances_.at(p.after).id;
}

}  // namespace precon
