// What precon learned from a task: the normalized demonstrations, one
// precondition graph per unit, and the prefix index used to execute them.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "precon/learn/fwd.hpp"
#include "precon/task/event_log.hpp"  // LoggedTask, parse_logged_text
#include "precon/task/task.hpp"

namespace precon {

struct CompactNormalized;

// Where a behavior sits in the learned units.
struct MemberRef {
  UnitId unit = 0;
  std::size_t member = 0;
};

// A model keeps the demonstrations as an event log and the normalized ones as
// a unit log (4 bytes a step each) with the prefix index over them. Task,
// Normalized and graph views are built on first use, once, and shared by
// copies: a copy of a Model is cheap, and all of it is immutable.
//
// The types it returns are defined in their own headers: the event log in
// task/event_log.hpp (included here: an embedder learns from a LoggedTask),
// and, private to precon (src/learn/), unit_log.hpp (Unit, UnitLog),
// normalize.hpp (Normalized, Removal), precondition_graph.hpp and
// prefix_index.hpp.
class Model {
 public:
  // Learns from a validated task (Chapter 3).
  [[nodiscard]] static Model learn(Task task);
  // Learns from a task held as an event log (parse_logged_text), without
  // building a Step per step.
  [[nodiscard]] static Model learn(LoggedTask task);
  // The model of a task whose normalization was done elsewhere (the rounds
  // of shard.hpp, a pickle): `learned` is what normalize_log gives for
  // `task`. Checked for consistency (units and removals name catalogue
  // behaviors, the unit log has the task's demonstrations and names only
  // its units, with one amount per member; InputError), not relearned.
  [[nodiscard]] static Model assemble(LoggedTask task, CompactNormalized learned);
  // The same with the prefix index over `learned`'s unit log read too (a
  // binary model file's, PrefixIndex::from_stored), not built again.
  [[nodiscard]] static Model assemble(LoggedTask task, CompactNormalized learned,
                                      PrefixIndex index);
  // The same for a task whose event log is made on first use by `events`
  // (the demonstrations of `index`'s unit log; without parameters): eval's
  // folds, whose models are asked for their units, index and statistics,
  // never for their events. Checked as above.
  [[nodiscard]] static Model assemble(Task header, std::function<EventLog()> events,
                                      std::vector<Unit> units,
                                      std::vector<Removal> removed, PrefixIndex index);

  // The task with its demonstrations as steps: a Step per step, built from
  // the event log on the first call (then kept, and shared by copies). A
  // computation, not an accessor: what needs only the name, threshold or
  // catalogue asks header().
  [[nodiscard]] const Task& build_task() const;
  // The task without its demonstrations (name, threshold, catalogue, source).
  [[nodiscard]] const Task& header() const;
  [[nodiscard]] const Catalogue& catalogue() const;
  [[nodiscard]] const Amount& threshold() const;
  [[nodiscard]] const EventLog& event_log() const;
  // Normalized demonstrations as UnitSteps, aggregated steps and repeats
  // (built on first use; unit_log() is the compact form).
  [[nodiscard]] const Normalized& normalized() const;
  [[nodiscard]] const UnitLog& unit_log() const;
  [[nodiscard]] const std::vector<Unit>& units() const;
  [[nodiscard]] const Unit& unit(UnitId id) const;
  [[nodiscard]] const std::vector<Removal>& removed() const;
  // Built on first use: execution needs only the prefix index, and a graph
  // with one node per event is what would make learning quadratic.
  [[nodiscard]] const std::vector<PreconditionGraph>& graphs() const;
  [[nodiscard]] const PrefixIndex& prefix_index() const;
  [[nodiscard]] std::size_t demonstration_count() const;

  // The unit and member a behavior belongs to; nullopt when it was removed
  // or never demonstrated.
  [[nodiscard]] std::optional<MemberRef> locate(std::string_view behavior) const;
  [[nodiscard]] const Removal* removal(std::string_view behavior) const;
  [[nodiscard]] std::optional<UnitId> unit_by_id(std::string_view id) const;
  // The amounts a behavior can do in one step.
  [[nodiscard]] const std::vector<Amount>& allowed_amounts(
      std::string_view behavior) const;
  // The constraint counts read with the model from a model file (nullptr
  // when it was learned from a task, or its file has none):
  // Constraints::learn starts from them instead of counting.
  [[nodiscard]] const ConstraintStatistics* constraint_statistics() const;
  // This model with `counts` (of its demonstrations: Constraints::check_fits)
  // as its constraint statistics: what a model file's reader returns. The
  // model itself is not changed.
  [[nodiscard]] Model with_constraint_statistics(ConstraintStatistics counts) const;

  // The demonstrations' arguments and states (parameters.hpp; empty for a
  // task without them): what learn/parameters.hpp learns from, kept beside
  // the event log, whose symbols are behaviors and amounts only.
  [[nodiscard]] const LogParameters& parameters() const;
  // Whether the task has anything of parameters: a behavior that declares
  // some, an object, an argument or a state.
  [[nodiscard]] bool has_parameters() const;
  // The task this model was learned from (Model::learn(Task) keeps it), or
  // nullptr when it was learned from an event log (then build_task() makes
  // one): what reads the demonstrations' arguments reads them there as they
  // are, without a copy.
  [[nodiscard]] const Task* task_learned_from() const;

  // What the teacher told (header().told): the facts the constraint model
  // takes as given (docs/constraints.md, "Told facts").
  [[nodiscard]] const ToldFacts& told() const;
  // This model with `told` as its told facts (validated against the
  // catalogue: InputError), the demonstrations and what was learned from
  // them the same. The model itself is not changed.
  [[nodiscard]] Model with_told(ToldFacts told) const;

  // "c d b" for a history of units.
  [[nodiscard]] std::string describe(const std::vector<UnitId>& history) const;

 private:
  struct State;  // src/learn/model.cpp
  explicit Model(std::shared_ptr<State> state);
  static Model learn_state(std::shared_ptr<State> state);
  // `index`: the prefix index over `learned`, moved from (built when null).
  static Model with_learned(std::shared_ptr<State> state, CompactNormalized learned,
                            PrefixIndex* index = nullptr);
  // The lookups of `state`'s units, its index set.
  static Model with_index(std::shared_ptr<State> state);

  std::shared_ptr<State> state_;
  std::shared_ptr<const ConstraintStatistics> statistics_;
};

}  // namespace precon
