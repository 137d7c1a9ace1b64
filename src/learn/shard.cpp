#include "learn/shard.hpp"

#include <algorithm>
#include <limits>
#include <memory>

#include "precon/util/error.hpp"

namespace precon {
namespace {

std::string amounts_text(const std::vector<Amount>& amounts) {
  std::string out = "[";
  for (std::size_t i = 0; i < amounts.size(); ++i)
    out += (i > 0 ? ", " : "") + amounts[i].to_string();
  return out + "]";
}

// The first difference between two catalogues, or "" when they are equal.
std::string catalogue_difference(const Catalogue& a, const Catalogue& b) {
  const auto& x = a.behaviors();
  const auto& y = b.behaviors();
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
    std::string where = "behavior " + std::to_string(i + 1) + " is ";
    if (x[i].id != y[i].id)
      return where + "'" + x[i].id + "' in one and '" + y[i].id + "' in the other";
    if (x[i].amounts != y[i].amounts) {
      return "'" + x[i].id + "' allows " + amounts_text(x[i].amounts) + " in one and " +
             amounts_text(y[i].amounts) + " in the other";
    }
    if (x[i].name != y[i].name || x[i].unit != y[i].unit)
      return "'" + x[i].id + "' has a different name or unit";
  }
  if (x.size() != y.size()) {
    return "one declares " + std::to_string(x.size()) + " behaviors and the other " +
           std::to_string(y.size());
  }
  return "";
}

[[noreturn]] void not_same_task(const Task& first, const Task& second,
                                const std::string& why) {
  throw InputError("cannot combine " +
                   (first.source.empty() ? "the model" : first.source) + " and " +
                   (second.source.empty() ? "the other model" : second.source) + ": " +
                   why + "; they must be learned from the same task");
}

// The shards' catalogues as learning their demonstrations at once builds
// it: each behavior in order of first appearance with the amounts seen. A
// shard's catalogue is already its own demonstrations' in that order, so
// replaying them shard by shard is replaying the steps.
Catalogue combined_catalogue(std::span<const ShardRelevance> shards) {
  Catalogue rebuilt;
  std::vector<const Catalogue*> from;
  for (const auto& shard : shards) {
    from.push_back(&shard.header.catalogue);
    for (const auto& spec : shard.header.catalogue.behaviors()) {
      for (const auto& amount : spec.amounts) rebuilt.allow(spec.id, amount);
    }
  }
  return with_names(rebuilt, from);
}

// Appends `log`'s demonstrations (its symbols over `behaviors`) to `out`,
// each symbol interned on first appearance, as reading them in order does.
void append_events(EventLog& out, const EventLog& log,
                   const std::vector<std::uint32_t>& behaviors) {
  append_translated(
      out, log,
      [&](std::uint32_t s, std::size_t) {
        const Symbol& from = log.symbol(s);
        return out.intern(behaviors[from.behavior], from.amount);
      },
      [&](std::size_t d) { out.end_demonstration(log.line(d), log.case_id(d)); });
}

// The same for unit logs, whose unit numbers are already the plan's.
void append_units(UnitLog& out, const UnitLog& log) {
  append_translated(
      out, log, [&](std::uint32_t s, std::size_t) { return out.intern(log.symbol(s)); },
      [&](std::size_t) { out.end_demonstration(); });
}

// Each behavior of `shard`'s catalogue: its place in the plan's.
std::vector<std::uint32_t> plan_behaviors(const Catalogue& shard, const Catalogue& plan) {
  std::vector<std::uint32_t> out;
  for (const auto& spec : shard.behaviors()) {
    auto at = plan.index_of(spec.id);
    if (!at) {
      throw InputError("behavior '" + spec.id + "' of a shard is not in the plan");
    }
    out.push_back(static_cast<std::uint32_t>(*at));
  }
  return out;
}

// A shard's choice evidence over the plan's catalogue, with the pairs its
// counts imply: a behavior every one of its demonstrations has is together
// with each behavior it has.
ChoiceEvidence choices_in_plan(const ShardRelevance& shard, const Catalogue& catalogue,
                               const std::vector<char>& candidates) {
  const auto& behaviors = shard.header.catalogue.behaviors();
  std::vector<std::uint32_t> global(behaviors.size());
  for (std::size_t b = 0; b < behaviors.size(); ++b)
    global[b] = static_cast<std::uint32_t>(*catalogue.index_of(behaviors[b].id));
  auto to_global = [&](std::uint32_t b) {
    if (b == ChoiceEvidence::kEnd) return b;
    if (b >= global.size())
      throw InputError("a shard's choice evidence names behavior " + std::to_string(b));
    return global[b];
  };
  const ChoiceEvidence& local = shard.choices;
  if (local.places.size() % 3 != 0 || local.together.size() % 2 != 0)
    throw InputError("a shard's choice evidence is cut short");
  std::vector<std::uint32_t> repeated;
  for (std::uint32_t b : local.repeated) repeated.push_back(to_global(b));
  std::vector<std::uint32_t> places;
  for (std::uint32_t b : local.places) places.push_back(to_global(b));
  std::vector<std::uint32_t> together;
  auto add_pair = [&](std::uint32_t a, std::uint32_t b) {
    together.push_back(std::min(a, b));
    together.push_back(std::max(a, b));
  };
  for (std::size_t i = 0; i < local.together.size(); i += 2)
    add_pair(to_global(local.together[i]), to_global(local.together[i + 1]));
  for (std::size_t u = 0; u < behaviors.size(); ++u) {
    if (shard.containing[u] != shard.demonstrations || candidates[global[u]] == 0)
      continue;
    for (std::size_t b = 0; b < behaviors.size(); ++b) {
      if (b != u && shard.containing[b] > 0 && candidates[global[b]] != 0)
        add_pair(global[u], global[b]);
    }
  }
  ChoiceEvidence mapped;
  mapped.repeated = std::move(repeated);
  mapped.places = std::move(places);
  mapped.together = std::move(together);
  ChoiceEvidence out;
  out.merge(mapped);  // sorted, without duplicates
  return out;
}

ChoiceEvidence merged_choices(std::span<const ShardRelevance> shards,
                              const Catalogue& catalogue,
                              std::span<const std::size_t> containing,
                              std::size_t demonstrations) {
  const std::vector<char> candidates = choice_candidates(containing, demonstrations);
  ChoiceEvidence out;
  for (const auto& shard : shards)
    out.merge(choices_in_plan(shard, catalogue, candidates));
  return out;
}

}  // namespace

