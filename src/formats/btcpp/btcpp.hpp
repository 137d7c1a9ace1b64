// BehaviorTree.CPP v4 XML (docs/formats.md, "BehaviorTree.CPP"): the learned
// order as a tree (`graph --format btcpp`) and one execution as a Sequence
// (`run --format btcpp`). Every tree calls one action, `Step`, with the input
// ports `behavior` (a precon behavior ID) and `amount` (exact text, "1/3"),
// declared in a <TreeNodesModel> so that Groot2 shows them.
// Private to precon (src/): not installed, not part of the public API.
#pragma once

#include <string>

#include "precon/exec/session.hpp"
#include "precon/learn/fwd.hpp"

namespace precon {

// The planned instances of the constraint model (learn/constraints.hpp) in
// their learned partial order: a Sequence where the order is total, a
// Parallel (success_count = every child) of the parts no order relates,
// and, where the order is not series-parallel, a Sequence of layers (each a
// Parallel of the instances whose predecessors are all in earlier layers).
// A generalized behavior is a SubTree of its members' Steps.
[[nodiscard]] std::string btcpp_task_tree(const Model& model, const Constraints& c);
// One execution: a Sequence of the robot's Steps; the helper's steps (and
// ignored ones) as XML comments, since the tree does not do them.
[[nodiscard]] std::string btcpp_execution_tree(const Model& model,
                                               const SessionState& state);

}  // namespace precon
