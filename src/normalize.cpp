#include "precon/normalize.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <set>
#include <unordered_set>

#include "precon/error.hpp"

namespace precon {
namespace {

// The one behavior that follows every occurrence of each behavior (or none).
struct Neighbours {
  std::map<std::string, std::optional<std::string>> next;
  std::map<std::string, std::optional<std::string>> prev;
};

// Neighbour of one behavior on one side, over dense behavior numbers.
constexpr int kUnset = -2;  // no occurrence seen yet
constexpr int kNone = -1;   // occurrences disagree, or one has no neighbour

void note_neighbour(int& slot, int neighbour) {
  if (slot == kUnset) {
    slot = neighbour;
  } else if (slot != neighbour) {
    slot = kNone;
  }
}

// One pass over the steps with behaviors numbered densely (a hash lookup
// per step); the per-behavior tables are then as before, A entries each.
Neighbours find_neighbours(const std::vector<std::vector<Step>>& demonstrations) {
  StringMap<int> number;
  std::vector<const std::string*> names;
  std::vector<int> next;
  std::vector<int> prev;
  std::vector<int> ids;
  for (const auto& demo : demonstrations) {
    ids.clear();
    for (const auto& step : demo) {
      auto [it, inserted] = number.try_emplace(step.behavior, static_cast<int>(names.size()));
      if (inserted) {
        names.push_back(&it->first);
        next.push_back(kUnset);
        prev.push_back(kUnset);
      }
      ids.push_back(it->second);
    }
    for (std::size_t i = 0; i < ids.size(); ++i) {
      note_neighbour(next[ids[i]], i + 1 < ids.size() ? ids[i + 1] : kNone);
      note_neighbour(prev[ids[i]], i > 0 ? ids[i - 1] : kNone);
    }
  }
  Neighbours n;
  auto named = [&](int id) {
    return id < 0 ? std::nullopt : std::optional<std::string>(*names[id]);
  };
  for (std::size_t b = 0; b < names.size(); ++b) {
    n.next.emplace(*names[b], named(next[b]));
    n.prev.emplace(*names[b], named(prev[b]));
  }
  return n;
}

std::size_t catalogue_rank(const Catalogue& catalogue, const std::string& id) {
  return catalogue.index_of(id).value_or(catalogue.behaviors().size());
}

std::string join(const std::vector<std::string>& parts, char separator) {
  std::string out;
  for (const auto& part : parts) {
    if (!out.empty()) out += separator;
    out += part;
  }
  return out;
}

}  // namespace

std::vector<Step> aggregate_repeats(const std::vector<Step>& steps,
                                    std::vector<std::vector<Amount>>* parts) {
  std::vector<Step> out;
  if (parts != nullptr) parts->clear();
  for (const auto& step : steps) {
    if (!out.empty() && out.back().behavior == step.behavior) {
      out.back().amount += step.amount;
      if (parts != nullptr) parts->back().push_back(step.amount);
    } else {
      out.push_back(step);
      if (parts != nullptr) parts->push_back({step.amount});
    }
  }
  return out;
}

std::vector<Removal> irrelevant_behaviors(const Task& task) {
  const std::size_t total = task.demonstrations.size();
  std::vector<Removal> removed;
  // One pass: how many demonstrations contain each catalogue behavior.
  const auto& behaviors = task.catalogue.behaviors();
  std::vector<std::size_t> containing_of(behaviors.size(), 0);
  std::vector<std::size_t> last_demo(behaviors.size(), total);
  for (std::size_t d = 0; d < total; ++d) {
    for (const auto& step : task.demonstrations[d].steps) {
      auto index = task.catalogue.index_of(step.behavior);
      if (!index || last_demo[*index] == d) continue;
      last_demo[*index] = d;
      ++containing_of[*index];
    }
  }
  for (std::size_t b = 0; b < behaviors.size(); ++b) {
    const BehaviorSpec& spec = behaviors[b];
    std::size_t containing = containing_of[b];
    if (containing == 0) continue;  // never demonstrated: nothing to remove
    if (Amount(static_cast<std::int64_t>(containing), static_cast<std::int64_t>(total)) <
        task.threshold) {
      removed.push_back(Removal{spec.id, containing, total});
    }
  }
  return removed;
}

std::vector<std::vector<std::string>> generalized_behaviors(
    const std::vector<std::vector<Step>>& demonstrations, const Catalogue& catalogue) {
  Neighbours n = find_neighbours(demonstrations);
  // x -> y when each is the other's only neighbour on that side.
  std::map<std::string, std::string> link;
  std::set<std::string> has_incoming;
  for (const auto& [x, y] : n.next) {
    if (!y || *y == x) continue;
    auto prev = n.prev.find(*y);
    if (prev != n.prev.end() && prev->second == x) {
      link[x] = *y;
      has_incoming.insert(*y);
    }
  }
  std::vector<std::vector<std::string>> chains;
  for (const auto& [start, ignored] : link) {
    if (has_incoming.count(start) != 0) continue;
    std::vector<std::string> chain{start};
    for (auto it = link.find(start); it != link.end(); it = link.find(it->second)) {
      chain.push_back(it->second);
    }
    chains.push_back(std::move(chain));
  }
  std::sort(chains.begin(), chains.end(), [&](const auto& a, const auto& b) {
    return catalogue_rank(catalogue, a.front()) < catalogue_rank(catalogue, b.front());
  });
  return chains;
}

Normalized normalize(const Task& task) {
  Normalized out;
  out.removed = irrelevant_behaviors(task);
  std::unordered_set<std::string> removed_ids;
  for (const auto& r : out.removed) removed_ids.insert(r.behavior);
  auto is_removed = [&](const std::string& behavior) {
    return !removed_ids.empty() && removed_ids.count(behavior) != 0;
  };

  for (std::size_t d = 0; d < task.demonstrations.size(); ++d) {
    std::vector<Step> kept;
    for (const auto& step : task.demonstrations[d].steps) {
      if (!is_removed(step.behavior)) kept.push_back(step);
    }
    std::vector<std::vector<Amount>> parts;
    out.aggregated.push_back(aggregate_repeats(kept, &parts));
    for (std::size_t i = 0; i < parts.size(); ++i) {
      if (parts[i].size() > 1) {
        const Step& step = out.aggregated.back()[i];
        out.repeats.push_back(Repeat{d, step.behavior, parts[i], step.amount});
      }
    }
  }

  // Units: the generalized behaviors, and every other behavior on its own.
  auto chains = generalized_behaviors(out.aggregated, task.catalogue);
  StringMap<std::pair<UnitId, std::size_t>> unit_of;  // behavior -> unit, member
  std::vector<std::vector<std::string>> members;
  std::set<std::string> in_chain;
  for (const auto& chain : chains) in_chain.insert(chain.begin(), chain.end());
  std::unordered_set<std::string> seen;
  for (const auto& demo : out.aggregated) {
    for (const auto& step : demo) {
      if (seen.size() == task.catalogue.behaviors().size()) break;
      seen.insert(step.behavior);
    }
  }
  for (const auto& spec : task.catalogue.behaviors()) {
    if (seen.count(spec.id) == 0) continue;
    if (in_chain.count(spec.id) == 0) {
      members.push_back({spec.id});
      continue;
    }
    for (const auto& chain : chains) {
      if (chain.front() == spec.id) members.push_back(chain);
    }
  }
  for (UnitId u = 0; u < members.size(); ++u) {
    for (std::size_t m = 0; m < members[u].size(); ++m) unit_of[members[u][m]] = {u, m};
    out.units.push_back(Unit{join(members[u], '+'), members[u], 0});
  }

  std::vector<std::size_t> last_demo(out.units.size(), out.aggregated.size());
  for (std::size_t d = 0; d < out.aggregated.size(); ++d) {
    const auto& demo = out.aggregated[d];
    UnitSequence sequence;
    sequence.reserve(demo.size());
    for (std::size_t i = 0; i < demo.size();) {
      auto [unit, member] = unit_of.at(demo[i].behavior);
      if (member != 0)
        throw Error("internal: generalized behavior split in a demonstration");
      UnitStep step{unit, {}};
      for (std::size_t m = 0; m < out.units[unit].members.size(); ++m, ++i) {
        step.amounts.push_back(demo.at(i).amount);
      }
      if (last_demo[unit] != d) {
        last_demo[unit] = d;
        ++out.units[unit].demonstrations;
      }
      sequence.push_back(std::move(step));
    }
    out.demonstrations.push_back(std::move(sequence));
  }
  return out;
}

}  // namespace precon
