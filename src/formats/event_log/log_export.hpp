// Event logs out (docs/formats.md, "Exporting event logs"): the
// demonstrations of a model (`learn --export-log`) and one execution
// (`run --format xes|csv`) as XES (IEEE 1849) or CSV with PM4Py's column
// names, which precon reads back (formats/event_log.hpp) to the same model.
// Private to precon (src/): not installed, not part of the public API.
#pragma once

#include <iosfwd>
#include <optional>
#include <string>

#include "precon/exec/session.hpp"
#include "precon/learn/fwd.hpp"
#include "precon/task/event_log.hpp"

namespace precon {

enum class LogFormat { xes, csv };

// By the file's extension: .xes, .csv (any case); nullopt for others.
[[nodiscard]] std::optional<LogFormat> log_format_of_path(const std::string& path);

// The activity name of a behavior in exported logs and Declare models: its
// catalogue name when it has one that differs from the ID (a behavior read
// from a log keeps the log's name there), else the ID.
[[nodiscard]] std::string activity_name(const Model& model, const std::string& behavior);

// One trace per demonstration (concept:name its case ID when it was read
// from a log, else "1", "2", ... by its place), one
// event per step: concept:name the activity, "amount" the step's amount.
// Demonstrations have no actor, so no org:resource. When an activity is not
// its behavior's ID, "precon:behavior" gives the ID (XES: on those events,
// with the precon extension declared; CSV: a column of every row's ID, in
// a log where any needs it), so the log reads back to the same behaviors.
[[nodiscard]] std::string demonstrations_log(const Model& model, LogFormat format);
// The same written to `out` as it is made (learn --export-log of a large log).
void write_demonstrations_log(const Model& model, LogFormat format, std::ostream& out);
// With the steps' arguments and states (precon:arguments, precon:state:
// docs/formats.md), `parameters` being the model's demonstrations' (empty:
// the log above, byte for byte).
void write_demonstrations_log(const Model& model, LogFormat format, std::ostream& out,
                              const LogParameters& parameters);
// One trace, the execution: every step with org:resource "robot" or
// "helper" (and "precon:ignored" true for a step the model did not match),
// and precon:arguments for a step with arguments (a session's with a world).
[[nodiscard]] std::string execution_log(const Model& model, const SessionState& state,
                                        LogFormat format);

}  // namespace precon
