// Keys and pairs of instances marked once each (check's broken orders,
// habits, strict sequences and fixed positions of one sequence): private to
// src/exec and its tests.
#pragma once

#include <cstddef>
#include <cstdint>
#include <unordered_set>
#include <vector>

namespace precon::detail {

// Keys 0 .. keys - 1, each marked at most once until clear(): a bit per key
// when they are few enough (a sequence that breaks many orders marks
// thousands, and a hash set's insert was a node and a hash each), else a
// hash set. clear() unmarks only what was marked.
class Marks {
 public:
  static constexpr std::size_t kMaxBits = std::size_t{1} << 24;  // 2 MB

  explicit Marks(std::uint64_t keys, std::size_t max_bits = kMaxBits) {
    if (keys <= max_bits) bits_.assign(static_cast<std::size_t>((keys + 63) / 64), 0);
  }

  // True when `key` was not marked yet (it is now).
  bool mark(std::uint64_t key) {
    if (bits_.empty()) return set_.insert(key).second;
    std::uint64_t& word = bits_[key / 64];
    const std::uint64_t bit = std::uint64_t{1} << (key % 64);
    if ((word & bit) != 0) return false;
    if (word == 0) touched_.push_back(static_cast<std::size_t>(key / 64));
    word |= bit;
    return true;
  }

  void clear() {
    for (std::size_t w : touched_) bits_[w] = 0;
    touched_.clear();
    set_.clear();
  }

  // Whether the marks are bits (for tests).
  [[nodiscard]] bool in_bits() const { return !bits_.empty(); }

 private:
  std::vector<std::uint64_t> bits_;
  std::vector<std::size_t> touched_;  // the words not zero
  std::unordered_set<std::uint64_t> set_;
};

// Pairs of instances, first * instances + second: bits while their square
// is at most `max_bits`.
class PairMarks : public Marks {
 public:
  explicit PairMarks(std::size_t instances, std::size_t max_bits = kMaxBits)
      : Marks(pairs(instances, max_bits), max_bits) {}

 private:
  // instances², or beyond max_bits where it would be (without overflowing).
  static std::uint64_t pairs(std::size_t instances, std::size_t max_bits) {
    if (instances != 0 && instances > max_bits / instances)
      return std::uint64_t{max_bits} + 1;
    return std::uint64_t{instances} * instances;
  }
};

}  // namespace precon::detail
