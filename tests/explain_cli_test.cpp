// explain, check, compare, graph --precedence and --mode generalize, run as
// the precon program.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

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
  // How many demonstrations it follows and the first few, not the list.
  EXPECT_EQ(j["demonstrations"], (nlohmann::json{{"count", 1}, {"first", {1}}}));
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

// The lines of `text` that are sequences (not blank, not '#'), with their
// 1-based line numbers.
std::vector<std::pair<std::size_t, std::string>> sequence_lines(const std::string& text) {
  std::vector<std::pair<std::size_t, std::string>> out;
  std::istringstream in(text);
  std::size_t number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    auto first = line.find_first_not_of(" \t\r");
    if (first != std::string::npos && line[first] != '#') out.emplace_back(number, line);
  }
  return out;
}

// check --file streams one report per line as it goes: the output is byte
// for byte each line checked alone (text: "line N: " before each; JSON: the
// array of the reports, each with its "line", as dump(2) writes it), in
// both modes, on generated tasks with lines the demonstrations never made.
TEST_F(ExplainCli, CheckFileGivesEachLineAsCheckedAlone) {
  for (int seed : {1, 2, 3}) {
    std::string task = path("task" + std::to_string(seed) + ".txt");
    ASSERT_EQ(run("generate -a 6 -n 40 --seed " + std::to_string(seed) + " -o " + task)
                  .exit_code,
              0);
    std::string demos = test::read_text(task);
    auto lines = sequence_lines(demos);
    std::string file = "# sequences\n\n";
    for (std::size_t i = 0; i < 6; ++i) {
      std::string line = lines[i * 5].second;
      if (i % 3 == 1) line = line.substr(0, line.find(' ', line.size() / 2));  // a prefix
      if (i % 3 == 2) line = "b5 " + line + " zz(2)";  // out of order, unknown
      file += line + (i == 3 ? "\n   \n" : "\n");
    }
    std::string seqs = write("seqs.txt", file);
    for (const char* mode : {"imitate", "generalize"}) {
      std::string flags = std::string(" --mode ") + mode;
      std::string text;
      nlohmann::json all = nlohmann::json::array();
      for (const auto& [number, line] : sequence_lines(file)) {
        Result alone = run("check " + task + " '" + line + "'" + flags);
        ASSERT_EQ(alone.exit_code, 0) << alone.err;
        text += "line " + std::to_string(number) + ": " + alone.out;
        alone = run("check " + task + " '" + line + "'" + flags + " --format json");
        ASSERT_EQ(alone.exit_code, 0) << alone.err;
        nlohmann::json j = nlohmann::json::parse(alone.out);
        EXPECT_EQ(j.dump(2) + "\n", alone.out);  // dump(2) is what check writes
        j["line"] = number;
        all.push_back(j);
      }
      Result streamed = run("check " + task + " --file " + seqs + flags);
      ASSERT_EQ(streamed.exit_code, 0) << streamed.err;
      EXPECT_EQ(streamed.out, text) << mode;
      streamed = run("check " + task + " --file " + seqs + flags + " --format json");
      ASSERT_EQ(streamed.exit_code, 0) << streamed.err;
      EXPECT_EQ(streamed.out, all.dump(2) + "\n") << mode;
      // The same from stdin.
      streamed = run("check " + task + " --file -" + flags + " --format json", seqs);
      ASSERT_EQ(streamed.exit_code, 0) << streamed.err;
      EXPECT_EQ(streamed.out, all.dump(2) + "\n") << mode;
    }
  }
  // No sequence at all: an empty array, as dump(2) writes it; the text says
  // so (issue 34: silence looked like a check that never ran).
  std::string none = write("none.txt", "# nothing\n\n");
  Result r = run("check " + example("sim-3") + " --file " + none + " --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "[]\n");
  r = run("check " + example("sim-3") + " --file " + none);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "no sequences in " + none + " (only blank lines and # comments)\n");
}

// Every line is read before anything is checked: a bad line far down is
// bad input at its line and column, with nothing on stdout, from a file and
// from stdin.
TEST_F(ExplainCli, CheckFileFailsOnALateBadLineBeforeAnyOutput) {
  std::string file;
  for (int i = 0; i < 20000; ++i) file += "CC(2) Sa(1) E(2)\n";
  file += "CC(2) Sa(1) E(x)\nCC(2)\n";
  std::string bad = write("late.txt", file);
  for (const char* flags : {"", " --format json", " --mode generalize"}) {
    Result r = run("check " + example("sim-3") + " --file " + bad + flags);
    EXPECT_EQ(r.exit_code, 2) << flags;
    EXPECT_NE(r.err.find("late.txt:20001:15: invalid amount 'x'"), std::string::npos)
        << r.err;
    EXPECT_TRUE(r.out.empty()) << flags;
    r = run("check " + example("sim-3") + " --file -" + flags, bad);
    EXPECT_EQ(r.exit_code, 2) << flags;
    EXPECT_NE(r.err.find("<stdin>:20001:15: invalid amount 'x'"), std::string::npos)
        << r.err;
    EXPECT_TRUE(r.out.empty()) << flags;
  }
  // A last line without its newline is a line too.
  std::string last = write("last.txt", "CC(2)\nCC(2) Sa(");
  Result r = run("check " + example("sim-3") + " --file " + last);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("last.txt:2:"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  r = run("check " + example("sim-3") + " --file " + path("missing.txt"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing.txt: cannot open file"), std::string::npos) << r.err;
  r = run("check " + example("sim-3") + " --file " + dir_.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is a directory"), std::string::npos) << r.err;
}

// A write that fails (a full disk) is a system error, not a silently short
// report: exit 2 and the reason, for one sequence and for --file.
TEST_F(ExplainCli, CheckSaysWhenItCannotWrite) {
  std::string seqs = write("seqs.txt", "CC(2) Sa(1)\nCC(2)\n");
  for (const std::string& args : {std::string("'CC(2) Sa(1)'"), "--file " + seqs}) {
    std::string command = std::string(PRECON_BINARY) + " check " + example("sim-3") +
                          " " + args + " >/dev/full 2>" + path("err.txt");
    int status = std::system(command.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 2) << args;
    EXPECT_NE(test::read_text(path("err.txt")).find("write error on standard output: No space left on device"),
              std::string::npos)
        << test::read_text(path("err.txt"));
  }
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
