// precon graph --format dot|svg|png, precon report and precon demo --reports,
// run as separate processes (without a shell) the way users run them.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "learn/unit_log.hpp"
#include "precon/learn/model.hpp"
#include "tests/cli_support.hpp"
#include "tests/test_support.hpp"
#include "tests/visual_support.hpp"
#include "util/process.hpp"

namespace precon {
namespace {

namespace fs = std::filesystem;

class GraphCli : public test::TempDirTest {
 protected:
  // precon with these arguments; `env` entries ("PATH=...") replace the
  // environment's, through env(1) so that no shell is involved.
  [[nodiscard]] static ProcessResult precon(const std::vector<std::string>& args,
                                            const std::vector<std::string>& env = {}) {
    std::vector<std::string> argv;
    if (!env.empty()) {
      argv.push_back("/usr/bin/env");
      argv.insert(argv.end(), env.begin(), env.end());
    }
    argv.push_back(PRECON_BINARY);
    argv.insert(argv.end(), args.begin(), args.end());
    return run_process(argv, "");
  }
};

TEST_F(GraphCli, TextAndJsonAreUnchangedByTheNewFormats) {
  std::string task = test::example_path("ch3-precondition-graphs");
  ProcessResult text = precon({"graph", task});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("└─ c3_1"), std::string::npos) << text.out;
  ProcessResult json = precon({"graph", task, "--format", "json"});
  ASSERT_EQ(json.exit_code, 0) << json.err;
  EXPECT_EQ(json.out.front(), '{');
  // -o writes the same text to a file.
  ProcessResult to_file = precon({"graph", task, "-o", path("g.txt")});
  ASSERT_EQ(to_file.exit_code, 0) << to_file.err;
  EXPECT_EQ(test::read_text(path("g.txt")), text.out);
}

TEST_F(GraphCli, GraphvizAcceptsTheDotOfEveryScenario) {
  for (const auto& id : test::example_ids()) {
    SCOPED_TRACE(id);
    ProcessResult r = precon({"graph", test::example_path(id), "--format", "dot"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    test::DrawnGraph g = test::read_dot(r.out);
    EXPECT_EQ(g.cluster_labels.size(), test::load_example(id)->units().size());
    // And written to a file, byte for byte the same.
    ProcessResult f = precon(
        {"graph", test::example_path(id), "--format", "dot", "-o", path(id + ".dot")});
    ASSERT_EQ(f.exit_code, 0) << f.err;
    EXPECT_EQ(test::read_text(path(id + ".dot")), r.out);
  }
}

TEST_F(GraphCli, BehaviorSelectsOneGraph) {
  ProcessResult r = precon(
      {"graph", test::example_path("sim-4"), "--behavior", "E", "--format", "dot"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  test::DrawnGraph g = test::read_dot(r.out);
  EXPECT_TRUE(g.cluster_labels.empty());
  EXPECT_EQ(test::count(r.out, "class=\"root\""), 1u);
  EXPECT_NE(r.out.find("label=\"B+E+V\""), std::string::npos);
}

TEST_F(GraphCli, SvgIsWellFormedXml) {
  std::string out = path("graphs.svg");
  ProcessResult r =
      precon({"graph", test::example_path("sim-7a"), "--format", "svg", "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(test::xml_errors(out), "");
  std::string svg = test::read_text(out);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  // One cluster per unit, and the legend's (docs/visualization.md).
  EXPECT_EQ(test::count(svg, "class=\"cluster\""),
            test::load_example("sim-7a")->units().size() + 1);
  // To stdout too, when there is no -o.
  ProcessResult stdout_svg = precon(
      {"graph", test::example_path("ch3-generalized-behavior"), "--format", "svg"});
  ASSERT_EQ(stdout_svg.exit_code, 0) << stdout_svg.err;
  std::ofstream(path("stdout.svg")) << stdout_svg.out;
  EXPECT_EQ(test::xml_errors(path("stdout.svg")), "");
}

TEST_F(GraphCli, PngHasTheSignatureAndASaneSize) {
  std::string out = path("f.png");
  ProcessResult r = precon({"graph", test::example_path("ch3-repeated-behavior"),
                            "--behavior", "f", "--format", "png", "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto size = test::png_size(test::read_text(out));
  ASSERT_TRUE(size.has_value());
  EXPECT_GT(size->width, 50u);
  EXPECT_LT(size->width, 5000u);
  EXPECT_GT(size->height, size->width / 2);  // three levels tall
  EXPECT_LT(size->height, 5000u);

  ProcessResult all =
      precon({"graph", test::example_path("ch3-precondition-graphs"), "--format", "png"});
  ASSERT_EQ(all.exit_code, 0) << all.err;
  auto wide = test::png_size(all.out);
  ASSERT_TRUE(wide.has_value());
  EXPECT_GT(wide->width, wide->height);  // four graphs side by side
}

TEST_F(GraphCli, MissingGraphvizIsAClearErrorAndWritesNothing) {
  std::string out = path("never.svg");
  ProcessResult r =
      precon({"graph", test::example_path("sim-1"), "--format", "svg", "-o", out},
             {"PATH=/nonexistent"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("graphviz"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_FALSE(fs::exists(out));
  // DOT needs no Graphviz.
  ProcessResult dot = precon({"graph", test::example_path("sim-1"), "--format", "dot"},
                             {"PATH=/nonexistent"});
  EXPECT_EQ(dot.exit_code, 0) << dot.err;
}

TEST_F(GraphCli, BadInputLeavesAnExistingOutputAsItWas) {
  std::string out = path("keep.svg");
  std::ofstream(out) << "old";
  ProcessResult r = precon({"graph", path("missing.yaml"), "--format", "svg", "-o", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(test::read_text(out), "old");
  ProcessResult fmt = precon({"graph", test::example_path("sim-1"), "--format", "gif"});
  EXPECT_EQ(fmt.exit_code, 2);
  ProcessResult behavior = precon({"graph", test::example_path("sim-1"), "--behavior",
                                   "Q", "--format", "png", "-o", out});
  EXPECT_EQ(behavior.exit_code, 2);
  EXPECT_NE(behavior.err.find("no such behavior"), std::string::npos) << behavior.err;
  EXPECT_EQ(test::read_text(out), "old");
}

TEST_F(GraphCli, ReportWritesOneHtmlFile) {
  std::string out = path("r.html");
  ProcessResult r = precon({"report", test::example_path("sim-4"), "-o", out, "--seed",
                            "3", "--helper", "0: CC(2)", "--helper", "5: B(1)"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "report: " + out + "\n");
  std::string html = test::read_text(out);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("With the helper: <code>0: CC(2)</code>, <code>5: B(1)</code>"),
            std::string::npos);
  EXPECT_NE(html.find("seed 3"), std::string::npos);
  EXPECT_EQ(test::count(html, "<li class=\"helper\""), 2u);

  // A model file gives the same report as its task.
  ASSERT_EQ(
      precon({"learn", test::example_path("sim-4"), "-o", path("m.json")}).exit_code, 0);
  ASSERT_EQ(precon({"report", path("m.json"), "-o", path("m.html"), "--seed", "3",
                    "--helper", "0: CC(2)", "--helper", "5: B(1)"})
                .exit_code,
            0);
  std::string from_model = test::read_text(path("m.html"));
  EXPECT_EQ(from_model.substr(from_model.find("<section")),
            html.substr(html.find("<section")));
}

TEST_F(GraphCli, ReportRejectsBadHelpersAndNeedsAnOutput) {
  std::string out = path("bad.html");
  ProcessResult r =
      precon({"report", test::example_path("sim-4"), "-o", out, "--helper", "x: CC(2)"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--helper"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(precon({"report", test::example_path("sim-4")}).exit_code, 2);
  ProcessResult no_dot =
      precon({"report", test::example_path("sim-4"), "-o", out}, {"PATH=/nonexistent"});
  EXPECT_EQ(no_dot.exit_code, 2);
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(GraphCli, DemoWritesEveryScenarioReport) {
  ProcessResult plain = precon({"demo"});
  ProcessResult r = precon({"demo", "--reports", path("reports")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The demo's own output is unchanged; the reports add one line at the end.
  ASSERT_EQ(r.out.rfind(plain.out, 0), 0u);
  std::string extra = r.out.substr(plain.out.size());
  EXPECT_EQ(extra.rfind("reports: ", 0), 0u) << extra;
  EXPECT_NE(extra.find(path("reports") + "/index.html"), std::string::npos) << extra;
  std::string index = test::read_text(path("reports/index.html"));
  for (const auto& id : test::example_ids()) {
    EXPECT_TRUE(fs::exists(path("reports/" + id + ".html"))) << id;
    EXPECT_NE(index.find("href=\"" + id + ".html\""), std::string::npos) << id;
  }
}

}  // namespace
}  // namespace precon
