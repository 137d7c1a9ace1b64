// The count of linear extensions behind the order evidence
// (learn/order_evidence.hpp): the integer count with its table and its
// cache is the layered count in doubles to the bit, and both are the
// number of orders a brute force finds.
#include "learn/order_evidence.hpp"

#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cstddef>
#include <numeric>
#include <optional>
#include <vector>

namespace precon::detail {
namespace {

// A random strict order on n elements: each pair i < j of a random
// permutation ordered with the given chance (in 1/8), then closed.
Relation random_order(std::size_t n, int density) {
  std::vector<std::size_t> rank(n);
  std::iota(rank.begin(), rank.end(), std::size_t{0});
  for (std::size_t i = n; i > 1; --i)
    std::swap(rank[i - 1], rank[*rc::gen::inRange<std::size_t>(0, i)]);
  Relation order(n, std::vector<bool>(n, false));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      if (*rc::gen::inRange(0, 8) < density) order[rank[i]][rank[j]] = true;
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t a = 0; a < n; ++a) {
      for (std::size_t b = 0; b < n; ++b) {
        if (order[a][k] && order[k][b]) order[a][b] = true;
      }
    }
  }
  return order;
}

double brute_force(const Relation& order) {
  std::vector<std::size_t> line(order.size());
  std::iota(line.begin(), line.end(), std::size_t{0});
  double count = 0;
  do {
    bool keeps = true;
    for (std::size_t i = 0; i < line.size() && keeps; ++i) {
      for (std::size_t j = i + 1; j < line.size() && keeps; ++j)
        keeps = !order[line[j]][line[i]];
    }
    count += keeps ? 1 : 0;
  } while (std::next_permutation(line.begin(), line.end()));
  return count;
}

bool same(std::optional<double> a, std::optional<double> b) {
  // Bit for bit: the same value, or both not affordable.
  return a.has_value() == b.has_value() && (!a || *a == *b);
}

RC_GTEST_PROP(CountLinearExtensions, IsTheNumberOfOrdersThatKeepTheRelation, ()) {
  const std::size_t n = *rc::gen::inRange<std::size_t>(0, 8);
  const Relation order = random_order(n, *rc::gen::inRange(0, 9));
  const std::optional<double> count = count_linear_extensions(order, kMaxDownsets);
  RC_ASSERT(count.has_value());
  RC_ASSERT(*count == brute_force(order));
}

// Asked twice (the second from the cache) and with limits that make it
// give up or not: always what the layered count in doubles gives.
RC_GTEST_PROP(CountLinearExtensions, IsTheLayeredCountInDoubles, ()) {
  const std::size_t n = *rc::gen::inRange<std::size_t>(0, 25);
  const Relation order = random_order(n, *rc::gen::inRange(0, 9));
  const std::size_t limit = *rc::gen::element<std::size_t>(1, 8, 64, 1000, kMaxDownsets);
  const std::optional<double> expected = count_linear_extensions_by_layers(order, limit);
  RC_ASSERT(same(count_linear_extensions(order, limit), expected));
  RC_ASSERT(same(count_linear_extensions(order, limit), expected));
  RC_ASSERT(same(count_linear_extensions(order, kMaxDownsets),
                 count_linear_extensions_by_layers(order, kMaxDownsets)));
}

// Above 2^53 the doubles round and the order of the sums matters: the
// count is then the layered one (19 unordered elements: 19! > 2^53, and
// one order more keeps it above).
TEST(CountLinearExtensions, AboveTwoToTheFiftyThreeIsTheLayeredCount) {
  const std::size_t limit = std::size_t{1} << 20;
  Relation order(19, std::vector<bool>(19, false));
  order[0][1] = true;
  const std::optional<double> expected = count_linear_extensions_by_layers(order, limit);
  ASSERT_TRUE(expected.has_value());
  EXPECT_GT(*expected, 9007199254740992.0);
  const std::optional<double> count = count_linear_extensions(order, limit);
  ASSERT_TRUE(count.has_value());
  EXPECT_EQ(*count, *expected);
}

TEST(CountLinearExtensions, ACycleHasNone) {
  Relation order(3, std::vector<bool>(3, false));
  order[0][1] = order[1][2] = order[2][0] = true;
  EXPECT_EQ(count_linear_extensions(order, kMaxDownsets), 0.0);
  EXPECT_EQ(count_linear_extensions_by_layers(order, kMaxDownsets), 0.0);
}

}  // namespace
}  // namespace precon::detail
