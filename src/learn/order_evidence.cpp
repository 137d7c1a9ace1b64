#include "learn/order_evidence.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <map>
#include <mutex>
#include <utility>

#include "precon/util/hash.hpp"

namespace precon::detail {
namespace {

// The walk: samples, and steps before the first (4 n^2) and between them
// (2 n): a bounded cost per pair; the estimate matters little when there are
// many demonstrations (the evidence then dwarfs it) and small orders are
// counted exactly.
constexpr std::size_t kSamples = 64;
// Concentration of the habit prior: Beta(2p, 2(1-p)) is uniform at p = 1/2.
constexpr double kHabitConcentration = 2.0;

std::vector<std::uint64_t> predecessor_masks(const Relation& order) {
  const std::size_t n = order.size();
  std::vector<std::uint64_t> pred(n, 0);
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = 0; b < n; ++b) {
      if (order[a][b]) pred[b] |= std::uint64_t{1} << a;
    }
  }
  return pred;
}

// A small deterministic generator (SplitMix64) for the walk.
class Walk {
 public:
  explicit Walk(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() { return mix64(state_++); }

 private:
  std::uint64_t state_;
};

// Any linear extension: repeatedly the smallest element whose predecessors
// are placed.
std::vector<std::size_t> some_extension(const Relation& order) {
  const std::size_t n = order.size();
  std::vector<std::size_t> waiting(n, 0);
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = 0; b < n; ++b) waiting[b] += order[a][b] ? 1 : 0;
  }
  std::vector<std::size_t> out;
  std::vector<bool> placed(n, false);
  while (out.size() < n) {
    std::size_t next = n;
    for (std::size_t a = 0; a < n && next == n; ++a) {
      if (!placed[a] && waiting[a] == 0) next = a;
    }
    if (next == n) return {};  // not acyclic: never for a strict order
    placed[next] = true;
    out.push_back(next);
    for (std::size_t b = 0; b < n; ++b) waiting[b] -= order[next][b] ? 1 : 0;
  }
  return out;
}

double estimate_fraction_before(const Relation& order, std::size_t x, std::size_t y) {
  const std::size_t n = order.size();
  std::vector<std::size_t> line = some_extension(order);
  if (line.size() < 2) return 0.5;
  // The walk asks the order hundreds of thousands of times: a flat byte
  // matrix instead of the bit vectors.
  std::vector<std::uint8_t> before(n * n, 0);
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = 0; b < n; ++b) before[a * n + b] = order[a][b] ? 1 : 0;
  }
  Walk walk(mix64(x * 0x9E3779B97F4A7C15ULL + y));
  auto step = [&] {
    std::uint64_t r = walk.next();
    std::size_t i = scale_to(r >> 1, n - 1);
    std::size_t a = line[i];
    std::size_t b = line[i + 1];
    // Half the steps stay put (the lazy chain), and so does an ordered pair;
    // written without branches, which would be mispredicted half the time.
    const bool swap = ((r & 1) != 0) & (before[a * n + b] == 0);
    line[i] = swap ? b : a;
    line[i + 1] = swap ? a : b;
  };
  const std::size_t burn = 4 * n * n;
  const std::size_t gap = 2 * n;
  for (std::size_t s = 0; s < burn; ++s) step();
  std::size_t first = 0;
  for (std::size_t k = 0; k < kSamples; ++k) {
    for (std::size_t s = 0; s < gap; ++s) step();
    auto at_x = std::find(line.begin(), line.end(), x);
    auto at_y = std::find(line.begin(), line.end(), y);
    first += at_x < at_y ? 1 : 0;
  }
  // Laplace's rule keeps the estimate inside (0, 1).
  return (static_cast<double>(first) + 1) / (static_cast<double>(kSamples) + 2);
}

// log B(a, b).
double log_beta(double a, double b) {
  return std::lgamma(a) + std::lgamma(b) - std::lgamma(a + b);
}

}  // namespace

