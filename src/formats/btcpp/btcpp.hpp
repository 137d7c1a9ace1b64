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
#include "precon/learn/parameters.hpp"
#include "precon/task/task.hpp"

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
// With parameters (issue 36; docs/interop.md, "BehaviorTree.CPP"): a step of
// a behavior `header`'s catalogue gives parameters is the action
// `Step_<behavior>`, declared in the <TreeNodesModel> with the ports
// `behavior`, `amount` and one input port per parameter, each a literal
// when `parameters` knows its value (a constant; a number's target) and
// else the blackboard entry named by the parameter ("{toy}"), which the
// controller fills with the object it chose. A quantified behavior's steps
// ("every toy") each run inside a LoopString over the blackboard queue
// "{<behavior>_<parameter>_queue}" that writes "{<parameter>}": the
// controller puts the objects in the queue, the first loop takes every one
// (it pops the shared queue) and any later one finds it empty and
// succeeds. Without parameters in the catalogue: the tree above, byte for
// byte.
[[nodiscard]] std::string btcpp_task_tree(const Model& model, const Constraints& c,
                                          const std::vector<UnitId>& plan,
                                          const ParameterModel& parameters,
                                          const Task& header);
// That tree for the plan `run --mode generalize` makes with `options` (seed
// 0, no helper): what `graph --format btcpp` writes; with the ports of the
// parameters when the task has some (task.parameters()).
[[nodiscard]] std::string btcpp_task_tree(LearnedTask& task,
                                          const ConstraintOptions& options);
// One execution: a Sequence of the robot's Steps; the helper's steps (and
// ignored ones) as XML comments, since the tree does not do them (and an
// AlwaysSuccess when the robot did none).
[[nodiscard]] std::string btcpp_execution_tree(const Model& model,
                                               const SessionState& state);
// That execution with parameters: each robot step of a behavior with
// parameters is its `Step_<behavior>` action, its ports the values
// `arguments` gives it (by step index, as state.steps; a step without an
// entry, or a parameter it leaves out, takes the value as in the task tree
// but for the loop: a quantified parameter is its blackboard entry).
[[nodiscard]] std::string btcpp_execution_tree(
    const Model& model, const SessionState& state, const ParameterModel& parameters,
    const Task& header, const std::vector<std::vector<Argument>>& arguments);

}  // namespace precon
