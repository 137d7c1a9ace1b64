// A set of K-tuples of 32-bit words, each kept once: an open-addressing
// table, for evidence that is a few distinct tuples seen at millions of
// steps (a tree node per insertion was most of the time where std::set held
// them: choice evidence, an instance's places).
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace precon::detail {

template <std::size_t K>
class TupleSet {
 public:
  using Tuple = std::array<std::uint32_t, K>;

  void insert(const Tuple& tuple) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    std::size_t at = slot_of(tuple);
    while (used_[at] != 0) {
      if (slots_[at] == tuple) return;
      at = (at + 1) & (slots_.size() - 1);
    }
    slots_[at] = tuple;
    used_[at] = 1;
    ++size_;
  }

  [[nodiscard]] std::size_t size() const { return size_; }

  // The tuples in order.
  [[nodiscard]] std::vector<Tuple> sorted() const {
    std::vector<Tuple> out;
    out.reserve(size_);
    for (std::size_t i = 0; i < slots_.size(); ++i)
      if (used_[i] != 0) out.push_back(slots_[i]);
    std::sort(out.begin(), out.end());
    return out;
  }

 private:
  [[nodiscard]] std::size_t slot_of(const Tuple& tuple) const {
    std::uint64_t h = 0x9E3779B97F4A7C15ULL;
    for (std::uint32_t word : tuple) {
      h ^= word;
      h *= 0xC2B2AE3D27D4EB4FULL;
      h ^= h >> 29;
    }
    return static_cast<std::size_t>(h) & (slots_.size() - 1);
  }

  void grow() {
    std::vector<Tuple> old = std::move(slots_);
    std::vector<char> old_used = std::move(used_);
    const std::size_t capacity = std::max<std::size_t>(64, 2 * old.size());
    slots_.assign(capacity, Tuple{});
    used_.assign(capacity, 0);
    size_ = 0;
    for (std::size_t i = 0; i < old.size(); ++i)
      if (old_used[i] != 0) insert(old[i]);
  }

  std::vector<Tuple> slots_;
  std::vector<char> used_;
  std::size_t size_ = 0;
};

}  // namespace precon::detail
