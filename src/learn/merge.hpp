// Incremental learning and merging (docs/formats.md, "Adding and merging"):
// a model keeps its catalogue and every demonstration, so adding
// demonstrations or merging two models gives exactly the model that
// learning from all of them at once gives: merging adds up what the two
// learned when that is exact, and relearns the union otherwise.
//
// Order: the first model's demonstrations, then the added (or second
// model's) ones. Order matters only through the tie rules ("tie: earliest
// demonstration"), so merge(A, B) equals learning A's file followed by B's.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/demonstration.hpp"
#include "precon/task/task.hpp"

namespace precon {

// The two tasks as one: `first`'s demonstrations then `second`'s. Throws
// Error when they are not the same task: different thresholds, one with a
// catalogue and one without, or different catalogues. Without a catalogue
// it is rebuilt from all the demonstrations, as learning them at once does.
// The name is `first`'s, or `second`'s when `first` has none.
[[nodiscard]] Task combine_tasks(const Task& first, const Task& second);

// `model`'s task with `more` appended (plain-text demonstrations carry no
// catalogue or threshold: they are checked against the model's catalogue
// when it has one). Throws Error naming the offending step.
[[nodiscard]] Task with_demonstrations(const Task& task, std::vector<Demonstration> more);

// The model of the combined task: from what the two learned when that is
// exact (the union removes what each part removed, and its generalized
// behaviors are the parts': the relevance counts, units, unit logs and
// constraint statistics add up), else learned from the combined
// demonstrations. Either way the model learning them at once gives.
[[nodiscard]] Model merge_models(const Model& first, const Model& second);
[[nodiscard]] Model add_demonstrations(const Model& model,
                                       std::vector<Demonstration> more);

namespace detail {
// A catalogue rebuilt from the demonstrations, with the names its behaviors
// had in `a` or `b` (an event log's activity names: docs/formats.md).
[[nodiscard]] Catalogue keep_names(const Catalogue& rebuilt, const Catalogue& a,
                                   const Catalogue& b);
// merge_models, saying in `replanned` how many of the two models were
// normalized again under the union's plan and units (0: the union was put
// together from what both learned; for tests).
[[nodiscard]] Model merge_from_statistics(const Model& first, const Model& second,
                                          std::size_t* replanned);

// One of the models whose constraint statistics are added up, with where
// its units and demonstrations go in the union.
struct StatisticsPart {
  // Read only for counts at the first positions not given (may be null
  // where the caller gives them: eval's blocks).
  const Model* model;
  std::vector<UnitId> units;  // per unit of the part: the union's
  ConstraintStatistics statistics;
  std::size_t first_demonstration;  // in the union
  // Per instance of the part (in the order of statistics.count_votes: each
  // unit's, one per time a demonstration does it), how many of its
  // demonstrations have it where the union's first demonstration has it
  // (0 where that one has none), when the caller knows; empty: counted from
  // the part's unit log.
  std::vector<std::size_t> at_first_positions;
};
// The constraint statistics of the union of `parts` (in order, over `units`
// units) from theirs: what Constraints::count gives for the union, when the
// union's units are the parts' (merge_models' path from the statistics; eval
// adds up blocks of demonstrations with it).
[[nodiscard]] ConstraintStatistics statistics_of_union(
    std::size_t units, const std::vector<StatisticsPart>& parts);
}  // namespace detail

}  // namespace precon
