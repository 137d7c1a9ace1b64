// Activity names of event logs as behavior IDs (docs/formats.md, "Activity
// names"). A behavior ID is a letter, then letters, digits or '_'; event
// logs name activities freely ("Add flour", "pour-milk", "Café"). The
// mapping is stable (it depends on the name alone) and reversible:
//   - a name that is an ID already is its own ID;
//   - otherwise every byte other than an ASCII letter or digit becomes '_'
//     and two uppercase hex digits ("Add flour" -> "Add_20flour",
//     "Café" -> "Caf_C3_A9"); when the first byte is not a letter, "x__"
//     goes in front ("1st" -> "x__1st", "_a" -> "x___5Fa"). No other ID
//     made this way has "__", so the name can be read back from the ID.
// The original name is kept as the behavior's name (BehaviorSpec::name), so
// outputs show it. Two names of one log that map to one ID ("Add flour" and
// "Add_20flour") are an InputError, never silently one behavior.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "precon/task/catalogue.hpp"

namespace precon {

// The ID of an activity name; an empty name has none (InputError).
[[nodiscard]] std::string activity_id(std::string_view name);
// Whether `id` is the ID of a name that is not an ID itself (it has escapes).
[[nodiscard]] bool is_mapped_activity_id(std::string_view id);
// The name an ID was made from: `id` itself unless it is a mapped one.
// nullopt for a string no name maps to.
[[nodiscard]] std::optional<std::string> activity_name_of(std::string_view id);

// The position in `catalogue` of the behavior for activity `name` done with
// `amount`: added (with `name` as its name when the ID differs from it) or
// its amounts extended, as validate() does for a task without catalogue.
// Throws InputError when `name` maps to the ID of a behavior with another
// name.
std::size_t allow_activity(Catalogue& catalogue, std::string_view name,
                           const Amount& amount);

}  // namespace precon