std::optional<double> count_linear_extensions_by_layers(const Relation& order,
                                                        std::size_t max_downsets) {
  const std::size_t n = order.size();
  if (n > 64) return std::nullopt;
  std::vector<std::uint64_t> pred = predecessor_masks(order);
  // Layer k holds the downsets of k elements with the number of ways to do
  // them first; sorted by mask so that the sums are made in a fixed order.
  std::vector<std::pair<std::uint64_t, double>> layer{{0, 1.0}};
  std::size_t seen = 1;
  for (std::size_t k = 0; k < n; ++k) {
    std::vector<std::pair<std::uint64_t, double>> next;
    for (const auto& [set, ways] : layer) {
      for (std::size_t a = 0; a < n; ++a) {
        std::uint64_t bit = std::uint64_t{1} << a;
        if ((set & bit) == 0 && (pred[a] & ~set) == 0) next.emplace_back(set | bit, ways);
      }
    }
    std::sort(next.begin(), next.end(),
              [](const auto& l, const auto& r) { return l.first < r.first; });
    layer.clear();
    for (const auto& entry : next) {
      if (!layer.empty() && layer.back().first == entry.first) {
        layer.back().second += entry.second;
      } else {
        layer.push_back(entry);
      }
    }
    seen += layer.size();
    if (seen > max_downsets) return std::nullopt;
  }
  return layer.empty() ? 0.0 : layer.front().second;
}

namespace {

// What counting in integers found.
struct IntegerCount {
  enum class Outcome { exact, unaffordable, too_large } outcome = Outcome::exact;
  double value = 0;
};

// Every integer up to 2^53 is a double; the layered count's sums are exact
// below it.
constexpr std::uint64_t kExactInDouble = std::uint64_t{1} << 53;

// The layered count in 64-bit integers, each layer's downsets found by an
// open-addressing table instead of a sort. Exact, and equal to the layered
// count in doubles whenever the count is at most 2^53: every partial sum
// there is at most the number of extensions of its downset S, which is at
// most the whole count (an extension of S followed by one of the rest is
// one of the whole order, S being a downset), so each double addition is of
// integers with an integer result below 2^53, exact in any order. Above
// 2^53 (or on overflow) the doubles' rounding depends on the order of the
// sums: too_large, and the caller counts in doubles. unaffordable exactly
// when the layered count gives up: more than max_downsets downsets in all.
IntegerCount count_in_integers(const std::vector<std::uint64_t>& pred,
                               std::size_t max_downsets) {
  const std::size_t n = pred.size();
  std::vector<std::uint64_t> sets{0};
  std::vector<std::uint64_t> ways{1};
  std::size_t seen = 1;
  // The table: keys 0 for free slots (the empty set is only in layer 0).
  std::vector<std::uint64_t> keys;
  std::vector<std::uint32_t> slot_of;  // index into the next layer
  std::vector<std::uint64_t> next_sets;
  std::vector<std::uint64_t> next_ways;
  std::vector<std::size_t> used;
  for (std::size_t k = 0; k < n && !sets.empty(); ++k) {
    const std::size_t room = std::min(sets.size() * (n - k), max_downsets) + 1;
    const std::size_t capacity = std::bit_ceil(2 * room + 2);
    if (keys.size() < capacity) {
      keys.assign(capacity, 0);
      slot_of.assign(capacity, 0);
    }
    const std::size_t mask = keys.size() - 1;
    next_sets.clear();
    next_ways.clear();
    used.clear();
    for (std::size_t i = 0; i < sets.size(); ++i) {
      const std::uint64_t set = sets[i];
      for (std::size_t a = 0; a < n; ++a) {
        const std::uint64_t bit = std::uint64_t{1} << a;
        if ((set & bit) != 0 || (pred[a] & ~set) != 0) continue;
        const std::uint64_t key = set | bit;
        std::size_t at = static_cast<std::size_t>(mix64(key)) & mask;
        while (keys[at] != 0 && keys[at] != key) at = (at + 1) & mask;
        if (keys[at] == 0) {
          if (seen + next_sets.size() + 1 > max_downsets)
            return {IntegerCount::Outcome::unaffordable, 0};
          keys[at] = key;
          slot_of[at] = static_cast<std::uint32_t>(next_sets.size());
          used.push_back(at);
          next_sets.push_back(key);
          next_ways.push_back(ways[i]);
        } else {
          std::uint64_t& sum = next_ways[slot_of[at]];
          if (__builtin_add_overflow(sum, ways[i], &sum))
            return {IntegerCount::Outcome::too_large, 0};
        }
      }
    }
    for (std::size_t at : used) keys[at] = 0;
    seen += next_sets.size();
    sets.swap(next_sets);
    ways.swap(next_ways);
  }
  if (sets.empty()) return {IntegerCount::Outcome::exact, 0.0};
  if (ways.front() > kExactInDouble) return {IntegerCount::Outcome::too_large, 0};
  return {IntegerCount::Outcome::exact, static_cast<double>(ways.front())};
}

// The counts asked for, by relation: learning a model weighs each covering
// pair with a count of the order without it, and eval learns up to 70
// models, most of them with the whole model's order. Bounded: cleared when
// full (a count is at most milliseconds to redo).
class ExtensionCounts {
 public:
  std::optional<std::optional<double>> find(const std::vector<std::uint64_t>& key) {
    std::lock_guard lock(mutex_);
    auto it = counts_.find(key);
    if (it == counts_.end()) return std::nullopt;
    return it->second;
  }
  void add(std::vector<std::uint64_t> key, std::optional<double> count) {
    std::lock_guard lock(mutex_);
    if (counts_.size() >= kMaxEntries) counts_.clear();
    counts_.emplace(std::move(key), count);
  }

