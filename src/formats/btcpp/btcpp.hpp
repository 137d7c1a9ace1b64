// BehaviorTree.CPP v4 XML (docs/formats.md, "BehaviorTree.CPP"): the learned
// order as a tree (`graph --format btcpp`) and one execution as a Sequence
// (`run --format btcpp`). Every tree calls one action, `Step`, with the input
// ports `behavior` (a precon behavior ID) and `amount` (exact text, "1/3"),
// declared in a <TreeNodesModel> so that Groot2 shows them; every port value
// is a literal on a Step, never passed through a SubTree.
// Private to precon (src/): not installed, not part of the public API.
#pragma once

#include <string>
#include <vector>

#include "precon/exec/learned_task.hpp"
#include "precon/exec/session.hpp"
#include "precon/learn/fwd.hpp"

namespace precon {

// The plan -- the units in the order `run --mode generalize` does them
// (SessionState::history) -- as a tree that, ticked left to right, does the
// plan, and whose other orders keep every required constraint. By
// contiguous stretches of the plan: a Sequence where every step of one
// stretch precedes every step after it, a Parallel (success_count = every
// child) of stretches no order relates, and otherwise a Sequence of layers
// (each a Parallel of consecutive steps no order relates). The order is the
// learned precedence with each fixed-position instance placed between what
// the plan does before and after it, so that every order the tree allows
// keeps its position. A generalized behavior is a Sequence (named by its
// unit) of its members' Steps, each amount a literal on the Step
// (BehaviorTree.CPP 4.9.1 and later type a numeric literal passed through a
// SubTree port as a number, which a std::string port then refuses). No
// step: an AlwaysSuccess.
[[nodiscard]] std::string btcpp_task_tree(const Model& model, const Constraints& c,
                                          const std::vector<UnitId>& plan);
// That tree for the plan `run --mode generalize` makes with `options` (seed
// 0, no helper): what `graph --format btcpp` writes.
[[nodiscard]] std::string btcpp_task_tree(LearnedTask& task,
                                          const ConstraintOptions& options);
// One execution: a Sequence of the robot's Steps; the helper's steps (and
// ignored ones) as XML comments, since the tree does not do them (and an
// AlwaysSuccess when the robot did none).
[[nodiscard]] std::string btcpp_execution_tree(const Model& model,
                                               const SessionState& state);

}  // namespace precon
