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

  // The same as one flat list of words, K a tuple.
  [[nodiscard]] std::vector<std::uint32_t> flat() const {
    std::vector<std::uint32_t> out;
    out.reserve(K * size_);
    for (const Tuple& t : sorted()) out.insert(out.end(), t.begin(), t.end());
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

// Whether the K-tuples of the flat list `flat` are in order, each once.
template <std::size_t K>
[[nodiscard]] bool strictly_ordered(const std::vector<std::uint32_t>& flat) {
  for (std::size_t i = K; i + K <= flat.size(); i += K) {
    if (!std::lexicographical_compare(flat.begin() + static_cast<std::ptrdiff_t>(i - K),
                                      flat.begin() + static_cast<std::ptrdiff_t>(i),
                                      flat.begin() + static_cast<std::ptrdiff_t>(i),
                                      flat.begin() + static_cast<std::ptrdiff_t>(i + K)))
      return false;
  }
  return true;
}

// The union of two flat lists of K-tuples, each in order and each tuple
// once (strictly_ordered), in one pass: in order, each tuple once.
template <std::size_t K>
[[nodiscard]] std::vector<std::uint32_t> merged_in_order(
    const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b) {
  std::vector<std::uint32_t> out;
  out.reserve(a.size() + b.size());
  const std::uint32_t* x = a.data();
  const std::uint32_t* const x_end = x + a.size();
  const std::uint32_t* y = b.data();
  const std::uint32_t* const y_end = y + b.size();
  auto less = [](const std::uint32_t* p, const std::uint32_t* q) {
    return std::lexicographical_compare(p, p + K, q, q + K);
  };
  while (x != x_end && y != y_end) {
    if (less(x, y)) {
      out.insert(out.end(), x, x + K);
      x += K;
    } else if (less(y, x)) {
      out.insert(out.end(), y, y + K);
      y += K;
    } else {
      out.insert(out.end(), x, x + K);
      x += K;
      y += K;
    }
  }
  out.insert(out.end(), x, x_end);
  out.insert(out.end(), y, y_end);
  return out;
}

}  // namespace precon::detail
