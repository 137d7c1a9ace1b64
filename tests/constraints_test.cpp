// The constraint model: instances, counts, precedence (with --order-support
// and cycle breaking), strict sequences, fixed positions, amounts, the task
// class, and what the thesis says each scenario shows.
#include "precon/learn/constraints.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "formats/task_graph/task_graph.hpp"
#include "precon/learn/model.hpp"
#include "precon/present/explain.hpp"
#include "tests/test_support.hpp"

namespace precon {
namespace {

std::vector<std::pair<std::string, std::string>> pairs(
    const Constraints& c, const std::vector<Precedence>& list) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& p : list)
    out.emplace_back(c.instance(p.before).id, c.instance(p.after).id);
  return out;
}

bool has_pair(const Constraints& c, const std::vector<Precedence>& list,
              const std::string& a, const std::string& b) {
  auto all = pairs(c, list);
  return std::find(all.begin(), all.end(), std::make_pair(a, b)) != all.end();
}

bool has_line(const std::string& text, const std::string& line) {
  return text.find("  " + line + "\n") != std::string::npos;
}

TEST(Constraints, PrecedenceHoldsOnlyWhenEveryCoOccurringDemonstrationAgrees) {
  auto model = test::learn_text("a b c\nb a c\na c b\n");
  auto c = Constraints::learn(*model, test::always_before());
  EXPECT_TRUE(has_pair(c, c.precedence(), "a", "c"));
  EXPECT_FALSE(has_pair(c, c.precedence(), "b", "c"));
  EXPECT_FALSE(has_pair(c, c.precedence(), "a", "b"));
  EXPECT_EQ(c.task_class(), "1.3");
}

TEST(Constraints, OrderSupportRelaxesEveryToAFraction) {
  auto model = test::learn_text("a b c\na b c\nb a c\n");
  EXPECT_FALSE(has_pair(Constraints::learn(*model, test::always_before()),
                        Constraints::learn(*model, test::always_before()).precedence(),
                        "a", "b"));
  auto relaxed = Constraints::learn(*model, test::always_before(Amount(2, 3)));
  EXPECT_TRUE(has_pair(relaxed, relaxed.precedence(), "a", "b"));
  auto strict = Constraints::learn(*model, test::always_before(Amount(3, 4)));
  EXPECT_FALSE(has_pair(strict, strict.precedence(), "a", "b"));
}

TEST(Constraints, ACycleLosesItsWeakestPairAndReportsIt) {
  // Optional steps: a<b (2 of 2), b<c (1 of 1), c<a (1 of 1): a cycle at
  // support 1. The strongest (a<b, seen most often) goes in first; then b<c
  // would imply a<c and c<a would imply c<b, both contradicted by a
  // demonstration, so both are left out.
  auto model = test::learn_text("a b d\na b d\nb c d\nc a d\n");
  auto c = Constraints::learn(*model, test::always_before());
  ASSERT_EQ(c.dropped().size(), 2u);
  EXPECT_TRUE(has_pair(c, c.precedence(), "a", "b"));
  EXPECT_TRUE(has_pair(c, c.dropped(), "c", "a"));
  EXPECT_TRUE(has_pair(c, c.dropped(), "b", "c"));
  // What is left is acyclic: a planner can execute it.
  EXPECT_FALSE(has_pair(c, c.precedence(), "b", "c") &&
               has_pair(c, c.precedence(), "c", "a"));
}

TEST(Constraints, HalfSupportDropsOneDirectionOfAnEvenSplit) {
  auto model = test::learn_text("a b\nb a\n");
  auto c = Constraints::learn(*model, test::always_before(Amount(1, 2)));
  EXPECT_EQ(c.precedence().size(), 1u);
  EXPECT_EQ(c.dropped().size(), 1u);
}

TEST(Constraints, CountIsTheMostCommonTieToTheSmaller) {
  auto model = test::learn_text("a(1) x a(2) y\na(1) y\na(3) x a(2) y a(1)\n");
  auto c = Constraints::learn(*model, test::always_before());
  UnitId a = *model->unit_by_id("a");
  EXPECT_EQ(c.count(a), 1u);  // counts 2, 1, 3: each once, tie to the smallest
  auto model2 = test::learn_text("a(1) x a(2) y\na(1) y a(2)\na(3) x\n");
  EXPECT_EQ(
      Constraints::learn(*model2, test::always_before()).count(*model2->unit_by_id("a")),
      2u);
  auto c2 = Constraints::learn(*model2, test::always_before());
  EXPECT_EQ(c2.instance(*c2.instance_of(*model2->unit_by_id("a"), 1)).id, "a#1");
  // Totals: the most common, ties to the earliest demonstration.
  EXPECT_EQ(c2.instance(*c2.instance_of(*model2->unit_by_id("a"), 1)).totals,
            std::vector<Amount>{Amount(1)});
  EXPECT_EQ(c2.instance(*c2.instance_of(*model2->unit_by_id("a"), 2)).totals,
            std::vector<Amount>{Amount(2)});
}

