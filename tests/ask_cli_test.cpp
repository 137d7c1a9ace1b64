// precon ask TASK in the terminal: answers piped on stdin (and one typed
// through a pseudo-terminal) are written into the task file, which keeps
// its comments; what is told is not asked again.
#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>

#include "precon/formats/task_file.hpp"
#include "tests/cli_support.hpp"
#include "tests/parameters_support.hpp"

namespace precon::test {
namespace {

const char* const kTask =
    "# A task to ask about\n"
    "name: ask test   # kept as it is\n"
    "\n"
    "behaviors:\n"
    "  s1: {name: Open}\n"
    "  s2:\n"
    "  s3:\n"
    "  s4:\n"
    "  s5:\n"
    "  s6:\n"
    "\n"
    "# what was shown\n"
    "demonstrations:\n"
    "  - s1 s2 s3 s4 s5 s6\n"
    "  - s2 s1 s3 s5 s4 s6\n"
    "  - s1 s3 s2 s5 s6\n";

class AskCliTest : public CliTest {
 protected:
  CliResult ask(const std::string& args, const std::string& answers) {
    write("answers.txt", answers);
    return run("ask " + args, path("answers.txt"));
  }
};

TEST_F(AskCliTest, PipedAnswersAreWrittenIntoTheTaskFileWithItsComments) {
  std::string task = write("t.yaml", kTask);
  // s4 first (the best question), then s5; `?` shows the evidence, `skip`
  // leaves s6 for later, a bad answer is refused and asked again.
  CliResult r = ask(task + " --max 3",
                    "s1 s3\n"  // s4: s1 and s3 first
                    "?\n"      // s5: the evidence
                    "none\n"   // s5: nothing first
                    "skip\n"   // s6: not now
                    "s9\n"     // s4 required?: not an answer
                    "yes\n");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("1. What must be done before s4?"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("s1 before s5 in 3 of 3 demonstrations"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("refused: expected yes"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("3 answers recorded in " + task), std::string::npos) << r.out;

  std::string written = read_text(task);
  EXPECT_NE(written.find("# A task to ask about\nname: ask test   # kept as it is\n\n"),
            std::string::npos)
      << written;
  EXPECT_NE(written.find("# what was shown\n"), std::string::npos) << written;
  EXPECT_NE(written.find("preconditions:\n  s4: [s1, s3]\n  s5: []\n"), std::string::npos)
      << written;
  EXPECT_NE(written.find("required: [s4]\n"), std::string::npos) << written;
  // The file without the told facts is the file as it was.
  EXPECT_EQ(with_told_facts(written, ToldFacts{}, task), kTask);

  // explain and ask --format json read them: s4 and s5 are not asked again.
  CliResult json = run("ask " + task + " --format json");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  EXPECT_EQ(json.out.find("What must be done before s4?"), std::string::npos) << json.out;
  EXPECT_EQ(json.out.find("What must be done before s5?"), std::string::npos) << json.out;
  EXPECT_EQ(json.out.find("Is s4 needed every time?"), std::string::npos) << json.out;
  EXPECT_NE(json.out.find("What must be done before s6?"), std::string::npos) << json.out;
  CliResult explain = run("explain " + task);
  ASSERT_EQ(explain.exit_code, 0) << explain.err;
  EXPECT_NE(explain.out.find(
                "told by the teacher:\n  s4 needs s1 and s3 (told)\n"
                "  s5 needs nothing first (told)\n  s4 needed every time (told)\n"),
            std::string::npos)
      << explain.out;
  EXPECT_EQ(explain.out.find("s4 optional"), std::string::npos) << explain.out;
}

// x and y are never done together, in one place: "Are x and y
// alternatives?" answered yes (after skipping what comes before it) is
// written as alternatives: [[x, y]]; no, as not_alternatives.
TEST_F(AskCliTest, AnAlternativesAnswerIsWrittenIntoTheTaskFile) {
  const std::string choice =
      "# a choice\n"
      "demonstrations:\n"
      "  - a x c\n"
      "  - a y c\n"
      "  - a x c\n"
      "  - a y c\n"
      "  - a x c\n";
  for (const std::string word : {"yes", "no"}) {
    std::string task = write("choice.yaml", choice);
    CliResult list = run("ask " + task + " --list");
    ASSERT_EQ(list.exit_code, 0) << list.err;
    std::size_t at = list.out.find(". Are x and y alternatives?");
    ASSERT_NE(at, std::string::npos) << list.out;
    const std::size_t number =
        std::stoul(list.out.substr(list.out.rfind('\n', at) + 1, at));
    std::string answers;
    for (std::size_t i = 1; i < number; ++i) answers += "skip\n";
    CliResult r = ask(task + " --max 1", answers + "?\n" + word + "\n");
    ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
    EXPECT_NE(r.out.find("never two of them in one"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(word == "yes" ? "recorded: x or y (told)"
                                       : "recorded: x and y are not alternatives (told)"),
              std::string::npos)
        << r.out;
    const std::string written = read_text(task);
    EXPECT_EQ(written, choice + (word == "yes" ? "alternatives: [[x, y]]\n"
                                               : "not_alternatives: [[x, y]]\n"));
    CliResult json = run("ask " + task + " --format json");
    ASSERT_EQ(json.exit_code, 0) << json.err;
    EXPECT_EQ(json.out.find("alternatives?"), std::string::npos) << json.out;
  }
}

// Issue 36: a category the demonstrations leave undetermined is asked
// about, and the answer is written as a told fits/does_not_fit.
TEST_F(AskCliTest, ACategoryAnswerIsWrittenIntoTheTaskFile) {
  const std::string toys = test::kToysOfAnUndeterminedCategory;
  for (const std::string word : {"yes", "no"}) {
    std::string task = write("toys.yaml", toys);
    CliResult list = run("ask " + task + " --list");
    ASSERT_EQ(list.exit_code, 0) << list.err;
    std::size_t at = list.out.find(". Would blue_medium do as Clean's toy?");
    ASSERT_NE(at, std::string::npos) << list.out;
    const std::size_t number =
        std::stoul(list.out.substr(list.out.rfind('\n', at) + 1, at));
    std::string answers;
    for (std::size_t i = 1; i < number; ++i) answers += "skip\n";
    CliResult r = ask(task + " --max 1", answers + "?\n" + word + "\n");
    ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
    EXPECT_NE(r.out.find("(the values seen)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(word == "yes" ? "recorded: blue_medium would do as Clean's toy (told)"
                                       : "recorded: blue_medium would not do as Clean's toy "
                                         "(told)"),
              std::string::npos)
        << r.out;
    EXPECT_EQ(read_text(task), toys + (word == "yes" ? "fits:\n  Clean.toy: [blue_medium]\n"
                                                     : "does_not_fit:\n  Clean.toy: "
                                                       "[blue_medium]\n"));
    CliResult again = run("ask " + task + " --list");
    ASSERT_EQ(again.exit_code, 0) << again.err;
    EXPECT_EQ(again.out.find("Would blue_medium do"), std::string::npos) << again.out;
  }
}

TEST_F(AskCliTest, ACycleOrAnUnknownBehaviorIsRefusedAndAskedAgain) {
  std::string task = write("t.yaml", kTask);
  CliResult r = ask(task + " --max 2",
                    "s1, s3\n"   // s4 needs s1 and s3
                    "Open s4\n"  // s5: Open is s1's name
                    "quit\n");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("2 answers recorded"), std::string::npos) << r.out;
  EXPECT_NE(read_text(task).find("  s5: [s1, s4]\n"), std::string::npos)
      << read_text(task);

  // Skipped up to the question about s3 (its place in --list), where s5
  // would close a cycle (s4 needs s3, s5 needs s4).
  CliResult listed = run("ask " + task + " --list");
  ASSERT_EQ(listed.exit_code, 0) << listed.err;
  std::size_t place = listed.out.find(". What must be done before s3?");
  ASSERT_NE(place, std::string::npos) << listed.out;
  std::size_t line_start = listed.out.rfind('\n', place);
  line_start = line_start == std::string::npos ? 0 : line_start + 1;
  int number = std::stoi(listed.out.substr(line_start, place - line_start));
  std::string skips;
  for (int i = 1; i < number; ++i) skips += "skip\n";
  CliResult again = ask(task + " --max 1", skips + "s5\nnothing_like_this\ns1\n");
  ASSERT_EQ(again.exit_code, 0) << again.err << again.out;
  EXPECT_NE(again.out.find("What must be done before s3?"), std::string::npos)
      << again.out;
  EXPECT_NE(
      again.out.find("refused: the told preconditions close a cycle: s4 needs s3 needs "
                     "s5 needs s4"),
      std::string::npos)
      << again.out;
  EXPECT_NE(again.out.find("refused: unknown behavior 'nothing_like_this'"),
            std::string::npos)
      << again.out;
  EXPECT_NE(again.out.find("1 answer recorded"), std::string::npos) << again.out;
  EXPECT_NE(read_text(task).find("  s5: [s1, s4]\n  s3: [s1]\n"), std::string::npos)
      << read_text(task);
}

TEST_F(AskCliTest, CtrlDStopsAndTheAnswersSoFarAreKept) {
  std::string task = write("t.yaml", kTask);
  CliResult r = ask(task, "s1 s3\n");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("1 answer recorded in " + task), std::string::npos) << r.out;
  EXPECT_NE(read_text(task).find("  s4: [s1, s3]\n"), std::string::npos);
}

TEST_F(AskCliTest, APlainTextTaskNeedsToldFile) {
  std::string task = write("t.txt", "s1 s2 s3\ns2 s1 s3\n");
  CliResult r = ask(task, "none\n");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("give --told FILE to record answers for a LOG/MODEL"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.out.find("What must be done"), std::string::npos) << r.out;

  CliResult told = ask(task + " --told " + path("told.yaml") + " --max 1", "none\n");
  ASSERT_EQ(told.exit_code, 0) << told.err << told.out;
  std::string written = read_text(path("told.yaml"));
  EXPECT_EQ(parse_told_yaml(written, "told.yaml").size(), 1U) << written;
  EXPECT_EQ(read_text(task), "s1 s2 s3\ns2 s1 s3\n");

  // A task file written as one flow mapping cannot take the answers in place.
  std::string flow =
      write("flow.yaml", "# one flow mapping\n{demonstrations: [s1 s2, s2 s1]}\n");
  CliResult refused = ask(flow, "none\n");
  EXPECT_EQ(refused.exit_code, 2) << refused.out;
  EXPECT_NE(refused.err.find("top-level flow mapping"), std::string::npos) << refused.err;
  EXPECT_EQ(refused.out.find("What must be done"), std::string::npos) << refused.out;

  // A YAML task file of another name, read as one with --input-format yaml.
  std::string yaml = write("t.task", kTask);
  CliResult named = ask(yaml + " --input-format yaml --max 1", "s1 s3\n");
  ASSERT_EQ(named.exit_code, 0) << named.err << named.out;
  EXPECT_NE(read_text(yaml).find("preconditions:\n  s4: [s1, s3]\n"), std::string::npos);
}

TEST_F(AskCliTest, AnUnwritableFileIsAnErrorAndNothingIsHalfWritten) {
  std::string task = write("t.yaml", kTask);
  // The --told file's folder is missing, or is a file: the first answer
  // cannot be written (exit 2), and nothing is left behind.
  write("not_a_folder", "x\n");
  for (const std::string& told :
       {path("missing/told.yaml"), path("not_a_folder/told.yaml")}) {
    CliResult r = ask(task + " --told " + told, "s1 s3\nnone\n");
    EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
    EXPECT_NE(r.err.find(told), std::string::npos) << r.err;
    EXPECT_EQ(r.out.find("recorded:"), std::string::npos) << r.out;
  }
  EXPECT_FALSE(std::filesystem::exists(path("missing")));
  EXPECT_EQ(read_text(path("not_a_folder")), "x\n");
  EXPECT_EQ(read_text(task), kTask);
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir_)) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 5U);  // t.yaml, not_a_folder, answers.txt, out.txt, err.txt
}

