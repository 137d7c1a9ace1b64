// The model file: a versioned JSON file that every command accepts in place
// of a task, with identical results (docs/formats.md).
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "precon/formats/event_log.hpp"
#include "precon/learn/fwd.hpp"

namespace precon {

// 2: "learned" without the graphs' branches (version 1 files still load).
inline constexpr int kModelFormatVersion = 3;

[[nodiscard]] std::string save_model(const Model& model);
// Throws InputError for a malformed, newer or inconsistent model file.
[[nodiscard]] Model load_model(std::string_view text, const std::string& file);

namespace detail {
// The checksum a model file's text should carry (for tests and tools).
[[nodiscard]] std::string model_checksum(std::string_view model_json);
// load_model reading the whole file as one JSON document, as it does when
// its demonstrations cannot be read straight from the text (for tests: both
// ways must give the same model, or the same error).
[[nodiscard]] Model load_model_document(std::string_view text, const std::string& file);
// Whether load_model reads `text`'s demonstrations straight from it (a
// top-level object whose keys have no escapes, with one "demonstrations"
// array of strings, the rest a valid JSON document).
[[nodiscard]] bool reads_demonstrations_from_text(std::string_view text);
}  // namespace detail

}  // namespace precon