TEST(Constraints, FixedPositionsCountAggregatedStepsAfterRemoval) {
  // n is removed (1 of 3); s s aggregates into one step; b is 3rd everywhere.
  auto model = test::learn_text("a s(1) s(1) b c\nn c a b s\ns c b a\n");
  auto c = Constraints::learn(*model, test::always_before());
  ASSERT_EQ(c.fixed_positions().size(), 1u);
  EXPECT_EQ(c.instance(c.fixed_positions()[0].instance).id, "b");
  EXPECT_EQ(c.fixed_positions()[0].position, 3u);
}

TEST(Constraints, ClassOneOneWhenAllAreTheSameAndOneTwoWithoutOrder) {
  auto same = test::learn_text("a b c\na b c\n");
  EXPECT_EQ(Constraints::learn(*same, test::always_before()).task_class(), "1.1");
  auto free = test::learn_text("a b c\nc a b\nb c a\nc b a\n");
  auto c = Constraints::learn(*free, test::always_before());
  EXPECT_EQ(c.task_class(), "1.2");
  EXPECT_TRUE(c.precedence().empty());
}

TEST(Constraints, TheReductionLeavesOutImpliedPairs) {
  auto model = test::learn_text("a x b y c\nx a y b c\na y x b c\n");
  auto c = Constraints::learn(*model, test::always_before());
  EXPECT_TRUE(has_pair(c, c.precedence(), "a", "c"));
  EXPECT_FALSE(has_pair(c, c.reduction(), "a", "c"));
  EXPECT_TRUE(has_pair(c, c.reduction(), "a", "b"));
}

TEST(Constraints, OrderSupportMustBeAFractionOfAtMostOne) {
  EXPECT_EQ(parse_order_support("0.8"), Amount(4, 5));
  EXPECT_EQ(parse_order_support("1"), Amount(1));
  EXPECT_THROW((void)parse_order_support("0"), Error);
  EXPECT_THROW((void)parse_order_support("1.5"), Error);
  EXPECT_THROW((void)parse_order_support("x"), Error);
}

// The library names the option in words, not as a flag (issue 30, item 5):
// the CLI spells it --order-support, Python order_support.
TEST(Constraints, ABadOptionIsAnInputErrorAboutItsField) {
  try {
    (void)parse_order_support("2");
    FAIL() << "took an order support of 2";
  } catch (const InputError& e) {
    EXPECT_EQ(
        e.message(),
        "order support: expected a fraction S with 0 < S <= 1 (such as 0.8 or 4/5), "
        "got '2'");
    EXPECT_EQ(e.field(), kOrderSupportField);
    EXPECT_EQ(
        e.respelled("--order-support").message().rfind("--order-support: expected", 0),
        0u);
  }
  try {
    (void)parse_confidence("0");
    FAIL() << "took a confidence of 0";
  } catch (const InputError& e) {
    EXPECT_EQ(e.message().rfind("confidence: expected a probability C", 0), 0u)
        << e.message();
    EXPECT_EQ(e.field(), kConfidenceField);
  }
}

// ---- the thesis scenarios --------------------------------------------------

TEST(ThesisConstraints, Sim3SaAlwaysBeforeE) {
  auto model = test::load_example("sim-3");
  auto c = Constraints::learn(*model, test::always_before());
  EXPECT_TRUE(has_pair(c, c.reduction(), "Sa", "E"));
  EXPECT_TRUE(has_line(explain_text(*model, c),
                       "Sa always before E (3 of 3), never immediately before: likely "
                       "required (0.65)"));
}

TEST(ThesisConstraints, Sim4TheTwoGeneralizedBehaviors) {
  auto model = test::load_example("sim-4");
  auto c = Constraints::learn(*model, test::always_before());
  std::string text = explain_text(*model, c);
  EXPECT_TRUE(has_line(text, "B → E → V always consecutive: one generalized behavior"));
  EXPECT_TRUE(
      has_line(text, "F → Sa → BSo → BSu always consecutive: one generalized behavior"));
  auto j = explain_json(*model, c);
  std::vector<std::vector<std::string>> multi;
  for (const auto& u : j["units"]) {
    if (u["members"].size() > 1) multi.push_back(u["members"]);
  }
  EXPECT_EQ(multi, (std::vector<std::vector<std::string>>{{"F", "Sa", "BSo", "BSu"},
                                                          {"B", "E", "V"}}));
  EXPECT_NE(std::find(c.class_parts().begin(), c.class_parts().end(), "1.3.2"),
            c.class_parts().end());
}

