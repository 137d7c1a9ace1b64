// A sequence of 32-bit symbols (a demonstration's steps, viewed in its event
// log) as a key: the report's and the web page's variants group
// demonstrations done step for step alike without copying them
// (group_sequences).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "precon/util/hash.hpp"

namespace precon::detail {

// Two symbols a round of multiply and rotate, mixed at the end: a full
// mix per symbol was most of the hashing of 100,000 demonstrations.
struct SymbolsHash {
  std::size_t operator()(std::span<const std::uint32_t> symbols) const noexcept {
    std::uint64_t h = mix64(symbols.size());
    std::size_t i = 0;
    for (; i + 2 <= symbols.size(); i += 2) {
      const std::uint64_t pair =
          (std::uint64_t{symbols[i]} << 32) | std::uint64_t{symbols[i + 1]};
      h = ((h ^ pair) * 0x9E3779B97F4A7C15ULL);
      h = (h << 29) | (h >> 35);
    }
    if (i < symbols.size()) h = (h ^ symbols[i]) * 0xC2B2AE3D27D4EB4FULL;
    return static_cast<std::size_t>(mix64(h));
  }
};

struct SymbolsEqual {
  bool operator()(std::span<const std::uint32_t> a,
                  std::span<const std::uint32_t> b) const noexcept {
    return std::equal(a.begin(), a.end(), b.begin(), b.end());
  }
};

// The sequences `count` of `sequence_of(i)` (i = 0 ... count - 1) grouped
// by equality: per sequence the number of its group, the groups numbered in
// order of their first sequence. An open-addressing table of each group's
// first sequence and hash (a node per group, std::unordered_map's, was
// most of the time for logs whose demonstrations are mostly distinct).
template <typename SequenceOf>
[[nodiscard]] std::vector<std::uint32_t> group_sequences(std::size_t count,
                                                         SequenceOf sequence_of,
                                                         std::size_t* groups = nullptr) {
  constexpr std::uint32_t kEmpty = 0xFFFFFFFFU;
  std::size_t capacity = 16;
  while (capacity < 2 * count) capacity *= 2;
  struct Slot {
    std::uint64_t hash;
    std::uint32_t first;  // kEmpty: unused
    std::uint32_t group;
  };
  std::vector<Slot> slots(capacity, Slot{0, kEmpty, 0});
  std::vector<std::uint32_t> out(count);
  std::uint32_t made = 0;
  const SymbolsHash hash_of;
  for (std::size_t i = 0; i < count; ++i) {
    const std::span<const std::uint32_t> sequence = sequence_of(i);
    const std::uint64_t hash = hash_of(sequence);
    std::size_t at = static_cast<std::size_t>(hash) & (capacity - 1);
    while (true) {
      Slot& slot = slots[at];
      if (slot.first == kEmpty) {
        slot = Slot{hash, static_cast<std::uint32_t>(i), made};
        out[i] = made++;
        break;
      }
      if (slot.hash == hash && SymbolsEqual{}(sequence_of(slot.first), sequence)) {
        out[i] = slot.group;
        break;
      }
      at = (at + 1) & (capacity - 1);
    }
  }
  if (groups != nullptr) *groups = made;
  return out;
}

}  // namespace precon::detail