void check_same_task(const Task& first, const Task& second) {
  if (first.threshold != second.threshold) {
    not_same_task(first, second,
                  "their thresholds differ (" + first.threshold.to_string() + " and " +
                      second.threshold.to_string() + ")");
  }
  if (first.catalogue_given != second.catalogue_given) {
    not_same_task(first, second,
                  "one declares a catalogue of behaviors and the other does not");
  }
  if (first.catalogue_given) {
    std::string difference = catalogue_difference(first.catalogue, second.catalogue);
    if (!difference.empty())
      not_same_task(first, second, "their catalogues differ: " + difference);
  }
}

Catalogue with_names(const Catalogue& rebuilt, std::span<const Catalogue* const> from) {
  Catalogue out;
  for (BehaviorSpec spec : rebuilt.behaviors()) {
    for (const Catalogue* catalogue : from) {
      const BehaviorSpec* known = catalogue->find(spec.id);
      if (spec.name.empty() && known != nullptr) spec.name = known->name;
    }
    out.add(std::move(spec));
  }
  return out;
}

ChoiceEvidence implied_choices(const ShardRelevance& shard, const Catalogue& catalogue) {
  return choices_in_plan(shard, catalogue,
                         std::vector<char>(catalogue.behaviors().size(), 1));
}

ShardPlan plan_shards(std::span<const ShardRelevance> shards) {
  return plan_shards(shards, ChoicesOf{});
}

ShardPlan plan_shards(std::span<const ShardRelevance> shards,
                      const ChoicesOf& choices_of) {
  if (shards.empty()) throw InputError("the task has no demonstrations (no shards)");
  ShardPlan plan;
  plan.header = shards.front().header;
  for (const auto& shard : shards.subspan(1)) {
    check_same_task(plan.header, shard.header);
    if (plan.header.name.empty()) plan.header.name = shard.header.name;
  }
  if (!plan.header.catalogue_given) plan.header.catalogue = combined_catalogue(shards);
  const Catalogue& catalogue = plan.header.catalogue;
  std::vector<std::size_t> containing(catalogue.behaviors().size(), 0);
  for (const auto& shard : shards) {
    const auto& behaviors = shard.header.catalogue.behaviors();
    if (shard.containing.size() != behaviors.size())
      throw InputError("a shard's relevance counts do not fit its catalogue");
    for (std::size_t b = 0; b < behaviors.size(); ++b)
      containing[*catalogue.index_of(behaviors[b].id)] += shard.containing[b];
    plan.demonstrations += shard.demonstrations;
  }
  plan.removed = removals_of(containing, plan.demonstrations, catalogue,
                             plan.header.threshold, nullptr, &plan.header.told);
  // As learning all at once: the choices are read only when the plain rule
  // removes something.
  if (!plan.removed.empty()) {
    ChoiceEvidence choices =
        choices_of ? choices_of(catalogue)
                   : merged_choices(shards, catalogue, containing, plan.demonstrations);
    plan.removed = removals_of(containing, plan.demonstrations, catalogue,
                               plan.header.threshold, &choices, &plan.header.told);
  }
  return plan;
}

