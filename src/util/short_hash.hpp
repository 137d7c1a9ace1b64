// A hash of short strings (the names of objects, attributes and values:
// "item_12", "distance", "36"), for the tables that read every name of a
// parameterized task once or more: up to 16 bytes are mixed as two words
// read in two loads, cheaper than std::hash's loop; longer strings take
// std::hash. Not stable across platforms (byte order): for tables in memory
// only, never a file.
#pragma once

#include <cstdint>
#include <cstring>
#include <functional>
#include <string_view>

#include "precon/util/hash.hpp"

namespace precon::detail {

namespace short_hash {
template <typename Word>
[[nodiscard]] inline std::uint64_t load(const char* p) noexcept {
  Word word;
  std::memcpy(&word, p, sizeof word);  // a fixed size: one load, no call
  return word;
}
}  // namespace short_hash

[[nodiscard]] inline std::uint64_t short_string_hash(std::string_view text) noexcept {
  using short_hash::load;
  const std::size_t n = text.size();
  const char* p = text.data();
  std::uint64_t a = 0;
  std::uint64_t b = 0;
  // Two loads that cover the text, overlapping when it is shorter than
  // both (with its length mixed in, texts of one prefix differ).
  if (n >= 8) {
    if (n > 16) return std::hash<std::string_view>{}(text);
    a = load<std::uint64_t>(p);
    b = load<std::uint64_t>(p + n - 8);
  } else if (n >= 4) {
    a = load<std::uint32_t>(p);
    b = load<std::uint32_t>(p + n - 4);
  } else if (n > 0) {
    a = static_cast<unsigned char>(p[0]) |
        static_cast<std::uint64_t>(static_cast<unsigned char>(p[n / 2])) << 8 |
        static_cast<std::uint64_t>(static_cast<unsigned char>(p[n - 1])) << 16;
  }
  return mix64(a ^ mix64(b ^ n));
}

}  // namespace precon::detail
