#include "tests/constraints_oracle.hpp"

#include <algorithm>
#include <iterator>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>

#include "learn/normalize.hpp"
#include "learn/unit_log.hpp"
#include "precon/learn/model.hpp"

namespace precon::test {
namespace {

constexpr std::size_t kAbsent = static_cast<std::size_t>(-1);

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

void learn_instances(const Model& model, ConstraintCountsOracle& c,
                     std::vector<std::vector<InstanceId>>& by_unit) {
  const auto& demos = model.normalized().demonstrations;
  const std::size_t units = model.units().size();
  c.counts.assign(units, 0);
  c.min_counts.assign(units, demos.empty() ? 0 : static_cast<std::size_t>(-1));
  by_unit.assign(units, {});
  std::vector<std::vector<std::size_t>> occurrences(demos.size(),
                                                    std::vector<std::size_t>(units, 0));
  for (std::size_t d = 0; d < demos.size(); ++d) {
    for (const auto& step : demos[d]) ++occurrences[d][step.unit];
  }
  c.max_counts.assign(units, 0);
  for (UnitId u = 0; u < units; ++u) {
    std::map<std::size_t, std::size_t> votes;
    for (const auto& per_demo : occurrences) {
      c.min_counts[u] = std::min(c.min_counts[u], per_demo[u]);
      c.max_counts[u] = std::max(c.max_counts[u], per_demo[u]);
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
    c.counts[u] = best;
  }
  for (UnitId u = 0; u < units; ++u) {
    const Unit& unit = model.unit(u);
    for (std::size_t k = 1; k <= c.max_counts[u]; ++k) {
      Instance instance;
      instance.unit = u;
      instance.occurrence = k;
      instance.id = c.max_counts[u] > 1 ? unit.id + "#" + std::to_string(k) : unit.id;
      by_unit[u].push_back(c.instances.size());
      c.instances.push_back(std::move(instance));
    }
  }
  std::vector<std::vector<std::vector<Amount>>> amounts(c.instances.size());
  for (const auto& demo : demos) {
    std::vector<std::size_t> seen(units, 0);
    std::vector<InstanceId> sequence;
    for (const auto& step : demo) {
      InstanceId id = by_unit[step.unit][seen[step.unit]++];
      sequence.push_back(id);
      amounts[id].push_back(step.amounts);
    }
    c.demonstrations.push_back(std::move(sequence));
  }
  for (InstanceId i = 0; i < c.instances.size(); ++i) {
    Instance& instance = c.instances[i];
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

// The required instances right before and right after instance i in
// demonstration d (nullopt: the start, the end), read off d directly.
struct Surroundings {
  std::optional<InstanceId> before;
  std::optional<InstanceId> after;
  friend bool operator==(const Surroundings&, const Surroundings&) = default;
};

std::optional<Surroundings> surroundings(const ConstraintCountsOracle& c,
                                         const std::vector<InstanceId>& demo,
                                         InstanceId i) {
  auto at = std::find(demo.begin(), demo.end(), i);
  if (at == demo.end()) return std::nullopt;
  auto required = [&](InstanceId j) { return c.instances[j].required; };
  Surroundings s;
  auto before = std::find_if(std::make_reverse_iterator(at), demo.rend(), required);
  if (before != demo.rend()) s.before = *before;
  auto after = std::find_if(std::next(at), demo.end(), required);
  if (after != demo.end()) s.after = *after;
  return s;
}

// docs/constraints.md, "exclusive choices": optional units done once that
// never occur in the same demonstration and fill the same place (the same
// required instances right around them in some demonstration of each).
bool exclusive(const ConstraintCountsOracle& c, InstanceId a, InstanceId b) {
  std::vector<Surroundings> places_of_a;
  for (const auto& demo : c.demonstrations) {
    auto sa = surroundings(c, demo, a);
    auto sb = surroundings(c, demo, b);
    if (sa && sb) return false;  // together in one demonstration
    if (sa) places_of_a.push_back(*sa);
  }
  for (const auto& demo : c.demonstrations) {
    auto sb = surroundings(c, demo, b);
    if (sb && std::find(places_of_a.begin(), places_of_a.end(), *sb) != places_of_a.end())
      return true;
  }
  return false;
}

// In the instances' order, each candidate not yet in a choice opens one and
// takes every later candidate exclusive with all the options it has; a
// choice needs two options.
void learn_choices(ConstraintCountsOracle& c,
                   const std::vector<std::vector<InstanceId>>& by_unit) {
  std::vector<InstanceId> candidates;
  for (InstanceId i = 0; i < c.instances.size(); ++i) {
    const Instance& instance = c.instances[i];
    if (!instance.required && by_unit[instance.unit].size() == 1) candidates.push_back(i);
  }
  std::set<InstanceId> taken;
  for (InstanceId opener : candidates) {
    if (taken.count(opener) != 0) continue;
    Choice choice;
    choice.options = {opener};
    for (InstanceId other : candidates) {
      bool joins = other > opener && taken.count(other) == 0 &&
                   std::all_of(choice.options.begin(), choice.options.end(),
                               [&](InstanceId o) { return exclusive(c, o, other); });
      if (joins) choice.options.push_back(other);
    }
    if (choice.options.size() == 1) continue;
    for (InstanceId o : choice.options) {
      taken.insert(o);
      c.instances[o].choice = c.choices.size();
      choice.demonstrations += c.instances[o].demonstrations;
    }
    choice.required = choice.demonstrations == c.demonstrations.size();
    c.choices.push_back(std::move(choice));
  }
}

void plan_instances(ConstraintCountsOracle& c,
                    const std::vector<std::vector<InstanceId>>& by_unit) {
  const std::size_t everyone = c.demonstrations.size();
  for (auto& instance : c.instances) {
    const Instance& first = c.instances[by_unit[instance.unit].front()];
    instance.planned =
        instance.required || (instance.occurrence <= c.counts[instance.unit] &&
                              2 * first.demonstrations > everyone && !instance.choice);
  }
  for (const auto& choice : c.choices) {
    if (2 * choice.demonstrations <= everyone) continue;
    InstanceId best = choice.options.front();
    for (InstanceId o : choice.options) {
      if (c.instances[o].demonstrations > c.instances[best].demonstrations) best = o;
    }
    c.instances[best].planned = true;
  }
}

void count_pairs(ConstraintCountsOracle& c) {
  const std::size_t n = c.instances.size();
  std::vector<std::vector<std::size_t>> index(c.demonstrations.size(),
                                              std::vector<std::size_t>(n, kAbsent));
  for (std::size_t d = 0; d < c.demonstrations.size(); ++d) {
    for (std::size_t j = 0; j < c.demonstrations[d].size(); ++j)
      index[d][c.demonstrations[d][j]] = j;
  }
  c.pairs.assign(n, std::vector<OraclePair>(n));
  for (InstanceId x = 0; x < n; ++x) {
    for (InstanceId y = 0; y < n; ++y) {
      if (x == y) continue;
      OraclePair& p = c.pairs[x][y];
      for (const auto& at : index) {
        if (at[x] == kAbsent || at[y] == kAbsent) continue;
        ++p.together;
        if (at[x] < at[y]) ++p.holds;
        if (at[x] + 1 == at[y]) ++p.adjacent;
      }
    }
  }
}

void learn_fixed_positions(const Model& model, ConstraintCountsOracle& c,
                           const std::vector<std::vector<InstanceId>>& by_unit) {
  const auto& demos = model.normalized().demonstrations;
  if (demos.empty()) return;
  std::vector<std::vector<std::size_t>> position(
      demos.size(), std::vector<std::size_t>(c.instances.size(), kAbsent));
  for (std::size_t d = 0; d < demos.size(); ++d) {
    std::vector<std::size_t> seen(model.units().size(), 0);
    std::size_t at = 1;
    for (const auto& step : demos[d]) {
      std::size_t k = ++seen[step.unit];
      position[d][by_unit[step.unit][k - 1]] = at;
      at += model.unit(step.unit).members.size();
    }
  }
  for (InstanceId i = 0; i < c.instances.size(); ++i) {
    std::size_t p = position[0][i];
    bool fixed = p != kAbsent;
    for (const auto& per_demo : position) fixed = fixed && per_demo[i] == p;
    if (fixed) c.fixed.push_back(FixedPosition{i, p});
  }
}

}  // namespace

ConstraintCountsOracle count_constraints_oracle(const Model& model) {
  ConstraintCountsOracle c;
  std::vector<std::vector<InstanceId>> by_unit;
  learn_instances(model, c, by_unit);
  learn_choices(c, by_unit);
  plan_instances(c, by_unit);
  count_pairs(c);
  learn_fixed_positions(model, c, by_unit);
  return c;
}

}  // namespace precon::test
