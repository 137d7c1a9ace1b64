// The HTML report: its structure as written (report_browser_test.cpp: as
// headless Chromium renders it).
#include "present/report.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include "learn/normalize.hpp"
#include "learn/precondition_graph.hpp"
#include "learn/unit_log.hpp"
#include "precon/exec/policy_factory.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "tests/cli_support.hpp"
#include "tests/report_support.hpp"
#include "tests/test_support.hpp"
#include "tests/visual_support.hpp"
#include "tools/generate.hpp"
#include "tools/thesis.hpp"
#include "util/files.hpp"

namespace precon {
namespace {

namespace fs = std::filesystem;
using test::drawn_nodes;
using test::ReportDir;
using test::section;
using test::thesis_report;
using test::variant_firsts;

TEST(Report, HasEverySectionAndGraph) {
  auto model = test::load_example("sim-5a");
  std::string html = thesis_report("sim-5a");
  for (const char* id :
       {"catalogue", "demonstrations", "learned", "requires", "graphs", "execution"}) {
    EXPECT_NE(html.find("<section id=\"" + std::string(id) + "\">"), std::string::npos)
        << id;
  }
  std::string graphs = section(html, "graphs");
  EXPECT_EQ(test::count(graphs, "<figure class=\"graph\""), model->units().size());
  EXPECT_EQ(test::count(graphs, "<svg"), model->units().size());
  EXPECT_EQ(test::count(html, "<tr class=\"demonstration\">"),
            variant_firsts(*model).size());
  // What explain finds, and the precedence graph drawn.
  std::string requires_part = section(html, "requires");
  EXPECT_NE(requires_part.find("<pre class=\"explain\">class "), std::string::npos);
  EXPECT_EQ(test::count(requires_part, "<svg"), 1u);
  EXPECT_EQ(test::count(html, "<tr class=\"behavior\""),
            model->catalogue().behaviors().size());
  // sim-5a removes N (in one demonstration of three): struck through where it was done.
  ASSERT_EQ(model->normalized().removed.size(), 1u);
  EXPECT_NE(
      html.find("<li class=\"removed-behavior\"><del class=\"removed\"><code>N</code>"),
      std::string::npos);
  std::size_t n_steps = 0;
  for (std::size_t d : variant_firsts(*model)) {
    for (const auto& s : model->build_task().demonstrations[d].steps)
      n_steps += s.behavior == "N" ? 1 : 0;
  }
  const Removal& r = model->normalized().removed.front();
  EXPECT_EQ(test::count(html, "removed: in " + std::to_string(r.demonstrations) + " of " +
                                  std::to_string(r.of) + " demonstrations\">"),
            n_steps);
}

TEST(Report, IsSelfContainedWithoutScripts) {
  std::string html = thesis_report("sim-4");
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find(" src="), std::string::npos);
  EXPECT_EQ(html.find("<?xml"), std::string::npos);
  // The only URLs are the SVG namespaces, which are names, not downloads.
  std::regex url("https?://[^\"' )]*");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), url);
       it != std::sregex_iterator(); ++it) {
    std::string u = it->str();
    EXPECT_TRUE(u == "http://www.w3.org/2000/svg" || u == "http://www.w3.org/1999/xlink")
        << u;
  }
  EXPECT_NE(html.find("@media print"), std::string::npos);
}

TEST(Report, BoxesGeneralizedBehaviorsAndGroupsRepeats) {
  auto model = test::load_example("sim-7a");
  std::string html = thesis_report("sim-7a");
  std::size_t repeats = model->normalized().repeats.size();
  ASSERT_GT(repeats, 0u);
  std::size_t shown = 0;
  for (std::size_t d : variant_firsts(*model)) {
    for (const auto& r : model->normalized().repeats)
      shown += r.demonstration == d ? 1 : 0;
  }
  EXPECT_EQ(test::count(html, "<span class=\"repeat\" title="), shown);
  EXPECT_EQ(test::count(html, "<li class=\"repeated-behavior\">"), repeats);

  auto gen = test::load_example("sim-4");
  std::string gen_html = thesis_report("sim-4");
  std::size_t boxes = 0;
  std::size_t generalized = 0;
  for (const auto& u : gen->units()) generalized += u.members.size() > 1 ? 1 : 0;
  for (const auto& d : gen->normalized().demonstrations) {
    for (const auto& s : d) boxes += gen->unit(s.unit).members.size() > 1 ? 1 : 0;
  }
  ASSERT_GT(generalized, 0u);
  EXPECT_EQ(test::count(gen_html, "\" title=\"generalized behavior "), boxes);
  EXPECT_EQ(test::count(gen_html, "<li class=\"generalized-behavior\">"), generalized);
}

