// The options of every command that reads a task or an event log
// (--input-format, --amount-key, --sort-by-time, --lifecycle and the CSV
// columns; docs/formats.md, "Event logs"), added by one call.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "precon/exec/check.hpp"
#include "precon/formats/event_log.hpp"
#include "precon/learn/fwd.hpp"
#include "precon/task/task.hpp"
#include "present/check_output.hpp"

namespace precon::cli {

struct LogInput {
  LogReadOptions options;
  // --told FILE: told facts added to the task's own (docs/formats.md, "Told facts").
  std::string told;
  std::string command;  // for warnings: "precon COMMAND: warning: ..."
};

// Adds the options to `command`, read into `input`.
void add_log_options(CLI::App& command, LogInput& input);

// Loads TASK|MODEL|LOG as `input` says; a reader's warnings (overlapping
// segments) are printed on stderr.
[[nodiscard]] std::shared_ptr<const Model> load(const std::string& path,
                                                const LogInput& input);

// The behaviors whose IDs were made from event log activity names
// (docs/formats.md, "Activity names"), each with its name, in catalogue order.
[[nodiscard]] std::vector<std::pair<std::string, std::string>> mapped_names(
    const Model& model);

// Those names as the last line of a text output:
// `names: Add_20flour = "Add flour", ...`; "" when there are none.
[[nodiscard]] std::string names_legend(const Model& model);

// A JSON output with those names as its "names" object ({ID: name}), added
// only when there are some, as the text legend is.
[[nodiscard]] nlohmann::json with_names(nlohmann::json out, const Model& model);

// check --file LOG: when `path` is an event log (by its name or
// --input-format), checks each of its demonstrations as a sequence and
// writes the reports as check --file does for lines, each under the line
// where its demonstration starts; false (nothing done) for anything else.
// With `arguments` active (a task with parameters), their arguments and
// states are checked too.
bool check_log_file(Checker& checker, const std::string& path, const LogInput& input,
                    bool json, const ArgumentCheck& arguments = {});

// `task` with the demonstrations of the file at `path` (learn --add).
[[nodiscard]] Task with_log_file(const Task& task, const std::string& path,
                                 const LogInput& input);

}  // namespace precon::cli
