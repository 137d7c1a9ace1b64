#include "learn/shard_order.hpp"

#include <algorithm>
#include <cstdint>
#include <queue>
#include <tuple>

#include "precon/util/error.hpp"
#include "precon/util/hash.hpp"
#include "task/case_order.hpp"

namespace precon {
namespace {

constexpr std::uint32_t kNotYetInterned = 0xFFFFFFFFu;

bool all_have_case_ids(const EventLog& log) {
  if (!log.has_case_ids()) return false;
  for (std::size_t d = 0; d < log.demonstration_count(); ++d)
    if (log.case_id(d).empty()) return false;
  return true;
}

// Where a behavior first appears: the case, then (in that case's shard,
// which holds all of it) its place in the shard's catalogue, which lists
// the behaviors of one case in the order the case does them.
struct FirstAppearance {
  const std::string* case_id;
  std::size_t shard;
  std::size_t place;
};

bool appears_before(const FirstAppearance& a, const FirstAppearance& b) {
  if (*a.case_id != *b.case_id) return detail::case_before(*a.case_id, *b.case_id);
  return std::tie(a.shard, a.place) < std::tie(b.shard, b.place);
}

// The shards' catalogues as one, each behavior where it first appears in
// case order, with every amount any shard allows it.
Catalogue catalogue_in_case_order(
    std::span<const ShardRelevance> shards,
    std::span<const std::optional<std::vector<std::string>>> first_cases) {
  StringMap<FirstAppearance> first;
  std::vector<std::string> ids;
  for (std::size_t i = 0; i < shards.size(); ++i) {
    const auto& behaviors = shards[i].header.catalogue.behaviors();
    const auto& cases = *first_cases[i];
    if (cases.size() != behaviors.size())
      throw InputError("a shard's first cases do not fit its catalogue");
    for (std::size_t b = 0; b < behaviors.size(); ++b) {
      FirstAppearance here{&cases[b], i, b};
      auto [it, added] = first.emplace(behaviors[b].id, here);
      if (added) {
        ids.push_back(behaviors[b].id);
      } else if (appears_before(here, it->second)) {
        it->second = here;
      }
    }
  }
  std::stable_sort(ids.begin(), ids.end(), [&](const std::string& a, const std::string& b) {
    return appears_before(first.at(a), first.at(b));
  });
  Catalogue rebuilt;
  for (const std::string& id : ids) {
    for (const auto& shard : shards) {
      if (const BehaviorSpec* spec = shard.header.catalogue.find(id))
        for (const Amount& amount : spec->amounts) rebuilt.allow(id, amount);
    }
  }
  std::vector<const Catalogue*> from;
  for (const auto& shard : shards) from.push_back(&shard.header.catalogue);
  return with_names(rebuilt, from);
}

// The demonstrations of all shards in case order, as (shard, demonstration):
// a merge of the shards, each already in case order.
std::vector<std::pair<std::uint32_t, std::uint32_t>> merged_order(
    std::span<const LoggedTask* const> shards) {
  using Head = std::pair<std::uint32_t, std::uint32_t>;
  auto case_of = [&](const Head& h) { return shards[h.first]->log.case_id(h.second); };
  auto later = [&](const Head& a, const Head& b) {
    return detail::case_before(case_of(b), case_of(a));
  };
  std::priority_queue<Head, std::vector<Head>, decltype(later)> heads(later);
  std::size_t total = 0;
  for (std::uint32_t i = 0; i < shards.size(); ++i) {
    total += shards[i]->log.demonstration_count();
    if (shards[i]->log.demonstration_count() > 0) heads.emplace(i, 0);
  }
  std::vector<Head> out;
  out.reserve(total);
  while (!heads.empty()) {
    Head h = heads.top();
    heads.pop();
    out.push_back(h);
    if (h.second + 1 < shards[h.first]->log.demonstration_count())
      heads.emplace(h.first, h.second + 1);
  }
  return out;
}

}  // namespace

std::optional<std::vector<std::string>> first_cases_of(const LoggedTask& shard) {
  const EventLog& log = shard.log;
  if (!all_have_case_ids(log)) return std::nullopt;
  std::vector<std::string> out(shard.header.catalogue.behaviors().size());
  std::vector<char> seen(out.size(), 0);
  for (std::size_t d = 0; d < log.demonstration_count(); ++d) {
    for (std::uint32_t s : log.demonstration(d)) {
      std::uint32_t b = log.symbol(s).behavior;
      if (seen[b] != 0) continue;
      seen[b] = 1;
      out[b] = std::string(log.case_id(d));
    }
  }
  return out;
}

ShardPlan plan_shards_in_case_order(
    std::span<const ShardRelevance> shards,
    std::span<const std::optional<std::vector<std::string>>> first_cases) {
  bool ordered = !shards.empty() && first_cases.size() == shards.size() &&
                 !shards.front().header.catalogue_given &&
                 std::all_of(first_cases.begin(), first_cases.end(),
                             [](const auto& f) { return f.has_value(); });
  if (!ordered) return plan_shards(shards);
  // plan_shards puts the catalogue in order of first appearance in shard
  // order: a first shard of no demonstrations whose catalogue is the one in
  // case order gives that order, and changes no count.
  std::vector<ShardRelevance> with_order;
  with_order.reserve(shards.size() + 1);
  ShardRelevance order;
  order.header = shards.front().header;
  order.header.catalogue = catalogue_in_case_order(shards, first_cases);
  order.containing.assign(order.header.catalogue.behaviors().size(), 0);
  with_order.push_back(std::move(order));
  with_order.insert(with_order.end(), shards.begin(), shards.end());
  return plan_shards(with_order);
}

Model assemble_shards_in_case_order(const ShardPlan& plan, std::vector<Unit> units,
                                    std::span<const LoggedTask* const> shards,
                                    std::span<const ShardUnitLog* const> unit_logs) {
  bool ordered = std::all_of(shards.begin(), shards.end(), [](const LoggedTask* s) {
    return all_have_case_ids(s->log);
  });
  if (!ordered || shards.size() < 2)
    return assemble_shards(plan, std::move(units), shards, unit_logs);
  if (shards.size() != unit_logs.size())
    throw InputError("as many unit logs as shards expected");
  // One shard of every demonstration in case order, each symbol interned
  // where it first appears, as reading them in that order does.
  LoggedTask all{plan.header, EventLog{}};
  ShardUnitLog all_units;
  all_units.containing.assign(units.size(), 0);
  std::size_t steps = 0;
  std::vector<std::vector<std::uint32_t>> behaviors, symbols, unit_symbols;
  for (std::size_t i = 0; i < shards.size(); ++i) {
    const ShardUnitLog& part = *unit_logs[i];
    if (part.containing.size() != units.size() ||
        part.log.demonstration_count() != shards[i]->log.demonstration_count())
      throw InputError("a shard's unit log does not fit its shard or the units");
    for (std::size_t u = 0; u < units.size(); ++u)
      all_units.containing[u] += part.containing[u];
    steps += shards[i]->log.step_count();
    std::vector<std::uint32_t> places;
    for (const auto& spec : shards[i]->header.catalogue.behaviors()) {
      auto at = plan.header.catalogue.index_of(spec.id);
      if (!at) throw InputError("behavior '" + spec.id + "' of a shard is not in the plan");
      places.push_back(static_cast<std::uint32_t>(*at));
    }
    behaviors.push_back(std::move(places));
    symbols.emplace_back(shards[i]->log.symbol_count(), kNotYetInterned);
    unit_symbols.emplace_back(part.log.symbol_count(), kNotYetInterned);
  }
  const auto order = merged_order(shards);
  all.log.reserve_steps(steps, order.size());
  all_units.log.reserve_steps(steps, order.size());
  for (auto [i, d] : order) {
    const EventLog& log = shards[i]->log;
    for (std::uint32_t s : log.demonstration(d)) {
      std::uint32_t& symbol = symbols[i][s];
      if (symbol == kNotYetInterned)
        symbol = all.log.intern(behaviors[i][log.symbol(s).behavior], log.symbol(s).amount);
      all.log.push(symbol);
    }
    all.log.end_demonstration(log.line(d), log.case_id(d));
    const UnitLog& unit_log = unit_logs[i]->log;
    for (std::uint32_t s : unit_log.demonstration(d)) {
      std::uint32_t& symbol = unit_symbols[i][s];
      if (symbol == kNotYetInterned) symbol = all_units.log.intern(unit_log.symbol(s));
      all_units.log.push(symbol);
    }
    all_units.log.end_demonstration();
  }
  const LoggedTask* one[] = {&all};
  const ShardUnitLog* one_log[] = {&all_units};
  return assemble_shards(plan, std::move(units), one, one_log);
}

Model learn_sharded_in_case_order(std::span<const LoggedTask> shards) {
  std::vector<ShardRelevance> relevance;
  std::vector<std::optional<std::vector<std::string>>> first_cases;
  for (const auto& shard : shards) {
    relevance.push_back(relevance_of(shard));
    first_cases.push_back(first_cases_of(shard));
  }
  ShardPlan plan = plan_shards_in_case_order(relevance, first_cases);
  ShardRounds rounds = run_shard_rounds(shards, plan);
  return assemble_shards_in_case_order(plan, std::move(rounds.units), rounds.shards,
                                       rounds.unit_log_ptrs);
}

}  // namespace precon