TEST(Report, TimelinesMarkRobotAndHelperSteps) {
  auto model = test::load_example("sim-1");
  ReportOptions options;
  options.helpers.push_back(parse_helper_event("7: E(1)"));
  std::string html = report_html(model, options);
  auto policy = std::shared_ptr<const Policy>(make_policy("imitate", model));
  auto alone = execute(model, policy, 0);
  auto helped = execute(model, policy, 0, options.helpers);
  std::size_t helper_steps = 0;
  for (const auto& s : helped.steps) helper_steps += s.actor == Actor::helper ? 1 : 0;
  ASSERT_EQ(helper_steps, 1u);
  EXPECT_EQ(test::count(html, "<li class=\"robot\""),
            alone.steps.size() + helped.steps.size() - helper_steps);
  EXPECT_EQ(test::count(html, "<li class=\"helper\""), helper_steps);
  EXPECT_NE(html.find("With the helper: <code>7: E(1)</code>"), std::string::npos);

  std::string none = report_html(model, {});
  EXPECT_EQ(test::count(none, "<li class=\"helper\""), 0u);
  EXPECT_NE(none.find("No helper events were given"), std::string::npos);
}

TEST(Report, EscapesAllUserText) {
  auto model = std::make_shared<const Model>(Model::learn(parse_task_yaml(
      "name: '<script>alert(1)</script> & \"x\"'\n"
      "behaviors:\n  a: {name: '<img src=x onerror=y>', amounts: [1], unit: '<u>'}\n"
      "  b: {amounts: [1]}\n"
      "demonstrations: [a b, b a]\n",
      "escape.yaml")));
  ReportOptions options;
  options.source = "dir/<evil>.yaml";
  std::string html = report_html(model, options);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<img"), std::string::npos);
  EXPECT_EQ(html.find("<u>"), std::string::npos);
  EXPECT_NE(
      html.find("<h1>&lt;script&gt;alert(1)&lt;/script&gt; &amp; &quot;x&quot;</h1>"),
      std::string::npos);
  EXPECT_NE(html.find("dir/&lt;evil&gt;.yaml"), std::string::npos);
  EXPECT_EQ(html_escape("<a href='x'>&</a>"),
            "&lt;a href=&#39;x&#39;&gt;&amp;&lt;/a&gt;");
}

TEST(Report, UsesTheGivenRenderer) {
  auto model = test::learn_text("a b\nb a");
  ReportOptions options;
  std::size_t calls = 0;
  options.render_svg = [&](std::string_view dot) {
    ++calls;
    EXPECT_NE(dot.find("digraph"), std::string_view::npos);
    return std::string("<svg class=\"fake\"></svg>");
  };
  std::string html = report_html(model, options);
  EXPECT_EQ(calls, 3u);  // the two units' graphs and the precedence graph
  EXPECT_EQ(test::count(html, "<svg class=\"fake\"></svg>"), 3u);
}

// A log of many runs is its variants, each once with how many did it; past
// the caps, the page says how many more there are instead of listing them.
TEST(Report, ALargeLogIsItsVariantsWithCounts) {
  std::string log;
  for (int i = 0; i < 50; ++i) log += "a b c\n";
  for (int i = 0; i < 30; ++i) log += "b a c\n";
  log += "a c b\n";
  auto model = test::learn_text(log);
  ReportOptions options;
  options.render_svg = [](std::string_view) { return std::string("<svg></svg>"); };
  std::string html = report_html(model, options);
  EXPECT_EQ(test::count(html, "<tr class=\"demonstration\">"), 3u);
  EXPECT_NE(html.find("1 <span class=\"count\">×50</span>"), std::string::npos);
  EXPECT_NE(html.find("51 <span class=\"count\">×30</span>"), std::string::npos);
  EXPECT_NE(html.find("<th>81</th>"), std::string::npos);  // done once: no count
  EXPECT_NE(html.find("81 demonstrations in 3 variants"), std::string::npos);

  std::string many;
  for (int i = 0; i < 250; ++i) many += "x(1) y(" + std::to_string(i + 1) + ")\n";
  auto wide = test::learn_text(many);
  std::string page = report_html(wide, options);
  EXPECT_EQ(test::count(page, "<tr class=\"demonstration\">"), 200u);
  EXPECT_NE(page.find("and 50 more variants (50 demonstrations)"), std::string::npos);
}

