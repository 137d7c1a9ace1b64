// Sharded learning: Model::learn of demonstrations split into shards, done
// as a few map/reduce rounds over statistics that merge exactly, so that no
// process but the last ever holds more than its shard.
//
// Normalization (normalize.hpp) needs three global facts, each computed
// from the one before:
//   1. relevance: how many demonstrations contain each behavior (sums), and
//      from that the removed behaviors (the plan);
//   2. the neighbour table over the kept, aggregated demonstrations (each
//      behavior's one successor and predecessor, or a conflict: a join that
//      is associative and commutative), and from it the units;
//   3. each demonstration as unit steps, with how many demonstrations
//      contain each unit (sums).
// The root then concatenates the shards' event logs and unit logs in shard
// order (symbols re-interned in order of first appearance, as learning all
// at once interns them) and builds the prefix index: assemble_shards gives
// exactly the model Model::learn gives for all demonstrations in shard
// order (tests/shard_learn_property_test.cpp).
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "learn/normalize.hpp"
#include "learn/prefix_index.hpp"
#include "learn/unit_log.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/event_log.hpp"
#include "precon/task/task.hpp"

namespace precon {

// Round 1, on each shard: its header, and how many of its demonstrations
// contain each behavior of its catalogue.
struct ShardRelevance {
  Task header;  // without demonstrations
  std::size_t demonstrations = 0;
  std::vector<std::size_t> containing;  // per behavior of header.catalogue
  // Over header.catalogue's numbers; pairs with a behavior every one of the
  // shard's demonstrations has are left out (implied by `containing`).
  ChoiceEvidence choices;
};

// What the reducer of round 1 decides: the task all shards are part of
// (the catalogue, when none was given, in order of first appearance) and the
// behaviors it removes.
struct ShardPlan {
  Task header;
  std::vector<Removal> removed;
  std::size_t demonstrations = 0;
};

// Round 2, on each shard: the neighbour table of its kept demonstrations,
// over the plan's catalogue.
struct ShardNeighbours {
  // Per behavior: the behavior that follows (precedes) each of its
  // occurrences, kNone when they disagree or a demonstration ends (starts)
  // there, kUnset when it never occurs.
  std::vector<int> next;
  std::vector<int> prev;
  std::vector<char> seen;  // per behavior: kept and demonstrated
  static constexpr int kNone = -1;
  static constexpr int kUnset = -2;
};

// Round 3, on each shard: its demonstrations as unit steps, and how many of
// them contain each unit.
struct ShardUnitLog {
  std::vector<std::size_t> containing;  // per unit
  UnitLog log;
};

// Throws InputError unless the two tasks can be learned as one: the same
// threshold, both with a catalogue or both without, the same catalogues.
void check_same_task(const Task& first, const Task& second);

// `rebuilt` with each behavior's name taken from the first of `from` that
// names it (a catalogue rebuilt from demonstrations keeps their names).
[[nodiscard]] Catalogue with_names(const Catalogue& rebuilt,
                                   std::span<const Catalogue* const> from);

[[nodiscard]] ShardRelevance relevance_of(const LoggedTask& shard);
// The same without its `choices` (its counts alone).
[[nodiscard]] ShardRelevance relevance_counts_of(const LoggedTask& shard);
// Its `choices` alone (`containing` its counts): what plan_shards reads only
// when the plain rule removes a behavior, so that a caller who plans many
// runs of shards may read it only then.
[[nodiscard]] ChoiceEvidence shard_choices(const LoggedTask& shard,
                                           std::span<const std::size_t> containing);
// Relevance from the counts: the behaviors contained in fewer than
// `threshold` of `demonstrations`, in catalogue order; with `choices`, an
// option of an exclusive choice is judged by the demonstrations that make
// the choice (docs/constraints.md, "Relevance and choices"). With `told`, a
// told choice (`alternatives`) is judged the same way, by the
// demonstrations that do one of its options, and a told `not_alternatives`
// pair is never a choice.
[[nodiscard]] std::vector<Removal> removals_of(std::span<const std::size_t> containing,
                                               std::size_t demonstrations,
                                               const Catalogue& catalogue,
                                               const Amount& threshold,
                                               const ChoiceEvidence* choices = nullptr,
                                               const ToldFacts* told = nullptr);
// The behaviors a ShardRelevance's evidence must cover, and what relevance
// reads: every demonstrated behavior some demonstration lacks.
[[nodiscard]] std::vector<char> choice_candidates(std::span<const std::size_t> containing,
                                                  std::size_t demonstrations);
// Throws InputError when the shards are not the same task, or there are none.
[[nodiscard]] ShardPlan plan_shards(std::span<const ShardRelevance> shards);
// The same, the shards' choice evidence merged over the plan's catalogue
// given by `choices(catalogue)` when relevance reads it (a caller that
// plans many unions of the same shards, eval's folds, merges each once).
// What it gives may hold more pairs than the shards' own, in pairs with a
// behavior that is no candidate (in every demonstration or in none):
// relevance reads the pairs of candidates only (implied_choices).
using ChoicesOf = std::function<ChoiceEvidence(const Catalogue&)>;
[[nodiscard]] ShardPlan plan_shards(std::span<const ShardRelevance> shards,
                                    const ChoicesOf& choices);
// A shard's choice evidence over `catalogue` (its choices read), with the
// pairs its counts imply for every behavior, candidate or not: what
// plan_shards reads of it, in any union of shards.
[[nodiscard]] ChoiceEvidence implied_choices(const ShardRelevance& shard,
                                             const Catalogue& catalogue);

[[nodiscard]] ShardNeighbours neighbours_of(const LoggedTask& shard,
                                            const ShardPlan& plan);
// `into` then `later` (the join is commutative: order does not matter).
void merge_neighbours(ShardNeighbours& into, const ShardNeighbours& later);
// The units of the merged table (Unit::demonstrations still 0).
[[nodiscard]] std::vector<Unit> units_of(const ShardNeighbours& merged,
                                         const ShardPlan& plan);

// Throws InputError when `units` do not cover the shard's kept behaviors
// (units from another plan), or a repeat's total overflows. With
// `removed_containing`, also the demonstrations with each behavior of the
// shard's catalogue that the plan removes (0 for the kept ones), counted in
// the same pass: what demonstrations_containing says of those.
// `room`: the steps and demonstrations to make room for in its unit log, when
// more than the shard's own (shards appended to it later).
struct LogRoom {
  std::size_t steps = 0;
  std::size_t demonstrations = 0;
};
[[nodiscard]] ShardUnitLog unit_log_of(
    const LoggedTask& shard, const ShardPlan& plan, const std::vector<Unit>& units,
    std::vector<std::size_t>* removed_containing = nullptr, LogRoom room = {});

// Two shards of one plan as one, symbols re-interned in order of first
// appearance, as assemble_shards concatenates them (the model file's
// reading in two parts): `later`'s unit log appended to `into`'s with its
// counts of demonstrations per unit added, and its event log to `into`'s.
void append_shard_units(ShardUnitLog& into, const ShardUnitLog& later);
void append_shard_events(LoggedTask& into, const LoggedTask& later);

// The model of all shards' demonstrations, in shard order. With
// `index_of`, its prefix index is what that makes of the assembled unit log
// (eval's folds restrict the whole log's index: PrefixIndex::restricted)
// rather than built.
[[nodiscard]] Model assemble_shards(
    const ShardPlan& plan, std::vector<Unit> units,
    std::span<const LoggedTask* const> shards,
    std::span<const ShardUnitLog* const> unit_logs,
    const std::function<PrefixIndex(std::shared_ptr<const UnitLog>)>& index_of = {});

// The rounds after the plan, in one process: the neighbour tables merged,
// the units, and each shard's unit log (with the pointers the assembly
// takes).
struct ShardRounds {
  std::vector<Unit> units;
  std::vector<ShardUnitLog> unit_logs;
  std::vector<const LoggedTask*> shards;
  std::vector<const ShardUnitLog*> unit_log_ptrs;
};
[[nodiscard]] ShardRounds run_shard_rounds(std::span<const LoggedTask> shards,
                                           const ShardPlan& plan);

// All rounds in one process: Model::learn of the concatenated shards.
[[nodiscard]] Model learn_sharded(std::span<const LoggedTask> shards);

}  // namespace precon
