// explain, check, compare, graph --precedence and --mode generalize, run as
// the precon program.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/cli_support.hpp"
#include "tests/test_support.hpp"

namespace precon {
namespace {

namespace fs = std::filesystem;

using Result = test::CliResult;

class ExplainCli : public test::CliTest {};

TEST_F(ExplainCli, ExplainTextSaysWhatTheThesisShows) {
  Result r = run("explain " + example("sim-3"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("Sa always before E (3 of 3), never immediately before"),
            std::string::npos)
      << r.out;
  r = run("explain " + example("sim-7a"));
  EXPECT_NE(r.out.find("St done twice, 5 times each: executed as St(4) St(1)"),
            std::string::npos)
      << r.out;
}

TEST_F(ExplainCli, ExplainJsonAndOrderSupport) {
  Result r = run("explain " + example("sim-6") + " --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["class"], "1.3");
  EXPECT_EQ(j["fixed_positions"][0]["instance"], "B");
  r = run("explain " + example("sim-6") + " --order-support 0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("--order-support"), std::string::npos) << r.err;
}

TEST_F(ExplainCli, CheckFlagsTheFirstStepThatBreaksTheTask) {
  Result r = run("check " + example("sim-3") +
                 " 'CC(2) E(2)' --mode generalize --confidence 0.01");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("broken: Sa before E at step 2"), std::string::npos) << r.out;
  r = run("check " + example("sim-3") + " 'CC(2) Sa(1)' --mode generalize --format json");
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["consistent"], true);
  EXPECT_EQ(j["complete"], false);
  r = run("check " + example("sim-3") + " 'CC(2) Sa(1) E(2)'");
  j = nlohmann::json::parse(
      run("check " + example("sim-3") + " 'CC(2) Sa(1) E(2)' --format json").out);
  EXPECT_EQ(j["mode"], "imitate");
  EXPECT_EQ(j["followed"], 2);
  EXPECT_EQ(j["first_error"], 3);
}

TEST_F(ExplainCli, CheckAFileOfSequences) {
  std::string file = write("seqs.txt", "# one per line\nCC(2) E(2)\n\nSa(1) CC(2)\n");
  Result r = run("check " + example("sim-3") + " --file " + file +
                 " --mode generalize --format json --confidence 0.01");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0]["line"], 2);
  EXPECT_EQ(j[0]["consistent"], false);
  EXPECT_EQ(j[1]["line"], 4);
  EXPECT_EQ(j[1]["consistent"], true);
  std::string bad = write("bad.txt", "CC(2) E(x)\n");
  r = run("check " + example("sim-3") + " --file " + bad);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.txt:1:"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

TEST_F(ExplainCli, RunInGeneralizeModeCarriesOnPastAHelper) {
  Result r = run("run " + example("sim-3") +
                 " --mode generalize --confidence 0.01 --helper '0: E(2)'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("outcome: done"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("breaks Sa before E"), std::string::npos) << r.out;
}

TEST_F(ExplainCli, GraphPrecedenceAndCompare) {
  Result r =
      run("graph " + example("sim-3") + " --precedence --format json --confidence 0.01");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto g = nlohmann::json::parse(r.out);
  EXPECT_EQ(g["nodes"].front(), "START");
  EXPECT_NE(std::find(g["edges"].begin(), g["edges"].end(), nlohmann::json({"Sa", "E"})),
            g["edges"].end());
  std::string learned = write("learned.json", r.out);
  r = run("compare " + learned + " " + learned);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("precision 1.000 (1)"), std::string::npos) << r.out;
  std::string a =
      write("a.json", R"({"nodes":[],"edges":[["a","b"],["b","c"],["a","d"]]})");
  std::string b = write(
      "b.json", R"({"nodes":[],"edges":[["a","b"],["b","c"],["c","d"],["d","e"]]})");
  r = run("compare " + a + " " + b + " --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["precision_exact"], "2/3");
  EXPECT_EQ(j["recall_exact"], "0.5");
  EXPECT_EQ(j["f1_exact"], "4/7");
  r = run("graph " + example("sim-3") + " --precedence --format dot --confidence 0.01");
  EXPECT_NE(r.out.find("\"Sa\" -> \"E\";"), std::string::npos) << r.out;
  std::string broken = write("broken.json", "{\"edges\": 3}");
  r = run("compare " + broken + " " + b);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("broken.json"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace precon

namespace precon {
namespace {

TEST_F(ExplainCli, RunTakesOrderSupportForTheGeneralizePlanner) {
  // a before b in 2 of 3 demonstrations: a precedence only when relaxed.
  std::string task = write("noisy.txt", "a b c\na b c\nb a c\n");
  Result strict =
      run("run " + task +
          " --mode generalize --confidence 0.01 --helper '0: b(1)' --format json");
  ASSERT_EQ(strict.exit_code, 0) << strict.err;
  EXPECT_EQ(nlohmann::json::parse(strict.out)["warnings"].size(), 0u) << strict.out;
  Result relaxed = run("run " + task +
                       " --mode generalize --order-support 2/3 --confidence 0.01 "
                       "--helper '0: b(1)' --format json");
  ASSERT_EQ(relaxed.exit_code, 0) << relaxed.err;
  auto j = nlohmann::json::parse(relaxed.out);
  EXPECT_EQ(j["outcome"], "done");
  ASSERT_EQ(j["warnings"].size(), 1u) << relaxed.out;
  EXPECT_NE(j["warnings"][0].get<std::string>().find("a before b"), std::string::npos);
  EXPECT_EQ(run("run " + task + " --order-support 0").exit_code, 2);
}

}  // namespace
}  // namespace precon