// Issue 32: the page of a large log is bounded in size (the first variants,
// repeats and graphs, with counts of the rest), whatever the number of
// demonstrations, and its counts add up to the log.
TEST(Report, ThePageOfALargeLogIsBoundedAndCountsTheRest) {
  GenerateOptions generate;
  generate.behaviors = 20;
  generate.demonstrations = 10'000;
  auto model = std::make_shared<const Model>(
      Model::learn(parse_logged_text(generated_text(TaskGenerator(generate)), "g.txt")));
  ReportOptions options;
  options.source = "g.txt";
  options.render_svg = [](std::string_view) { return std::string("<svg></svg>"); };
  const std::string html = report_html(model, options);
  EXPECT_LE(html.size(), 2'000'000u);
  // 200 rows, each a variant's first demonstration with its count; the
  // rest counted in one line. Together they are every demonstration.
  EXPECT_EQ(test::count(html, "<tr class=\"demonstration\">"), 200u);
  std::size_t shown = 0;
  std::regex row("<tr class=\"demonstration\"><th>(?:<span title=\"[^\"]*\">\\d+ "
                 "<span class=\"count\">×(\\d+)</span></span>|\\d+)</th>");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), row);
       it != std::sregex_iterator(); ++it)
    shown += (*it)[1].matched ? std::stoul((*it)[1].str()) : 1;
  std::smatch rest;
  ASSERT_TRUE(std::regex_search(html, rest,
                                std::regex("and ([0-9]+) more variants \\(([0-9]+) "
                                           "demonstrations\\)")));
  EXPECT_EQ(shown + std::stoul(rest[2].str()), 10'000u);
  // A graph not drawn says how many states it has: what build_graphs gives.
  std::smatch states;
  std::string::const_iterator from = html.begin();
  std::size_t named = 0;
  const std::regex too_many("([0-9]+) states: too many to draw on this page\\. "
                            "<code>precon graph g\\.txt --behavior ([^ ]+) ");
  while (std::regex_search(from, html.end(), states, too_many)) {
    auto unit = model->unit_by_id(states[2].str());
    ASSERT_TRUE(unit.has_value()) << states[2].str();
    EXPECT_EQ(std::stoul(states[1].str()), model->graphs().at(*unit).nodes().size());
    ++named;
    from = states.suffix().first;
  }
  EXPECT_GT(named, 0u);
}

// A graph of thousands of states is not handed to Graphviz (minutes); the
// page names the command that draws it alone.
TEST(Report, DoesNotDrawAGraphTooLargeForThePage) {
  // 400 orders of eight behaviors: graphs of hundreds of histories.
  std::vector<std::string> order = {"a", "b", "c", "d", "e", "f", "g", "h"};
  std::string log;
  for (int i = 0; i < 400; ++i) {
    for (int k = 0; k < 97; ++k) std::next_permutation(order.begin(), order.end());
    for (const auto& b : order) log += b + " ";
    log += "\n";
  }
  auto model = test::learn_text(log);
  std::vector<std::string> large;
  for (UnitId u = 0; u < model->units().size(); ++u) {
    if (model->graphs().at(u).nodes().size() > 300) large.push_back(model->unit(u).id);
  }
  ASSERT_FALSE(large.empty());
  ReportOptions options;
  options.source = "runs.txt";
  std::size_t drawn = 0;
  options.render_svg = [&](std::string_view) {
    ++drawn;
    return std::string("<svg></svg>");
  };
  std::string html = report_html(model, options);
  for (const auto& id : large) {
    EXPECT_NE(html.find("too many to draw on this page. <code>precon graph runs.txt "
                        "--behavior " +
                        id + " --format svg -o " + id + ".svg</code>"),
              std::string::npos)
        << id;
  }
  // Every other graph, and the precedence graph, is drawn.
  EXPECT_EQ(drawn, model->units().size() - large.size() + 1);
}

// Every scenario's report has every graph, with its nodes, the
// demonstrations, and both timelines, as written; report_browser_test.cpp
// checks in headless Chromium that a browser builds the same structure.
class ReportOfEveryScenario : public ::testing::TestWithParam<std::string> {};

TEST_P(ReportOfEveryScenario, HasEveryGraphAndTimeline) {
  const std::string id = GetParam();
  auto model = test::load_example(id);
  test::expect_report_structure(thesis_report(id), *model);
}

INSTANTIATE_TEST_SUITE_P(Scenarios, ReportOfEveryScenario,
                         ::testing::ValuesIn(test::example_ids()), [](const auto& info) {
                           std::string name = info.param;
                           for (char& c : name)
                             c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           return name;
                         });

}  // namespace
}  // namespace precon