TEST_F(AskCliTest, AModelFileNeedsToldFileToo) {
  std::string task = write("t.yaml", kTask);
  ASSERT_EQ(run("learn " + task + " -o " + path("m.json")).exit_code, 0);
  CliResult r = ask(path("m.json"), "none\n");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("give --told FILE to record answers for a LOG/MODEL"),
            std::string::npos)
      << r.err;
  CliResult told =
      ask(path("m.json") + " --told " + path("told.yaml") + " --max 1", "s1 s3\n");
  ASSERT_EQ(told.exit_code, 0) << told.err << told.out;
  EXPECT_EQ(read_text(path("told.yaml")), "preconditions:\n  s4: [s1, s3]\n");
  // The next session reads it back with --told: s4 is not asked again.
  CliResult next =
      run("ask " + path("m.json") + " --told " + path("told.yaml") + " --list");
  ASSERT_EQ(next.exit_code, 0) << next.err;
  EXPECT_EQ(next.out.find("What must be done before s4?"), std::string::npos) << next.out;
}

// The output of a program on a pseudo-terminal, read as it comes.
struct Terminal {
  int fd = -1;
  std::string seen;    // everything read
  std::size_t at = 0;  // past the last text waited for
};

// Reads until `text` shows past `terminal.at` (or 30 s pass), and moves
// `at` past it.
bool read_until(Terminal& terminal, const std::string& text) {
  const int fd = terminal.fd;
  std::string& seen = terminal.seen;
  auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (true) {
    std::size_t found = seen.find(text, terminal.at);
    if (found != std::string::npos) {
      terminal.at = found + text.size();
      return true;
    }
    if (std::chrono::steady_clock::now() > deadline) return false;
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 1000) <= 0) continue;
    char buffer[4096];
    ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n <= 0) return false;
    seen.append(buffer, static_cast<std::size_t>(n));
  }
}

