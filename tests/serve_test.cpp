// The serve protocol in-process: one request line in, one reply line out.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>

#include "formats/task_file/scene_file.hpp"
#include "learn/normalize.hpp"
#include "precon/exec/check.hpp"
#include "precon/exec/learned_task.hpp"
#include "precon/exec/policy_factory.hpp"
#include "precon/exec/run.hpp"
#include "precon/formats/source.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "present/check_output.hpp"
#include "serve/protocol.hpp"
#include "serve/serve_sensing.hpp"
#include "tests/test_support.hpp"
#include "tools/thesis.hpp"

namespace precon {
namespace {

using nlohmann::json;

json ask(ServeSession& serve, const std::string& line) {
  return json::parse(serve.handle_line(line));
}

json ask_json(ServeSession& serve, const json& request) {
  return ask(serve, request.dump());
}

ServeSession example(const std::string& id, std::uint64_t seed = 0) {
  return ServeSession(test::load_example(id), Mode::imitate, seed);
}

TEST(Serve, NextGivesTheStepAndRecordAdvances) {
  auto serve = example("sim-1");
  json next = ask(serve, R"j({"op": "next"})j");
  EXPECT_EQ(next["ok"], true);
  // The ID, and the catalogue's name beside it (issue 33).
  EXPECT_EQ(next["step"], (json{{"behavior", "F"}, {"name", "Add Flour"}, {"amount", 2}}));
  EXPECT_EQ(next["outcome"], "in_progress");
  json recorded = ask(serve, R"j({"op": "record", "step": "F(2)", "actor": "robot"})j");
  EXPECT_EQ(recorded["ok"], true);
  EXPECT_EQ(recorded["outcome"], "in_progress");
  EXPECT_EQ(ask(serve, R"j({"op": "next"})j")["step"],
            (json{{"behavior", "Sa"}, {"name", "Add Salt"}, {"amount", 1}}));
}

TEST(Serve, ARunToTheEndRepliesANullStepAndDone) {
  auto serve = example("sim-7b");
  for (int guard = 0; guard < 100; ++guard) {
    json next = ask(serve, R"j({"op": "next"})j");
    ASSERT_EQ(next["ok"], true);
    if (next["step"].is_null()) {
      EXPECT_EQ(next["outcome"], "done");
      break;
    }
    ASSERT_EQ(ask_json(serve, json{{"op", "record"},
                                   {"step", next["step"]},
                                   {"actor", "robot"}})["ok"],
              true);
  }
  json state = ask(serve, R"j({"op": "state"})j");
  EXPECT_EQ(state["outcome"], "done");
  EXPECT_TRUE(state["in_progress"].is_null());
  EXPECT_EQ(state["remaining"], 0);
  EXPECT_EQ(
      format_steps(parse_steps(test::run_sequence(test::load_example("sim-7b"), 0))),
      format_execution(serve.session().state().steps, false));
}

TEST(Serve, StateTellsHistoryUnitInProgressRemainingOutcomeAndWarnings) {
  auto serve = example("sim-1");
  for (int i = 0; i < 7; ++i) {
    json next = ask(serve, R"j({"op": "next"})j");
    ask_json(serve, json{{"op", "record"}, {"step", next["step"]}, {"actor", "robot"}});
  }
  ask(serve, R"j({"op": "record", "step": "E(1)", "actor": "helper"})j");
  json state = ask(serve, R"j({"op": "state"})j");
  EXPECT_EQ(state["ok"], true);
  EXPECT_TRUE(state["history"].is_array());
  EXPECT_EQ(state["in_progress"]["behavior"], "E");
  EXPECT_EQ(state["in_progress"]["name"], "Add Eggs");
  EXPECT_EQ(state["remaining"], 1);
  EXPECT_EQ(state["outcome"], "in_progress");
  EXPECT_TRUE(state["warnings"].is_array());
  EXPECT_EQ(state["steps"].size(), 8u);
  EXPECT_EQ(state["steps"][7],
            (json{{"behavior", "E"}, {"amount", 1}, {"actor", "helper"}, {"name", "Add Eggs"}}));
  EXPECT_EQ(ask(serve, R"j({"op": "next"})j")["step"],
            (json{{"behavior", "E"}, {"name", "Add Eggs"}, {"amount", 1}}));
}

TEST(Serve, AStepTheModelCannotPlaceIsAValidRequestThatDiverges) {
  auto serve = example("sim-1");
  json reply = ask(serve, R"j({"op": "record", "step": "E(1)", "actor": "helper"})j");
  EXPECT_EQ(reply["ok"], true);
  EXPECT_EQ(reply["outcome"], "diverged");
  EXPECT_EQ(reply["divergence"]["step"], 1);  // counted from 1
  EXPECT_NE(reply["divergence"]["message"].get<std::string>().find("expected F"),
            std::string::npos)
      << reply;
}

// Issue 34, item 5: once diverged, a record is refused (nothing stored, the
// reply says why and what to do), and undo takes back the step that diverged.
TEST(Serve, ADivergedSessionRefusesRecordsAndUndoTakesBackTheStepThatDiverged) {
  ServeSession serve(test::learn("Br Ha Ch Le To Br Cu\nBr Tu Ch Le To Br Cu\n"),
                     Mode::imitate, 0);
  json diverged = ask(serve, R"j({"op": "record", "step": "Cu", "actor": "helper"})j");
  ASSERT_EQ(diverged["ok"], true);
  ASSERT_EQ(diverged["outcome"], "diverged");
  json before = ask(serve, R"j({"op": "state"})j");
  for (int i = 0; i < 2; ++i) {
    json refused =
        ask(serve, R"j({"op": "record", "step": "Ch(3)", "actor": "helper"})j");
    EXPECT_EQ(refused["ok"], false);
    EXPECT_EQ(refused["error"],
              "the session diverged at step 1 (Cu(1) fits no demonstration after "
              "(nothing yet): expected Br); nothing recorded: undo takes back step 1, "
              "reset starts over");
    EXPECT_EQ(ask(serve, R"j({"op": "state"})j"), before);
  }
  json undone = ask(serve, R"j({"op": "undo"})j");
  ASSERT_EQ(undone["ok"], true);
  EXPECT_EQ(undone["steps"], json::array());
  EXPECT_EQ(undone["outcome"], "in_progress");
  EXPECT_FALSE(undone.contains("divergence"));
  EXPECT_EQ(ask(serve, R"j({"op": "record", "step": "Br", "actor": "helper"})j")["ok"],
            true);
}

// Steps after the one that diverged can still be in a session when an answer
// replays it under a new model; undo then goes back to before the divergence.
TEST(Serve, UndoAfterADivergenceGoesBackToBeforeTheStepThatDiverged) {
  auto model = test::learn("a b c\na b c\n");
  auto policy = make_policy("imitate", model);
  std::vector<ExecutedStep> steps = {{"a", Amount(1), Actor::robot, false},
                                     {"c", Amount(1), Actor::helper, false},
                                     {"b", Amount(1), Actor::helper, false}};
  Session session = replay(model, policy, 0, steps);
  ASSERT_EQ(session.outcome(), Outcome::diverged);
  ASSERT_EQ(session.state().steps.size(), 3u);
  ServeSession serve(model, Mode::imitate, 0);
  ASSERT_EQ(ask(serve, R"j({"op": "record", "step": "a", "actor": "robot"})j")["ok"], true);
  ASSERT_EQ(ask(serve, R"j({"op": "record", "step": "c", "actor": "helper"})j")["outcome"],
            "diverged");
  serve.session() = session;
  json undone = ask(serve, R"j({"op": "undo"})j");
  ASSERT_EQ(undone["ok"], true);
  EXPECT_EQ(undone["outcome"], "in_progress");
  EXPECT_EQ(undone["steps"],
            (json::array(
                {{{"behavior", "a"}, {"amount", 1}, {"actor", "robot"}, {"name", "a"}}})));
}

// A frame that recognizes a step is a record too: refused once diverged,
// with nothing recorded; frames that recognize nothing still go through.
TEST(Serve, ADivergedSessionRefusesAFrameThatRecognizesAStep) {
  std::string path = test::source_dir() + "/examples/nao-kitchen.yaml";
  std::string text = test::read_text(path);
  auto model = load_source_text(text, path);
  ServeSession serve(std::make_shared<LearnedTask>(model), Mode::imitate, 0,
                     ConstraintOptions{});
  enable_frames(serve, parse_scene(text, path, model->catalogue()));
  // No demonstration begins with stirring.
  ASSERT_EQ(ask(serve, R"j({"op": "record", "step": "St", "actor": "helper"})j")["outcome"],
            "diverged");
  json before = ask(serve, R"j({"op": "state"})j");
  std::size_t refused = 0;
  for (int i = 0; i <= 22; ++i) {
    // At the sugar bowl for 2 s (a frame every 0.1 s), then back home.
    json frame = {{"op", "frame"}, {"t", 0.1 * i}, {"x", i <= 20 ? -0.30 : 0.0},
                  {"y", i <= 20 ? 0.25 : -0.10}};
    json reply = ask_json(serve, frame);
    if (reply["ok"] == false) {
      ++refused;
      EXPECT_NE(reply["error"].get<std::string>().find("the session diverged at step 1"),
                std::string::npos)
          << reply;
    }
  }
  json done = ask(serve, R"j({"op": "frames_end"})j");
  if (done["ok"] == false) ++refused;
  EXPECT_GE(refused, 1u) << "the contact with the sugar bowl made no step";
  EXPECT_EQ(ask(serve, R"j({"op": "state"})j"), before);
}

TEST(Serve, ARemovedBehaviorIsReportedAndIgnored) {
  // sim-5a: nuts (N) appear in too few demonstrations and are removed.
  auto model = test::load_example("sim-5a");
  ASSERT_FALSE(model->normalized().removed.empty());
  ServeSession serve(model, Mode::imitate, 0);
  std::string removed = model->normalized().removed.front().behavior;
  json reply = ask_json(serve, json{{"op", "record"},
                                    {"step", {{"behavior", removed}, {"amount", 1}}},
                                    {"actor", "helper"}});
  EXPECT_EQ(reply["ok"], true);
  EXPECT_EQ(reply["outcome"], "in_progress");
  EXPECT_EQ(reply["ignored"], true);
  ASSERT_EQ(reply["warnings"].size(), 1u);
  EXPECT_NE(reply["warnings"][0].get<std::string>().find("removed"), std::string::npos);
}

TEST(Serve, ResetStartsAFreshSessionWithTheSeed) {
  auto serve = example("sim-1");
  ask(serve, R"j({"op": "record", "step": "F(2)", "actor": "robot"})j");
  json reply = ask(serve, R"j({"op": "reset", "seed": 3})j");
  EXPECT_EQ(reply["ok"], true);
  EXPECT_EQ(reply["seed"], 3);
  json state = ask(serve, R"j({"op": "state"})j");
  EXPECT_TRUE(state["steps"].empty());
  EXPECT_EQ(state["seed"], 3);
  EXPECT_EQ(ask(serve, R"j({"op": "reset"})j")["seed"], 3)
      << "no seed keeps the current one";
}

TEST(Serve, MalformedRequestsAreRejectedAndTheSessionIsUnchanged) {
  auto serve = example("sim-4");
  ask(serve, R"j({"op": "record", "step": "CC(2)", "actor": "robot"})j");
  const std::string before = serve.handle_line(R"j({"op": "state"})j");
  for (
      const std::string line :
      {"", "x", "{", "null", "[]", "{}", R"j({"op": null})j", R"j({"op": "Next"})j",
       R"j({"op": "record", "step": "F(2"})j", R"j({"op": "record", "actor": "robot"})j",
       R"j({"op": "record", "step": 7, "actor": "robot"})j",
       R"j({"op": "record", "step": "F(0)", "actor": "robot"})j",
       R"j({"op": "record", "step": "F(2)", "actor": "Robot"})j",
       R"j({"op": "record", "step": {"behavior": "F", "amount": -1}, "actor": "robot"})j",
       R"j({"op": "reset", "seed": -3})j", R"j({"op": "reset", "seed": "1"})j"}) {
    json reply = ask(serve, line);
    EXPECT_EQ(reply["ok"], false) << line;
    EXPECT_TRUE(reply["error"].is_string()) << line;
    EXPECT_EQ(serve.handle_line(R"j({"op": "state"})j"), before) << line;
  }
}

TEST(Serve, AnOpThatThrowsHalfwayLeavesTheSessionAsItWas) {
  auto serve = example("sim-1");
  serve.add_op("half", [](ServeSession& s, const json&) -> json {
    s.session().record(Step{"F", Amount(2), {}}, Actor::robot);
    throw ProtocolError("gave up halfway");
  });
  const std::string before = serve.handle_line(R"j({"op": "state"})j");
  json reply = ask(serve, R"j({"op": "half", "id": 9})j");
  EXPECT_EQ(reply, (json{{"ok", false}, {"error", "gave up halfway"}, {"id", 9}}));
  EXPECT_EQ(serve.handle_line(R"j({"op": "state"})j"), before);
}

TEST(Serve, OpsCanBeAddedAndAreListed) {
  auto serve = example("sim-1");
  serve.add_op("echo", [](ServeSession&, const json& request) -> json {
    return {{"echo", request_string(request, "text")}};
  });
  EXPECT_EQ(ask(serve, R"j({"op": "echo", "text": "hi"})j"),
            (json{{"ok", true}, {"echo", "hi"}}));
  json ops = ask(serve, R"j({"op": "ops"})j")["ops"];
  EXPECT_NE(std::find(ops.begin(), ops.end(), "echo"), ops.end());
  for (const auto& name : {"next", "record", "state", "reset"})
    EXPECT_NE(std::find(ops.begin(), ops.end(), name), ops.end()) << name;
}

TEST(Serve, ThesisHelperRunsThroughTheProtocolGiveTheThesisSequence) {
  for (const auto& id : test::example_ids()) {
    auto thesis = parse_thesis_scenario(test::read_text(test::example_path(id)), id);
    if (thesis.helper.empty() || thesis.helper_output.empty()) continue;
    auto serve = example(id);
    std::vector<HelperEvent> events;
    for (const auto& h : thesis.helper) events.push_back(parse_helper_event(h));
    std::size_t next_event = 0;
    for (int guard = 0; guard < 200; ++guard) {
      while (next_event < events.size() &&
             events[next_event].after <= serve.session().state().steps.size()) {
        const Step& s = events[next_event++].step;
        ask_json(serve, json{{"op", "record"},
                             {"step", format_step(s.behavior, s.amount)},
                             {"actor", "helper"}});
      }
      json next = ask(serve, R"j({"op": "next"})j");
      if (next["step"].is_null()) break;
      ask_json(serve, json{{"op", "record"}, {"step", next["step"]}, {"actor", "robot"}});
    }
    EXPECT_EQ(format_execution(serve.session().state().steps, false),
              format_steps(parse_steps(thesis.helper_output)))
        << id;
  }
}

// Whatever the line, the reply is one JSON object with "ok"; a rejected line
// changes nothing.
RC_GTEST_PROP(ServeProperty, EveryLineGetsOneReplyAndRejectionsChangeNothing,
              (const std::vector<std::string>& fragments)) {
  static const auto model = test::load_example("sim-4");
  ServeSession serve(model, Mode::imitate, 0);
  static const std::vector<std::string> pieces = {
      "{",         "}",         "\"op\"",     ":",        "\"next\"",  "\"record\"",
      "\"state\"", "\"reset\"", "\"step\"",   "\"F(2)\"", "\"CC(2)\"", "\"E(1\"",
      "\"actor\"", "\"robot\"", "\"helper\"", ",",        "\"seed\"",  "3",
      "-1",        "[",         "]",          "null",     "\xff",      " "};
  for (const auto& fragment : fragments) {
    std::string line;
    // Mostly near-JSON assembled from pieces, sometimes the raw fragment.
    for (char c : fragment) line += pieces[static_cast<unsigned char>(c) % pieces.size()];
    if (!fragment.empty() && fragment[0] == 'r') line = fragment;
    const std::string before = serve.handle_line(R"j({"op": "state"})j");
    std::string reply_text = serve.handle_line(line);
    RC_ASSERT(reply_text.find('\n') == std::string::npos);
    json reply = json::parse(reply_text);
    RC_ASSERT(reply.is_object());
    RC_ASSERT(reply["ok"].is_boolean());
    if (reply["ok"] == false) {
      RC_ASSERT(reply["error"].is_string());
      RC_ASSERT(serve.handle_line(R"j({"op": "state"})j") == before);
    }
  }
}

TEST(Serve, CheckTellsWhetherTheStepsSoFarAreConsistent) {
  ServeSession serve(test::load_example("sim-3"), Mode::imitate, 0);
  // Nothing done yet: consistent, not complete.
  json empty = json::parse(serve.handle_line(R"j({"op": "check"})j"));
  ASSERT_EQ(empty["ok"], true) << empty;
  EXPECT_EQ(empty["check"]["consistent"], true);
  EXPECT_EQ(empty["check"]["complete"], false);
  // E before Sa breaks "Sa always before E", which three demonstrations do
  // not make more than a habit (generalize: a note), and leaves every
  // demonstration (imitate).
  json broken = json::parse(serve.handle_line(
      R"j({"op": "check", "steps": "CC(2) E(2)", "mode": "generalize"})j"));
  EXPECT_EQ(broken["check"]["consistent"], true) << broken;
  EXPECT_NE(broken["check"]["notes"].dump().find("breaks Sa before E, a habit"),
            std::string::npos)
      << broken;
  json left =
      json::parse(serve.handle_line(R"j({"op": "check", "steps": "CC(2) E(2)"})j"));
  EXPECT_EQ(left["check"]["consistent"], false) << left;
  // A demonstration checks as consistent and complete.
  json whole = json::parse(serve.handle_line(
      R"j({"op": "check", "steps": "CC(2) Sa(1) V(1) Su(0.5) BSu(1) B(2) BSo(1) E(2) F(2)"})j"));
  EXPECT_EQ(whole["check"]["ok"], true) << whole;
  // Bad requests are rejected.
  EXPECT_EQ(json::parse(serve.handle_line(R"j({"op": "check", "steps": "F("})j"))["ok"],
            false);
  EXPECT_EQ(json::parse(serve.handle_line(R"j({"op": "check", "mode": "x"})j"))["ok"],
            false);
}

// The `check` op keeps one checker per mode for the session; a check after
// others gives what checking those steps alone gives.
TEST(Serve, RepeatedChecksAnswerAsEachAlone) {
  auto model = test::load_example("sim-3");
  ServeSession serve(model, Mode::imitate, 0);
  const Constraints c = Constraints::learn(*model);
  for (const char* steps : {"CC(2) E(2)", "CC(2) Sa(1) V(1)", "F(2)", "CC(2) E(2)",
                            "CC(2) Sa(1) V(1) Su(0.5) BSu(1) B(2) BSo(1) E(2) F(2)"}) {
    for (Mode mode : {Mode::generalize, Mode::imitate}) {
      json request = {{"op", "check"}, {"steps", steps}, {"mode", to_string(mode)}};
      json reply = json::parse(serve.handle_line(request.dump()));
      ASSERT_EQ(reply["ok"], true) << reply;
      std::vector<Step> parsed = parse_steps(steps);
      CheckReport alone = mode == Mode::generalize ? check_generalize(*model, c, parsed)
                                                   : check_imitate(model, parsed);
      EXPECT_EQ(reply["check"], check_json(alone)) << steps;
    }
  }
}

// --confidence reaches the session's policy and its `check` op: at a
// confidence that makes every kept order required, the habit that E(2)
// breaks is a broken constraint.
TEST(Serve, TheConstraintOptionsReachTheCheckOp) {
  auto model = test::load_example("sim-3");
  const json request = {{"op", "check"}, {"steps", "CC(2) E(2)"}, {"mode", "generalize"}};
  ServeSession loose(model, Mode::generalize, 0);
  EXPECT_EQ(json::parse(loose.handle_line(request.dump()))["check"]["consistent"], true);
  ServeSession strict(std::make_shared<LearnedTask>(model), Mode::generalize, 0,
                      test::always_before());
  json reply = json::parse(strict.handle_line(request.dump()));
  EXPECT_EQ(reply["check"]["consistent"], false) << reply;
  const json& broken = reply["check"]["broken"];
  EXPECT_TRUE(std::any_of(broken.begin(), broken.end(), [](const json& b) {
    return b["constraint"] == "Sa before E";
  })) << reply;
}

}  // namespace
}  // namespace precon
