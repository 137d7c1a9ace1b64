#include "task/decompose.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "precon/util/error.hpp"

namespace precon {
namespace {

std::vector<Amount> amounts(std::initializer_list<std::int64_t> values) {
  std::vector<Amount> out;
  for (auto v : values) out.emplace_back(v);
  return out;
}

TEST(Decompose, StirFiveTimesIsFourThenOne) {
  auto d = decompose(Amount(5), amounts({1, 2, 3, 4}));
  EXPECT_EQ(d.parts, amounts({4, 1}));
  EXPECT_TRUE(d.exact);
}

TEST(Decompose, TwoAndAHalfCupsOfFlourIsTwoThenAHalf) {
  auto d = decompose(Amount(5, 2), {Amount(1, 2), Amount(1), Amount(2)});
  EXPECT_EQ(d.parts, (std::vector<Amount>{Amount(2), Amount(1, 2)}));
}

TEST(Decompose, ExactWhereGreedyFails) {
  // Greedy would do 4 + 1 + 1.
  EXPECT_EQ(decompose(Amount(6), amounts({1, 3, 4})).parts, amounts({3, 3}));
}

TEST(Decompose, UnreachableTotalsGoToTheLargestReachableBelow) {
  auto d = decompose(Amount(5), amounts({2}));
  EXPECT_FALSE(d.exact);
  EXPECT_EQ(d.total, Amount(4));
  EXPECT_EQ(d.parts, amounts({2, 2}));
  auto none = decompose(Amount(1), amounts({2}));
  EXPECT_TRUE(none.parts.empty());
}

TEST(Decompose, LargeTargetsAreExactToo) {
  auto d = decompose(Amount(100003), amounts({1, 3, 4}));
  EXPECT_EQ(d.total, Amount(100003));
  EXPECT_EQ(d.parts.size(), 25001u);  // 25000 x 4 + 3
}

// Brute force over every count of each coin (small cases only).
std::size_t fewest_by_search(std::int64_t target, const std::vector<std::int64_t>& coins,
                             std::size_t i = 0) {
  if (target == 0) return 0;
  if (i == coins.size()) return SIZE_MAX;
  std::size_t best = SIZE_MAX;
  for (std::int64_t k = 0; k * coins[i] <= target; ++k) {
    std::size_t rest = fewest_by_search(target - k * coins[i], coins, i + 1);
    if (rest != SIZE_MAX) best = std::min(best, rest + static_cast<std::size_t>(k));
  }
  return best;
}

RC_GTEST_PROP(DecomposeProperty, FewestStepsLargerFirstAndNeverOver, ()) {
  auto coins =
      *rc::gen::unique<std::vector<std::int64_t>>(rc::gen::inRange<std::int64_t>(1, 9));
  RC_PRE(!coins.empty());
  std::int64_t target = *rc::gen::inRange<std::int64_t>(1, 40);
  std::vector<Amount> allowed;
  for (auto c : coins) allowed.emplace_back(c);
  auto d = decompose(Amount(target), allowed);
  Amount sum;
  for (std::size_t i = 0; i < d.parts.size(); ++i) {
    sum += d.parts[i];
    if (i > 0) RC_ASSERT(d.parts[i] <= d.parts[i - 1]);
  }
  RC_ASSERT(sum == d.total);
  RC_ASSERT(d.total <= Amount(target));
  std::size_t best = fewest_by_search(target, coins);
  RC_ASSERT(d.exact == (best != SIZE_MAX));
  if (d.exact) RC_ASSERT(d.parts.size() == best);
}

TEST(Decompose, StepsLargerThanTheTargetAreNeverNeeded) {
  // A huge step would make the exact search table huge; it cannot be used.
  auto d = decompose(Amount(5), {Amount(1), Amount(1'000'000'000'000)});
  EXPECT_EQ(d.parts, std::vector<Amount>(5, Amount(1)));
}

TEST(Decompose, AmountsBeyondSixtyFourBitsAreAnErrorNotACrash) {
  // Found by fuzz_task: 1.123 and 1212345678901235780 share no 64-bit
  // denominator, so a target that needs planning cannot be planned exactly.
  EXPECT_THROW(
      (void)decompose(*Amount::parse("2424691357802471560"),
                      {*Amount::parse("1.123"), *Amount::parse("1212345678901235780")}),
      Error);
}

TEST(Decompose, ATargetThatIsAnAllowedAmountIsOneStepWithoutPlanning) {
  Amount huge = *Amount::parse("1212345678901235780");
  Decomposition plan = decompose(huge, {*Amount::parse("1.123"), huge});
  EXPECT_EQ(plan.parts, std::vector<Amount>{huge});
  EXPECT_EQ(plan.total, huge);
  EXPECT_TRUE(plan.exact);
  EXPECT_EQ(decompose(Amount(2), {Amount(1, 2), Amount(1), Amount(2)}).parts,
            amounts({2}));
}

}  // namespace
}  // namespace precon