 private:
  static constexpr std::size_t kMaxEntries = 4096;
  std::mutex mutex_;
  std::map<std::vector<std::uint64_t>, std::optional<double>> counts_;
};

ExtensionCounts& extension_counts() {
  static ExtensionCounts counts;
  return counts;
}

std::optional<double> count_uncached(const Relation& order,
                                     const std::vector<std::uint64_t>& pred,
                                     std::size_t max_downsets) {
  const IntegerCount count = count_in_integers(pred, max_downsets);
  switch (count.outcome) {
    case IntegerCount::Outcome::exact:
      return count.value;
    case IntegerCount::Outcome::unaffordable:
      return std::nullopt;
    case IntegerCount::Outcome::too_large:
      break;
  }
  return count_linear_extensions_by_layers(order, max_downsets);
}

}  // namespace

std::optional<double> count_linear_extensions(const Relation& order,
                                              std::size_t max_downsets) {
  const std::size_t n = order.size();
  if (n > 64) return std::nullopt;
  // The key: the size, the limit, then each element's predecessors (which
  // are the relation).
  std::vector<std::uint64_t> key{n, max_downsets};
  const std::vector<std::uint64_t> pred = predecessor_masks(order);
  key.insert(key.end(), pred.begin(), pred.end());
  ExtensionCounts& counts = extension_counts();
  if (auto known = counts.find(key)) return *known;
  std::optional<double> count = count_uncached(order, pred, max_downsets);
  counts.add(std::move(key), count);
  return count;
}

double fraction_before(const Relation& order, std::size_t x, std::size_t y,
                       std::optional<double> with_count) {
  auto all = with_count ? count_linear_extensions(order, kMaxDownsets) : std::nullopt;
  if (all && *all > 0) return *with_count / *all;
  return estimate_fraction_before(order, x, y);
}

double order_strength(std::size_t holds, std::size_t against, double p,
                      const Amount& order_support) {
  const double h = static_cast<double>(holds);
  const double v = static_cast<double>(against);
  p = std::clamp(p, 1e-9, 1 - 1e-9);
  // Habit: the Beta-Binomial chance of this split.
  const double a = kHabitConcentration * p;
  const double b = kHabitConcentration * (1 - p);
  const double log_habit = log_beta(a + h, b + v) - log_beta(a, b);
  // Required: no slip, or (with a support S below 1) a slip rate uniform on
  // [0, 1 - S]; the integral by a fixed midpoint rule.
  double log_required = 0;
  if (against > 0) {
    const double tolerance = 1 - order_support.to_double();
    if (tolerance <= 0) return 0;
    constexpr int kPoints = 256;
    double sum = 0;
    for (int i = 0; i < kPoints; ++i) {
      double s = tolerance * (i + 0.5) / kPoints;
      sum += std::exp(v * std::log(s) + h * std::log1p(-s));
    }
    log_required = std::log(sum / kPoints);
  }
  const double log_odds = log_required - log_habit;
  return 1 / (1 + std::exp(-log_odds));
}

}  // namespace precon::detail
