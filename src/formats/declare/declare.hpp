// The constraint model (learn/constraints.hpp) as a Declare model in the
// .decl text of Declare4Py and RuM (`explain --format decl`;
// docs/formats.md, "Declare"): what process-mining tools check logs with.
// Private to precon (src/): not installed, not part of the public API.
#pragma once

#include <string>

#include "precon/learn/fwd.hpp"

namespace precon {

// `activity X` for every kept behavior, then Chain Succession (generalized
// behaviors' consecutive members), Existence/Absence/Exactly (how many
// times), Init (a fixed first position) and Precedence (the required
// orders), each after a `#` comment with its support. What Declare cannot
// say (a fixed position beyond the first, amounts, an order on a later
// occurrence) is listed in `#` comments.
[[nodiscard]] std::string declare_model(const Model& model, const Constraints& c);

}  // namespace precon
