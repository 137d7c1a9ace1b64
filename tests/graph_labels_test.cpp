// Precondition-graph labels that cannot be misread (issue 20, item 17): the
// thesis's "c3_1" when every ID ends in a letter, "b12:1" otherwise; and the
// legend of a picture drawn on its own.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "formats/dot/dot.hpp"
#include "learn/precondition_graph.hpp"
#include "learn/unit_log.hpp"
#include "precon/learn/model.hpp"
#include "present/describe.hpp"
#include "tests/test_support.hpp"
#include "util/process.hpp"

namespace precon {
namespace {

using Parts = std::tuple<std::string, std::size_t, std::size_t>;  // ID, level, final

std::vector<Unit> units_of(const std::vector<std::string>& ids) {
  std::vector<Unit> units;
  for (const auto& id : ids) {
    Unit unit;
    unit.id = id;
    unit.members = {id};
    units.push_back(unit);
  }
  return units;
}

GraphNode node(UnitId unit, std::size_t level, std::size_t final_count) {
  GraphNode n;
  n.unit = unit;
  n.level = level;
  n.final_count = final_count;
  return n;
}

TEST(GraphLabels, TheThesisLabelsStayWhenEveryIdEndsInALetter) {
  std::vector<Unit> units = units_of({"a", "b", "c", "B+E+V"});
  NodeLabels labels(units);
  EXPECT_TRUE(labels.thesis());
  EXPECT_EQ(labels(node(2, 3, 1)), "c3_1");
  EXPECT_EQ(labels(node(0, 1, 0)), "a1");
  EXPECT_EQ(labels(node(3, 2, 0)), "B+E+V2");
  EXPECT_EQ(labels(node(kNullUnit, 1, 2)), "NULL1_2");
  EXPECT_EQ(labels(node(1, 0, 0)), "b");  // the root
}

TEST(GraphLabels, IdsEndingInADigitGetASeparator) {
  // b12 at level 1 and b1 at level 21 are both "b121" in the thesis's notation.
  std::vector<Unit> units = units_of({"b1", "b12"});
  NodeLabels labels(units);
  EXPECT_FALSE(labels.thesis());
  EXPECT_EQ(labels(node(1, 1, 0)), "b12:1");
  EXPECT_EQ(labels(node(0, 21, 0)), "b1:21");
  EXPECT_EQ(labels(node(0, 2, 1)), "b1:2_1");
  EXPECT_EQ(labels(node(1, 2, 1)), "b12:2_1");
  EXPECT_EQ(labels(node(kNullUnit, 1, 3)), "NULL:1_3");
  EXPECT_EQ(labels(node(1, 0, 0)), "b12");
}

TEST(GraphLabels, AnIdEndingInAnUnderscoreOrNamedNullGetsASeparator) {
  EXPECT_FALSE(NodeLabels(units_of({"a", "b_"})).thesis());
  std::vector<Unit> units = units_of({"NULL", "a"});
  NodeLabels labels(units);
  EXPECT_FALSE(labels.thesis());
  EXPECT_EQ(labels(node(0, 1, 1)), "NULL:1_1");
  EXPECT_EQ(labels(node(kNullUnit, 1, 1)), "(none):1_1");
}

TEST(GraphLabels, TextAndDotOfAGeneratedStyleTaskUseTheSeparator) {
  // b1 then b12, and b12 done first: b12's graph has b1 at level 1.
  auto model = test::learn_text("b1 b12 b2\nb12 b1 b2\nb2 b1 b12\n");
  std::string text = graphs_text(*model);
  EXPECT_NE(text.find("b1:1_1"), std::string::npos) << text;
  EXPECT_EQ(text.find("b11_1"), std::string::npos) << text;
  std::string dot = graphs_dot(*model);
  EXPECT_NE(dot.find("label=\"b1:1_1\""), std::string::npos) << dot;
}

TEST(GraphLabels, TheChapterThreeFiguresKeepTheirLabels) {
  auto model = test::learn_text("a b c d\nc a d b\nc d b a\n");
  std::string text = graphs_text(*model);
  EXPECT_NE(text.find("└─ b3_1"), std::string::npos) << text;
  EXPECT_NE(text.find("NULL1_1"), std::string::npos) << text;
  EXPECT_EQ(text.find(':'), std::string::npos) << text;
}

// An ID as a task may have it: a letter, then letters, digits or '_', often
// ending in a digit (as precon generate's b0...b39). Inside a property.
std::string random_id() {
  static const std::string first = "abX";
  static const std::string rest = "ab012_";
  std::string id(1, first[*rc::gen::inRange<std::size_t>(0, first.size())]);
  auto length = *rc::gen::inRange<std::size_t>(0, 4);
  for (std::size_t i = 0; i < length; ++i)
    id += rest[*rc::gen::inRange<std::size_t>(0, rest.size())];
  return id;
}

std::vector<std::string> random_ids(std::size_t fewest, std::size_t most) {
  std::set<std::string> ids;
  auto wanted = *rc::gen::inRange<std::size_t>(fewest, most + 1);
  // Small sizes give few distinct IDs: try a bounded number of times.
  for (int tries = 0; ids.size() < wanted && tries < 100; ++tries)
    ids.insert(random_id());
  return {ids.begin(), ids.end()};
}

RC_GTEST_PROP(GraphLabels, DifferentNodesOfAGraphNeverShareALabel, ()) {
  std::vector<Unit> units = units_of(random_ids(1, 6));
  NodeLabels labels(units);
  // Every node a graph of these units may have, up to level 25.
  std::map<std::string, Parts> seen;
  for (UnitId u = 0; u <= units.size(); ++u) {
    UnitId unit = u == units.size() ? kNullUnit : u;
    std::string id = unit == kNullUnit ? "NULL" : units[u].id;
    for (std::size_t level = 1; level <= 25; ++level) {
      for (std::size_t final_count = 0; final_count <= 12; ++final_count) {
        std::string label = labels(node(unit, level, final_count));
        Parts parts{id, level, final_count};
        auto [at, added] = seen.emplace(label, parts);
        RC_ASSERT(added || at->second == parts);
      }
    }
  }
}

RC_GTEST_PROP(GraphLabels, TheLabelsOfALearnedGraphTellItsNodesApart, ()) {
  std::vector<std::string> ids = random_ids(2, 5);
  std::string text;
  auto demonstrations = *rc::gen::inRange<std::size_t>(1, 5);
  for (std::size_t d = 0; d < demonstrations; ++d) {
    auto steps = *rc::gen::inRange<std::size_t>(1, 14);
    for (std::size_t i = 0; i < steps; ++i)
      text += (i == 0 ? "" : " ") + ids[*rc::gen::inRange<std::size_t>(0, ids.size())];
    text += "\n";
  }
  auto model = test::learn_text(text);
  NodeLabels labels(model->units());
  for (const auto& graph : model->graphs()) {
    std::map<std::string, std::tuple<UnitId, std::size_t, std::size_t>> seen;
    for (std::size_t i = 0; i < graph.nodes().size(); ++i) {
      const GraphNode& n = graph.nodes()[i];
      auto parts = std::make_tuple(n.unit, n.level, n.final_count);
      auto [at, added] = seen.emplace(labels(n), parts);
      RC_ASSERT(added || at->second == parts);
    }
  }
}

TEST(GraphLegend, OnlyAPictureOnItsOwnHasALegend) {
  auto model = test::learn_text("b1 b12 b2\nb12 b1 b2\n");
  EXPECT_EQ(graphs_dot(*model).find("cluster_legend"), std::string::npos);
  DotOptions options;
  options.legend = true;
  std::string dot = graphs_dot(*model, options);
  EXPECT_NE(dot.find("subgraph \"cluster_legend\""), std::string::npos) << dot;
  // In the model's notation, and saying which way the levels count.
  EXPECT_NE(dot.find("x:3_2"), std::string::npos) << dot;
  EXPECT_NE(dot.find("level 1 = the first step"), std::string::npos) << dot;
  EXPECT_NE(graph_dot(*model, 0, options).find("cluster_legend"), std::string::npos);
}

TEST(GraphLegend, TheSvgOfGraphHasItAndGraphvizDrawsIt) {
  std::string task = test::example_path("ch3-precondition-graphs");
  ProcessResult svg = run_process({PRECON_BINARY, "graph", task, "--format", "svg"}, "");
  ASSERT_EQ(svg.exit_code, 0) << svg.err;
  EXPECT_NE(svg.out.find("id=\"legend\""), std::string::npos);
  EXPECT_NE(svg.out.find("x3_2: the history ended here"), std::string::npos);
  ProcessResult dot = run_process({PRECON_BINARY, "graph", task, "--format", "dot"}, "");
  ASSERT_EQ(dot.exit_code, 0) << dot.err;
  EXPECT_EQ(dot.out.find("legend"), std::string::npos);
}

}  // namespace
}  // namespace precon
