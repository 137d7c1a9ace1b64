// What the event-log writers share (XES in formats/xes/xes_writer.hpp, CSV
// in formats/csv/csv_writer.hpp): the exported event, and the key that names
// a behavior's ID. log_export.cpp makes the events from a model or a run.
// Private to the formats layer.
#pragma once

#include <string>
#include <vector>

#include "precon/task/amount.hpp"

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
};
using LogTrace = std::vector<LogEvent>;

// Where a log names a behavior ID (XES: an event attribute of the precon
// extension; CSV: a column).
inline constexpr const char* kBehaviorKey = "precon:behavior";

}  // namespace precon::detail
