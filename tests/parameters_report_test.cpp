// The report and the precondition graphs of a task with parameters (issue
// 36, item 4): the page's steps and variants with their arguments, what was
// learned of the parameters as explain says it, and a graph's title naming
// a behavior with its parameters ("Clean(toy: toy that is blue or
// yellow)", "every toy" for a quantified one). A task without parameters
// gets the page and the graphs of before.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "formats/dot/dot.hpp"
#include "precon/exec/learned_task.hpp"
#include "precon/exec/run.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "precon/learn/parameters.hpp"
#include "present/graph_formats.hpp"
#include "present/report.hpp"
#include "tests/cli_support.hpp"
#include "tests/test_support.hpp"

namespace precon::parameters_report_test {
namespace {

std::shared_ptr<const Model> future_work(const std::string& name) {
  return std::make_shared<const Model>(
      Model::learn(load_task(test::source_dir() + "/examples/future-work/" + name)));
}

// The page without Graphviz: each drawing an empty picture.
std::string page(const std::shared_ptr<const Model>& model) {
  ReportOptions options;
  options.render_svg = [](std::string_view) { return std::string("<svg></svg>"); };
  return report_html(model, options);
}

std::string section(const std::string& html, const std::string& id) {
  std::size_t start = html.find("<section id=\"" + id + "\">");
  if (start == std::string::npos) return {};
  return html.substr(start, html.find("</section>", start) - start);
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos;
       at = text.find(what, at + what.size()))
    ++n;
  return n;
}

TEST(ParametersReport, StepsAndVariantsHaveTheirArguments) {
  const std::string html = page(future_work("blue-or-yellow-toy.yaml"));
  const std::string demonstrations = section(html, "demonstrations");
  EXPECT_NE(demonstrations.find(">Clean(1, toy=blue_toy)<"), std::string::npos)
      << demonstrations;
  EXPECT_NE(demonstrations.find(">Find(1, toy=yellow_toy)<"), std::string::npos);
  // Demonstrations 1 and 3 are alike, arguments and all; 2 cleans another toy.
  EXPECT_EQ(count(demonstrations, "<tr class=\"demonstration\">"), 2U) << demonstrations;
  EXPECT_NE(demonstrations.find("title=\"demonstrations 1, 3\""), std::string::npos)
      << demonstrations;
}

TEST(ParametersReport, WhatWasLearnedOfParametersIsInItsWords) {
  const auto model = future_work("toys-box-shelf.yaml");
  const std::string html = page(model);
  const std::string learned = section(html, "learned");
  EXPECT_NE(learned.find("Parameters, the world and \"all of them\""),
            std::string::npos)
      << learned;
  for (const std::string& line :
       describe_parameters(learn_parameters(model->build_task()), model->header()))
    EXPECT_NE(learned.find("<li class=\"parameter\">" + html_escape(line) + "</li>"),
              std::string::npos)
        << line << "\n"
        << learned;
  // explain's text on the page has its parameters section too.
  EXPECT_NE(section(html, "requires").find("parameters, the world and"), std::string::npos);
}

TEST(ParametersReport, AGraphsCaptionNamesItsBehaviorsWithTheirParameters) {
  const std::string html = page(future_work("blue-or-yellow-toy.yaml"));
  EXPECT_NE(section(html, "graphs").find("Clean(toy: toy that is blue or yellow)"),
            std::string::npos)
      << section(html, "graphs");
}

// The execution's timelines show their steps as `run` does, arguments and
// all: in the task's objects, every toy put once, a yellow one in the box and
// the others on the shelf (the thesis's sentence); a helper's step with the
// arguments it said.
TEST(ParametersReport, TheExecutionsTimelinesHaveTheirArguments) {
  const auto model = future_work("toys-box-shelf.yaml");
  ReportOptions options;
  options.render_svg = [](std::string_view) { return std::string("<svg></svg>"); };
  options.helpers = {parse_helper_event("1: Put(1, toy=frog, place=shelf)")};
  const std::string html = report_html(model, options);
  const std::string alone = section(html, "execution").substr(
      0, section(html, "execution").find("id=\"run-helper\""));
  for (const auto& [toy, place] :
       std::vector<std::pair<std::string, std::string>>{{"duck", "box"},
                                                        {"banana", "box"},
                                                        {"star", "box"},
                                                        {"car", "shelf"},
                                                        {"frog", "shelf"},
                                                        {"ball", "shelf"}})
    EXPECT_EQ(count(alone, ">Put(1, toy=" + toy + ", place=" + place + ")<"), 1U)
        << toy << "\n"
        << alone;
  EXPECT_EQ(count(alone, ">Put(1, toy="), 6U) << alone;
  EXPECT_NE(alone.find(">Open(1)<"), std::string::npos) << alone;
  const std::string helped = section(html, "execution").substr(alone.size());
  EXPECT_EQ(count(helped, ">Put(1, toy=frog, place=shelf)<"), 1U) << helped;
  EXPECT_EQ(count(helped, ">Put(1, toy="), 6U) << helped;
}

TEST(ParametersReport, APageWithoutParametersIsThePageOfBefore) {
  for (const std::string& id : test::example_ids()) {
    const std::string html = page(test::load_example(id));
    EXPECT_EQ(html.find("Parameters, the world"), std::string::npos) << id;
    EXPECT_EQ(html.find("class=\"parameter\""), std::string::npos) << id;
  }
}

// ---- the DOT graphs ------------------------------------------------------------

std::string graphs(const std::shared_ptr<const Model>& model) {
  LearnedTask task(model);
  GraphRequest request;
  request.legend = false;
  return graph_output(task, GraphFormat::dot, request);
}

TEST(ParametersGraphs, ABehaviorIsLabelledWithItsParameters) {
  const std::string dot = graphs(future_work("blue-or-yellow-toy.yaml"));
  EXPECT_NE(dot.find("\\nFind(toy: toy that is blue or yellow)\\nClean(toy: toy that is "
                     "blue or yellow)\\n"),
            std::string::npos)
      << dot;
}

TEST(ParametersGraphs, AQuantifiedOneSaysEvery) {
  const auto model = future_work("toys-box-shelf.yaml");
  const std::string dot = graphs(model);
  EXPECT_NE(dot.find("Put(toy: every "), std::string::npos) << dot;
  const ParameterModel parameters = learn_parameters(model->build_task());
  EXPECT_EQ(behavior_with_parameters(*model, parameters, "Open"), "");
}

TEST(ParametersGraphs, ThePrecedenceGraphNamesThemToo) {
  const auto model = future_work("toys-box-shelf.yaml");
  LearnedTask task(model);
  GraphRequest request;
  request.precedence = true;
  const std::string dot = graph_output(task, GraphFormat::dot, request);
  EXPECT_NE(dot.find("[label=\"Open+Put+Close (always 1st)\\nPut(toy: every toy, place: "
                     "box or shelf)\"]"),
            std::string::npos)
      << dot;
  // The report draws the same graph.
  std::string drawn;
  ReportOptions options;
  options.render_svg = [&drawn](std::string_view d) {
    drawn += std::string(d);
    return std::string("<svg></svg>");
  };
  (void)report_html(model, options);
  EXPECT_NE(drawn.find("\\nPut(toy: every toy"), std::string::npos) << drawn;
}

TEST(ParametersGraphs, ANumberIsItsTargetAndRange) {
  const auto model = future_work("push-chair.yaml");
  const ParameterModel parameters = learn_parameters(model->build_task());
  const std::string label = behavior_with_parameters(*model, parameters, "Push");
  EXPECT_NE(label.find(" cm"), std::string::npos) << label;
  EXPECT_EQ(label.rfind("Push(", 0), 0U) << label;
}

TEST(ParametersGraphs, AGraphWithoutParametersIsTheGraphOfBefore) {
  for (const std::string& id : test::example_ids()) {
    const auto model = test::load_example(id);
    // Even with something learned of parameters: only a catalogue's
    // parameters label a behavior.
    ParameterModel parameters;
    parameters.quantifiers.push_back(Quantifier{model->catalogue().behaviors()[0].id,
                                                "x", Category{}, 1, {1}});
    DotOptions with;
    with.parameters = &parameters;
    EXPECT_EQ(graphs_dot(*model, with), graphs_dot(*model)) << id;
  }
}

}  // namespace
}  // namespace precon::parameters_report_test
