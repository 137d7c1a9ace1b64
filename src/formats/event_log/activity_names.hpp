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
//
// An event may also give its behavior's ID (`precon:behavior`, as precon's
// own exports write it when the activity is not the ID: F named "Add Flour"):
// then the name is kept as that behavior's name, unmapped. Within one log
// each ID has one name (or none) and each name one ID.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "precon/task/catalogue.hpp"
#include "precon/util/hash.hpp"

namespace precon {

// The ID of an activity name; an empty name has none (InputError).
[[nodiscard]] std::string activity_id(std::string_view name);
// Whether `id` is the ID of a name that is not an ID itself (it has escapes).
[[nodiscard]] bool is_mapped_activity_id(std::string_view id);
// The name an ID was made from: `id` itself unless it is a mapped one.
// nullopt for a string no name maps to.
[[nodiscard]] std::optional<std::string> activity_name_of(std::string_view id);

// The activity an event log names a behavior by: its name when it has one
// that differs from its ID (a behavior read from a log keeps the log's name
// there), else its ID.
[[nodiscard]] const std::string& activity_of(const BehaviorSpec& spec);
// Whether that activity would read back as another behavior (its mapped ID
// is not `spec.id`: F named "Add Flour"), so that a log must give the ID
// (`precon:behavior`).
[[nodiscard]] bool activity_needs_id(const BehaviorSpec& spec);

// The behaviors of one log as its events name them, checked as they come
// (one name per ID, one ID per name): what the log readers use.
class ActivityTable {
 public:
  // `catalogue` is filled as the events come; the names it has are taken.
  explicit ActivityTable(Catalogue& catalogue);

  // The position of the behavior of an event named `name` alone (its ID is
  // activity_id(name)), done with `amount`. InputError (no location) on a
  // conflict.
  std::size_t allow(std::string_view name, const Amount& amount);
  // The same for an event that gives its behavior's ID: `id` must be a
  // behavior ID (InputError naming `precon:behavior` otherwise); `name` is
  // its name unless it is `id` itself.
  std::size_t allow(std::string_view name, std::string_view id, const Amount& amount);

 private:
  std::size_t allow_kept(const std::string& id, std::string_view kept,
                         std::string_view name, const Amount& amount);

  Catalogue& catalogue_;
  StringMap<std::string> id_of_name_;  // a behavior's name -> its ID
};

// Whether `id` is a behavior ID; InputError for `precon:behavior` otherwise.
void check_behavior_attribute(std::string_view id);

}  // namespace precon