TEST_F(AskCliTest, AtATerminalLibeditAsksAndRecords) {
  std::string task = write("t.yaml", kTask);
  int master = -1;
  pid_t child = ::forkpty(&master, nullptr, nullptr, nullptr);
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::execl(PRECON_BINARY, "precon", "ask", task.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  Terminal terminal;
  terminal.fd = master;
  const std::string& seen = terminal.seen;
  bool asked = read_until(terminal, "answer> ");
  if (asked) {
    // "Op" completed by Tab to "Open " (s1's name), then s3.
    std::string typed = "Op\ts3\r";
    (void)::write(master, typed.data(), typed.size());
  }
  bool recorded = asked && read_until(terminal, "recorded: ");
  // The next question's prompt: libedit reads again (the terminal raw).
  if (recorded) recorded = read_until(terminal, "answer> ");
  // quit, not Ctrl-D: a Ctrl-D typed before libedit has the terminal raw
  // again is the line discipline's end of file, lost when it switches.
  (void)::write(master, "quit\r", 5);
  bool ended = read_until(terminal, "recorded in ");
  if (!ended) ::kill(child, SIGKILL);  // a hang fails here, not at the timeout
  // What the program still writes (a sanitizer's report) goes into `seen`.
  if (ended) (void)read_until(terminal, "\x04 never printed");
  int status = 0;
  ::waitpid(child, &status, 0);
  ::close(master);
  ASSERT_TRUE(asked) << seen;
  ASSERT_TRUE(recorded) << seen;
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << seen;
  EXPECT_NE(seen.find("1 answer recorded"), std::string::npos) << seen;
  EXPECT_NE(read_text(task).find("  s4: [s1, s3]\n"), std::string::npos)
      << read_text(task);
}

}  // namespace
}  // namespace precon::test
