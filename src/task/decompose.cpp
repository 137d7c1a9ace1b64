#include "task/decompose.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <optional>

#include "precon/util/error.hpp"

namespace precon {
namespace {

constexpr std::int64_t kMaxTable = 20'000'000;
constexpr std::int64_t kMaxSteps = 1'000'000;
__extension__ typedef __int128 Wide;
constexpr std::int32_t kUnreachable = std::numeric_limits<std::int32_t>::max();

// Fewest coins for every value up to `limit`, over integer coins.
std::vector<std::int32_t> fewest_coins(std::int64_t limit,
                                       const std::vector<std::int64_t>& coins) {
  std::vector<std::int32_t> best(static_cast<std::size_t>(limit) + 1, kUnreachable);
  best[0] = 0;
  for (std::int64_t v = 1; v <= limit; ++v) {
    for (std::int64_t c : coins) {
      if (c > v || best[v - c] == kUnreachable) continue;
      best[v] = std::min(best[v], best[v - c] + 1);
    }
  }
  return best;
}

// The plan of decompose() without listing it: `bulk` copies of the largest
// step (the run beyond the table's window), then `tail`. Its cost depends on
// the allowed amounts only, never on how many steps the target takes, so a
// session asking for the next step of a long repeat pays O(1) per step.
struct Plan {
  std::int64_t bulk = 0;
  Amount largest;
  std::vector<Amount> tail;  // larger first
  bool exact = true;
};

Plan plan(const Amount& target, const std::vector<Amount>& allowed) {
  Plan out;
  if (target.is_zero() || allowed.empty()) {
    out.exact = target.is_zero();
    return out;
  }
  // One step is the fewest there can be: the usual case, a target that is
  // itself an allowed amount, needs no table.
  if (std::find(allowed.begin(), allowed.end(), target) != allowed.end()) {
    out.tail.push_back(target);
    return out;
  }
  std::int64_t scale = target.den();
  for (const auto& a : allowed) scale = common_denominator(scale, a.den());
  auto to_units = [&](const Amount& a) {
    Wide units = static_cast<Wide>(a.num()) * (scale / a.den());
    if (units > std::numeric_limits<std::int64_t>::max()) {
      throw InputError("the amount " + a.to_string() + " is too large to plan exactly");
    }
    return static_cast<std::int64_t>(units);
  };
  std::int64_t value = to_units(target);
  // Steps larger than the target can never be part of it.
  std::vector<std::int64_t> coins;
  for (const auto& a : allowed) {
    if (!a.is_zero() && a <= target) coins.push_back(to_units(a));
  }
  if (coins.empty()) {
    out.exact = false;
    return out;
  }
  std::sort(coins.begin(), coins.end(), std::greater<>());
  coins.erase(std::unique(coins.begin(), coins.end()), coins.end());
  const std::int64_t largest = coins.front();

  // An optimal solution uses fewer than `largest` smaller coins (any
  // `largest` of them contain a subset summing to a multiple of it), so
  // beyond largest^2 every extra amount is one more largest coin.
  std::int64_t bulk = 0;
  if (largest > 0 && largest > kMaxTable / largest) {
    throw InputError("the allowed amounts are too fine to plan exactly (" +
                     std::to_string(largest) + " units in the largest step)");
  }
  const std::int64_t window = largest * largest + largest;
  if (value > window) {
    bulk = (value - largest * largest) / largest;
    value -= bulk * largest;
  }
  if (bulk > kMaxSteps) {
    throw InputError("the target " + target.to_string() + " needs more than " +
                     std::to_string(kMaxSteps) + " steps");
  }
  auto best = fewest_coins(value, coins);
  std::int64_t reached = value;
  while (reached > 0 && best[reached] == kUnreachable) --reached;
  out.exact = reached == value;
  out.bulk = bulk;
  out.largest = Amount(largest, scale);
  // Taking the largest coin that keeps the count optimal yields the parts
  // already in non-increasing order.
  for (std::int64_t v = reached; v > 0;) {
    for (std::int64_t c : coins) {
      if (c <= v && best[v - c] != kUnreachable && best[v - c] + 1 == best[v]) {
        out.tail.push_back(Amount(c, scale));
        v -= c;
        break;
      }
    }
  }
  return out;
}

}  // namespace

Decomposition decompose(const Amount& target, const std::vector<Amount>& allowed) {
  Plan p = plan(target, allowed);
  Decomposition out;
  out.exact = p.exact;
  out.parts.reserve(static_cast<std::size_t>(p.bulk) + p.tail.size());
  out.parts.assign(static_cast<std::size_t>(p.bulk), p.largest);
  out.parts.insert(out.parts.end(), p.tail.begin(), p.tail.end());
  // bulk * largest + tail, without adding the bulk one part at a time.
  if (p.bulk > 0) out.total = p.largest * p.bulk;
  for (const auto& part : p.tail) out.total += part;
  return out;
}

std::optional<Amount> first_part(const Amount& target,
                                 const std::vector<Amount>& allowed) {
  Plan p = plan(target, allowed);
  if (p.bulk > 0) return p.largest;
  if (!p.tail.empty()) return p.tail.front();
  return std::nullopt;
}

}  // namespace precon
