// Plain-text descriptions of what was learned and done, for people.
#pragma once

#include <string>
#include <string_view>

#include "precon/exec/session.hpp"
#include "precon/learn/model.hpp"

namespace precon {

// One unit's precondition graph as an indented tree with the thesis's labels.
[[nodiscard]] std::string graph_text(const Model& model, UnitId unit);
// Every unit's graph, in unit order.
[[nodiscard]] std::string graphs_text(const Model& model);

// What normalization found: removed behaviors (with their support),
// generalized behaviors, repeats with their totals. One finding per line.
[[nodiscard]] std::string learned_text(const Model& model,
                                       const std::string& indent = "");

// Why a model has nothing to learn or do, or "" when it has a unit: "every
// behavior was dropped as irrelevant, so no behavior is left: each is in
// fewer demonstrations than the threshold 1 asks (100% of 3): A in 2, B in 2;
// a lower threshold ...". explain, graph, web and the warnings say it.
[[nodiscard]] std::string nothing_learned_text(const Model& model);

// The sequence ([X] marks helper steps), the outcome and the warnings.
[[nodiscard]] std::string execution_text(const SessionState& state);

// The unit `name` names: a unit ID (B+E+V) or one of its members (E). A
// removed or unknown behavior is an InputError that starts with `what` and
// the name ("--behavior x: ...") and says why it has no graph.
[[nodiscard]] UnitId find_unit(const Model& model, const std::string& name,
                               std::string_view what);

}  // namespace precon
