// Reading tasks: a YAML task file, or plain text with one demonstration a line.
#pragma once

#include <string>
#include <string_view>

#include "precon/task/event_log.hpp"
#include "precon/task/task.hpp"

namespace precon {

// What a task is read for: learning needs its demonstrations; sensing
// (segment, learn --tracks) only its catalogue and scene, so there a task
// with a 'scene:' may leave 'demonstrations' out (docs/sensing.md).
enum class TaskUse { learning, sensing };

// Parses a YAML task file (see docs/formats.md). `file` names it in errors.
[[nodiscard]] Task parse_task_yaml(std::string_view text, const std::string& file,
                                   TaskUse use = TaskUse::learning);

// The same task as parse_task_yaml, held as an event log (what
// Model::learn takes fastest): a plain `demonstrations:` list (one `- STEPS`
// a line, unquoted; docs/formats.md) is read without yaml-cpp and without a
// Step per step, at the speed of the plain text form.
[[nodiscard]] LoggedTask parse_logged_yaml(std::string_view text, const std::string& file);

// Parses plain text: one demonstration per line, '#' starts a comment.
[[nodiscard]] Task parse_task_text(std::string_view text, const std::string& file);

// True for the names a YAML task file has (.yaml, .yml).
[[nodiscard]] bool has_yaml_extension(std::string_view path);

// Loads a task file by its extension: .yaml/.yml are YAML, anything else is
// plain text. The result is validated.
[[nodiscard]] Task load_task(const std::string& path);
[[nodiscard]] Task parse_task(std::string_view text, const std::string& file);

// Told facts on their own (for an event log: --told FILE): a YAML mapping
// with the task file's keys preconditions, required, optional, alternatives
// and not_alternatives (docs/formats.md, "Told facts"). Not validated: validate_told needs the
// task's catalogue.
[[nodiscard]] ToldFacts parse_told_yaml(std::string_view text, const std::string& file);
[[nodiscard]] ToldFacts load_told(const std::string& path);

// `yaml_text` (a YAML task file, or a told-facts file: possibly empty) with
// `told` as its told facts (precon ask): the top-level preconditions,
// required, optional, alternatives and not_alternatives entries (block or
// flow style) are replaced where
// they are, a key with nothing told is dropped, and the keys that were not
// there are appended after the last entry. Every other line (order,
// comments, blank lines, formatting) stays byte for byte. The told names
// are not validated (validate_told). `file` names the text in errors: an
// InputError for text that is not YAML or whose top level is not a block
// mapping.
[[nodiscard]] std::string with_told_facts(std::string_view yaml_text,
                                          const ToldFacts& told, const std::string& file);

// The task of the sensing commands: a YAML task file (TaskUse::sensing). A
// model file or a plain-text task is refused with what is needed.
[[nodiscard]] Task load_sensing_task(const std::string& path);

}  // namespace precon
