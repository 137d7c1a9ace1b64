// The model file's hooks for tests and tools (private: not installed).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "precon/formats/model_file.hpp"

namespace precon::detail {
// The checksum a model file's text should carry (for tests and tools): of
// its content, however it is laid out, as loading computes it.
[[nodiscard]] std::string model_checksum(std::string_view model_json);
// How many files of version 2 or later loading has learned again because
// their "learned" did not fit (docs/formats.md, "Loading without
// relearning"), in this process: for tests, that a valid file never is.
[[nodiscard]] std::size_t models_relearned_on_load();
}  // namespace precon::detail
