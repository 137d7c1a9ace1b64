// `precon interactive` with scripted input, and once under a pseudo-terminal.
#include <gtest/gtest.h>
#include <poll.h>
#include <pty.h>

#include "precon/task/demonstration.hpp"
#include "precon/tools/thesis.hpp"
#include "tests/child_process.hpp"
#include "tests/test_support.hpp"

namespace precon {
namespace {

using test::ChildProcess;

struct Session {
  int exit_code = -1;
  std::string out;
};

Session converse(const std::string& example, const std::vector<std::string>& lines) {
  ChildProcess child({"interactive", test::example_path(example)});
  for (const auto& line : lines) child.write_line(line);
  child.close_input();
  Session s;
  s.out = child.read_all();
  s.exit_code = child.wait();
  return s;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(Interactive, AcceptingEveryProposalPerformsTheTask) {
  Session s = converse("sim-7b", std::vector<std::string>(40, ""));
  EXPECT_EQ(s.exit_code, 0);
  EXPECT_TRUE(contains(s.out, "next: F(2)")) << s.out;
  EXPECT_TRUE(contains(s.out, "outcome: done")) << s.out;
}

TEST(Interactive, TheHelpersStepTypedInIsRecordedAndTheRobotCarriesOn) {
  // sim-1's thesis run: after 7 steps the helper adds one egg.
  std::vector<std::string> lines(7, "y");
  lines.push_back("E(1)");
  for (int i = 0; i < 10; ++i) lines.push_back("");
  Session s = converse("sim-1", lines);
  EXPECT_EQ(s.exit_code, 0);
  auto thesis =
      parse_thesis_scenario(test::read_text(test::example_path("sim-1")), "sim-1");
  std::string expected = format_steps(parse_steps(thesis.helper_output));
  // The summary marks helper steps in brackets.
  std::string marked = expected;
  marked.replace(marked.find("E(1) E(1)"), 9, "[E(1)] E(1)");
  EXPECT_TRUE(contains(s.out, marked)) << s.out;
  EXPECT_TRUE(contains(s.out, "helper did E(1)")) << s.out;
  EXPECT_TRUE(contains(s.out, "outcome: done")) << s.out;
}

TEST(Interactive, NoInputCrashesItAndStateHelpAndQuitWork) {
  std::vector<std::string> lines = {
      "state",
      "help",
      "?",
      "n",
      "(((",
      "E(",
      "E(0)",
      "E(1/0)",
      "+",
      "robot",
      "helper",
      "\x01\x02\x7f",
      std::string(10000, 'x'),
      "St(99999999999999999999)",
      "St(9223372036854775807) St(9223372036854775807)",
      "F(2)",
      "state",
      "quit",
  };
  Session s = converse("sim-1", lines);
  EXPECT_EQ(s.exit_code, 0);
  EXPECT_TRUE(contains(s.out, "in progress:")) << s.out;
  EXPECT_TRUE(contains(s.out, "Enter or y")) << s.out;
  EXPECT_TRUE(contains(s.out, "not understood")) << s.out;
  EXPECT_TRUE(contains(s.out, "helper did F(2)")) << s.out;
  EXPECT_TRUE(contains(s.out, "outcome: in_progress")) << s.out;
}

TEST(Interactive, EndOfInputQuitsCleanly) {
  Session s = converse("sim-4", {"y", "y"});
  EXPECT_EQ(s.exit_code, 0);
  EXPECT_TRUE(contains(s.out, "(end of input)")) << s.out;
}

TEST(Interactive, ADivergingStepIsExplainedAndEndsTheSession) {
  Session s = converse("sim-1", {"CC(2)", "y", "y"});
  EXPECT_EQ(s.exit_code, 0);
  EXPECT_TRUE(contains(s.out, "diverged: CC(2) fits no demonstration")) << s.out;
  EXPECT_TRUE(contains(s.out, "outcome: diverged")) << s.out;
}

TEST(Interactive, WorksUnderAPseudoTerminal) {
  int master = -1;
  pid_t pid = ::forkpty(&master, nullptr, nullptr, nullptr);
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::string binary = PRECON_BINARY;
    std::string command = "interactive";
    std::string path = test::example_path("sim-7b");
    char* argv[] = {binary.data(), command.data(), path.data(), nullptr};
    ::execv(binary.c_str(), argv);
    ::_exit(127);
  }
  std::string input = "state\nhelp\n";
  for (int i = 0; i < 40; ++i) input += "y\n";
  ASSERT_EQ(::write(master, input.data(), input.size()),
            static_cast<ssize_t>(input.size()));
  std::string out;
  char buffer[4096];
  // Reads until the child closes the terminal; the poll limit only turns a
  // hang into a failure.
  while (true) {
    pollfd fd{master, POLLIN, 0};
    int ready = ::poll(&fd, 1, 60000);
    ASSERT_GT(ready, 0) << "interactive hung; output so far:\n" << out;
    ssize_t n = ::read(master, buffer, sizeof buffer);
    if (n <= 0) break;  // EIO once the child has exited
    out.append(buffer, static_cast<std::size_t>(n));
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ::close(master);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << out;
  EXPECT_TRUE(contains(out, "next: F(2)")) << out;
  EXPECT_TRUE(contains(out, "> ")) << out;
  EXPECT_TRUE(contains(out, "outcome: done")) << out;
}

}  // namespace
}  // namespace precon
