// The model file's hooks for tests and tools (private: not installed).
#pragma once

#include <string>
#include <string_view>

#include "precon/formats/model_file.hpp"

namespace precon::detail {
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
}  // namespace precon::detail
