// The precon program, run as a separate process the way users run it.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "formats/model_file/model_file_detail.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/learn/model.hpp"
#include "tests/cli_support.hpp"
#include "tests/test_support.hpp"

namespace precon {
namespace {

namespace fs = std::filesystem;

using Result = test::CliResult;

class Cli : public test::CliTest {};

TEST_F(Cli, RunPrintsTheSequenceAndOutcome) {
  Result r = run("run " + example("sim-7b"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("F(2) F(0.5)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("outcome: done"), std::string::npos) << r.out;
}

// `precon help` and `precon help CMD` answer; a typo of a command or flag
// gets the nearest name (issue 20, item 19).
TEST_F(Cli, HelpAnswersAndTyposGetTheNearestName) {
  auto all = run("help");
  EXPECT_EQ(all.exit_code, 0) << all.err;
  EXPECT_NE(all.out.find("explain"), std::string::npos);
  auto one = run("help run");
  EXPECT_EQ(one.exit_code, 0) << one.err;
  EXPECT_NE(one.out.find("--seed"), std::string::npos);
  auto typo = run("explian " + example("sim-3"));
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_EQ(typo.out, "");
  EXPECT_NE(typo.err.find("unknown command 'explian'; did you mean 'explain'?"),
            std::string::npos)
      << typo.err;
  // "precon --hlep" is a typo of --help, not a missing command (issue 34).
  auto program_flag = run("--hlep");
  EXPECT_EQ(program_flag.exit_code, 2);
  EXPECT_NE(program_flag.err.find("unknown flag '--hlep'; did you mean '--help'?"),
            std::string::npos)
      << program_flag.err;
  // "precon help help" explains help instead of calling help a command.
  auto help_help = run("help help");
  EXPECT_EQ(help_help.exit_code, 0) << help_help.err;
  EXPECT_NE(help_help.out.find("precon help COMMAND"), std::string::npos) << help_help.out;
  auto flag = run("run " + example("sim-3") + " --sed 3");
  EXPECT_EQ(flag.exit_code, 2);
  EXPECT_NE(flag.err.find(
                "unknown flag '--sed'; did you mean '--seed'? (see 'precon run --help')"),
            std::string::npos)
      << flag.err;
}

TEST_F(Cli, RunMarksHelperStepsAndTakesEveryHelperFlag) {
  Result r = run("run " + example("sim-4") + " --helper '0: CC(2)' --helper '5: B(1)'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.substr(0, r.out.find('\n')),
            "[CC(2)] F(2) Sa(1) BSo(1) BSu(1) [B(1)] B(1) E(2) V(1) Su(0.5)");
}

TEST_F(Cli, RunJsonHasTheDocumentedKeys) {
  Result r = run("run " + example("sim-1") + " --helper '7: E(1)' --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["outcome"], "done");
  ASSERT_EQ(j["steps"].size(), 10u);
  EXPECT_EQ(j["steps"][0],
            (nlohmann::json{{"behavior", "F"}, {"amount", 2}, {"actor", "robot"}}));
  EXPECT_EQ(j["steps"][5]["amount"], 0.5);
  EXPECT_EQ(j["steps"][7]["actor"], "helper");
  EXPECT_TRUE(j["warnings"].is_array());
}

// Activity names mapped to IDs are shown in every output: the text legend,
// and "names" in JSON (issue 18); a task of plain IDs has neither.
TEST_F(Cli, JsonOutputsNameTheBehaviorsMappedFromActivityNames) {
  std::string log = write("named.csv",
                          "case:concept:name,concept:name\n1,Add Flour\n1,Stir it\n"
                          "2,Add Flour\n2,Stir it\n");
  const nlohmann::json names = {{"Add_20Flour", "Add Flour"}, {"Stir_20it", "Stir it"}};
  for (const char* command : {"run", "explain", "simulate --trials 3", "eval"}) {
    Result r = run(std::string(command) + " " + log + " --format json");
    ASSERT_EQ(r.exit_code, 0) << command << ": " << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["names"], names) << command;
    Result plain = run(std::string(command) + " " + example("sim-1") + " --format json");
    ASSERT_EQ(plain.exit_code, 0) << command << ": " << plain.err;
    EXPECT_FALSE(nlohmann::json::parse(plain.out).contains("names")) << command;
  }
  Result text = run("run " + log);
  EXPECT_NE(text.out.find("names: Add_20Flour = \"Add Flour\", Stir_20it = \"Stir it\""),
            std::string::npos)
      << text.out;
}

TEST_F(Cli, RunReportsDivergenceClearly) {
  Result r = run("run " + example("sim-4") + " --helper '0: E(2)' --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["outcome"], "diverged");
  EXPECT_NE(j["divergence"]["message"].get<std::string>().find("E(2)"),
            std::string::npos);
  // Step numbers count from 1 in JSON as in text: step 1 is steps[0].
  EXPECT_EQ(j["divergence"]["step"], 1);
  EXPECT_EQ(j["steps"][0]["behavior"], "E");
  EXPECT_EQ(j["steps"][0]["actor"], "helper");
  Result text = run("run " + example("sim-4") + " --helper '0: E(2)'");
  EXPECT_NE(text.out.find("diverged at step 1: E(2) fits no demonstration"),
            std::string::npos)
      << text.out;
}

TEST_F(Cli, ADivergenceLaterInTheRunHasTheStepNumberOfItsStep) {
  Result r = run("run " + example("sim-4") + " --helper '3: E(2)' --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["outcome"], "diverged");
  int step = j["divergence"]["step"].get<int>();
  ASSERT_GE(step, 1);
  ASSERT_LE(step, static_cast<int>(j["steps"].size()));
  EXPECT_EQ(j["steps"][step - 1]["actor"], "helper");
  Result text = run("run " + example("sim-4") + " --helper '3: E(2)'");
  EXPECT_NE(text.out.find("diverged at step " + std::to_string(step) + ":"),
            std::string::npos)
      << text.out;
}

// check --file reads lines as every other reader does: a byte-order mark is
// skipped and a lone CR ends a line (issue 20, item 14).
TEST_F(Cli, CheckFileTakesAByteOrderMarkAndCrLineEnds) {
  std::string lines[] = {"F(2) Sa(1)", "E(2)", "F(2) Sa(1) BSo(1)"};
  std::string lf, cr, crlf;
  for (const auto& l : lines) {
    lf += l + "\n";
    cr += l + "\r";
    crlf += l + "\r\n";
  }
  Result plain = run("check " + example("sim-1") + " --file " + write("lf.txt", lf) +
                     " --format json");
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  for (const auto& [name, text] :
       {std::pair<std::string, std::string>{"bom.txt", "\xEF\xBB\xBF" + lf},
        {"cr.txt", cr},
        {"bom-cr.txt", "\xEF\xBB\xBF" + cr},
        {"crlf.txt", crlf}}) {
    Result r = run("check " + example("sim-1") + " --file " + write(name, text) +
                   " --format json");
    EXPECT_EQ(r.exit_code, 0) << name << ": " << r.err;
    EXPECT_EQ(r.out, plain.out) << name;
    Result piped =
        run("check " + example("sim-1") + " --file - --format json", path(name));
    EXPECT_EQ(piped.out, plain.out) << name << " on stdin";
  }
}

// With a catalogue, a step it does not allow is an input error at every
// front end that takes steps: a typo is never checked or recorded as a step
// (issue 34, item 2).
const char kCatalogueTask[] =
    "behaviors:\n"
    "  Br: {name: Lay bread slice, amounts: [1], unit: slice}\n"
    "  Ch: {name: Add cheese, amounts: [1, 2], unit: slice}\n"
    "demonstrations:\n"
    "  - Br Ch Br\n"
    "  - Br Ch(2) Br\n";

TEST_F(Cli, StepsTheCatalogueDoesNotAllowAreErrorsWhereTheyAre) {
  std::string task = write("task.yaml", kCatalogueTask);
  Result file = run("check " + task + " --file " +
                    write("steps.txt", "Br Ch Br\n# a comment\nBr Ch(3) Br\n"));
  EXPECT_EQ(file.exit_code, 2);
  EXPECT_EQ(file.out, "");
  EXPECT_EQ(file.err, path("steps.txt") +
                          ":3:4: behavior 'Ch' cannot do 3 in one step (allowed: 1, 2)\n");
  Result unknown = run("check " + task + " 'Br Qq Br' --mode generalize");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_EQ(unknown.err,
            "STEPS:1:4: unknown behavior 'Qq' (the catalogue has: Br, Ch)\n");
  Result helper = run("run " + task + " --helper '2: Ch(3)'");
  EXPECT_EQ(helper.exit_code, 2);
  EXPECT_EQ(helper.err,
            "--helper \"2: Ch(3)\": behavior 'Ch' cannot do 3 in one step (allowed: 1, "
            "2)\n");
  // interactive says so, records nothing of the line and goes on.
  Result talk = run("interactive " + task,
                    write("talk.txt", "Br\nBr Ch(3)\nCh(2)\nquit\n"));
  EXPECT_EQ(talk.exit_code, 0) << talk.err;
  EXPECT_NE(talk.out.find("not recorded: behavior 'Ch' cannot do 3 in one step "
                          "(allowed: 1, 2); nothing of the line is recorded"),
            std::string::npos)
      << talk.out;
  EXPECT_NE(talk.out.find("[Br(1)] [Ch(2)]"), std::string::npos) << talk.out;
  // serve answers an error, records nothing, and takes the next request.
  Result serve = run("serve " + task,
                     write("requests.txt",
                           "{\"op\": \"record\", \"step\": \"Qq\", \"actor\": "
                           "\"helper\"}\n"
                           "{\"op\": \"record\", \"step\": {\"behavior\": \"Ch\", "
                           "\"amount\": 3}, \"actor\": \"helper\"}\n"
                           "{\"op\": \"check\", \"steps\": \"Br Ch(3)\"}\n"
                           "{\"op\": \"state\"}\n"));
  EXPECT_EQ(serve.exit_code, 0) << serve.err;
  std::istringstream replies(serve.out);
  std::vector<nlohmann::json> answers;
  for (std::string line; std::getline(replies, line);)
    answers.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(answers.size(), 4u) << serve.out;
  EXPECT_EQ(answers[0]["error"],
            "\"step\": unknown behavior 'Qq' (the catalogue has: Br, Ch)");
  EXPECT_EQ(answers[1]["error"],
            "\"step\": behavior 'Ch' cannot do 3 in one step (allowed: 1, 2)");
  EXPECT_EQ(answers[2]["error"],
            "\"steps\": behavior 'Ch' cannot do 3 in one step (allowed: 1, 2)");
  EXPECT_EQ(answers[3]["steps"], nlohmann::json::array());
}

// Without a catalogue, the demonstrations are all that is known of the
// amounts: one they never did is a note on stderr, once, and the command
// goes on as before.
TEST_F(Cli, WithoutACatalogueAnAmountNeverDemonstratedIsANote) {
  std::string task = write("task.txt", "Br Ch Br\nBr Ch(2) Br\n");
  const std::string said =
      "Ch(3): the demonstrations did Ch only in steps of 1, 2; the task declares no "
      "catalogue (behaviors:), so Ch(3) is taken as given\n";
  Result check = run("check " + task + " 'Br Ch(3) Br'");
  EXPECT_EQ(check.exit_code, 0) << check.err;
  EXPECT_EQ(check.err, "precon check: note: STEPS:1:4: " + said);
  EXPECT_NE(check.out.find("consistent"), std::string::npos) << check.out;
  Result file = run("check " + task + " --file " +
                    write("steps.txt", "Br Ch(3) Br\nBr Ch Br\n Br Ch(3) Br\n"));
  EXPECT_EQ(file.exit_code, 0) << file.err;
  EXPECT_EQ(file.err, "precon check: note: " + path("steps.txt") + ":1:4: " + said);
  EXPECT_NE(file.out.find("line 3: "), std::string::npos) << file.out;
  Result helper = run("run " + task + " --helper '1: Ch(3)'");
  EXPECT_EQ(helper.exit_code, 0) << helper.err;
  EXPECT_EQ(helper.err, "precon run: note: --helper \"1: Ch(3)\": " + said);
  EXPECT_NE(helper.out.find("[Ch(3)]"), std::string::npos) << helper.out;
  Result talk = run("interactive " + task, write("talk.txt", "Br\nCh(3)\nquit\n"));
  EXPECT_EQ(talk.exit_code, 0) << talk.err;
  EXPECT_NE(talk.out.find("note: " + said + "helper did Ch(3)"), std::string::npos)
      << talk.out;
  Result serve = run("serve " + task,
                     write("requests.txt",
                           "{\"op\": \"record\", \"step\": \"Ch(3)\", \"actor\": "
                           "\"helper\"}\n"));
  auto reply = nlohmann::json::parse(serve.out);
  EXPECT_EQ(reply["ok"], true) << serve.out;
  EXPECT_EQ(reply["note"], said.substr(0, said.size() - 1));
}

TEST_F(Cli, SimulateRatesAreAlwaysNumbers) {
  Result r = run("simulate " + example("sim-1") +
                 " --trials 2 --helper-rate 1/3 --partial-rate 0.5 --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["helper_rate"].is_number()) << j["helper_rate"];
  EXPECT_NEAR(j["helper_rate"].get<double>(), 1.0 / 3.0, 1e-15);
  EXPECT_EQ(j["partial_rate"], 0.5);
}

TEST_F(Cli, ConstraintFlagsInImitateModeAreWarnedAbout) {
  for (std::string command : {"run", "check"}) {
    std::string steps = command == "check" ? " 'F(2)'" : "";
    Result plain = run(command + " " + example("sim-1") + steps);
    Result flagged =
        run(command + " " + example("sim-1") + steps + " --order-support 0.8");
    ASSERT_EQ(flagged.exit_code, plain.exit_code) << flagged.err;
    EXPECT_EQ(flagged.out, plain.out);
    EXPECT_EQ(plain.err, "");
    EXPECT_NE(flagged.err.find("warning: --order-support has no effect in imitate mode"),
              std::string::npos)
        << command << ": " << flagged.err;
    Result generalize = run(command + " " + example("sim-1") + steps +
                            " --mode generalize --order-support 0.8");
    EXPECT_EQ(generalize.err.find("warning"), std::string::npos) << generalize.err;
  }
}

// An enumerated flag takes its spellings only: not the number of the enum it
// is parsed into, nor a spelling another command offers; the message lists
// what it takes (CLI11's, as for any choice).
TEST_F(Cli, EnumeratedFlagsTakeTheirSpellingsOnly) {
  std::string task = example("sim-1");
  struct Bad {
    std::string args;
    std::string error;
  };
  for (const Bad& bad : std::vector<Bad>{
           {"run " + task + " --format 1",
            "--format: 1 not in {text,json,xes,csv,btcpp}"},
           {"run " + task + " --format decl",
            "--format: decl not in {text,json,xes,csv,btcpp}"},
           {"explain " + task + " --format xes", "--format: xes not in {text,json,decl}"},
           {"graph " + task + " --format 0",
            "--format: 0 not in {text,json,dot,svg,png,btcpp}"},
           {"run " + task + " --mode 1", "--mode: 1 not in {imitate,generalize}"},
           {"check " + task + " 'F(2)' --mode Imitate",
            "--mode: Imitate not in {imitate,generalize}"},
           {"simulate " + task + " --helper-choice 0",
            "--helper-choice: 0 not in {any,robot}"},
           {"run " + task + " --lifecycle 2",
            "--lifecycle: 2 not in {start,complete,all}"},
           {"run " + task + " --input-format 1",
            "--input-format: 1 not in {automatic,text,yaml,xes,csv,intervals}"}}) {
    Result r = run(bad.args);
    EXPECT_EQ(r.exit_code, 2) << bad.args;
    EXPECT_EQ(r.out, "") << bad.args;
    EXPECT_NE(r.err.find(bad.error), std::string::npos) << bad.args << ": " << r.err;
  }
  // Each spelling reaches its value: the outputs differ as the values do.
  Result text = run("run " + task + " --format text");
  Result json = run("run " + task + " --format json --mode generalize");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  ASSERT_EQ(json.exit_code, 0) << json.err;
  EXPECT_EQ(text.out, run("run " + task).out);
  EXPECT_EQ(nlohmann::json::parse(json.out)["mode"], "generalize");
}

// --order-support and --confidence are one group, under its own heading in
// every command that has them, and still flags of the command (a typo of one
// gets the nearest; a bad value is the parser's message).
TEST_F(Cli, TheConstraintOptionsAreOneGroup) {
  for (std::string command :
       {"run", "serve", "interactive", "web", "graph", "explain", "check", "eval"}) {
    Result help = run(command + " --help");
    ASSERT_EQ(help.exit_code, 0) << command;
    std::size_t heading = help.out.find("\nConstraint options:\n");
    ASSERT_NE(heading, std::string::npos) << command << ": " << help.out;
    EXPECT_GT(help.out.find("--order-support", heading), heading) << command;
    EXPECT_GT(help.out.find("--confidence", heading), heading) << command;
    EXPECT_EQ(help.out.find("--order-support"), help.out.find("--order-support", heading))
        << command << ": listed once, in the group";
  }
  Result typo = run("explain " + example("sim-1") + " --confidense 0.5");
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_NE(typo.err.find("unknown flag '--confidense'; did you mean '--confidence'?"),
            std::string::npos)
      << typo.err;
  Result bad = run("explain " + example("sim-1") + " --confidence 2");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.out, "");
  EXPECT_EQ(bad.err,
            "precon: --confidence: expected a probability C with 0 < C <= 1 (such as "
            "0.95 or 19/20), got '2'\n");
}

TEST_F(Cli, AModelWithEveryBehaviorDroppedIsWarnedAbout) {
  std::string task = write(
      "nothing.yaml", "threshold: 1\ndemonstrations:\n  - A(1) B(1)\n  - C(1) D(1)\n");
  for (std::string command : {"run", "explain"}) {
    Result r = run(command + " " + task);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("warning: every behavior was dropped as irrelevant"),
              std::string::npos)
        << command << ": " << r.err;
  }
  Result kept = run("run " + example("sim-1"));
  EXPECT_EQ(kept.err.find("warning"), std::string::npos) << kept.err;
}

TEST_F(Cli, DifferentSeedsReachDifferentValidSequences) {
  std::set<std::string> seen;
  for (int seed = 0; seed < 12; ++seed) {
    seen.insert(
        run("run " + example("robot-2a") + " --seed " + std::to_string(seed)).out);
  }
  EXPECT_EQ(seen.size(), 3u);
  EXPECT_EQ(run("run " + example("robot-2a") + " --seed 5").out,
            run("run " + example("robot-2a") + " --seed 5").out);
}

TEST_F(Cli, PlainTextTasksWork) {
  std::string task = write("demos.txt", "# Chapter 3\na b c d\nc a d b\nc d b a\n");
  Result r = run("run " + task);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("c(1) ", 0), 0u) << r.out;
}

TEST_F(Cli, LearnWritesAModelThatEveryCommandAcceptsWithIdenticalResults) {
  std::string model = path("model.json");
  Result learned = run("learn " + example("sim-7a") + " -o " + model);
  ASSERT_EQ(learned.exit_code, 0) << learned.err;
  auto j = nlohmann::json::parse(test::read_text(model));
  EXPECT_EQ(j["format"], "precon-model");
  EXPECT_EQ(j["version"], kModelFormatVersion);
  EXPECT_TRUE(j.contains("constraint_statistics"));
  for (const std::string args :
       {"run {} --seed 3", "run {} --helper '0: B(2)' --format json", "graph {}",
        "graph {} --format json", "graph {} --behavior St"}) {
    auto with = [&](const std::string& source) {
      std::string a = args;
      return a.replace(a.find("{}"), 2, source);
    };
    Result from_task = run(with(example("sim-7a")));
    Result from_model = run(with(model));
    EXPECT_EQ(from_task.exit_code, 0) << from_task.err;
    EXPECT_EQ(from_task.out, from_model.out) << args;
  }
}

TEST_F(Cli, GraphTextUsesTheThesisLabels) {
  std::string task = write("demos.txt", "a b c d\nc a d b\nc d b a\n");
  Result r = run("graph " + task + " --behavior d");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* label : {"a1", "b2", "c3_1", "c1_1", "a2_1"}) {
    EXPECT_NE(r.out.find(label), std::string::npos) << label << "\n" << r.out;
  }
}

TEST_F(Cli, GraphJsonListsUnitsAndBranches) {
  Result r = run("graph " + example("sim-4") + " --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["removed"].empty());
  bool found = false;
  for (const auto& unit : j["units"]) {
    if (unit["id"] != "B+E+V") continue;
    found = true;
    EXPECT_EQ(unit["members"], (nlohmann::json{"B", "E", "V"}));
    EXPECT_EQ(unit["support"], 1.0);
    nlohmann::json expected = {{"history", {"CC", "F+Sa+BSo+BSu"}}, {"count", 1}};
    EXPECT_NE(std::find(unit["branches"].begin(), unit["branches"].end(), expected),
              unit["branches"].end());
    nlohmann::json null_branch = {{"history", nlohmann::json::array()}, {"count", 1}};
    EXPECT_NE(std::find(unit["branches"].begin(), unit["branches"].end(), null_branch),
              unit["branches"].end());
  }
  EXPECT_TRUE(found);
  Result removed = run("graph " + example("sim-5a") + " --format json");
  EXPECT_EQ(nlohmann::json::parse(removed.out)["removed"], (nlohmann::json{"N"}));
}

TEST_F(Cli, DemoRunsEveryScenarioAndAgreesWithTheThesis) {
  Result r = run("demo");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  for (const auto& id : test::example_ids()) {
    EXPECT_NE(r.out.find("━━ " + id + " "), std::string::npos) << id;
  }
  EXPECT_NE(r.out.find("removed N: in 1 of 3 demonstrations"), std::string::npos);
  EXPECT_NE(r.out.find("generalized behavior F+Sa+BSo+BSu"), std::string::npos);
  EXPECT_NE(r.out.find("St total 5"), std::string::npos);
  EXPECT_EQ(r.out.find("✗"), std::string::npos) << r.out;
}

struct BadCall {
  const char* name;
  std::string args;
  std::string file_content;  // written to bad.yaml when not empty
  const char* message_part;
};

void PrintTo(const BadCall& bad, std::ostream* os) { *os << bad.name; }

class CliErrors : public Cli, public ::testing::WithParamInterface<BadCall> {};

TEST_P(CliErrors, ExitTwoWithAMessageAndNothingWritten) {
  const BadCall& bad = GetParam();
  if (!bad.file_content.empty()) write("bad.yaml", bad.file_content);
  std::string args = bad.args;
  for (auto at = args.find("DIR/"); at != std::string::npos; at = args.find("DIR/")) {
    args.replace(at, 4, dir_.string() + "/");
  }
  Result r = run(args);
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find(bad.message_part), std::string::npos) << r.err;
  EXPECT_LE(std::count(r.err.begin(), r.err.end(), '\n'), 2) << r.err;
  EXPECT_FALSE(fs::exists(path("model.json")));
}

INSTANTIATE_TEST_SUITE_P(
    All, CliErrors,
    ::testing::Values(
        BadCall{"missing_file", "run DIR/none.yaml", "", "none.yaml: cannot open file"},
        BadCall{"bad_step", "learn DIR/bad.yaml -o DIR/model.json",
                "demonstrations:\n  - F(2) St(\n", "bad.yaml:2:13: expected ')'"},
        BadCall{"unknown_behavior", "run DIR/bad.yaml",
                "behaviors:\n  F: {amounts: [1]}\ndemonstrations:\n  - F(1) X\n",
                "bad.yaml:4:10: unknown behavior 'X'"},
        BadCall{"bad_helper", "run DIR/bad.yaml --helper 'x: F'",
                "demonstrations:\n  - F\n", "--helper"},
        BadCall{"unknown_flag", "run DIR/bad.yaml --frobnicate",
                "demonstrations:\n  - F\n", "frobnicate"},
        BadCall{"bad_format", "run DIR/bad.yaml --format xml", "demonstrations:\n  - F\n",
                "format"},
        BadCall{"no_command", "", "", "subcommand"},
        BadCall{"unknown_behavior_flag", "graph DIR/bad.yaml --behavior Q",
                "demonstrations:\n  - F\n", "no such behavior"}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

// Exit codes by kind of failure (docs/cli.md): bad input 2, a system error
// 2 with the path and the system's reason, an internal error 1.
TEST_F(Cli, ADirectoryGivenAsAFileIsBadInputNamingIt) {
  fs::create_directories(path("adir"));
  const std::string d = path("adir");
  const std::string task = example("sim-1");
  for (const std::string& args :
       {"run " + d, "explain " + d, "learn " + d + " -o " + path("model.json"),
        "learn " + task + " --add " + d + " -o " + path("model.json"),
        "merge " + d + " " + task + " -o " + path("model.json"),
        "check " + task + " --file " + d,
        "segment " + d + " --task " + test::source_dir() + "/examples/nao-kitchen.yaml",
        "compare " + d + " " + d, "report " + d + " -o " + path("model.json")}) {
    Result r = run(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << args << "\n" << r.out;
    EXPECT_EQ(r.err, d + ": is a directory; expected a file\n") << args;
    EXPECT_FALSE(fs::exists(path("model.json"))) << args;
  }
}

TEST_F(Cli, ASystemErrorNamesThePathAndTheReason) {
  Result missing = run("run " + path("none.txt"));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(missing.err,
            path("none.txt") + ": cannot open file: No such file or directory\n");
  Result unwritable =
      run("learn " + example("sim-1") + " -o " + path("no/such/dir/m.json"));
  EXPECT_EQ(unwritable.exit_code, 2);
  EXPECT_EQ(unwritable.err, path("no/such/dir/m.json") + ": its folder " +
                                path("no/such/dir/") + " does not exist\n");
  EXPECT_TRUE(unwritable.out.empty());
  Result injected = run_with_env("PRECON_TEST_FAULT=system", "run " + example("sim-1"));
  EXPECT_EQ(injected.exit_code, 2);
  EXPECT_EQ(injected.err, "PRECON_TEST_FAULT: test fault: Input/output error\n");
}

TEST_F(Cli, AnInternalErrorExitsOneAndSaysItIsABug) {
  Result r = run_with_env("PRECON_TEST_FAULT=internal", "run " + example("sim-1"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(
      r.err,
      "precon: internal error: test fault (PRECON_TEST_FAULT) (a bug: please report "
      "it)\n");
  Result memory = run_with_env("PRECON_TEST_FAULT=memory", "run " + example("sim-1"));
  EXPECT_EQ(memory.exit_code, 1);
  EXPECT_EQ(memory.err, "precon: internal error: out of memory\n");
  // Unset, the hook does nothing.
  EXPECT_EQ(run("run " + example("sim-1")).exit_code, 0);
}

TEST_F(Cli, AFailedLearnLeavesTheOldModelIntact) {
  std::string model = path("keep.json");
  ASSERT_EQ(run("learn " + example("sim-1") + " -o " + model).exit_code, 0);
  std::string before = test::read_text(model);
  write("bad.yaml", "demonstrations:\n  - F(\n");
  EXPECT_EQ(run("learn " + path("bad.yaml") + " -o " + model).exit_code, 2);
  EXPECT_EQ(test::read_text(model), before);
}

TEST_F(Cli, EditedOrNewerModelFilesAreRejected) {
  std::string model = path("m.json");
  ASSERT_EQ(run("learn " + example("sim-4") + " -o " + model).exit_code, 0);
  auto j = nlohmann::json::parse(test::read_text(model));
  j["learned"]["units"][0]["demonstrations"] = 99;
  write("edited.json", j.dump());
  Result edited = run("run " + path("edited.json"));
  EXPECT_EQ(edited.exit_code, 2);
  EXPECT_NE(edited.err.find("checksum does not match"), std::string::npos) << edited.err;
  j["checksum"] = detail::model_checksum(j.dump());  // resealed, still inconsistent
  write("resealed.json", j.dump());
  Result resealed = run("run " + path("resealed.json"));
  EXPECT_EQ(resealed.exit_code, 2);
  EXPECT_NE(resealed.err.find("inconsistent"), std::string::npos) << resealed.err;
  j = nlohmann::json::parse(test::read_text(model));
  j["version"] = 99;
  write("newer.json", j.dump());
  Result newer = run("run " + path("newer.json"));
  EXPECT_EQ(newer.exit_code, 2);
  EXPECT_NE(newer.err.find("newer"), std::string::npos) << newer.err;
  std::string text = test::read_text(model);
  write("truncated.json", text.substr(0, text.size() / 2));
  Result truncated = run("run " + path("truncated.json"));
  EXPECT_EQ(truncated.exit_code, 2);
  EXPECT_NE(truncated.err.find("truncated.json:"), std::string::npos) << truncated.err;
}

}  // namespace
}  // namespace precon
