// The DOT precon writes, read back by Graphviz itself (dot -Tjson) and
// compared with what the thesis's figures show.
#include "formats/dot/dot.hpp"

#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "learn/precondition_graph.hpp"
#include "learn/unit_log.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"
#include "tests/test_support.hpp"
#include "tests/visual_support.hpp"
#include "util/process.hpp"

namespace precon {
namespace {

using Edges = std::multiset<std::pair<std::string, std::string>>;

std::vector<std::vector<std::string>> words(const std::string& text) {
  std::vector<std::vector<std::string>> demos;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream in(line);
    demos.emplace_back();
    for (std::string w; in >> w;) demos.back().push_back(w);
  }
  return demos;
}

// Figure 3.3 worked out from the demonstrations by hand's rule, without
// PreconditionGraph: every prefix before an occurrence of x is a branch of
// x's graph; a node is "<behavior><level>" plus "_<count>" where a branch ends.
struct Expected {
  std::map<std::string, std::size_t> ends;  // prefix path -> times it ended a history
  std::set<std::string> paths;              // every prefix path, "" is the root
};

std::map<std::string, Expected> expected_graphs(const std::string& text) {
  std::map<std::string, Expected> graphs;
  for (const auto& demo : words(text)) {
    for (std::size_t i = 0; i < demo.size(); ++i) {
      Expected& g = graphs[demo[i]];
      std::string path = i == 0 ? " NULL" : "";
      for (std::size_t k = 0; k < i; ++k) {
        path += " " + demo[k];
        g.paths.insert(path);
      }
      if (i == 0) g.paths.insert(path);
      ++g.ends[path];
    }
  }
  return graphs;
}

std::string expected_label(const Expected& g, const std::string& path) {
  std::istringstream in(path);
  std::vector<std::string> parts;
  for (std::string w; in >> w;) parts.push_back(w);
  std::string label = parts.back() + std::to_string(parts.size());
  auto end = g.ends.find(path);
  if (end != g.ends.end()) label += "_" + std::to_string(end->second);
  return label;
}

Edges drawn_edges(const test::DrawnGraph& g) {
  Edges edges;
  for (const auto& e : g.edges) {
    edges.insert({g.node(e.tail).label, g.node(e.head).label});
  }
  return edges;
}

TEST(Dot, Chapter3HasExactlyTheNodesAndEdgesOfFigure3_3) {
  const std::string demos =
      test::read_text(test::source_dir() + "/examples/chapter3.txt");
  auto model =
      std::make_shared<const Model>(Model::learn(parse_task_text(demos, "chapter3.txt")));
  std::string plain;  // the file without its comments
  for (const auto& d : words(demos)) {
    if (!d.empty() && d[0] != "#") {
      for (const auto& w : d) plain += w + " ";
      plain += "\n";
    }
  }
  auto expected = expected_graphs(plain);
  ASSERT_EQ(model->units().size(), expected.size());
  for (const auto& [root, want] : expected) {
    SCOPED_TRACE("graph of " + root);
    UnitId unit = *model->unit_by_id(root);
    test::DrawnGraph g = test::read_dot(graph_dot(*model, unit));

    std::map<std::string, bool> want_nodes{{root, false}};
    Edges want_edges;
    for (const auto& path : want.paths) {
      std::string label = expected_label(want, path);
      want_nodes[label] = want.ends.count(path) != 0;
      std::string parent = path.substr(0, path.rfind(' '));
      want_edges.insert({parent.empty() ? root : expected_label(want, parent), label});
    }
    std::map<std::string, bool> got_nodes;
    for (const auto& [name, n] : g.nodes) got_nodes[n.label] = n.final;
    EXPECT_EQ(got_nodes, want_nodes);
    EXPECT_EQ(drawn_edges(g), want_edges);
    // Root on top, one rank per level: a parent is always drawn above its child
    // and every node of a level on the same row.
    std::map<char, std::set<double>> rows;
    for (const auto& [name, n] : g.nodes) {
      if (n.label != root) rows[n.label[n.label.find_first_of("0123456789")]].insert(n.y);
    }
    for (const auto& [level, ys] : rows) EXPECT_EQ(ys.size(), 1u) << "level " << level;
    for (const auto& e : g.edges) EXPECT_GT(g.node(e.tail).y, g.node(e.head).y);
  }
  // The labels the thesis's text names.
  auto d = test::read_dot(graph_dot(*model, *model->unit_by_id("d")));
  EXPECT_TRUE(d.labelled("c3_1").final);
  auto c = test::read_dot(graph_dot(*model, *model->unit_by_id("c")));
  EXPECT_TRUE(c.labelled("NULL1_2").final);
  EXPECT_EQ(c.labelled("NULL1_2").cls, "null final");
}

TEST(Dot, AllGraphsSideBySideInCatalogueOrder) {
  auto model = test::learn_text("a b c d\nc a d b\nc d b a");
  test::DrawnGraph g = test::read_dot(graphs_dot(*model));
  ASSERT_EQ(g.cluster_labels.size(), 4u);
  double previous = -1;
  for (UnitId u = 0; u < model->units().size(); ++u) {
    const auto& root = g.node("u" + std::to_string(u) + "n0");
    EXPECT_EQ(root.label, model->unit(u).id);
    EXPECT_EQ(root.cls, "root");
    EXPECT_GT(root.x, previous) << "cluster " << u << " is out of order";
    previous = root.x;
  }
  std::size_t nodes = 0;
  for (const auto& graph : model->graphs()) nodes += graph.nodes().size();
  EXPECT_EQ(g.nodes.size(), nodes);
}

TEST(Dot, Figure3_4BackEdgeToTheRoot) {
  // a b c f d e f g: f's graph holds a-b-c (merged into a+b+c here: they are
  // always consecutive), f again, then d-e.
  auto model = test::load_example("ch3-repeated-behavior");
  UnitId f = *model->unit_by_id("f");
  test::DrawnGraph g = test::read_dot(graph_dot(*model, f));
  const std::string root = "u" + std::to_string(f) + "n0";
  ASSERT_EQ(g.node(root).label, "f");
  const auto& abc = g.labelled("a+b+c1_1");
  const auto& de = g.labelled("d+e3_1");
  EXPECT_TRUE(abc.final);
  EXPECT_TRUE(de.final);
  std::size_t back = 0;
  std::size_t continued = 0;
  for (const auto& e : g.edges) {
    if (e.cls == "back") {
      ++back;
      EXPECT_EQ(e.tail, abc.name);
      EXPECT_EQ(e.head, root);
      EXPECT_EQ(e.label, "f2");
      EXPECT_EQ(e.style, "dashed");
    }
    if (e.cls == "continued") {
      ++continued;
      EXPECT_EQ(e.tail, root);
      EXPECT_EQ(e.head, de.name);
      EXPECT_EQ(e.label, "after f2");
    }
  }
  EXPECT_EQ(back, 1u);
  EXPECT_EQ(continued, 1u);
  // d+e keeps the rank of level 3: below level 1, not beside it.
  EXPECT_LT(de.y, abc.y - 1);
  // No node is drawn for the root's second occurrence.
  for (const auto& [name, n] : g.nodes) EXPECT_NE(n.label, "f2");
}

TEST(Dot, ABehaviorRightAfterItselfLoopsOnTheRoot) {
  // x x: two separate demonstrations keep x and x apart from merging; the
  // second x's history is [x], a node that is the root again.
  auto model = test::learn_text("x y x\ny x");
  UnitId x = *model->unit_by_id("x");
  test::DrawnGraph g = test::read_dot(graph_dot(*model, x));
  std::size_t back = 0;
  for (const auto& e : g.edges) back += e.cls == "back" ? 1 : 0;
  std::size_t back_nodes = 0;
  for (const auto& n : model->graphs()[x].nodes()) {
    back_nodes += model->graphs()[x].points_to_root(n) ? 1 : 0;
  }
  EXPECT_EQ(back, back_nodes);
  EXPECT_GE(back, 1u);
}

TEST(Dot, Figure3_5GeneralizedBehaviorIsOneGraphLabelledWithItsMembers) {
  auto model = test::load_example("ch3-generalized-behavior");
  auto ab = model->unit_by_id("a+b");
  ASSERT_TRUE(ab.has_value());
  test::DrawnGraph all = test::read_dot(graphs_dot(*model));
  bool titled = false;
  for (const auto& label : all.cluster_labels) {
    titled = titled || label.rfind("a+b  (generalized behavior)", 0) == 0;
  }
  EXPECT_TRUE(titled);
  EXPECT_EQ(all.node("u" + std::to_string(*ab) + "n0").label, "a+b");
  // Figure 3.5 (right): NULL, c, and e-c-d under a+b.
  test::DrawnGraph g = test::read_dot(graph_dot(*model, *ab));
  std::set<std::string> labels;
  for (const auto& [name, n] : g.nodes) labels.insert(n.label);
  EXPECT_EQ(labels,
            (std::set<std::string>{"a+b", "NULL1_1", "c1_1", "e1", "c2", "d3_1"}));
  // Neither a nor b has a graph of its own.
  EXPECT_FALSE(model->unit_by_id("a").has_value());
  // In the others' graphs the generalized behavior appears under its name.
  test::DrawnGraph c = test::read_dot(graph_dot(*model, *model->unit_by_id("c")));
  EXPECT_TRUE(c.labelled("a+b1_1").final);
}

TEST(Dot, GraphvizAcceptsEveryGraphOfEveryScenario) {
  for (const auto& id : test::example_ids()) {
    SCOPED_TRACE(id);
    auto model = test::load_example(id);
    test::DrawnGraph all = test::read_dot(graphs_dot(*model));
    EXPECT_EQ(all.cluster_labels.size(), model->units().size());
    for (UnitId u = 0; u < model->units().size(); ++u) {
      DotOptions options;
      options.id_prefix = "g" + std::to_string(u);
      test::DrawnGraph one = test::read_dot(graph_dot(*model, u, options));
      std::size_t back = 0;
      for (const auto& n : model->graphs()[u].nodes()) {
        back += model->graphs()[u].points_to_root(n) ? 1 : 0;
      }
      EXPECT_EQ(one.nodes.size(), model->graphs()[u].nodes().size() - back);
    }
  }
}

// Every node, final mark and back edge of any graph survives the trip
// through Graphviz.
RC_GTEST_PROP(DotProperty, DrawsEveryNodeWithItsLabelAndFinalMark, ()) {
  auto demos = *rc::gen::container<std::vector<std::string>>(
      *rc::gen::inRange<std::size_t>(1, 4),
      rc::gen::map(
          rc::gen::container<std::vector<char>>(*rc::gen::inRange<std::size_t>(1, 7),
                                                rc::gen::elementOf(std::string("abcd"))),
          [](const std::vector<char>& letters) {
            std::string line;
            for (char l : letters) line += std::string(1, l) + " ";
            return line;
          }));
  std::string text;
  for (const auto& d : demos) text += d + "\n";
  auto model = test::learn_text(text);
  test::DrawnGraph g = test::read_dot(graphs_dot(*model));
  std::size_t drawn = 0;
  std::size_t back_edges = 0;
  for (const auto& e : g.edges) back_edges += e.cls == "back" ? 1 : 0;
  std::size_t back_nodes = 0;
  for (UnitId u = 0; u < model->units().size(); ++u) {
    const auto& graph = model->graphs()[u];
    for (std::size_t i = 0; i < graph.nodes().size(); ++i) {
      const GraphNode& n = graph.nodes()[i];
      if (graph.points_to_root(n)) {
        ++back_nodes;
        continue;
      }
      ++drawn;
      const auto& d = g.node("u" + std::to_string(u) + "n" + std::to_string(i));
      RC_ASSERT(d.label == graph.label(n, model->units()));
      RC_ASSERT(d.final == (n.final_count > 0));
    }
  }
  RC_ASSERT(g.nodes.size() == drawn);
  RC_ASSERT(back_edges == back_nodes);
}

TEST(Dot, QuotesAnyTextSafely) {
  EXPECT_EQ(dot_quote("a \"b\" \\ c\nd"), "\"a \\\"b\\\" \\\\ c\\nd\"");
  EXPECT_EQ(dot_quote(std::string("x\x01y\tz", 5)), "\"xy z\"");
  // A catalogue name with every character that matters to DOT, XML and HTML.
  auto model = std::make_shared<const Model>(Model::learn(parse_task_yaml(
      "name: 'quote \" back \\ amp & lt < gt > brace }'\n"
      "behaviors:\n  a: {name: 'Say \"hi\" & <b>go</b> \\ }', amounts: [1]}\n"
      "  b: {amounts: [1]}\n"
      "demonstrations: [a b, b a]\n",
      "escape.yaml")));
  std::string dot = graphs_dot(*model);
  test::DrawnGraph g = test::read_dot(dot);
  ASSERT_EQ(g.cluster_labels.size(), 2u);
  EXPECT_NE(g.cluster_labels[0].find("Say \"hi\" &amp; <b>go</b> \\\\ }"),
            std::string::npos)
      << g.cluster_labels[0];
  std::string svg = render_dot(dot, "svg");
  EXPECT_NE(svg.find("Say &quot;hi&quot; &amp; &lt;b&gt;go&lt;/b&gt; \\ }"),
            std::string::npos);
}

// The caller decides how long Graphviz may take and how its user waits
// longer (the program: PRECON_DOT_TIMEOUT); a library caller that says
// nothing gets no hint at an environment variable.
TEST(Dot, RenderStopsAHungProgramAfterTheCallersTimeout) {
  std::filesystem::path dir = std::filesystem::temp_directory_path() /
                              ("precon-dot-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::filesystem::path hung = dir / "dot";
  std::ofstream(hung) << "#!/bin/sh\nexec sleep 600\n";
  std::filesystem::permissions(hung, std::filesystem::perms::owner_all);
  DotRendering rendering;
  rendering.program = hung.string();
  rendering.timeout = std::chrono::milliseconds(200);
  for (std::string hint : {"", "WAIT=LONGER works"}) {
    rendering.wait_longer = hint;
    try {
      (void)render_dot("digraph { a }", "svg", rendering);
      ADD_FAILURE() << "a hung program was not stopped";
    } catch (const SystemError& e) {
      EXPECT_EQ(e.code().value(), ETIMEDOUT);
      EXPECT_EQ(e.message(),
                "did not finish drawing the graphs in 0.2 s and was stopped" +
                    (hint.empty() ? "" : " (" + hint + ")"));
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(Dot, RenderReportsAMissingProgramAndBadInputAsErrors) {
  try {
    (void)render_dot("digraph { a }", "svg", "precon-no-such-dot-program");
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(e.message().find("graphviz"), std::string::npos) << e.message();
  }
  try {
    (void)render_dot("digraph { a -> }", "svg");
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(e.message().find("syntax error"), std::string::npos) << e.message();
  }
  EXPECT_THROW((void)render_dot("digraph { a }", "pdf"), Error);
  auto png = test::png_size(render_dot("digraph { a -> b }", "png"));
  ASSERT_TRUE(png.has_value());
  EXPECT_GT(png->width, 10u);
  EXPECT_GT(png->height, png->width);  // two nodes, one above the other
}

TEST(Process, PassesLargeInputAndOutputWithoutDeadlock) {
  std::string big(3 << 20, 'x');
  for (std::size_t i = 0; i < big.size(); i += 97) big[i] = '\n';
  ProcessResult r = run_process({"cat"}, big);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, big);
}

TEST(Process, AProgramThatIgnoresItsInputDoesNotKillUs) {
  ProcessResult r = run_process({"true"}, std::string(1 << 20, 'x'));
  EXPECT_EQ(r.exit_code, 0);
  ProcessResult f = run_process({"false"}, "");
  EXPECT_EQ(f.exit_code, 1);
  // Arguments reach the program as they are: no shell in between.
  ProcessResult echo = run_process({"echo", "$HOME; rm -rf /tmp/nothing"}, "");
  EXPECT_EQ(echo.out, "$HOME; rm -rf /tmp/nothing\n");
  EXPECT_THROW((void)run_process({"/nonexistent/program"}, ""), Error);
  EXPECT_THROW((void)run_process({}, ""), Error);
}

}  // namespace
}  // namespace precon
