// What the program says when it is used a little wrong, or when it checks a
// file (issue 34, "Confusing", first half): the places of fixed positions
// said in one counting, "no sequences", the trace of an event log, the input
// limits on every command that reads input, a missing -o, a missing folder
// and a lock left by a writer that is gone, the seeds' defaults, and the
// nearest flag or command to a typo.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/cli_support.hpp"
#include "tests/test_support.hpp"

namespace precon::cli_messages_test {
namespace {

namespace fs = std::filesystem;

using Result = test::CliResult;

std::string data(const std::string& name) {
  return test::source_dir() + "/tests/data/" + name;
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class CliMessages : public test::CliTest {};

// --- item 1: a fixed position in one counting ------------------------------------

// "P+W+R always 3rd at step 3: P+W+R is 2nd here" read as a contradiction:
// the places count Bo Bo as one, the step numbers do not. The message says
// why they differ.
TEST_F(CliMessages, AFixedPositionSaysWhyItsPlaceIsNotTheStepNumber) {
  Result r = run("check " + data("tea.yaml") + " 'Bo Bo P W R T M Su' --mode generalize");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(
      has(r.out,
          "broken: P+W+R always 3rd at step 3: P+W+R is 2nd here (Bo, done back to "
          "back, counts as one step)\n"))
      << r.out;
  // Where places and steps agree, nothing is added.
  Result plain =
      run("check " + data("tea.yaml") + " 'T P W(2) W(1) R Bo M Su' --mode generalize");
  EXPECT_TRUE(has(plain.out, "broken: P+W+R always 3rd at step 2: P+W+R is 2nd here\n"))
      << plain.out;
}

// The step that takes a fixed instance's place: said as a place ("3rd"), as
// the rule says it, never as "step 3 takes position 3".
TEST_F(CliMessages, AStepInAFixedPlaceIsNamedWithItsPlace) {
  Result r = run("check " + data("tea.yaml") + " 'Bo T Bo P W R M Su' --mode generalize");
  EXPECT_TRUE(has(r.out,
                  "broken: P+W+R always 3rd at step 3: Bo#2 is 3rd here, taking P+W+R's "
                  "place before P+W+R was done\n"))
      << r.out;
  EXPECT_FALSE(has(r.out, "takes position")) << r.out;
}

// A removed behavior is a step of the sequence and no place: said too.
TEST_F(CliMessages, AnIgnoredStepIsWhyAPlaceIsNotTheStepNumber) {
  // x is in 1 of 3 demonstrations: removed as irrelevant; c+d always 3rd.
  std::string task = write("t.txt", "a b c d\nb a c d\na b c d x\n");
  Result r = run("check " + task + " 'a x c d b' --mode generalize");
  EXPECT_TRUE(has(r.out, "is 2nd here (ignored steps do not count)")) << r.out;
}

// --- item 2: an empty check --file ----------------------------------------------

TEST_F(CliMessages, AnEmptyCheckFileSaysThereAreNoSequences) {
  std::string empty = write("empty.txt", "");
  std::string comments = write("comments.txt", "# nothing yet\n\n   \n");
  for (const std::string& file : {empty, comments}) {
    Result text = run("check " + data("tea.yaml") + " --file " + file);
    EXPECT_EQ(text.exit_code, 0) << text.err;
    EXPECT_EQ(text.out,
              "no sequences in " + file + " (only blank lines and # comments)\n");
    Result json = run("check " + data("tea.yaml") + " --file " + file + " --format json");
    EXPECT_EQ(json.exit_code, 0) << json.err;
    EXPECT_EQ(json.out, "[]\n");
  }
  Result in = run("check " + data("tea.yaml") + " --file -", empty);
  EXPECT_EQ(in.out, "no sequences in <stdin> (only blank lines and # comments)\n");
}

// --- item 3: the trace of an event log ----------------------------------------------

TEST_F(CliMessages, CheckingAnEventLogNamesEachTraceOrCase) {
  Result learned = run("learn " + data("tea.yaml") + " -o " + path("m.json") +
                       " --export-log " + path("tea.xes"));
  ASSERT_EQ(learned.exit_code, 0) << learned.err;
  Result xes = run("check " + data("tea.yaml") + " --file " + path("tea.xes") +
                   " --mode generalize");
  EXPECT_EQ(xes.exit_code, 0) << xes.err;
  // precon's export names trace k "k"; the first is at line 14.
  EXPECT_TRUE(has(xes.out, "\ntrace 2 \"2\" (line ")) << xes.out;
  EXPECT_EQ(xes.out.rfind("trace 1 \"1\" (line 14): generalize check of 9 steps", 0), 0u)
      << xes.out;
  EXPECT_FALSE(has(xes.out, "\nline ")) << xes.out;
  Result json = run("check " + data("tea.yaml") + " --file " + path("tea.xes") +
                    " --mode generalize --format json");
  EXPECT_TRUE(has(json.out, "    \"case\": \"1\",\n")) << json.out;
  EXPECT_TRUE(has(json.out, "    \"steps\": 9,\n    \"trace\": 1\n")) << json.out;

  // A trace without concept:name, and one with no step (counted: "trace 2"
  // is the file's second <trace>).
  std::string log =
      write("plain.xes",
            "<log>\n"
            "<trace><event><string key=\"concept:name\" value=\"a\"/></event>"
            "<event><string key=\"concept:name\" value=\"b\"/></event></trace>\n"
            "<trace></trace>\n"
            "<trace><string key=\"concept:name\" value=\"third\"/>"
            "<event><string key=\"concept:name\" value=\"b\"/></event>"
            "<event><string key=\"concept:name\" value=\"a\"/></event></trace>\n"
            "</log>\n");
  std::string task = write("ab.txt", "a b\na b\n");
  Result plain = run("check " + task + " --file " + log);
  EXPECT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_EQ(plain.out.rfind("trace 1 (line 2): imitate check", 0), 0u) << plain.out;
  EXPECT_TRUE(has(plain.out, "\ntrace 3 \"third\" (line 4): imitate check")) << plain.out;

  std::string csv = write("log.csv",
                          "case:concept:name,concept:name\n"
                          "c1,a\nc1,b\nc2,b\nc2,a\n");
  Result cases = run("check " + task + " --file " + csv);
  EXPECT_EQ(cases.exit_code, 0) << cases.err;
  EXPECT_EQ(cases.out.rfind("case \"c1\" (line 2): imitate check", 0), 0u) << cases.out;
  EXPECT_TRUE(has(cases.out, "\ncase \"c2\" (line 4): imitate check")) << cases.out;
  // A text file keeps its lines.
  std::string lines = write("lines.txt", "a b\n\nb a\n");
  Result text = run("check " + task + " --file " + lines);
  EXPECT_EQ(text.out.rfind("line 1: imitate check", 0), 0u) << text.out;
  EXPECT_TRUE(has(text.out, "\nline 3: imitate check")) << text.out;
}

// --- item 4: the input limits after the command ------------------------------------

// Every command that reads input takes --max-input-size (and
// --max-markup-size) after its name, where the limit's message says to put
// it; before the command it still works.
TEST_F(CliMessages, EveryCommandThatReadsInputTakesTheInputLimit) {
  std::string big = write("big.txt", std::string(3000, 'a') + "\n");
  std::string track = write("track.csv", std::string(3000, '0') + "\n");
  const std::vector<std::string> commands{
      "run " + big,
      "serve " + big,
      "web " + big + " --port 0",
      "interactive " + big,
      "simulate " + big,
      "learn " + big + " -o " + path("m.json"),
      "merge " + big + " " + big + " -o " + path("m.json"),
      "graph " + big,
      "explain " + big,
      "check " + big + " 'a'",
      "ask " + big,
      "eval " + big,
      "report " + big + " -o " + path("r.html"),
      "compare " + big + " " + big,
      "segment " + track + " --task " + test::source_dir() + "/examples/nao-kitchen.yaml",
      "generate-tracks " + big + " 'a' -o " + path("t.csv"),
  };
  for (const std::string& command : commands) {
    Result r = run(command + " --max-input-size 1K --max-markup-size 1K");
    EXPECT_EQ(r.exit_code, 2) << command << ": " << r.err;
    EXPECT_TRUE(has(r.err,
                    ": larger than the input limit of 1 KiB (raise it with "
                    "--max-input-size or PRECON_MAX_INPUT_BYTES)\n"))
        << command << ": " << r.err;
  }
  Result before = run("--max-input-size 1K run " + big);
  EXPECT_TRUE(has(before.err, "larger than the input limit of 1 KiB")) << before.err;
  // The flag wins over the environment, after the command as before it.
  Result raised = run_with_env("PRECON_MAX_INPUT_BYTES=1K",
                               "explain " + big + " --max-input-size 1M");
  EXPECT_EQ(raised.exit_code, 0) << raised.err;
  Result lowered = run_with_env("PRECON_MAX_INPUT_BYTES=1K", "explain " + big);
  EXPECT_TRUE(has(lowered.err, "larger than the input limit of 1 KiB")) << lowered.err;
  // A command that reads nothing does not offer it.
  Result generate = run("generate --max-input-size 1K");
  EXPECT_EQ(generate.exit_code, 2);
  EXPECT_TRUE(has(generate.err, "unknown flag '--max-input-size'")) << generate.err;
}

// --- item 5: a missing -o
// ---------------------------------------------------------------

TEST_F(CliMessages, AMissingOutputIsNamedAsHelpListsIt) {
  Result learn = run("learn " + data("tea.yaml"));
  EXPECT_EQ(learn.exit_code, 2);
  EXPECT_EQ(learn.err,
            "precon: -o/--output FILE is required (see 'precon learn --help')\n");
  Result report = run("report " + data("tea.yaml"));
  EXPECT_EQ(report.err,
            "precon: -o/--output FILE is required (see 'precon report --help')\n");
  // A missing positional stays as CLI11 names it.
  Result task = run("run");
  EXPECT_EQ(task.err, "precon: TASK is required (see 'precon run --help')\n");
}

// --- item 6: the folder and the lock ------------------------------------------------

TEST_F(CliMessages, AMissingFolderIsNamedWithThePathGiven) {
  Result r = run("learn " + data("tea.yaml") + " -o " + path("nodir/x.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, path("nodir/x.json") + ": its folder " + path("nodir/") +
                       " does not exist\n");
  EXPECT_FALSE(has(r.err, ".lock")) << r.err;
  Result file = run("learn " + data("tea.yaml") + " -o " + data("tea.yaml") + "/x.json");
  EXPECT_EQ(file.err, data("tea.yaml") + "/x.json: its folder " + data("tea.yaml") +
                          "/ is not a folder (a part of it is a file)\n");
}

// A process id that no process has: a child's, once it has ended and been
// waited for.
pid_t gone_process() {
  pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

TEST_F(CliMessages, ALockLeftByAWriterThatIsGoneIsTakenOverWithANote) {
  std::string model = path("m.json");
  std::ofstream(model + ".lock") << gone_process() << "\n";
  Result r = run("learn " + data("tea.yaml") + " -o " + model);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "precon: removed " + model +
                       ".lock, left by an interrupted write of " + model +
                       " (its writer is gone: this write takes the lock over)\n");
  EXPECT_TRUE(fs::exists(model));
  EXPECT_FALSE(fs::exists(model + ".lock")) << "the lock was not released";
}

// A lock whose process is running, or whose flock is held (its writer may
// be in another PID namespace, or on another machine), is not taken.
TEST_F(CliMessages, ALockOfALiveWriterIsNotTakenOver) {
  std::string model = path("m.json");
  std::string lock = model + ".lock";
  std::ofstream(lock) << ::getpid() << "\n";
  Result alive = run("learn " + data("tea.yaml") + " -o " + model);
  EXPECT_EQ(alive.exit_code, 2);
  EXPECT_TRUE(has(alive.err, lock + ": another precon (process " +
                                 std::to_string(::getpid()) + ") is writing " + model))
      << alive.err;
  EXPECT_TRUE(fs::exists(lock));

  std::ofstream(lock, std::ios::trunc) << gone_process() << "\n";
  int fd = ::open(lock.c_str(), O_RDONLY | O_CLOEXEC);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);
  Result held = run("learn " + data("tea.yaml") + " -o " + model);
  EXPECT_EQ(held.exit_code, 2);
  EXPECT_TRUE(has(held.err, "another precon")) << held.err;
  EXPECT_TRUE(fs::exists(lock)) << "a lock whose flock is held was removed";
  ::close(fd);
  Result free = run("learn " + data("tea.yaml") + " -o " + model);
  EXPECT_EQ(free.exit_code, 0) << free.err;
  EXPECT_FALSE(fs::exists(lock));
}

// --- item 7: the seeds' defaults --------------------------------------------------

// Each --seed's help says its default in words, and docs/cli.md's "Seeds"
// lists the same default for each command.
TEST_F(CliMessages, EverySeedsDefaultIsSaidInHelpAndInTheDocs) {
  std::string docs = test::read_text(test::source_dir() + "/docs/cli.md");
  auto at = docs.find("### Seeds");
  ASSERT_NE(at, std::string::npos) << "docs/cli.md has no \"Seeds\" section";
  std::string seeds = docs.substr(at, docs.find("\n#", at + 1) - at);
  for (const std::string command : {"run", "serve", "web", "interactive", "simulate",
                                    "report", "demo", "generate", "generate-tracks"}) {
    Result help = run(command + " --help");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(help.out, m, std::regex(R"(--seed [^\n]*=(\d+)\s)")))
        << command << ": " << help.out;
    std::string value = m[1];
    EXPECT_TRUE(has(help.out, "default " + value)) << command << ": " << help.out;
    EXPECT_TRUE(has(seeds, "`" + command + "` | " + value + " |"))
        << command << " (default " << value << ") in docs/cli.md: " << seeds;
  }
}

// --- item 8: typos ------------------------------------------------------------------

// Under AddressSanitizer a precon start costs ten times the plain one, and
// this test starts 534: there each flag is mistyped once, without and with
// the TASK in turn (so every command gets both), half the starts for the
// same expectations; the plain build tries both for every flag.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kEveryFlagBothWays = false;
#else
constexpr bool kEveryFlagBothWays = true;
#endif

// Every flag of every command, typed with one letter too many, gets that
// flag as the nearest, with or without the command's TASK (CLI11 would say
// that TASK is required first).
TEST_F(CliMessages, EveryCommandsMistypedFlagGetsTheNearestOne) {
  Result all = run("--help");
  std::set<std::string> commands;
  std::istringstream lines(all.out.substr(all.out.find("Subcommands:")));
  std::smatch m;
  for (std::string line; std::getline(lines, line);)
    if (std::regex_search(line, m, std::regex(R"(^  ([a-z-]+) )"))) commands.insert(m[1]);
  ASSERT_GE(commands.size(), 18u) << all.out;
  for (const std::string& command : commands) {
    Result help = run(command + " --help");
    std::istringstream options(help.out);
    int checked = 0;
    for (std::string line; std::getline(options, line);) {
      if (!std::regex_search(line, m, std::regex(R"(^  (?:-\w, ?)?(--[a-z][a-z-]+))")))
        continue;
      std::string flag = m[1];
      const std::vector<std::string> tasks = {std::string(), " " + data("tea.yaml")};
      for (std::size_t i = 0; i < tasks.size(); ++i) {
        if (!kEveryFlagBothWays && i != static_cast<std::size_t>(checked) % tasks.size())
          continue;
        const std::string& task = tasks[i];
        Result typo = run(command + " " + flag + "x" + task);
        EXPECT_EQ(typo.exit_code, 2) << command << " " << flag;
        EXPECT_TRUE(has(typo.err, "unknown flag '" + flag + "x'; did you mean '" + flag +
                                      "'? (see 'precon " + command + " --help')"))
            << command << " " << flag << "x" << task << ": " << typo.err;
      }
      ++checked;
    }
    EXPECT_GT(checked, 0) << command;
  }
}

TEST_F(CliMessages, AMistypedHelpGetsHelp) {
  Result word = run("hlep");
  EXPECT_EQ(word.exit_code, 2);
  EXPECT_EQ(word.err,
            "precon: unknown command 'hlep'; did you mean 'help'? (see 'precon "
            "--help')\n");
  Result topic = run("help hlep");
  EXPECT_EQ(topic.err, word.err);
  Result flag = run("--hlep");
  EXPECT_EQ(flag.err,
            "precon: unknown flag '--hlep'; did you mean '--help'? (see 'precon "
            "--help')\n");
  Result of_help = run("help help");
  EXPECT_EQ(of_help.exit_code, 0);
  EXPECT_EQ(of_help.out.rfind("Usage: precon help [COMMAND]\n", 0), 0u) << of_help.out;
  EXPECT_EQ(run("help --help").out, of_help.out);
  // A program flag before the command is the program's, not the command's typo.
  Result before = run("--max-markup-size 1K generate --seedx 3");
  EXPECT_EQ(before.err,
            "precon: unknown flag '--seedx'; did you mean '--seed'? (see 'precon generate "
            "--help')\n");
  // A short flag no command has is named too, not "argument not expected".
  Result letter = run("run " + data("tea.yaml") + " -x");
  EXPECT_EQ(letter.err, "precon: unknown flag '-x' (see 'precon run --help')\n");
}

}  // namespace
}  // namespace precon::cli_messages_test
