#include "precon/normalize.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <set>

#include "precon/error.hpp"

namespace precon {
namespace {

// The one behavior that follows every occurrence of each behavior (or none).
struct Neighbours {
  std::map<std::string, std::optional<std::string>> next;
  std::map<std::string, std::optional<std::string>> prev;
};

void note_neighbour(std::map<std::string, std::optional<std::string>>& table,
                    const std::string& of, const std::string* neighbour) {
  auto [it, inserted] = table.try_emplace(
      of, neighbour ? std::optional<std::string>(*neighbour) : std::nullopt);
  if (!inserted && (neighbour == nullptr || it->second != *neighbour)) it->second.reset();
}

Neighbours find_neighbours(const std::vector<std::vector<Step>>& demonstrations) {
  Neighbours n;
  for (const auto& demo : demonstrations) {
    for (std::size_t i = 0; i < demo.size(); ++i) {
      const std::string* next = i + 1 < demo.size() ? &demo[i + 1].behavior : nullptr;
      const std::string* prev = i > 0 ? &demo[i - 1].behavior : nullptr;
      note_neighbour(n.next, demo[i].behavior, next);
      note_neighbour(n.prev, demo[i].behavior, prev);
    }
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
  for (const auto& spec : task.catalogue.behaviors()) {
    std::size_t containing = 0;
    for (const auto& demo : task.demonstrations) {
      bool has = std::any_of(demo.steps.begin(), demo.steps.end(),
                             [&](const Step& s) { return s.behavior == spec.id; });
      if (has) ++containing;
    }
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
  auto is_removed = [&](const std::string& behavior) {
    return std::any_of(out.removed.begin(), out.removed.end(),
                       [&](const Removal& r) { return r.behavior == behavior; });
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
  std::map<std::string, std::pair<UnitId, std::size_t>>
      unit_of;  // behavior -> unit, member
  std::vector<std::vector<std::string>> members;
  std::set<std::string> in_chain;
  for (const auto& chain : chains) in_chain.insert(chain.begin(), chain.end());
  std::set<std::string> seen;
  for (const auto& demo : out.aggregated) {
    for (const auto& step : demo) seen.insert(step.behavior);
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

  for (const auto& demo : out.aggregated) {
    UnitSequence sequence;
    std::set<UnitId> present;
    for (std::size_t i = 0; i < demo.size();) {
      auto [unit, member] = unit_of.at(demo[i].behavior);
      if (member != 0)
        throw Error("internal: generalized behavior split in a demonstration");
      UnitStep step{unit, {}};
      for (std::size_t m = 0; m < out.units[unit].members.size(); ++m, ++i) {
        step.amounts.push_back(demo.at(i).amount);
      }
      present.insert(unit);
      sequence.push_back(std::move(step));
    }
    for (UnitId u : present) ++out.units[u].demonstrations;
    out.demonstrations.push_back(std::move(sequence));
  }
  return out;
}

}  // namespace precon
