#include "precon/normalize.hpp"

#include <gtest/gtest.h>

#include "precon/task_io.hpp"
#include "tests/test_support.hpp"

namespace precon {
namespace {

std::vector<std::string> unit_ids(const Normalized& n) {
  std::vector<std::string> ids;
  for (const auto& u : n.units) ids.push_back(u.id);
  return ids;
}

TEST(Repeats, ConsecutiveStepsOfOneBehaviorBecomeTheirTotal) {
  auto steps = aggregate_repeats(parse_steps("St(1) St(2) St(1) St(1) F(1) St(3)"));
  EXPECT_EQ(format_steps(steps), "St(5) F(1) St(3)");
}

TEST(Relevance, BelowTheThresholdIsRemovedExactlyHalfIsKept) {
  Task third = parse_task_text("a N b\na b\nb a\n", "t.txt");
  auto removed = irrelevant_behaviors(third);
  ASSERT_EQ(removed.size(), 1u);
  EXPECT_EQ(removed[0].behavior, "N");
  EXPECT_EQ(removed[0].demonstrations, 1u);
  EXPECT_EQ(removed[0].of, 3u);

  Task half = parse_task_text("a N b\nb a\n", "t.txt");
  EXPECT_TRUE(irrelevant_behaviors(half).empty());

  Task two_thirds = parse_task_text("a N b\nN a b\na b\n", "t.txt");
  EXPECT_TRUE(irrelevant_behaviors(two_thirds).empty());
}

TEST(Relevance, RemovalMakesNeighboursConsecutiveAndTheyAreAggregatedAgain) {
  Normalized n = normalize(parse_task_text("St(1) N St(2) F\nF St(3)\nSt F\n", "t.txt"));
  ASSERT_EQ(n.removed.size(), 1u);
  EXPECT_EQ(format_steps(n.aggregated[0]), "St(3) F(1)");
}

TEST(GeneralizedBehaviors, FigureThreeFiveMergesAAndB) {
  Normalized n = normalize(parse_task_text("a b c d e\nc a b e d\ne c d a b\n", "t.txt"));
  EXPECT_EQ(unit_ids(n), (std::vector<std::string>{"a+b", "c", "d", "e"}));
  ASSERT_EQ(n.demonstrations[1].size(), 4u);
  EXPECT_EQ(n.demonstrations[1][1].amounts.size(), 2u);
}

TEST(GeneralizedBehaviors, ChainsAreMergedToTheirFullLength) {
  auto model = test::load_example("sim-4");
  std::vector<std::string> ids;
  for (const auto& u : model->units()) ids.push_back(u.id);
  EXPECT_NE(std::find(ids.begin(), ids.end(), "F+Sa+BSo+BSu"), ids.end());
  EXPECT_NE(std::find(ids.begin(), ids.end(), "B+E+V"), ids.end());
  EXPECT_EQ(ids.size(), 4u);
}

TEST(GeneralizedBehaviors, NeedBothHalvesOfTheRule) {
  // Every b is preceded by a, but one a is not followed by b: merging would
  // give the second demonstration a b it never had.
  Normalized n = normalize(parse_task_text("a b c\nc a\n", "t.txt"));
  EXPECT_EQ(unit_ids(n), (std::vector<std::string>{"a", "b", "c"}));
  // Every a is followed by b, but one b is not preceded by a.
  Normalized m = normalize(parse_task_text("a b c\nb c a b\n", "t.txt"));
  for (const auto& u : m.units) EXPECT_NE(u.id, "a+b");
}

TEST(GeneralizedBehaviors, AmountsOfEachMemberAreKept) {
  Normalized n = normalize(parse_task_text("a(2) b(3) c\nc a(1) b(1)\n", "t.txt"));
  ASSERT_EQ(n.units[0].id, "a+b");
  EXPECT_EQ(n.demonstrations[0][0].amounts, (std::vector<Amount>{Amount(2), Amount(3)}));
}

TEST(Normalize, RepeatsAreReportedWithTheirParts) {
  Normalized n =
      normalize(parse_task_text("F(1) F(1) F(0.5) S\nS F(2) F(0.5)\n", "t.txt"));
  ASSERT_EQ(n.repeats.size(), 2u);
  EXPECT_EQ(n.repeats[0].total, Amount(5, 2));
  EXPECT_EQ(n.repeats[0].parts.size(), 3u);
  EXPECT_EQ(n.repeats[1].demonstration, 1u);
}

}  // namespace
}  // namespace precon
