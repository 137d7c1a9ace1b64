// Sharded learning in case order (issue 33): shards whose demonstrations
// have case IDs (a Dask DataFrame's partitions, each read by case order)
// learned as all their demonstrations in one case order, wherever each
// case lies: the model a CSV file or one DataFrame of the same rows gives,
// whatever the rows' order and partitioning. shard.hpp's rounds stay as
// they are; what depends on order is the plan's catalogue (behaviors in
// order of first appearance) and the root's concatenation, here.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "learn/shard.hpp"

namespace precon {

// Per behavior of the shard's catalogue, the case ID of its first
// demonstration that does it; nullopt when some demonstration of the shard
// has no case ID (then shard order is the order).
[[nodiscard]] std::optional<std::vector<std::string>> first_cases_of(
    const LoggedTask& shard);

// plan_shards, with the catalogue (when the task gives none) in order of
// first appearance over all demonstrations in case order. `first_cases` is
// first_cases_of per shard; with a nullopt among them, plan_shards.
[[nodiscard]] ShardPlan plan_shards_in_case_order(
    std::span<const ShardRelevance> shards,
    std::span<const std::optional<std::vector<std::string>>> first_cases);

// assemble_shards over the shards' demonstrations in case order (merged:
// each shard is in case order already); in shard order when a shard has a
// demonstration without a case ID.
[[nodiscard]] Model assemble_shards_in_case_order(
    const ShardPlan& plan, std::vector<Unit> units,
    std::span<const LoggedTask* const> shards,
    std::span<const ShardUnitLog* const> unit_logs);

// All rounds in one process, in case order: what precon.dask's rounds give
// (python/precon/dask.py), Model::learn of the shards' demonstrations in
// case order.
[[nodiscard]] Model learn_sharded_in_case_order(std::span<const LoggedTask> shards);

}  // namespace precon
