// What the outputs say, read by a new user (issue 34, "Confusing"): counts
// and amounts in words, the report's catalogue, task graph and --mode, a
// model with no behavior left, and the task graph's font.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "formats/dot/dot.hpp"
#include "formats/task_graph/task_graph.hpp"
#include "precon/exec/learned_task.hpp"
#include "precon/exec/run.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/catalogue.hpp"
#include "present/describe.hpp"
#include "present/report.hpp"
#include "tests/child_process.hpp"
#include "tests/cli_support.hpp"
#include "tests/report_support.hpp"
#include "tests/test_support.hpp"
#include "util/strings.hpp"

namespace precon::wording_test {
namespace {

using test::CliResult;

std::string data_path(const std::string& name) {
  return test::source_dir() + "/tests/data/" + name;
}

std::shared_ptr<const Model> learned(const std::string& name) {
  return std::make_shared<const Model>(Model::learn(load_task(data_path(name))));
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Every match of `pattern`'s first group in `text`, in order.
std::vector<std::string> matches(const std::string& text, const std::string& pattern) {
  std::vector<std::string> out;
  std::regex re(pattern);
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re);
       it != std::sregex_iterator(); ++it)
    out.push_back((*it)[1].str());
  return out;
}

// The part of the page from `start` to the next `end`.
std::string between(const std::string& text, const std::string& start,
                    const std::string& end) {
  std::size_t from = text.find(start);
  if (from == std::string::npos) return {};
  return text.substr(from, text.find(end, from) - from);
}

// ---- counts and amounts in words -----------------------------------------

TEST(Words, ACountNamesItsNounInTheRightNumber) {
  EXPECT_EQ(count_noun(0, "step"), "0 steps");
  EXPECT_EQ(count_noun(1, "step"), "1 step");
  EXPECT_EQ(count_noun(2, "step"), "2 steps");
  EXPECT_EQ(count_noun(1, "required order"), "1 required order");
  EXPECT_EQ(plural(1, "pinch"), "pinch");
  EXPECT_EQ(plural(3, "pinch"), "pinches");
}

TEST(Words, PluralsFollowTheRegularEnglishRules) {
  EXPECT_EQ(plural_noun("minute"), "minutes");
  EXPECT_EQ(plural_noun("pinch"), "pinches");
  EXPECT_EQ(plural_noun("splash"), "splashes");
  EXPECT_EQ(plural_noun("glass"), "glasses");
  EXPECT_EQ(plural_noun("box"), "boxes");
  EXPECT_EQ(plural_noun("berry"), "berries");
  EXPECT_EQ(plural_noun("tray"), "trays");
  EXPECT_EQ(plural_noun("leaf"), "leaves");
  EXPECT_EQ(plural_noun("knife"), "knives");
  EXPECT_EQ(plural_noun("roof"), "roofs");
  EXPECT_EQ(plural_noun("cliff"), "cliffs");
  EXPECT_EQ(plural_noun("grams"), "grams");
}

TEST(Words, AnAmountNamesItsUnitInTheRightNumber) {
  EXPECT_EQ(format_quantity(Amount(1), "minute"), "1 minute");
  EXPECT_EQ(format_quantity(Amount(2), "minute"), "2 minutes");
  EXPECT_EQ(format_quantity(Amount(0), "minute"), "0 minutes");
  EXPECT_EQ(format_quantity(Amount(1, 2), "cup"), "0.5 cup");
  EXPECT_EQ(format_quantity(Amount(3, 2), "cup"), "1.5 cups");
  EXPECT_EQ(format_quantity(Amount(2), "pinch"), "2 pinches");
  EXPECT_EQ(format_quantity(Amount(2), "leaf"), "2 leaves");
  EXPECT_EQ(format_quantity(Amount(2), "knife"), "2 knives");
  // Abbreviations read the same in the plural.
  EXPECT_EQ(format_quantity(Amount(2), "tsp"), "2 tsp");
  EXPECT_EQ(format_quantity(Amount(3), "min"), "3 min");
  EXPECT_EQ(format_quantity(Amount(5), "g"), "5 g");
  EXPECT_EQ(format_quantity(Amount(2), ""), "2");
}

TEST(Words, AnExecutionOfOneStepSaysOneStep) {
  auto model = test::learn_text("a\na");
  LearnedTask task(model);
  SessionState state = execute(model, task.policy(Mode::imitate), 0,
                               {parse_helper_event("5: a")});
  std::string text = execution_text(state);
  EXPECT_TRUE(contains(text, "(1 step: 1 by the robot, 0 by the helper)")) << text;
  EXPECT_TRUE(contains(text, "the execution ended after 1 step\n")) << text;
}

class WordingCli : public test::CliTest {};

// interactive names a step's amount in its unit: "(Wait, 2 minutes)", and
// what is left of one in progress.
TEST_F(WordingCli, InteractiveNamesAmountsInTheirUnit) {
  std::string in = write("in.txt", "y\ny\ny\ny\nstate\nquit\n");
  CliResult r = run("interactive " + data_path("tea.yaml"), in);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "next: W(2)  (Wait, 2 minutes)")) << r.out;
  EXPECT_TRUE(contains(r.out, "next: W(1)  (Wait, 1 minute)")) << r.out;
  EXPECT_TRUE(contains(r.out, "next: P(1)  (Pour water, 1 cup)")) << r.out;
  EXPECT_TRUE(contains(r.out, "in progress: P+W+R, W 2 of 3 minutes (1 minute remaining)"))
      << r.out;
  EXPECT_TRUE(contains(r.out, "(4 steps: 4 by the robot, 0 by the helper)")) << r.out;
}

