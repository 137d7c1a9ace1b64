// JSON forms of what precon learned and did (docs/formats.md).
#pragma once

#include <nlohmann/json.hpp>

#include "precon/exec/session.hpp"
#include "precon/learn/model.hpp"

namespace precon {

// A number when the amount has a finite decimal form (2, 0.5), else "1/3".
[[nodiscard]] nlohmann::json amount_json(const Amount& amount);
// Reads what amount_json writes (and decimal or fraction strings).
[[nodiscard]] Amount amount_from_json(const nlohmann::json& value);

// Sets out["removed"] (behavior IDs) and out["removed_details"]
// ([{"behavior", "demonstrations", "of"}]): what relevance removed.
void add_removed_json(nlohmann::json& out, const Model& model);

// {"removed": [...], "units": [{"id", "members", "support", "demonstrations",
// "branches"}]}: the precondition graphs (their size grows with the square of
// the demonstrations' length).
[[nodiscard]] nlohmann::json graph_json(const Model& model);
[[nodiscard]] nlohmann::json unit_json(const Model& model, UnitId unit);
// The same for a graph of one of the model's units built by the caller
// (build_graph), without the model building every graph.
[[nodiscard]] nlohmann::json unit_json(const Model& model, const PreconditionGraph& graph);
// graph_json without "branches": what the model file keeps as "learned".
[[nodiscard]] nlohmann::json learned_json(const Model& model);
// {"behavior": "F", "amount": 2, "actor": "robot"}
[[nodiscard]] nlohmann::json step_json(const ExecutedStep& step);
// The told facts in the order told (docs/formats.md, "Told facts"):
// {"preconditions": [{"behavior": "P", "needs": ["Bo", "T"]}], "required":
// [...], "optional": [...]}, and "alternatives" and "not_alternatives" ([["Ha",
// "Tu"]]) when told, and "fits" and "does_not_fit" ([{"parameter":
// "Clean.toy", "objects": ["red_toy"]}]) when told: the model file's "told", explain's and serve's
// (a --told file may have this layout too).
[[nodiscard]] nlohmann::json told_json(const ToldFacts& told);
// {"step", "message"}: "step" counts from 1, as every step number in
// precon's JSON does (the first step is step 1; docs/formats.md).
[[nodiscard]] nlohmann::json divergence_json(const Divergence& divergence);
// {"outcome", "steps", "warnings", "divergence"?}
[[nodiscard]] nlohmann::json execution_json(const SessionState& state);

}  // namespace precon
