// The constraint model (learn/constraints.hpp) as a Declare model in the
// .decl text of Declare4Py and RuM (`explain --format decl`;
// docs/formats.md, "Declare"): what process-mining tools check logs with.
// Private to precon (src/): not installed, not part of the public API.
#pragma once

#include <string>

#include "precon/learn/fwd.hpp"

namespace precon {

// In Declare's own semantics, over the demonstrations as the exported logs
// give them (one event a step: "St(1) St(2)" is two events of St):
// `activity X` for every kept behavior whose log name Declare4Py reads, then
// Chain Response + Chain Precedence (generalized behaviors' consecutive
// members; Response/Precedence where a member is done in several steps in a
// row), Existence/Absence/Exactly (how many events), Init (a fixed first
// position) and Precedence (the required orders), each after a `#` comment
// with its support. Every constraint written is checked on every
// demonstration's trace first; one that a trace breaks is listed in a
// comment instead. What Declare cannot say (a fixed position beyond the
// first, amounts, an order on a later occurrence) is listed in `#` comments.
[[nodiscard]] std::string declare_model(const Model& model, const Constraints& c);

}  // namespace precon