// ---- the report ------------------------------------------------------------

std::string report_of(const std::string& name, Mode mode = Mode::imitate) {
  ReportOptions options;
  options.mode = mode;
  return report_html(learned(name), options);
}

std::string catalogue_status(const std::string& html, const std::string& behavior) {
  std::string row = between(html, "data-behavior=\"" + behavior + "\"", "</tr>");
  std::vector<std::string> cells = matches(row, "<td>(.*?)</td>");
  return cells.empty() ? "" : cells.back();
}

// The catalogue says what explain says of each behavior: required, optional,
// one of a choice, removed; never "kept".
TEST(ReportWording, TheCatalogueSaysRequiredOptionalOrAChoice) {
  std::string html = report_of("sandwich.yaml");
  EXPECT_FALSE(contains(html, "<td>kept</td>"));
  EXPECT_EQ(catalogue_status(html, "Br"), "required");
  EXPECT_EQ(catalogue_status(html, "Bu"), "optional");
  EXPECT_EQ(catalogue_status(html, "Ha"), "one of Ha or Tu");
  EXPECT_EQ(catalogue_status(html, "Tu"), "one of Ha or Tu");
  EXPECT_TRUE(contains(catalogue_status(html, "Sa"), "removed")) << html;
}

// The count is of every required order, the drawing their transitive
// reduction: the caption says both, and the arrows drawn are the reduction.
TEST(ReportWording, ThePrecedenceCaptionSaysTheDrawingIsTheTransitiveReduction) {
  auto model = learned("sandwich.yaml");
  LearnedTask task(model);
  const Constraints& c = *task.constraints();
  ASSERT_GT(c.precedence().size(), c.reduction().size());
  std::string drawn;
  ReportOptions options;
  options.render_svg = [&](std::string_view dot) {
    if (contains(std::string(dot), "rankdir=LR")) drawn = std::string(dot);
    return std::string("<svg></svg>");
  };
  std::string html = report_html(task, options);
  std::string caption = between(html, "<figure class=\"graph\" id=\"precedence\">",
                                "</figcaption>");
  EXPECT_TRUE(contains(caption, std::to_string(c.precedence().size()) +
                                    " required orders, drawn as their transitive "
                                    "reduction: " +
                                    std::to_string(c.reduction().size()) + " arrows; " +
                                    std::to_string(c.precedence().size() -
                                                   c.reduction().size()) +
                                    " implied by chains of arrows, not drawn"))
      << caption;
  EXPECT_TRUE(contains(test::section(html, "requires"), "transitive reduction"));
  // The solid arrows between instances: the reduction, one each.
  std::size_t arrows = 0;
  for (const std::string& line : matches(drawn, "\n  (\"[^\"]+\" -> \"[^\"]+\"[^\n]*)"))
    arrows += contains(line, "START") || contains(line, "END") ||
                      contains(line, "style=dashed")
                  ? 0
                  : 1;
  EXPECT_EQ(arrows, c.reduction().size()) << drawn;
}

