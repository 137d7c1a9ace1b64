// Pairs of instances marked once each (check's broken orders and habits of
// one sequence): private to src/exec and its tests.
#pragma once

#include <cstddef>
#include <cstdint>
#include <unordered_set>
#include <vector>

namespace precon::detail {

// Pairs of instances (first * instances + second), each marked at most once
// until clear(): a bit per pair when the instances are few enough for their
// square to be small (a sequence that breaks many orders marks thousands,
// and a hash set's insert was a node and a hash each), else a hash set.
// clear() unmarks only what was marked.
class PairMarks {
 public:
  static constexpr std::size_t kMaxBits = std::size_t{1} << 24;  // 2 MB

  explicit PairMarks(std::size_t instances, std::size_t max_bits = kMaxBits) {
    if (instances <= max_bits / (instances == 0 ? 1 : instances))
      bits_.assign((instances * instances + 63) / 64, 0);
  }

  // True when `pair` was not marked yet (it is now).
  bool mark(std::uint64_t pair) {
    if (bits_.empty()) return set_.insert(pair).second;
    std::uint64_t& word = bits_[pair / 64];
    const std::uint64_t bit = std::uint64_t{1} << (pair % 64);
    if ((word & bit) != 0) return false;
    if (word == 0) touched_.push_back(static_cast<std::size_t>(pair / 64));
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

}  // namespace precon::detail