TEST(ThesisConstraints, Sim5aNDropped) {
  auto model = test::load_example("sim-5a");
  auto c = Constraints::learn(*model, test::always_before());
  EXPECT_TRUE(has_line(explain_text(*model, c),
                       "N dropped: in 1 of 3 demonstrations (33% < 50%)"));
  EXPECT_EQ(explain_json(*model, c)["removed"], nlohmann::json::array({"N"}));
}

TEST(ThesisConstraints, Sim6BAtPositionFive) {
  auto model = test::load_example("sim-6");
  auto c = Constraints::learn(*model, test::always_before());
  auto j = explain_json(*model, c);
  EXPECT_EQ(j["fixed_positions"],
            nlohmann::json::array({{{"instance", "B"}, {"position", 5}}}));
  EXPECT_TRUE(has_line(explain_text(*model, c), "B always 5th"));
}

TEST(ThesisConstraints, Sim7aStirringTwiceFiveEach) {
  auto model = test::load_example("sim-7a");
  auto c = Constraints::learn(*model, test::always_before());
  EXPECT_TRUE(has_line(explain_text(*model, c),
                       "St done twice, 5 times each: executed as St(4) St(1)"));
  auto j = explain_json(*model, c);
  int stirs = 0;
  for (const auto& i : j["instances"]) {
    if (i["unit"] == "St") {
      ++stirs;
      EXPECT_EQ(i["count"], 2);
      EXPECT_EQ(i["total"], 5);
    }
  }
  EXPECT_EQ(stirs, 2);
  EXPECT_TRUE(has_pair(c, c.reduction(), "St#1", "St#2"));
}

TEST(ThesisConstraints, Sim7bFlourTwoAndAHalf) {
  auto model = test::load_example("sim-7b");
  auto c = Constraints::learn(*model, test::always_before());
  EXPECT_TRUE(has_line(explain_text(*model, c),
                       "F done once, 2.5 cups in total: executed as F(2) F(0.5)"));
  auto j = explain_json(*model, c);
  for (const auto& i : j["instances"]) {
    if (i["id"] == "F") EXPECT_EQ(i["total"], 2.5);
  }
}

TEST(ThesisConstraints, ExplainJsonHasTheIssueKeys) {
  auto model = test::load_example("sim-7a");
  auto j = explain_json(*model, Constraints::learn(*model, test::always_before()));
  for (const char* key : {"class", "removed", "units", "instances", "precedence",
                          "fixed_positions", "dropped"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["class"], "1.3");
  EXPECT_TRUE(j["precedence"][0].is_array());
  EXPECT_EQ(j["precedence"][0].size(), 2u);
}

// ---- the task graph and compare --------------------------------------------

TEST(TaskGraph, StartAndEndFrameTheReduction) {
  auto model = test::learn_text("a b c\nb a c\n");
  auto g = precedence_graph_json(Constraints::learn(*model, test::always_before()));
  EXPECT_EQ(g["nodes"], nlohmann::json::array({"START", "a", "b", "c", "END"}));
  EXPECT_EQ(g["edges"],
            nlohmann::json::parse(
                R"([["START","a"],["START","b"],["a","c"],["b","c"],["c","END"]])"));
  std::string dot =
      precedence_graph_dot(Constraints::learn(*model, test::always_before()), "t");
  EXPECT_NE(dot.find("\"a\" -> \"c\";"), std::string::npos) << dot;
}

TEST(TaskGraph, CompareCountsMatchedEdgesExactly) {
  std::vector<std::pair<std::string, std::string>> learned{
      {"a", "b"}, {"b", "c"}, {"a", "d"}};
  std::vector<std::pair<std::string, std::string>> reference{
      {"a", "b"}, {"b", "c"}, {"c", "d"}, {"d", "e"}};
  GraphComparison r = compare_graphs(learned, reference);
  EXPECT_EQ(r.matched, 2u);
  EXPECT_EQ(*r.precision(), Amount(2, 3));
  EXPECT_EQ(*r.recall(), Amount(1, 2));
  EXPECT_EQ(*r.f1(), Amount(4, 7));  // 2PR/(P+R) = (2/3)/(7/6)
  EXPECT_EQ(r.missing.size(), 2u);
  EXPECT_EQ(r.extra, (std::vector<std::pair<std::string, std::string>>{{"a", "d"}}));
  EXPECT_FALSE(compare_graphs({}, reference).precision().has_value());
}

TEST(TaskGraph, ReadRejectsMalformedEdges) {
  EXPECT_THROW((void)read_task_graph(nlohmann::json::parse(R"({"nodes": []})"), "f.json"),
               Error);
  EXPECT_THROW(
      (void)read_task_graph(nlohmann::json::parse(R"({"edges": [["a"]]})"), "f.json"),
      Error);
  auto edges = read_task_graph(
      nlohmann::json::parse(R"({"edges": [["a","b"],["a","b"]]})"), "f.json");
  EXPECT_EQ(edges.size(), 1u);
}

}  // namespace
}  // namespace precon