std::vector<std::string> timeline_steps(const std::string& html, const std::string& id) {
  return matches(between(html, "<ol class=\"timeline\" id=\"timeline-" + id + "\">",
                         "</ol>"),
                 "<span class=\"what\">([^<]*)</span>");
}

std::vector<std::string> run_steps(const std::shared_ptr<const Model>& model, Mode mode) {
  LearnedTask task(model);
  std::vector<std::string> out;
  for (const auto& s : execute(model, task.policy(mode), 0).steps)
    out.push_back(format_step(s.behavior, s.amount));
  return out;
}

// --mode picks the policy of the runs shown; tea's two modes differ at the end
// (imitate: M Su as the first demonstration; generalize: the votes' Su M).
TEST(ReportWording, TheModeChoosesThePolicyOfTheRunsShown) {
  auto model = learned("tea.yaml");
  ASSERT_NE(run_steps(model, Mode::imitate), run_steps(model, Mode::generalize));
  for (Mode mode : {Mode::imitate, Mode::generalize}) {
    std::string html = report_of("tea.yaml", mode);
    EXPECT_EQ(timeline_steps(html, "run-alone"), run_steps(model, mode)) << to_string(mode);
    EXPECT_TRUE(contains(html, "mode " + std::string(to_string(mode)) + " · seed 0"));
    EXPECT_TRUE(contains(test::section(html, "execution"),
                         "<code>--mode " + std::string(to_string(mode)) + "</code>"));
  }
}

TEST_F(WordingCli, ReportTakesModeAsRunDoes) {
  CliResult r = run("report " + data_path("tea.yaml") + " -o " + path("g.html") +
                    " --mode generalize");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string html = test::read_text(path("g.html"));
  EXPECT_TRUE(contains(html, "mode generalize · seed 0")) << html.substr(0, 2000);
  CliResult bad = run("report " + data_path("tea.yaml") + " -o " + path("b.html") +
                      " --mode improvise");
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
  EXPECT_TRUE(contains(bad.err, "--mode")) << bad.err;
  EXPECT_TRUE(contains(run("report --help").out, "--mode"));
}

// ---- a model with no behavior left -----------------------------------------

// threshold 1 and no behavior in every demonstration: everything is dropped.
constexpr const char* kNothingLeft =
    "name: nothing left\nthreshold: 1\ndemonstrations:\n  - A B\n  - B C\n  - A C\n";

TEST(NothingLearned, TheTextSaysWhyWithTheThresholdAndCounts) {
  auto model = test::learn_text("a b\nb c\na c");
  EXPECT_EQ(nothing_learned_text(*model), "");  // threshold 0.5 keeps them all
  Model none = Model::learn(parse_task(kNothingLeft, "none.yaml"));
  EXPECT_EQ(nothing_learned_text(none),
            "every behavior was dropped as irrelevant, so no behavior is left: each is "
            "in fewer demonstrations than the threshold 1 asks (100% of 3): A in 2, B "
            "in 2, C in 2; a lower threshold (the task's threshold:) keeps the "
            "behaviors that some demonstrations leave out");
}

TEST_F(WordingCli, ExplainShowsNoClassOfNothing) {
  std::string task = write("none.yaml", kNothingLeft);
  CliResult text = run("explain " + task);
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_FALSE(contains(text.out, "class 1.1")) << text.out;
  EXPECT_EQ(text.out.rfind("no class: every behavior was dropped as irrelevant, so no "
                           "behavior is left",
                           0),
            0u)
      << text.out;
  EXPECT_TRUE(contains(text.err, "warning: every behavior was dropped")) << text.err;
  CliResult json = run("explain " + task + " --format json");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  nlohmann::json j = nlohmann::json::parse(json.out);
  EXPECT_EQ(j["class"], "none");
  EXPECT_TRUE(contains(j["nothing_learned"].get<std::string>(), "A in 2, B in 2, C in 2"));
  // A model that learned something has no such key.
  nlohmann::json kept =
      nlohmann::json::parse(run("explain " + data_path("tea.yaml") + " --format json").out);
  EXPECT_FALSE(kept.contains("nothing_learned"));
  EXPECT_NE(kept["class"], "none");
}

