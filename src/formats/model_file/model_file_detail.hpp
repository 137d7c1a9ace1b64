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

// From how many demonstrations on load_model reads a JSON model file's
// demonstrations in two parts at once (docs/formats.md, "Reading a large
// file in two parts"): below it a thread costs about what it saves.
inline constexpr std::size_t kModelPartsFrom = 1000;
// load_model with the parts from `parts_from` demonstrations on (tests: 2,
// so that a small file takes the way a large one does; SIZE_MAX: never).
[[nodiscard]] Model load_model_in_parts_from(std::string_view text,
                                             const std::string& file,
                                             std::size_t parts_from);
// How many files this process has read in two parts: for tests, that the
// way was taken.
[[nodiscard]] std::size_t models_read_in_parts();
}  // namespace precon::detail
