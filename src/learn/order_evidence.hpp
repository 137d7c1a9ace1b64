// The evidence behind an order (docs/constraints.md, "Evidence"): how likely
// "x before y" is required rather than a habit, given how often the
// demonstrations kept it and how easily they could have done otherwise.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "precon/task/amount.hpp"

namespace precon::detail {

// A strict partial order over elements 0..n-1, transitively closed:
// before[a][b] when a must come before b.
using Relation = std::vector<std::vector<bool>>;

// How many linear extensions (total orders that keep every pair) `order`
// has, counted exactly by dynamic programming over its downsets (the sets of
// elements that can be done first). nullopt when there are more than 64
// elements or more than `max_downsets` downsets: the count is then not
// affordable. A double: the counts reach n!. Counted in integers (and in
// doubles, as count_linear_extensions_by_layers does, only above 2^53, where
// the doubles round) and kept by relation: the same relation is counted
// once in a process.
[[nodiscard]] std::optional<double> count_linear_extensions(const Relation& order,
                                                            std::size_t max_downsets);

// The same count layer by layer in doubles, each layer sorted by mask: the
// definition count_linear_extensions keeps to the bit (its oracle in the
// tests), and what it uses above 2^53.
[[nodiscard]] std::optional<double> count_linear_extensions_by_layers(
    const Relation& order, std::size_t max_downsets);

// Downsets above this many make the exact count too costly.
inline constexpr std::size_t kMaxDownsets = std::size_t{1} << 16;

// The fraction of the linear extensions of `order` in which x comes before
// y, for x and y incomparable in it. `with_count` is the number of
// extensions of `order` with x before y added, when known (the caller counts
// it once for many pairs): then exact when affordable; else estimated by a
// seeded random walk over the extensions (adjacent transpositions, Bubley
// and Dyer), the same estimate on every machine.
[[nodiscard]] double fraction_before(const Relation& order, std::size_t x, std::size_t y,
                                     std::optional<double> with_count);

// The posterior probability that an order is required (every demonstration
// keeps it, up to slips a support below 1 allows) rather than a habit (each
// demonstration puts x first with an unknown rate q, q ~ Beta(2p, 2(1-p)),
// where p is the chance of x first if nothing ordered the two), from `holds`
// demonstrations with x first and `against` with y first; prior 1/2.
[[nodiscard]] double order_strength(std::size_t holds, std::size_t against, double p,
                                    const Amount& order_support);

}  // namespace precon::detail
