// Deterministic tie-breaking: the same seed and history give the same choice
// on every platform and compiler (no std::uniform_int_distribution).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "precon/normalize.hpp"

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

// A choice among n equal candidates, as a function of the seed and of the
// history so far: calling it again never changes the answer.
[[nodiscard]] std::size_t tie_break(std::uint64_t seed,
                                    const std::vector<UnitId>& history, std::size_t n);

}  // namespace precon
