// Hashing with fixed, platform-independent results: precon's own mapping
// from seeds to choices (no std::uniform_int_distribution, whose results
// differ between standard libraries), and the hashes of its file formats.
//
// Private: include "precon/task/task.hpp", which includes this
// (docs/development.md, "The public API").
#pragma once
// IWYU pragma: private, include "precon/task/task.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <unordered_map>

namespace precon {

// SplitMix64 finalizer: a fixed, well-mixed 64-bit permutation.
[[nodiscard]] constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

namespace detail {
__extension__ typedef unsigned __int128 Uint128;
}  // namespace detail

// Maps a 64-bit value onto [0, n) by multiply-shift.
[[nodiscard]] constexpr std::size_t scale_to(std::uint64_t value, std::size_t n) {
  return static_cast<std::size_t>((static_cast<detail::Uint128>(value) * n) >> 64);
}

// FNV-1a (64 bits), fed in pieces: the model file's checksum is one over
// text as large as its demonstrations, hashed without being kept.
class Fnv1a {
 public:
  Fnv1a& operator+=(std::string_view text) {
    for (unsigned char c : text) {
      hash_ ^= c;
      hash_ *= 0x100000001b3ULL;
    }
    return *this;
  }
  Fnv1a& operator+=(char c) { return *this += std::string_view(&c, 1); }

  // "fnv1a64:" and 16 hex digits.
  [[nodiscard]] std::string hex() const {
    static const char* kHex = "0123456789abcdef";
    std::string out = "fnv1a64:";
    for (int shift = 60; shift >= 0; shift -= 4) out += kHex[(hash_ >> shift) & 0xF];
    return out;
  }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ULL;
};

// Hashes strings and string_views alike, so that lookups by string_view
// build no string.
struct StringHash {
  using is_transparent = void;
  [[nodiscard]] std::size_t operator()(std::string_view text) const noexcept {
    return std::hash<std::string_view>{}(text);
  }
};
template <typename Value>
using StringMap = std::unordered_map<std::string, Value, StringHash, std::equal_to<>>;

}  // namespace precon