void merge_neighbours(ShardNeighbours& into, const ShardNeighbours& later) {
  if (into.next.size() != later.next.size() || into.prev.size() != later.prev.size() ||
      into.seen.size() != later.seen.size()) {
    throw InputError("neighbour tables of different catalogues");
  }
  // The table of both is what noting all their pairs in turn gives.
  auto join = [](int& slot, int other) {
    if (other == ShardNeighbours::kUnset || slot == other) return;
    slot = slot == ShardNeighbours::kUnset ? other : ShardNeighbours::kNone;
  };
  for (std::size_t b = 0; b < into.next.size(); ++b) {
    join(into.next[b], later.next[b]);
    join(into.prev[b], later.prev[b]);
    into.seen[b] = static_cast<char>(into.seen[b] != 0 || later.seen[b] != 0);
  }
}

Model assemble_shards(
    const ShardPlan& plan, std::vector<Unit> units,
    std::span<const LoggedTask* const> shards,
    std::span<const ShardUnitLog* const> unit_logs,
    const std::function<PrefixIndex(std::shared_ptr<const UnitLog>)>& index_of) {
  if (shards.size() != unit_logs.size())
    throw InputError("as many unit logs as shards expected");
  LoggedTask all{plan.header, EventLog{}};
  std::size_t steps = 0;
  std::size_t demonstrations = 0;
  for (const LoggedTask* shard : shards) {
    steps += shard->log.step_count();
    demonstrations += shard->log.demonstration_count();
  }
  all.log.reserve_steps(steps, demonstrations);
  auto unit_log = std::make_shared<UnitLog>();
  unit_log->reserve_steps(steps, demonstrations);
  for (auto& unit : units) unit.demonstrations = 0;
  for (std::size_t i = 0; i < shards.size(); ++i) {
    const ShardUnitLog& part = *unit_logs[i];
    if (part.containing.size() != units.size() ||
        part.log.demonstration_count() != shards[i]->log.demonstration_count())
      throw InputError("a shard's unit log does not fit its shard or the units");
    append_events(all.log, shards[i]->log,
                  plan_behaviors(shards[i]->header.catalogue, plan.header.catalogue));
    append_units(*unit_log, part.log);
    for (std::size_t u = 0; u < units.size(); ++u)
      units[u].demonstrations += part.containing[u];
  }
  CompactNormalized learned{std::move(units), unit_log, plan.removed};
  if (!index_of) return Model::assemble(std::move(all), std::move(learned));
  PrefixIndex index = index_of(std::move(unit_log));
  return Model::assemble(std::move(all), std::move(learned), std::move(index));
}

void append_shard_units(ShardUnitLog& into, const ShardUnitLog& later) {
  if (later.containing.size() != into.containing.size())
    throw InputError("a shard's unit log does not fit the units");
  into.log.reserve_steps(
      into.log.step_count() + later.log.step_count(),
      into.log.demonstration_count() + later.log.demonstration_count());
  append_units(into.log, later.log);
  for (std::size_t u = 0; u < into.containing.size(); ++u)
    into.containing[u] += later.containing[u];
}

void append_shard_events(LoggedTask& into, const LoggedTask& later) {
  into.log.reserve_steps(
      into.log.step_count() + later.log.step_count(),
      into.log.demonstration_count() + later.log.demonstration_count());
  append_events(into.log, later.log,
                plan_behaviors(later.header.catalogue, into.header.catalogue));
}

ShardRounds run_shard_rounds(std::span<const LoggedTask> shards, const ShardPlan& plan) {
  ShardNeighbours neighbours = neighbours_of(shards.front(), plan);
  for (const auto& shard : shards.subspan(1))
    merge_neighbours(neighbours, neighbours_of(shard, plan));
  ShardRounds rounds;
  rounds.units = units_of(neighbours, plan);
  for (const auto& shard : shards)
    rounds.unit_logs.push_back(unit_log_of(shard, plan, rounds.units));
  for (std::size_t i = 0; i < shards.size(); ++i) {
    rounds.shards.push_back(&shards[i]);
    rounds.unit_log_ptrs.push_back(&rounds.unit_logs[i]);
  }
  return rounds;
}

Model learn_sharded(std::span<const LoggedTask> shards) {
  std::vector<ShardRelevance> relevance;
  for (const auto& shard : shards) relevance.push_back(relevance_of(shard));
  ShardPlan plan = plan_shards(relevance);
  ShardRounds rounds = run_shard_rounds(shards, plan);
  return assemble_shards(plan, std::move(rounds.units), rounds.shards,
                         rounds.unit_log_ptrs);
}

}  // namespace precon
