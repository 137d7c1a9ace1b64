// The constraint model (learn/constraints.hpp) as a Declare model in the
// .decl text of Declare4Py and RuM (`explain --format decl`;
// docs/formats.md, "Declare"): what process-mining tools check logs with.
// Private to precon (src/): not installed, not part of the public API.
#pragma once

#include <string>

#include "precon/learn/fwd.hpp"
#include "precon/learn/parameters.hpp"
#include "precon/task/task.hpp"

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

// With parameters (issue 36; docs/interop.md, "Declare"): each activity
// whose behavior `header`'s catalogue gives parameters is bound to one
// event attribute per parameter, named by it (`bind Clean: toy`), with its
// domain (the objects of its declared category, a number's range), and
// what `parameters` learned of each is an MP-Declare activation condition
// Declare4Py's checker evaluates on that attribute, as an Absence1 of the
// events outside it: a category as the objects of the task in it
// (`Absence1[Clean] | A.toy not in (blue_toy, yellow_toy) |`), a constant
// (`A.toy is not blue_toy`, `A.distance != 10`), a number's range
// (`A.distance < 8 or A.distance > 12`). Rules, object choices, "every"
// and choices by the world are listed as having no Declare equivalent.
// Without parameters in the catalogue: the model above, byte for byte.
[[nodiscard]] std::string declare_model(const Model& model, const Constraints& c,
                                        const ParameterModel& parameters,
                                        const Task& header);

}  // namespace precon
