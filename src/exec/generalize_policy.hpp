// --mode generalize: a planner that executes the constraint model instead of
// replaying a demonstrated history. It does every planned instance (the
// required ones, and the optional ones most demonstrations do; members
// consecutively: the Session does that), obeys every required precedence and
// fixed position, and never walks into a dead end.
// docs/constraints.md describes the search and its cost.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "precon/exec/policy.hpp"
#include "precon/learn/constraints.hpp"

namespace precon {

// Where a history of units stands against the constraint model.
struct Progress {
  std::vector<bool> done;  // per instance
  // Per instance: not needed by the plan (not planned, or another option of
  // its choice was done). The search treats it as done.
  std::vector<bool> skipped;
  std::vector<std::size_t> started_at;   // per instance: its position, 0 if not done
  std::vector<std::size_t> occurrences;  // per unit, in the history
  std::size_t position = 1;              // where the next unit would start
  std::optional<UnitId> last;            // the last unit of the history
  std::size_t remaining = 0;             // instances needed and not done

  [[nodiscard]] bool complete() const { return remaining == 0; }
};

[[nodiscard]] Progress progress_of(const Model& model, const Constraints& constraints,
                                   const std::vector<UnitId>& history);

// What the planner may start next, and how much it had to relax to find it.
struct PlanStep {
  std::vector<InstanceId> allowed;  // each leaves the rest completable
  // Fixed positions given up (latest first) because a helper made them
  // unreachable; 0 normally.
  std::size_t relaxed_fixed = 0;
  // True when a unit had to follow itself (two occurrences back to back,
  // which a normalizer would read as one).
  bool relaxed_adjacency = false;
};

// The instances that may start after `history`: their live predecessors are
// done, they respect every live fixed position, and the rest can still be
// completed (an exact search when fixed positions are live). Empty only when
// every instance is done.
[[nodiscard]] PlanStep plan_next(const Model& model, const Constraints& constraints,
                                 const std::vector<UnitId>& history);

// The constraints a step of `unit` after `history` breaks, in words
// ("Sa before E; B always 5th"); empty when it breaks none.
[[nodiscard]] std::string broken_by(const Model& model, const Constraints& constraints,
                                    const std::vector<UnitId>& history, UnitId unit);

// Why a step of `unit` after `history` that breaks no rule of its own
// (broken_by is empty) is not allowed: the rules the rest can then no longer
// keep, in words ("the rule that b0 is never done twice in a row (what is
// left cannot keep its occurrences apart)"; "B always 5th (out of reach after
// it)"); empty when it costs none.
[[nodiscard]] std::string unreachable_by(const Model& model,
                                         const Constraints& constraints,
                                         const std::vector<UnitId>& history, UnitId unit);

// The planner as a policy. Learning the constraints happens once, here;
// each execution's cursor then keeps its own progress and votes.
class GeneralizePolicy : public Policy {
 public:
  // Over the constraint model of `model` (LearnedTask::policy makes one per
  // option set). `open_choices` are the options (behaviors) of each learned
  // behavior choice by the world (ParameterModel::choices): a choice of the
  // constraint model between them is kept open, every option of it that can
  // take the planned one's place offered (Option::open), for the world to
  // decide when it is next (docs/parameters.md); empty: none.
  GeneralizePolicy(std::shared_ptr<const Model> model,
                   std::shared_ptr<const Constraints> constraints,
                   const std::vector<std::vector<std::string>>& open_choices = {});
  ~GeneralizePolicy() override;

  [[nodiscard]] std::string_view name() const override { return "generalize"; }
  [[nodiscard]] PolicyCursor start() const override;
  // Non-empty when no order obeys every learned constraint (the planner then
  // relaxes, as plan_next describes).
  [[nodiscard]] std::vector<std::string> warnings() const override { return warnings_; }
  [[nodiscard]] const Constraints& constraints() const { return *constraints_; }

 private:
  class Cursor;

  std::shared_ptr<const Constraints> constraints_;
  std::vector<bool> open_;         // per choice of the constraint model
  std::unique_ptr<Cursor> start_;  // at the empty history, copied by start()
  std::vector<std::string> warnings_;
};

}  // namespace precon
