// Event logs from other tools (docs/formats.md, "Event logs"): XES
// (IEEE 1849), CSV with PM4Py's column names, and interval annotations of
// recorded demonstrations. Each is read into a LoggedTask, as the step
// notation is by parse_logged_text, and learned with Model::learn.
#pragma once

#include <compare>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "precon/task/event_log.hpp"
#include "precon/util/error.hpp"

namespace precon {

// How a task or log file is read. `automatic` chooses by the file's name:
// .xes and .xes.gz are XES, .csv is CSV, .yaml/.yml a YAML task, anything
// else the step notation (a model file, .json or text starting with '{', is
// recognized by the commands before this).
enum class InputFormat { automatic, text, yaml, xes, csv, intervals };

// Which XES events are steps, by their lifecycle:transition (an event
// without one is `complete`): the ends of activities by default, their
// starts, or every event.
enum class Lifecycle { start, complete, all };

struct LogReadOptions {
  InputFormat format = InputFormat::automatic;
  // XES: the numeric event attribute that is a step's amount (its decimal
  // text read exactly); empty: every step has amount 1.
  std::string amount_key;
  // XES: order each trace's events by time:timestamp (stable: equal or
  // missing times keep the file's order). CSV rows are always ordered by
  // their timestamp column when there is one.
  bool sort_by_time = false;
  Lifecycle lifecycle = Lifecycle::complete;
  // CSV columns (PM4Py's names by default). An empty timestamp column means
  // none: the rows' order. An empty amount column: amount 1. The actor
  // column, when given, must exist; who did a demonstrated step does not
  // change what is learned.
  std::string case_column = "case:concept:name";
  std::string activity_column = "concept:name";
  std::string timestamp_column = "time:timestamp";
  std::string amount_column;
  std::string actor_column;
  // CSV: the column of behavior IDs (precon's exports write it when a
  // behavior's name is not its ID); optional. A row with one is that
  // behavior, its activity column the behavior's name. Empty: no such column.
  std::string behavior_column = "precon:behavior";
  // XES and CSV: keep what the file calls each demonstration
  // (LoggedTask::cases: the trace's number and the case's name).
  bool keep_cases = false;
};

// The fields of LogReadOptions as errors name them: an InputError about one
// has its name as field() ("amount key"), which each front end spells its
// own way (the CLI's --amount-key, Python's amount_key=).
enum class LogOption {
  input_format,
  amount_key,
  sort_by_time,
  lifecycle,
  case_column,
  activity_column,
  timestamp_column,
  amount_column,
  actor_column,
};
// "input format", "amount key", "sort by time", "lifecycle", "case column", ...
[[nodiscard]] const char* log_option_name(LogOption option);
// The option of that name (InputError::field()); nullopt for any other.
[[nodiscard]] std::optional<LogOption> parse_log_option(std::string_view name);
// An error's FieldName for `option`.
[[nodiscard]] FieldName field_of(LogOption option);

// Something a reader noticed that does not stop it (overlapping segments).
struct LogWarning {
  Location where;
  std::string message;
};

// "automatic", "text", "yaml", "xes", "csv", "intervals".
[[nodiscard]] std::string_view input_format_name(InputFormat format);
[[nodiscard]] std::optional<InputFormat> parse_input_format(std::string_view name);
[[nodiscard]] const std::vector<std::string>& input_format_names();
[[nodiscard]] std::string_view lifecycle_name(Lifecycle lifecycle);
[[nodiscard]] std::optional<Lifecycle> parse_lifecycle(std::string_view name);

// The format `path` is read in: options.format unless it is automatic, else
// by the name (never `automatic`).
[[nodiscard]] InputFormat resolve_input_format(const std::string& path,
                                               const LogReadOptions& options);
// XES, CSV and interval annotations: the formats read_event_log reads.
[[nodiscard]] bool is_event_log_format(InputFormat format);

// Reads an event log file ("-" is standard input) in the format
// resolve_input_format gives, which must be an event log format. Errors are
// InputErrors at FILE:LINE:COL; warnings, when `warnings` is given, are
// added to it (else dropped).
[[nodiscard]] LoggedTask read_event_log(const std::string& path,
                                        const LogReadOptions& options,
                                        std::vector<LogWarning>* warnings = nullptr);
// The same for a log's text already in memory (an XES text may be gzipped).
[[nodiscard]] LoggedTask parse_event_log(std::string_view text, const std::string& file,
                                         InputFormat format,
                                         const LogReadOptions& options,
                                         std::vector<LogWarning>* warnings = nullptr);

}  // namespace precon