TEST_F(WordingCli, GraphSaysWhyThereIsNoGraphInEachFormat) {
  std::string task = write("none.yaml", kNothingLeft);
  CliResult text = run("graph " + task);
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_EQ(text.out.rfind("no precondition graphs: every behavior was dropped", 0), 0u)
      << text.out;
  EXPECT_TRUE(contains(text.err, "precon graph: warning: every behavior was dropped"))
      << text.err;
  CliResult json = run("graph " + task + " --format json");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  nlohmann::json j = nlohmann::json::parse(json.out);  // empty but valid
  EXPECT_TRUE(j["units"].empty());
  EXPECT_EQ(j["removed"].size(), 3u);
  // The picture's label, in lines; its first says what is missing and why.
  for (std::string precedence : {"", " --precedence"}) {
    std::string first = precedence.empty() ? "no precondition graphs: every behavior"
                                           : "no task graph: every behavior";
    CliResult dot = run("graph " + task + " --format dot" + precedence);
    ASSERT_EQ(dot.exit_code, 0) << dot.err;
    EXPECT_TRUE(contains(dot.out, "label=\"" + first + " was dropped as irrelevant"))
        << dot.out;
    EXPECT_TRUE(contains(dot.out, "A in 2, B in 2, C in 2;")) << dot.out;
    CliResult svg = run("graph " + task + " --format svg" + precedence);
    ASSERT_EQ(svg.exit_code, 0) << svg.err;
    EXPECT_TRUE(contains(svg.out, ">" + first + " was dropped as irrelevant")) << svg.out;
  }
}

// web says it on stderr before its URL: the page would show an empty task.
TEST_F(WordingCli, WebWarnsBeforeServingAModelWithNothingLeft) {
  std::string task = write("none.yaml", kNothingLeft);
  test::ChildProcess web({"web", task, "--port", "0"}, path("web.err"));
  std::string url;
  ASSERT_TRUE(web.read_line(url)) << test::read_text(path("web.err"));
  EXPECT_EQ(url.rfind("precon web: http://127.0.0.1:", 0), 0u) << url;
  ::kill(web.pid(), SIGTERM);
  EXPECT_EQ(web.wait(), 0);
  EXPECT_TRUE(contains(test::read_text(path("web.err")),
                       "precon web: warning: every behavior was dropped as irrelevant, so "
                       "no behavior is left"))
      << test::read_text(path("web.err"));
}

// ---- the task graph's font ---------------------------------------------

// The precedence graph is drawn in the font of every other picture, not in
// Graphviz's default serif (Times).
TEST(TaskGraphFont, ThePrecedenceDotCarriesTheFontOfEveryPicture) {
  auto model = learned("sandwich.yaml");
  LearnedTask task(model);
  std::string dot = precedence_graph_dot(*task.constraints(), "sandwich");
  std::string font = "fontname=\"" + std::string(kDotFont) + "\"";
  for (const char* what : {"graph [", "node [", "edge ["}) {
    std::string line = between(dot, std::string("  ") + what, "\n");
    EXPECT_TRUE(contains(line, font)) << what << " in\n" << dot;
  }
  std::string svg = render_dot(dot, "svg");
  EXPECT_TRUE(contains(svg, "font-family=\"Helvetica")) << svg.substr(0, 1500);
  EXPECT_FALSE(contains(svg, "font-family=\"Times")) << svg.substr(0, 1500);
  // The precondition graphs use the same.
  EXPECT_TRUE(contains(graphs_dot(*model), font));
}

}  // namespace
}  // namespace precon::wording_test
