// A hash of short strings (the names of objects, attributes and values:
// "item_12", "distance", "36"), for the tables that read every name of a
// parameterized task once or more: up to 16 bytes are mixed as two words,
// cheaper than std::hash's loop; longer strings take std::hash. Not stable
// across platforms (byte order): for tables in memory only, never a file.
#pragma once

#include <cstdint>
#include <cstring>
#include <functional>
#include <string_view>

#include "precon/util/hash.hpp"

namespace precon::detail {

[[nodiscard]] inline std::uint64_t short_string_hash(std::string_view text) noexcept {
  const std::size_t n = text.size();
  if (n > 16) return std::hash<std::string_view>{}(text);
  std::uint64_t words[2] = {0, 0};
  std::memcpy(words, text.data(), n);
  return mix64(words[0] ^ mix64(words[1] ^ n));
}

}  // namespace precon::detail
