// `precon interactive` with scripted input, and under a pseudo-terminal:
// typos, undo, divergence, line editing, Ctrl-C (issue 20, item 15).
#include <gtest/gtest.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <unistd.h>

#include "precon/task/demonstration.hpp"
#include "tests/child_process.hpp"
#include "tests/cli_support.hpp"
#include "tests/test_support.hpp"
#include "tools/thesis.hpp"

namespace precon {
namespace interactive_test {  // its own names in a unity build (CMakeLists.txt)
namespace {

using test::ChildProcess;

struct Session {
  int exit_code = -1;
  std::string out;
};

// `precon interactive TASK` given `lines` on its standard input.
Session converse_task(const std::string& task, const std::vector<std::string>& lines) {
  ChildProcess child({"interactive", task});
  for (const auto& line : lines) child.write_line(line);
  child.close_input();
  Session s;
  s.out = child.read_all();
  s.exit_code = child.wait();
  return s;
}

Session converse(const std::string& example, const std::vector<std::string>& lines) {
  return converse_task(test::example_path(example), lines);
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

// How many times `part` occurs in `text`.
std::size_t count(const std::string& text, const std::string& part) {
  std::size_t n = 0;
  for (std::size_t at = text.find(part); at != std::string::npos;
       at = text.find(part, at + part.size()))
    ++n;
  return n;
}

// The state blocks ("  done: ... outcome so far: ...") in order.
std::vector<std::string> states(const std::string& out) {
  std::vector<std::string> blocks;
  for (std::size_t at = out.find("  done: "); at != std::string::npos;
       at = out.find("  done: ", at + 1)) {
    std::size_t end = out.find("outcome so far: ", at);
    end = out.find('\n', end);
    blocks.push_back(out.substr(at, end - at));
  }
  return blocks;
}

TEST(Interactive, ADivergingStepIsExplainedAndOffersUndoOrGeneralize) {
  Session s = converse("sim-1", {"CC(2)", "y", "quit"});
  EXPECT_EQ(s.exit_code, 0);
  EXPECT_TRUE(contains(s.out, "diverged: CC(2) fits no demonstration")) << s.out;
  EXPECT_TRUE(contains(s.out,
                       "Type undo to take back helper step CC(2), generalize to "
                       "carry on in generalize mode"))
      << s.out;
  // Enter at the offer proposes nothing and ends nothing.
  EXPECT_TRUE(contains(s.out, "there is no proposed step")) << s.out;
  EXPECT_TRUE(contains(s.out, "outcome: diverged")) << s.out;
}

TEST(Interactive, UndoAfterADivergenceCarriesOnAsBefore) {
  std::vector<std::string> lines = {"CC(2)", "undo"};
  for (int i = 0; i < 20; ++i) lines.push_back("");
  Session s = converse("sim-1", lines);
  EXPECT_EQ(s.exit_code, 0);
  EXPECT_TRUE(contains(s.out, "undone: helper step CC(2)")) << s.out;
  EXPECT_TRUE(contains(s.out, "outcome: done")) << s.out;
  // The helper's step is gone from the sequence.
  EXPECT_FALSE(contains(s.out, "[CC(2)]")) << s.out;
}

TEST(Interactive, GeneralizeAfterADivergenceCarriesOnInGeneralizeMode) {
  // sim-3's demonstrations differ in order; imitate follows one of them.
  std::vector<std::string> lines = {"Sa(1)", "generalize"};
  for (int i = 0; i < 30; ++i) lines.push_back("");
  Session s = converse("sim-3", lines);
  EXPECT_EQ(s.exit_code, 0);
  if (contains(s.out, "diverged: Sa(1)")) {
    EXPECT_TRUE(contains(s.out, "carrying on in generalize mode")) << s.out;
    EXPECT_FALSE(contains(s.out, "diverged in generalize mode too")) << s.out;
    EXPECT_TRUE(contains(s.out, "outcome: done")) << s.out;
  } else {
    ADD_FAILURE() << "Sa(1) first was expected to diverge in imitate mode:\n" << s.out;
  }
}

// The session's end: "with arguments: ..." (a task with parameters), its
// steps and its outcome, as `precon run` prints them.
std::string summary_of(const std::string& out) {
  const std::size_t at = out.rfind("with arguments: ");
  return at == std::string::npos ? "" : out.substr(at);
}

std::string run_output(const std::vector<std::string>& args) {
  ChildProcess child(args);
  child.close_input();
  std::string out = child.read_all();
  EXPECT_EQ(child.wait(), 0) << out;
  return out;
}

// A task with parameters in generalize mode (issue 36): the session's
// parameters and every policy come from one LearnedTask, learned once.
// Accepting every proposal performs what `precon run` performs with the
// same seed (its policy and parameters share a LearnedTask too), arguments
// and all; so does the generalize command before the first step (the same
// steps, none, placed by the generalize policy).
TEST(Interactive, WithParametersGeneralizeModePerformsWhatRunPerforms) {
  for (const char* name : {"toys-box-shelf.yaml", "blue-or-yellow-toy.yaml"}) {
    const std::string task = test::source_dir() + "/examples/future-work/" + name;
    for (const char* seed : {"0", "1", "2"}) {
      SCOPED_TRACE(std::string(name) + " seed " + seed);
      const std::string expected =
          run_output({"run", task, "--mode", "generalize", "--seed", seed});
      ASSERT_TRUE(contains(expected, "outcome: done")) << expected;
      for (bool command : {false, true}) {
        std::vector<std::string> args = {"interactive", task, "--seed", seed};
        if (!command) args.insert(args.end(), {"--mode", "generalize"});
        ChildProcess child(args);
        if (command) child.write_line("generalize");
        for (int i = 0; i < 40; ++i) child.write_line("");
        child.close_input();
        const std::string out = child.read_all();
        EXPECT_EQ(child.wait(), 0) << out;
        EXPECT_EQ(contains(out, "carrying on in generalize mode"), command) << out;
        EXPECT_EQ(summary_of(out), expected) << out;
      }
    }
  }
}

TEST(Interactive, TyposAreQuestionsAndNeverRecordedAsSteps) {
  Session s = converse("sim-1", {"hlep", "undo", "bso", "bso(1)", "F(2) frob", "Quit"});
  EXPECT_EQ(s.exit_code, 0);
  EXPECT_TRUE(contains(s.out, "unknown command or behavior 'hlep' — did you mean help?"))
      << s.out;
  EXPECT_TRUE(contains(s.out, "nothing to undo")) << s.out;
  EXPECT_TRUE(contains(s.out, "unknown command or behavior 'bso' — did you mean BSo?"))
      << s.out;
  EXPECT_TRUE(contains(s.out, "unknown command or behavior 'frob'")) << s.out;
  // Nothing was recorded: not even the F(2) of the line with a typo.
  EXPECT_FALSE(contains(s.out, "\nhelper did ")) << s.out;
  EXPECT_TRUE(contains(s.out, "outcome: in_progress")) << s.out;
  EXPECT_FALSE(contains(s.out, "warning: ")) << s.out;
}

// The tea task of issue 34: behaviors of its own, none named E or F.
class InteractiveTea : public test::TempDirTest {
 protected:
  std::string tea() const {
    return write("tea.yaml",
                 "name: making tea\n"
                 "threshold: 0.5\n"
                 "behaviors:\n"
                 "  Bo: {name: Boil water, amounts: [1], unit: kettle}\n"
                 "  T:  {name: Add tea bag, amounts: [1], unit: bag}\n"
                 "  P:  {name: Pour water, amounts: [0.5, 1], unit: cup}\n"
                 "  W:  {name: Wait, amounts: [1, 2], unit: minute}\n"
                 "  R:  {name: Remove tea bag, amounts: [1], unit: bag}\n"
                 "  M:  {name: Add milk, amounts: [1], unit: splash}\n"
                 "  Su: {name: Add sugar, amounts: [1], unit: spoon}\n"
                 "  L:  {name: Add lemon, amounts: [1], unit: slice}\n"
                 "demonstrations:\n"
                 "  - Bo T P W(1) W(1) W(1) R M Su\n"
                 "  - T Bo P W(2) W(1) R Su M\n"
                 "  - Bo T P(0.5) P(0.5) W(1) W(2) R Su Su\n"
                 "  - Bo T P W(2) W(1) R M\n"
                 "  - T Bo P W(1) W(1) W(1) R L Su\n");
  }
};

// "help run", "quit now": a command with a word after it is answered as
// that command's misuse, never "did you mean help?" (issue 34, item 9).
TEST_F(InteractiveTea, ACommandWithAnExtraWordSaysItTakesNone) {
  Session s = converse_task(tea(), {"help run", "quit now", "undo it", "Bo"});
  EXPECT_EQ(s.exit_code, 0);
  EXPECT_FALSE(contains(s.out, "did you mean")) << s.out;
  EXPECT_TRUE(contains(s.out, "'help' takes no word after it; the commands:\n  Enter or y"))
      << s.out;
  EXPECT_TRUE(contains(s.out, "'quit' takes no word after it; nothing done")) << s.out;
  EXPECT_TRUE(contains(s.out, "'undo' takes no word after it; nothing done")) << s.out;
  // "quit now" did not quit: the step after it is recorded.
  EXPECT_TRUE(contains(s.out, "helper did Bo(1)")) << s.out;
}

// The help's examples are steps of the task at hand, not the cookie task's
// E(1) and F(2) (issue 34, item 9).
TEST_F(InteractiveTea, TheHelpShowsExamplesOfThisTasksBehaviors) {
  Session s = converse_task(tea(), {"help"});
  EXPECT_EQ(s.exit_code, 0);
  EXPECT_TRUE(contains(s.out, "(several steps: Bo(1) T(1))")) << s.out;
  EXPECT_TRUE(contains(s.out, "  robot T(1) ")) << s.out;
  EXPECT_FALSE(contains(s.out, "E(1)")) << s.out;
  EXPECT_FALSE(contains(s.out, "F(")) << s.out;
}

TEST(Interactive, UndoRestoresTheStateBeforeTheStepExactly) {
  // A robot step, a helper step that changes the plan, a partial helper step.
  Session s =
      converse("sim-1", {"y", "state", "E(1)", "undo", "state", "y", "state", "undo",
                         "state", "F(1)", "undo", "undo", "state", "quit"});
  EXPECT_EQ(s.exit_code, 0);
  std::vector<std::string> blocks = states(s.out);
  ASSERT_EQ(blocks.size(), 5u) << s.out;
  EXPECT_EQ(blocks[1], blocks[0]);  // E(1) undone
  EXPECT_EQ(blocks[3], blocks[0]);  // the robot's second step undone
  EXPECT_NE(blocks[2], blocks[0]);
  EXPECT_TRUE(contains(blocks[4], "steps: (none yet)")) << blocks[4];
  EXPECT_TRUE(contains(s.out, "undone: robot step")) << s.out;
  EXPECT_TRUE(contains(s.out, "undone: helper step E(1)")) << s.out;
}

TEST(Interactive, CtrlCPrintsTheSummaryAndExits130) {
  ChildProcess child({"interactive", test::example_path("sim-1")});
  child.write_line("y");
  std::string line;
  std::string out;
  // Waits for the second proposal, so that the signal finds it reading.
  while (child.read_line(line)) {
    out += line + "\n";
    if (contains(line, "[2] next:")) break;
  }
  ASSERT_TRUE(contains(out, "[2] next:")) << out;
  ::usleep(100000);
  ::kill(child.pid(), SIGINT);
  out += child.read_all();
  int code = child.wait();
  EXPECT_EQ(code, 130) << out;
  EXPECT_TRUE(contains(out, "(interrupted)")) << out;
  EXPECT_TRUE(contains(out, "outcome: in_progress")) << out;
  EXPECT_TRUE(contains(out, "F(2)")) << out;
}

TEST(Interactive, AnEndlessLineIsRefusedAndTheSessionGoesOn) {
  Session s = converse("sim-1", {std::string(200000, 'x'), "y", "quit"});
  EXPECT_EQ(s.exit_code, 0);
  EXPECT_TRUE(contains(s.out, "a line of more than 65536 bytes")) << s.out;
  EXPECT_TRUE(contains(s.out, "robot did F(2)")) << s.out;
}

// precon interactive under a pseudo-terminal, one line at a time.
class Terminal {
 public:
  explicit Terminal(const std::string& example) {
    pid_ = ::forkpty(&master_, nullptr, nullptr, nullptr);
    if (pid_ == 0) {
      std::string binary = PRECON_BINARY;
      std::string command = "interactive";
      std::string path = test::example_path(example);
      char* argv[] = {binary.data(), command.data(), path.data(), nullptr};
      ::execv(binary.c_str(), argv);
      ::_exit(127);
    }
  }
  Terminal(const Terminal&) = delete;
  Terminal& operator=(const Terminal&) = delete;
  ~Terminal() {
    if (pid_ > 0 && !waited_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    if (master_ >= 0) ::close(master_);
  }

  [[nodiscard]] bool started() const { return pid_ > 0; }

  // Reads until `part` appears after what was already expected (false after
  // 30 s or at the end).
  bool expect(const std::string& part) {
    while (out_.find(part, mark_) == std::string::npos) {
      if (!read_some(30000)) return false;
    }
    mark_ = out_.find(part, mark_) + part.size();
    return true;
  }

  void type(const std::string& keys) {
    ASSERT_EQ(::write(master_, keys.data(), keys.size()),
              static_cast<ssize_t>(keys.size()));
  }

  // Everything until the program closes the terminal; its exit code.
  int finish() {
    while (read_some(30000)) {
    }
    int status = 0;
    ::waitpid(pid_, &status, 0);
    waited_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  [[nodiscard]] const std::string& out() const { return out_; }

 private:
  bool read_some(int timeout_ms) {
    pollfd fd{master_, POLLIN, 0};
    if (::poll(&fd, 1, timeout_ms) <= 0) return false;
    char buffer[4096];
    ssize_t n = ::read(master_, buffer, sizeof buffer);
    if (n <= 0) return false;  // EIO once the child has exited
    out_.append(buffer, static_cast<std::size_t>(n));
    return true;
  }

  int master_ = -1;
  pid_t pid_ = -1;
  bool waited_ = false;
  std::string out_;
  std::size_t mark_ = 0;
};

TEST(Interactive, ArrowKeysEditTheLineAndRecallTheHistory) {
  Terminal t("sim-1");
  ASSERT_TRUE(t.started());
  ASSERT_TRUE(t.expect("> ")) << t.out();
  // "tate", four times left, "s": the line is "state", no escape codes.
  t.type("tate\x1b[D\x1b[D\x1b[D\x1b[Ds\r");
  ASSERT_TRUE(t.expect("outcome so far: in_progress")) << t.out();
  ASSERT_TRUE(t.expect("> ")) << t.out();
  // Arrow up brings "state" back.
  t.type("\x1b[A\r");
  ASSERT_TRUE(t.expect("outcome so far: in_progress")) << t.out();
  ASSERT_TRUE(t.expect("> ")) << t.out();
  t.type("quit\r");
  EXPECT_EQ(t.finish(), 0) << t.out();
  EXPECT_FALSE(contains(t.out(), "unknown command")) << t.out();
  EXPECT_FALSE(contains(t.out(), "not understood")) << t.out();
}

TEST(Interactive, CtrlCAtATerminalPrintsTheSummary) {
  Terminal t("sim-1");
  ASSERT_TRUE(t.started());
  ASSERT_TRUE(t.expect("> ")) << t.out();
  t.type("\r");
  ASSERT_TRUE(t.expect("robot did F(2)")) << t.out();
  ASSERT_TRUE(t.expect("> ")) << t.out();
  t.type("\x03");  // the terminal's interrupt character: SIGINT
  int code = t.finish();
  EXPECT_EQ(code, 130) << t.out();
  EXPECT_TRUE(contains(t.out(), "(interrupted)")) << t.out();
  EXPECT_TRUE(contains(t.out(), "outcome: in_progress")) << t.out();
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
}  // namespace interactive_test
}  // namespace precon
