// Sessions with a world through the commands (issue 36, item 4): run
// --helper with arguments and told states, run --format xes|csv|btcpp with
// the arguments, and interactive's next step with its arguments and its
// state lines (docs/cli.md, docs/parameters.md).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "tests/cli_support.hpp"
#include "tests/export_support.hpp"

namespace precon::session_world_cli_test {
namespace {

using nlohmann::json;

std::string future_work(const std::string& name) {
  return test::source_dir() + "/examples/future-work/" + name;
}

class SessionWorldCli : public test::CliTest {};

TEST_F(SessionWorldCli, AHelpersStepCarriesItsArgumentsAndWhatItSaw) {
  auto r = run("run " + future_work("toys-box-shelf.yaml") +
               " --world \"[duck box shelf]\" --helper \"1: [frog] Put(1, toy=frog, place=box)\"");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out,
            "with arguments: Open(1) Put(1, toy=frog, place=box) Put(1, toy=duck, "
            "place=box) Close(1)\n"
            "Open(1) [Put(1)] Put(1) Close(1)\n"
            "outcome: done (4 steps: 3 by the robot, 1 by the helper, in [brackets])\n");
  auto j = run("run " + future_work("toys-box-shelf.yaml") +
               " --world \"[duck box shelf]\" --helper \"1: Put(1, toy=duck, place=shelf)\""
               " --format json");
  ASSERT_EQ(j.exit_code, 0) << j.err;
  EXPECT_EQ(json::parse(j.out)["with_arguments"],
            json({"Open(1)", "Put(1, toy=duck, place=shelf)", "Close(1)"}));
}

TEST_F(SessionWorldCli, AHelpersValueOutsideWhatWasLearnedIsAWarning) {
  auto r = run("run " + future_work("blue-or-yellow-toy.yaml") +
               " --helper \"0: Find(1, toy=red_toy)\"");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string said = r.out + r.err;
  EXPECT_NE(said.find("helper step 1: Find's toy red_toy is not a toy that is blue or yellow"),
            std::string::npos)
      << said;
}

TEST_F(SessionWorldCli, AToldObjectTheTaskDoesNotDeclareIsAnError) {
  auto r = run("run " + future_work("toys-box-shelf.yaml") +
               " --helper \"1: [ghost] Put(1, toy=duck, place=box)\"");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown object 'ghost'"), std::string::npos) << r.err;
}

TEST_F(SessionWorldCli, TheBehaviorChoiceFollowsTheWorldInBothModes) {
  for (const char* mode : {"imitate", "generalize"}) {
    auto r = run("run " + future_work("sandwich-by-state.yaml") + " --mode " + mode +
                 " --world \"[fridge.ham=false]\"");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out.substr(0, r.out.find('\n')), "with arguments: Bread(1) Tuna(1) Close(1)")
        << mode;
  }
}

TEST_F(SessionWorldCli, TheExportsWriteTheArguments) {
  const std::string base =
      "run " + future_work("toys-box-shelf.yaml") + " --world \"[duck car box shelf]\"";
  auto csv = run(base + " --format csv");
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  EXPECT_NE(csv.out.find("precon:arguments"), std::string::npos) << csv.out;
  EXPECT_NE(csv.out.find("\"toy=car, place=shelf\""), std::string::npos) << csv.out;
  auto xes = run(base + " --format xes");
  ASSERT_EQ(xes.exit_code, 0) << xes.err;
  EXPECT_NE(xes.out.find("precon:arguments"), std::string::npos) << xes.out;
  auto bt = run(base + " --format btcpp");
  ASSERT_EQ(bt.exit_code, 0) << bt.err;
  EXPECT_NE(bt.out.find("<Step_Put name=\"Put away\" behavior=\"Put\" amount=\"1\" "
                        "toy=\"car\" place=\"shelf\"/>"),
            std::string::npos)
      << bt.out;
}

// The helper's steps of `run --format btcpp` are comments with their
// arguments (docs/interop.md), and the tree still loads as BehaviorTree.CPP
// 4.10's schema says.
TEST_F(SessionWorldCli, RunsBtcppTreeWritesAHelpersStepWithItsArguments) {
  auto bt = run("run " + future_work("toys-box-shelf.yaml") +
                " --world \"[duck box shelf]\" --helper \"1: [frog] Put(1, toy=frog, "
                "place=box)\" --format btcpp");
  ASSERT_EQ(bt.exit_code, 0) << bt.err;
  EXPECT_NE(bt.out.find("<!-- helper: Put(1, toy=frog, place=box) -->"), std::string::npos)
      << bt.out;
  EXPECT_NE(bt.out.find("toy=\"duck\" place=\"box\"/>"), std::string::npos) << bt.out;
  EXPECT_TRUE(test::btcpp_load_errors(bt.out).empty()) << bt.out;
  if (!test::have_xmllint()) GTEST_SKIP() << "xmllint (libxml2-utils) is not installed";
  std::string schema = test::btcpp_schema_with_actions(
      {{"Step_Put", {"amount", "behavior", "place", "toy"}}}, write("schema.xsd", ""));
  EXPECT_EQ(test::schema_errors(bt.out, schema, write("run", "")), "") << bt.out;
}

TEST_F(SessionWorldCli, InteractiveShowsTheArgumentsAndReadsWhatIsSeen) {
  std::string in = write("in.txt",
                         "y\n"
                         "[frog] Put(1, toy=frog, place=box)\n"
                         "[ghost]\n"
                         "y\ny\ny\n");
  auto r = run("interactive " + future_work("toys-box-shelf.yaml") +
                   " --world \"[duck car box shelf]\"",
               in);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("[2] next: Put(1, toy=car, place=shelf)  (Put away, 1)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("seen: [frog]\nhelper did Put(1, toy=frog, place=box)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("not recorded: unknown object 'ghost'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("with arguments: Open(1) [Put(1, toy=frog, place=box)] Put(1, "
                       "toy=car, place=shelf) Put(1, toy=duck, place=box) Close(1)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("outcome: done"), std::string::npos) << r.out;
}

TEST_F(SessionWorldCli, InteractiveWithoutParametersReadsNoStateLine) {
  std::string task = write("t.txt", "A B C\nA C B\n");
  std::string in = write("in.txt", "[a]\nquit\n");
  auto r = run("interactive " + task, in);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("not understood"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("what is seen now"), std::string::npos) << r.out;
  auto world = run("interactive " + task + " --world \"[a]\"", in);
  EXPECT_EQ(world.exit_code, 2);
}

}  // namespace
}  // namespace precon::session_world_cli_test
