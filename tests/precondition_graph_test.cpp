#include "learn/precondition_graph.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <map>

#include "learn/normalize.hpp"
#include "learn/unit_log.hpp"
#include "precon/formats/task_file.hpp"
#include "learn/prefix_index.hpp"
#include "precon/learn/model.hpp"
#include "tests/random_text.hpp"
#include "tests/test_support.hpp"

namespace precon {
namespace {

// Every node's thesis label, in tree order below the root.
std::vector<std::string> labels(const Model& model, UnitId unit) {
  const auto& graph = model.graphs()[unit];
  std::vector<std::string> out;
  for (std::size_t i = 1; i < graph.nodes().size(); ++i) {
    out.push_back(graph.label(graph.nodes()[i], model.units()));
  }
  return out;
}

// Two graphs alike node for node: unit, level, final count and children.
bool same_graph(const PreconditionGraph& a, const PreconditionGraph& b) {
  if (a.nodes().size() != b.nodes().size()) return false;
  for (std::size_t i = 0; i < a.nodes().size(); ++i) {
    const GraphNode& x = a.nodes()[i];
    const GraphNode& y = b.nodes()[i];
    if (x.unit != y.unit || x.level != y.level || x.final_count != y.final_count ||
        x.children != y.children)
      return false;
  }
  return true;
}

// The units whose graph alone (build_graph) or whose size counted on the
// prefix index (graph_sizes) differs from build_graphs': none.
std::vector<std::string> disagreeing(const Model& model) {
  const auto& graphs = model.graphs();
  std::vector<std::size_t> sizes = graph_sizes(model.prefix_index(), model.units().size());
  std::vector<std::string> out;
  for (UnitId u = 0; u < graphs.size(); ++u) {
    if (u >= sizes.size() || sizes[u] != graphs[u].nodes().size())
      out.push_back(model.unit(u).id + " (size)");
    if (!same_graph(build_graph(model.unit_log(), u), graphs[u]))
      out.push_back(model.unit(u).id + " (graph)");
  }
  if (sizes.size() != graphs.size()) out.push_back("(count)");
  return out;
}

// What the report and the web page read instead of every graph (issue 32)
// agrees with build_graphs on random logs (shared prefixes, repeats, long
// tails, identical demonstrations) and on every thesis scenario.
RC_GTEST_PROP(PreconditionGraph, OneGraphAndTheSizesAgreeWithBuildingThemAll, ()) {
  const std::string text = *test::random_demonstrations({5, 30, 12, 3});
  // Or every demonstration twice, so that the index has deep nodes.
  auto model = test::learn_text(text + (*rc::gen::arbitrary<bool>() ? text : ""));
  RC_ASSERT(disagreeing(*model).empty());
}

TEST(PreconditionGraph, OneGraphAndTheSizesAgreeOnEveryScenario) {
  for (const auto& id : test::example_ids())
    EXPECT_TRUE(disagreeing(*test::load_example(id)).empty()) << id;
  // A long shared prefix, then tails that repeat a unit.
  EXPECT_TRUE(
      disagreeing(*test::learn_text("a b c d e a b\na b c d e f a f\na b c d e\nf e a\n"))
          .empty());
}

TEST(PreconditionGraph, FigureThreeOneAfterTheFirstDemonstration) {
  // Only the first demonstration: "a b c d" (no other demonstration, so it is
  // also one generalized behavior; build the graphs from the raw units).
  Normalized n = normalize(parse_task_text("a b c d\nc a d b\nc d b a\n", "t.txt"));
  n.demonstrations.resize(1);
  auto graphs = build_graphs(n);
  std::map<std::string, std::vector<std::string>> got;
  for (const auto& g : graphs) {
    for (std::size_t i = 1; i < g.nodes().size(); ++i) {
      got[n.units[g.root()].id].push_back(g.label(g.nodes()[i], n.units));
    }
  }
  EXPECT_EQ(got["a"], (std::vector<std::string>{"NULL1_1"}));
  EXPECT_EQ(got["b"], (std::vector<std::string>{"a1_1"}));
  EXPECT_EQ(got["c"], (std::vector<std::string>{"a1", "b2_1"}));
  EXPECT_EQ(got["d"], (std::vector<std::string>{"a1", "b2", "c3_1"}));
}

TEST(PreconditionGraph, FigureThreeThreeAfterAllThree) {
  auto model = test::learn_text("a b c d\nc a d b\nc d b a\n");
  ASSERT_EQ(model->units().size(), 4u);
  // a: NULL (demo 1), c (demo 2), c d b (demo 3)
  EXPECT_EQ(labels(*model, 0),
            (std::vector<std::string>{"NULL1_1", "c1_1", "d2", "b3_1"}));
  // c: a b (demo 1), NULL twice (demos 2 and 3)
  EXPECT_EQ(labels(*model, 2), (std::vector<std::string>{"a1", "b2_1", "NULL1_2"}));
  auto branches = model->graphs()[2].branches();
  ASSERT_EQ(branches.size(), 2u);
  EXPECT_TRUE(branches[1].history.empty());
  EXPECT_EQ(branches[1].count, 2u);
}

TEST(PreconditionGraph, FigureThreeFourPointsBackToTheRoot) {
  // a b c f d e f g with every behavior its own unit, as drawn in Figure 3.4.
  PreconditionGraph f(3);  // units: a=0 b=1 c=2 f=3 d=4 e=5 g=6
  f.add_history({0, 1, 2});
  f.add_history({0, 1, 2, 3, 4, 5});
  std::vector<Unit> units{{"a", {"a"}, 1}, {"b", {"b"}, 1}, {"c", {"c"}, 1},
                          {"f", {"f"}, 1}, {"d", {"d"}, 1}, {"e", {"e"}, 1},
                          {"g", {"g"}, 1}};
  std::vector<std::string> got;
  std::size_t back_edges = 0;
  for (std::size_t i = 1; i < f.nodes().size(); ++i) {
    got.push_back(f.label(f.nodes()[i], units));
    if (f.points_to_root(f.nodes()[i])) {
      ++back_edges;
      EXPECT_EQ(f.nodes()[i].level, 4u);
    }
  }
  EXPECT_EQ(got, (std::vector<std::string>{"a1", "b2", "c3_1", "f4", "d5", "e6_1"}));
  EXPECT_EQ(back_edges, 1u);
}

TEST(PreconditionGraph, TheThesisRepeatedBehaviorExampleHasTheBackEdge) {
  auto model = test::load_example("ch3-repeated-behavior");
  auto f = model->unit_by_id("f");
  ASSERT_TRUE(f.has_value());
  const auto& graph = model->graphs()[*f];
  auto back = std::find_if(graph.nodes().begin(), graph.nodes().end(),
                           [&](const GraphNode& n) { return graph.points_to_root(n); });
  ASSERT_NE(back, graph.nodes().end());
  ASSERT_EQ(back->children.size(), 1u);
  EXPECT_EQ(model->unit(graph.nodes()[back->children[0]].unit).id, "d+e");
}

TEST(PreconditionGraph, MatchesOnlyCompleteBranches) {
  auto model = test::learn_text("a b c d\nc a d b\nc d b a\n");
  const auto& d = model->graphs()[3];
  EXPECT_EQ(d.matching_count({2}), 1u);        // c d b a
  EXPECT_EQ(d.matching_count({2, 0}), 1u);     // c a d b
  EXPECT_EQ(d.matching_count({0, 1, 2}), 1u);  // a b c d
  EXPECT_EQ(d.matching_count({0}), 0u);        // a node, but not a final state
  EXPECT_EQ(d.matching_count({0, 1}), 0u);
  EXPECT_EQ(d.matching_count({}), 0u);  // d never came first
}

}  // namespace
}  // namespace precon
