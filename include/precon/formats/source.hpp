// Any input a command takes as TASK|MODEL (docs/formats.md): a model file
// (.json, or text starting with '{'), a task file (YAML or plain text) or an
// event log (XES, CSV, interval annotations), and adding one file's
// demonstrations to a task (docs/formats.md, "Adding and merging").
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "precon/formats/event_log.hpp"
#include "precon/learn/fwd.hpp"
#include "precon/task/task.hpp"

namespace precon {

// TASK|MODEL: a model file (.json, or text starting with '{') or a task file.
[[nodiscard]] std::shared_ptr<const Model> load_source(const std::string& path);
// The same, reading event logs (XES, CSV, interval annotations) too: by the
// name, or as options.format says (docs/formats.md, "Event logs"). A
// reader's warnings go to `warnings` when it is given.
[[nodiscard]] std::shared_ptr<const Model> load_source(
    const std::string& path, const LogReadOptions& options,
    std::vector<LogWarning>* warnings = nullptr);
// The same for the text of the file at `path`, already read (a command that
// needs the text again, e.g. for a scene, reads the file once).
[[nodiscard]] std::shared_ptr<const Model> load_source_text(std::string_view text,
                                                            const std::string& path);

// `task` with the demonstrations of a file: a model file (.json) or a YAML
// task is combined as by combine_tasks; plain text is appended as by
// with_demonstrations. "-" is stdin (plain text).
[[nodiscard]] Task with_file(const Task& task, const std::string& path);
// The same, reading event logs too (by the name, or options.format): their
// demonstrations are appended as plain text's are, keeping activity names.
[[nodiscard]] Task with_file(const Task& task, const std::string& path,
                             const LogReadOptions& options);

}  // namespace precon
