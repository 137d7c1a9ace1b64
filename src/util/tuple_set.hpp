// A set of K-tuples of 32-bit words, each kept once: an open-addressing
// table, for evidence that is a few distinct tuples seen at millions of
// steps (a tree node per insertion was most of the time where std::set held
// them: choice evidence, an instance's places).
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace precon::detail {

// The same table with a value per tuple (made by V{} when first inserted):
// what was seen, and where (eval's choice evidence by demonstration).
template <std::size_t K, class V>
class TupleMap {
 public:
  using Tuple = std::array<std::uint32_t, K>;

  // The tuple's value, and whether the tuple is new.
  std::pair<V&, bool> insert(const Tuple& tuple) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    std::size_t at = slot_of(tuple);
    while (used_[at] != 0) {
      if (slots_[at] == tuple) return {values_[at], false};
      at = (at + 1) & (slots_.size() - 1);
    }
    slots_[at] = tuple;
    values_[at] = V{};
    used_[at] = 1;
    ++size_;
    return {values_[at], true};
  }

  [[nodiscard]] std::size_t size() const { return size_; }

  // The tuples and their values, in the tuples' order.
  [[nodiscard]] std::vector<std::pair<Tuple, V>> sorted_entries() const {
    std::vector<std::pair<Tuple, V>> out;
    out.reserve(size_);
    for (std::size_t i = 0; i < slots_.size(); ++i)
      if (used_[i] != 0) out.emplace_back(slots_[i], values_[i]);
    std::sort(out.begin(), out.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    return out;
  }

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
    std::vector<V> old_values = std::move(values_);
    std::vector<char> old_used = std::move(used_);
    const std::size_t capacity = std::max<std::size_t>(64, 2 * old.size());
    slots_.assign(capacity, Tuple{});
    values_.assign(capacity, V{});
    used_.assign(capacity, 0);
    size_ = 0;
    for (std::size_t i = 0; i < old.size(); ++i)
      if (old_used[i] != 0) insert(old[i]).first = std::move(old_values[i]);
  }

  std::vector<Tuple> slots_;
  std::vector<V> values_;
  std::vector<char> used_;
  std::size_t size_ = 0;
};

// A TupleMap without values.
template <std::size_t K>
class TupleSet {
 public:
  using Tuple = std::array<std::uint32_t, K>;

  void insert(const Tuple& tuple) { map_.insert(tuple); }
  [[nodiscard]] std::size_t size() const { return map_.size(); }
  [[nodiscard]] std::vector<Tuple> sorted() const { return map_.sorted(); }
  [[nodiscard]] std::vector<std::uint32_t> flat() const { return map_.flat(); }

 private:
  struct Nothing {};
  TupleMap<K, Nothing> map_;
};

// Where a tuple was seen: the first two demonstrations (of a log read in
// order) that show it.
struct Sighting {
  static constexpr std::uint32_t kNone = 0xffffffffU;
  std::uint32_t first = kNone;
  std::uint32_t second = kNone;  // another demonstration than first's
};

// K-tuples seen in the demonstrations of a log read in order (see with
// increasing d), each with its Sighting: after finish(), the tuples of the
// first few demonstrations and of all but one, in order, without reading
// the log again (eval's folds).
template <std::size_t K>
class TupleSightings {
 public:
  static constexpr std::uint32_t kLast = 0xffffffffU;  // an end marker: the largest word
  static constexpr std::size_t kDenseSlots = std::size_t{1} << 16;

  // With `dense_below`, tuples of words below it (or kLast) are noted in a
  // table indexed by the tuple when it has at most kDenseSlots slots: the
  // places of a behavior's runs among a few dozen behaviors cost an index,
  // not a hash and a probe. Any other tuple goes to the hash table.
  explicit TupleSightings(std::uint32_t dense_below = 0) {
    std::size_t slots = 1;
    for (std::size_t k = 0; k < K && dense_below > 0; ++k) {
      slots *= std::size_t{dense_below} + 1;
      if (slots > kDenseSlots) return;
    }
    if (dense_below == 0) return;
    radix_ = std::size_t{dense_below} + 1;
    dense_.assign(slots, Sighting{});
  }

  void see(const std::array<std::uint32_t, K>& tuple, std::size_t d) {
    if (!dense_.empty()) {
      std::size_t at = 0;
      bool fits = true;
      for (std::uint32_t word : tuple) {
        const std::size_t digit = word == kLast ? radix_ - 1 : word;
        fits = fits && (word == kLast || digit + 1 < radix_);
        at = at * radix_ + digit;
      }
      if (fits) {
        sight(dense_[at], d);
        return;
      }
    }
    sight(map_.insert(tuple).first, d);
  }

  // Done seeing: the tuples in order.
  void finish() {
    std::vector<std::pair<std::array<std::uint32_t, K>, Sighting>> dense;
    for (std::size_t at = 0; at < dense_.size(); ++at) {
      if (dense_[at].first == Sighting::kNone) continue;
      std::array<std::uint32_t, K> tuple{};
      for (std::size_t k = K, rest = at; k-- > 0; rest /= radix_) {
        const std::size_t digit = rest % radix_;
        tuple[k] = digit + 1 == radix_ ? kLast : static_cast<std::uint32_t>(digit);
      }
      dense.emplace_back(tuple, dense_[at]);
    }
    const auto hashed = map_.sorted_entries();
    auto x = dense.begin();
    auto y = hashed.begin();
    while (x != dense.end() || y != hashed.end()) {
      const bool from_dense =
          y == hashed.end() || (x != dense.end() && x->first < y->first);
      const auto& [tuple, where] = from_dense ? *x++ : *y++;
      tuples_.insert(tuples_.end(), tuple.begin(), tuple.end());
      seen_.push_back(where);
    }
    map_ = {};
    dense_ = {};
  }

  // The tuples demonstrations [0, count) show, a flat list in order.
  [[nodiscard]] std::vector<std::uint32_t> before(std::size_t count) const {
    return where([count](const Sighting& s) { return s.first < count; });
  }
  // The tuples some demonstration but d shows.
  [[nodiscard]] std::vector<std::uint32_t> without(std::size_t d) const {
    return where(
        [d](const Sighting& s) { return s.first != d || s.second != Sighting::kNone; });
  }

 private:
  static void sight(Sighting& seen, std::size_t d) {
    const auto demo = static_cast<std::uint32_t>(d);
    if (seen.first == Sighting::kNone) {
      seen.first = demo;
    } else if (seen.second == Sighting::kNone && seen.first != demo) {
      seen.second = demo;
    }
  }

  template <class Keep>
  [[nodiscard]] std::vector<std::uint32_t> where(const Keep& keep) const {
    std::vector<std::uint32_t> out;
    for (std::size_t i = 0; i < seen_.size(); ++i) {
      if (keep(seen_[i]))
        out.insert(out.end(), tuples_.begin() + static_cast<std::ptrdiff_t>(K * i),
                   tuples_.begin() + static_cast<std::ptrdiff_t>(K * (i + 1)));
    }
    return out;
  }

  std::size_t radix_ = 0;
  std::vector<Sighting> dense_;  // by the tuple's digits, when it is small
  TupleMap<K, Sighting> map_;
  std::vector<std::uint32_t> tuples_;
  std::vector<Sighting> seen_;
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
