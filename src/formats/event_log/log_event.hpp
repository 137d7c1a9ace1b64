// What the event-log writers share (XES in formats/xes/xes_writer.hpp, CSV
// in formats/csv/csv_writer.hpp): the exported event, and the key that names
// a behavior's ID. log_export.cpp makes the events from a model or a run.
// Private to the formats layer.
#pragma once

#include <charconv>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "precon/task/amount.hpp"
#include "precon/task/parameters.hpp"

namespace precon::detail {

// One exported event; `actor` empty for a demonstrated step; `behavior`
// the ID, which `needs_id` when the activity does not give it.
struct LogEvent {
  std::string activity;
  Amount amount;
  std::string actor;
  bool ignored = false;
  std::string behavior;
  bool needs_id = false;
  // precon:arguments and precon:state (docs/formats.md): "" for none.
  std::string arguments{};
  std::string state{};
  // The same arguments one by one: each is also an attribute (a CSV column)
  // of its own, named as its parameter (`toy` = `blue_toy`), for the tools
  // that read an event's attributes (Declare4Py's `A.toy` data conditions;
  // docs/interop.md). Readers ignore them: precon:arguments is what
  // precon reads back.
  std::vector<Argument> argument_values{};
};
using LogTrace = std::vector<LogEvent>;

// What an exported log writes beside each event's activity and amount:
// the actor (org:resource), the behavior ID (precon:behavior) once any
// behavior needs it, and the exact amount (precon:amount) once any amount's
// float is not exact. A column is the file's: present for every row.
// An amount's nearest float, as the shortest text that reads back to it
// (0.3333333333333333): what `amount` holds where the amount has no
// finite decimal.
[[nodiscard]] inline std::string float_text(const Amount& amount) {
  char buffer[32];
  auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, amount.to_double());
  return ec == std::errc() ? std::string(buffer, end) : amount.to_string();
}

struct LogColumns {
  bool actor = false;
  bool behavior = false;
  bool exact_amount = false;
  bool arguments = false;  // precon:arguments, once any step has arguments
  bool state = false;      // precon:state, once any step has a state before it
  // CSV: a column per parameter an argument names (own_attribute), in the
  // order first given in the log; a row without it leaves it empty.
  std::vector<std::string> argument_columns{};
};

// Whether an argument of this parameter is an attribute of its own: each
// is but one named `amount`, the attribute every event has already, which
// precon:arguments alone then holds (a parameter's name has no ':', so no
// other name of a log's can be one).
[[nodiscard]] inline bool own_attribute(std::string_view parameter) {
  return parameter != "amount";
}

// An argument's value as its own attribute writes it: a number as `amount`
// is written (its decimal text, 25/2 as 12.5, or its nearest float where it
// has none: a number Declare4Py compares), an object by its name.
[[nodiscard]] inline std::string argument_attribute_text(const Argument& argument) {
  if (!argument.number) return argument.value;
  return argument.number->is_decimal() ? argument.number->to_string()
                                       : float_text(*argument.number);
}

// Where a log names a behavior ID (XES: an event attribute of the precon
// extension; CSV: a column).
inline constexpr const char* kBehaviorKey = "precon:behavior";
// Where a log keeps an amount's exact text when its float is not exact
// (1/3: the float 0.3333333333333333 beside "1/3"), so that `amount` is
// numeric everywhere (PM4Py's type) and reads back exactly.
inline constexpr const char* kExactAmountKey = "precon:amount";
// A step's arguments as the step notation writes them after its amount
// ("toy=blue_toy, distance=10"), and the state recorded before it in the
// state notation without brackets ("t1 box.open=true"): absent when empty,
// so a log without parameters is what it was.
inline constexpr const char* kArgumentsKey = "precon:arguments";
inline constexpr const char* kStateKey = "precon:state";

}  // namespace precon::detail
