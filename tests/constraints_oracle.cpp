#include "tests/constraints_oracle.hpp"

#include <algorithm>
#include <map>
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

using Place = std::pair<std::size_t, std::size_t>;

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

void learn_choices(ConstraintCountsOracle& c,
                   const std::vector<std::vector<InstanceId>>& by_unit) {
  const auto& demos = c.demonstrations;
  const std::size_t n = c.instances.size();
  auto single = [&](InstanceId i) {
    return !c.instances[i].required && by_unit[c.instances[i].unit].size() == 1 &&
           c.instances[i].demonstrations > 0;
  };
  std::vector<std::set<Place>> places(n);
  std::vector<std::vector<bool>> together(n, std::vector<bool>(n, false));
  for (const auto& demo : demos) {
    std::vector<std::size_t> previous(demo.size(), kAbsent);
    std::size_t last = kAbsent;
    for (std::size_t j = 0; j < demo.size(); ++j) {
      previous[j] = last;
      if (c.instances[demo[j]].required) last = demo[j];
    }
    std::size_t following = kAbsent;
    for (std::size_t j = demo.size(); j-- > 0;) {
      if (single(demo[j])) places[demo[j]].insert({previous[j], following});
      if (c.instances[demo[j]].required) following = demo[j];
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
      c.instances[o].choice = c.choices.size();
      choice.demonstrations += c.instances[o].demonstrations;
    }
    choice.required = choice.demonstrations == demos.size();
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
