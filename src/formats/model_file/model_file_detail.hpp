// The model file's hooks for tests and tools (private: not installed).
#pragma once

#include <string>
#include <string_view>

#include "precon/formats/model_file.hpp"

namespace precon::detail {
// The checksum a model file's text should carry (for tests and tools): of
// its content, however it is laid out, as loading computes it.
[[nodiscard]] std::string model_checksum(std::string_view model_json);
}  // namespace precon::detail
