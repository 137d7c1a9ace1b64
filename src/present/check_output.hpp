// The output of `precon check`: a CheckReport (exec/check.hpp) as JSON and
// as text.
// Private to precon (src/): not installed, not part of the public API.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "precon/exec/check.hpp"
#include "precon/learn/parameters.hpp"
#include "precon/task/event_log.hpp"

namespace precon {

// docs/constraints.md: {"mode", "ok", "consistent", "complete", "first_error",
// "broken", "missing", "extra", "amounts", ...}: built from the same
// description of a report's JSON as append_check_json's text (one writer,
// two sinks), so that its dump(2) is that text; no text is parsed back.
[[nodiscard]] nlohmann::json check_json(const CheckReport& report);
[[nodiscard]] std::string check_text(const CheckReport& report);

// Appends the report's JSON as nlohmann's dump(2) lays it out (keys in byte
// order; with a "line" key when `line` is given), as an element `depth`
// levels deep in arrays that are dumped with indent 2 (its lines after the
// first indented by 2 * depth more spaces), without building a JSON value:
// check --file writes one per sequence.
void append_check_json(std::string& out, const CheckReport& report,
                       std::optional<std::size_t> line = std::nullopt,
                       std::size_t depth = 0);
// The same for a sequence of an event log, with what the log calls it
// (`logged`, may be null): "case" (its name, when it has one) and "trace"
// (XES: its number in the file).
void append_check_json(std::string& out, const CheckReport& report,
                       std::optional<std::size_t> line, std::size_t depth,
                       const LoggedCase* logged);
// Appends check_text(report).
void append_check_text(std::string& out, const CheckReport& report);

// validate_step (exec/check.hpp) for each distinct step of the log (a
// symbol) at its first demonstration, before anything is checked: a step
// the catalogue does not allow is an InputError at its place; each note
// (a catalogue-less task's amount never seen) goes to `note` once.
void validate_symbols(const Task& task, const LoggedTask& logged,
                      const std::function<void(const std::string&)>& note);

enum class CheckFormat { text, json };

// What check --file and a log's check add for a task with parameters, as
// `check "STEPS"` does (exec/parameters.hpp's check_arguments, then
// add_argument_problems): the learned model, and the scene a sequence that
// records none before its first step was done in (--world's; empty: the
// task's objects). Without a model (a task without parameters) nothing is
// read or checked of arguments and states: its check costs what it did.
struct ArgumentCheck {
  const ParameterModel* model = nullptr;
  std::vector<StepState> world{};

  [[nodiscard]] bool active() const { return model != nullptr; }
};

// The steps' argument problems added to `report`, the steps done in the
// world of `states` (the scene of `arguments` first when `states` has none
// before step 0).
void add_argument_check(CheckReport& report, const ArgumentCheck& arguments,
                        const Task& header, const std::vector<Step>& steps,
                        const std::vector<StepState>& states);

// "text", "json": the default first.
[[nodiscard]] std::string_view check_format_name(CheckFormat format);
[[nodiscard]] const std::vector<std::string>& check_format_names();
// nullopt for anything but a name check_format_names() lists.
[[nodiscard]] std::optional<CheckFormat> parse_check_format(std::string_view name);
// The format named `name`, for a front end that takes it as text (Python's
// format=); otherwise InputError "format: expected one of text, json, got
// 'NAME'" about the field "format" (field()).
[[nodiscard]] CheckFormat check_format_from_name(std::string_view name);

// `precon check --file`: every sequence of the file at `path` ("-": standard
// input), one per line (blank lines and '#' comments skipped), checked by
// `checker` in turn. Every line is read first, so that bad input is an
// InputError (file, line, column) before anything is written; then each
// report goes to `write` as it is made, in pieces of about 64 KiB: text
// ("line N: " and check_text; "no sequences in FILE (...)" when there are
// none) or JSON (the dump(2) of the array of reports, each with its "line";
// "[]" when there are none). Memory stays that of the
// longest line whatever the number of lines; more than `input_limit` bytes
// is an InputError. A non-regular input (a pipe) is spooled to an unnamed
// temporary file to be read twice. A step the checked task's catalogue does
// not allow is an InputError at its place like a step that does not read
// (validate_step); without a catalogue, its notes go to `note` before any
// report, each once. With `arguments` active, a line is a demonstration in
// the plain-text notation (states in brackets, docs/formats.md) and its
// arguments are checked (ArgumentCheck).
void check_sequences(Checker& checker, const std::string& path, CheckFormat format,
                     std::uint64_t input_limit,
                     const std::function<void(std::string_view)>& write,
                     const std::function<void(const std::string&)>& note = {},
                     const ArgumentCheck& arguments = {});
// The same for the demonstrations of an event log read whole (XES, CSV,
// intervals), each report with its demonstration's line and, when the log
// was read with LogReadOptions::keep_cases, what the log calls it: text
// `trace 2 "tea 2" (line 30): ` for XES (`trace 2 (line 30): ` without a
// concept:name), `case "c1" (line 2): ` for CSV; JSON "trace" and "case".
// With `arguments` active, each demonstration's arguments and states (the
// log's LogParameters) are checked too.
void check_log(Checker& checker, const LoggedTask& logged, CheckFormat format,
               const std::function<void(std::string_view)>& write,
               const std::function<void(const std::string&)>& note = {},
               const ArgumentCheck& arguments = {});
// The reports check_log writes, demonstration by demonstration (`each(d,
// report)`), for a front end that gathers them itself (Python's check_log):
// no validation notes, nothing written.
void check_log_reports(Checker& checker, const LoggedTask& logged,
                       const ArgumentCheck& arguments,
                       const std::function<void(std::size_t, CheckReport&&)>& each);

}  // namespace precon
