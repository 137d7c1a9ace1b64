// The serve protocol with parameters and a world (issue 36; docs/protocol.md,
// "Parameters and the world"): steps with arguments in and out, the
// `observe` op, and the replies of a task without parameters unchanged.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <memory>
#include <string>

#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "serve/protocol.hpp"
#include "tests/test_support.hpp"

namespace precon {
namespace {

using nlohmann::json;

std::shared_ptr<const Model> future_work(const std::string& name) {
  return std::make_shared<const Model>(
      Model::learn(load_task(test::source_dir() + "/examples/future-work/" + name)));
}

json send(ServeSession& serve, const json& request) {
  return json::parse(serve.handle_line(request.dump()));
}

// The error of a rejected request (and that it was rejected).
std::string refused(ServeSession& serve, const json& request) {
  json reply = send(serve, request);
  EXPECT_EQ(reply["ok"], false) << reply.dump();
  return reply.value("error", "");
}

Step step_of(const json& step) { return request_step(json{{"step", step}}, "step"); }

TEST(ServeParameters, AStepsArgumentsReadTheSameInTextAndAsAnObject) {
  Step text = step_of("Push(2, chair=chair_1, distance=10)");
  Step object = step_of(
      {{"behavior", "Push"}, {"amount", 2}, {"arguments", {{"chair", "chair_1"}, {"distance", 10}}}});
  EXPECT_EQ(text, object);
  ASSERT_EQ(object.arguments.size(), 2U);
  EXPECT_EQ(object.arguments[1].value, "10");
  EXPECT_EQ(object.arguments[1].number, Amount(10));
  // A number as a string, or not a whole one.
  EXPECT_EQ(step_of({{"behavior", "Push"}, {"arguments", {{"distance", "1/2"}}}})
                .arguments[0].number,
            Amount(1, 2));
  EXPECT_EQ(step_of({{"behavior", "Push"}, {"arguments", {{"distance", 0.5}}}})
                .arguments[0].number,
            Amount(1, 2));
  // Without "arguments", none: what `next` replies for a task without them.
  EXPECT_TRUE(step_of({{"behavior", "F"}, {"amount", 2}}).arguments.empty());
}

TEST(ServeParameters, MalformedArgumentsAreProtocolErrorsNamingTheField) {
  auto bad = [](const json& arguments) {
    try {
      (void)step_of({{"behavior", "Clean"}, {"arguments", arguments}});
    } catch (const ProtocolError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(bad(json::array({"blue_toy"})),
            "\"step\": expected \"arguments\" as an object such as {\"toy\": \"blue_toy\", "
            "\"distance\": 10}, got [\"blue_toy\"]");
  EXPECT_EQ(bad({{"toy", "a toy"}}),
            "\"step\": toy: expected an object's name or a number, got \"a toy\"");
  EXPECT_EQ(bad({{"toy", true}}), "\"step\": toy: expected an object's name or a number, got true");
  EXPECT_EQ(bad({{"2x", "t"}}),
            "\"step\": \"2x\" is not a parameter's name (a letter, then letters, digits or '_')");
  EXPECT_EQ(bad({{"distance", -1}}), "\"step\": distance: an amount cannot be negative");
}

TEST(ServeParameters, AProposalHasArgumentsOnlyWhenItsStepHasSome) {
  auto model = test::learn("F(2) St(1)");
  Proposal plain{Step{"F", Amount(2), {}}, 0, 0};
  EXPECT_EQ(proposal_json(*model, plain),
            (json{{"behavior", "F"}, {"name", "F"}, {"amount", 2}}));
  Proposal with{Step{"F", Amount(2), {}, {Argument{"toy", "duck"}, Argument{"distance", "1/3"}}},
                0, 0};
  EXPECT_EQ(proposal_json(*model, with)["arguments"],
            (json{{"toy", "duck"}, {"distance", "1/3"}}));
}

TEST(ServeParameters, AStateReadsInTheNotationWithOrWithoutBracketsAndAsAnObject) {
  Task header = future_work("toys-box-shelf.yaml")->header();
  auto world = [&](const json& state) {
    return initial_state(header.objects, {request_state(json{{"world", state}}, "world", header)});
  };
  WorldState bracketed = world("[duck box box.open=true]");
  EXPECT_EQ(bracketed, world("duck box.open=true box"));
  EXPECT_EQ(bracketed, world({{"duck", nullptr}, {"box", {{"open", true}}}}));
  EXPECT_EQ(world_json(bracketed),
            (json{{"box", {{"kind", "place"}, {"open", "true"}}},
                  {"duck", {{"color", "yellow"}, {"kind", "toy"}}}}));
  // Numbers are attribute values as written.
  EXPECT_EQ(world({{"box", {{"distance", 0.5}}}}).at("box").at("distance"), "0.5");
}

TEST(ServeParameters, ABadStateIsAProtocolErrorNamingTheField) {
  Task header = future_work("toys-box-shelf.yaml")->header();
  auto bad = [&](const json& state) {
    try {
      (void)request_state(json{{"state", state}}, "state", header);
    } catch (const ProtocolError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(bad("[duck teddy]"),
            "\"state\": unknown object \"teddy\" (the task's objects are declared in its "
            "`objects:`)");
  EXPECT_EQ(bad({{"teddy", nullptr}}),
            "\"state\": unknown object \"teddy\" (the task's objects are declared in its "
            "`objects:`)");
  EXPECT_EQ(bad("[duck"), "\"state\": expected the state to end with ']'");
  EXPECT_EQ(bad({{"box", {{"open", nullptr}}}}),
            "\"state\": box.open: expected a value (a word, a number, true or false), got null");
  EXPECT_EQ(bad({{"box", "open"}}),
            "\"state\": expected the attributes of \"box\" as an object {\"color\": \"blue\"}, "
            "or null, got \"open\"");
  EXPECT_EQ(bad(3), "\"state\": expected a state such as \"[blue_toy box.open=true]\" or "
                    "{\"blue_toy\": {\"color\": \"blue\"}}, got 3");
  EXPECT_NE(bad("[box.=x]"), "accepted");
}

// The toys put away (Put's toy and place) by driving the session to its end,
// the robot doing each step proposed as `next` gives it.
std::map<std::string, std::string> run_to_the_end(ServeSession& serve) {
  std::map<std::string, std::string> put;
  for (int guard = 0; guard < 40; ++guard) {
    json next = send(serve, {{"op", "next"}});
    EXPECT_EQ(next["ok"], true) << next.dump();
    if (next["step"].is_null()) break;
    const json& step = next["step"];
    if (step["behavior"] == "Put") {
      EXPECT_FALSE(put.count(step["arguments"]["toy"].get<std::string>())) << step.dump();
      put[step["arguments"]["toy"].get<std::string>()] = step["arguments"]["place"].get<std::string>();
    }
    json recorded = send(serve, {{"op", "record"}, {"step", step}, {"actor", "robot"}});
    EXPECT_EQ(recorded["ok"], true) << recorded.dump();
  }
  return put;
}

TEST(ServeParameters, ObserveGivesTheSessionItsWorldAndTheStepsTheirArguments) {
  for (Mode mode : {Mode::imitate, Mode::generalize}) {
    ServeSession serve(future_work("toys-box-shelf.yaml"), mode, 0);
    json observed = send(serve, {{"op", "observe"}, {"world", "[banana frog ball box shelf]"}});
    ASSERT_EQ(observed["ok"], true) << observed.dump();
    EXPECT_EQ(observed["world"]["banana"], (json{{"color", "yellow"}, {"kind", "toy"}}));
    EXPECT_EQ(observed["world"].size(), 5U);
    EXPECT_EQ(send(serve, {{"op", "state"}})["world"], observed["world"]);
    // Every toy of this world, once each; the yellow one in the box (the
    // learned rule), the others on the shelf.
    EXPECT_EQ(run_to_the_end(serve), (std::map<std::string, std::string>{
                                         {"ball", "shelf"}, {"banana", "box"}, {"frog", "shelf"}}))
        << to_string(mode);
    json state = send(serve, {{"op", "state"}});
    EXPECT_EQ(state["outcome"], "done") << state.dump();
    for (const json& step : state["steps"]) {
      if (step["behavior"] == "Put") EXPECT_TRUE(step.contains("arguments")) << step.dump();
      else EXPECT_FALSE(step.contains("arguments")) << step.dump();
    }
  }
}

TEST(ServeParameters, ObservingAStateChangesOnlyWhatItNames) {
  ServeSession serve(future_work("toys-box-shelf.yaml"), Mode::imitate, 0);
  // Before any observe, the world is the task's objects.
  json before = send(serve, {{"op", "state"}})["world"];
  EXPECT_EQ(before.size(), 8U);
  json observed = send(serve, {{"op", "observe"}, {"state", {{"box", {{"open", true}}}}}});
  ASSERT_EQ(observed["ok"], true) << observed.dump();
  json expected = before;
  expected["box"]["open"] = "true";
  EXPECT_EQ(observed["world"], expected);
  // A scene replaces the world; a state then changes it.
  (void)send(serve, {{"op", "observe"}, {"world", {{"duck", nullptr}, {"box", nullptr}}}});
  json changed = send(serve, {{"op", "observe"}, {"state", "car duck.dirty=true"}});
  EXPECT_EQ(changed["world"],
            (json{{"box", {{"kind", "place"}}},
                  {"car", {{"color", "red"}, {"kind", "toy"}}},
                  {"duck", {{"color", "yellow"}, {"dirty", "true"}, {"kind", "toy"}}}}));
}

TEST(ServeParameters, ABadObserveIsRefusedAndChangesNothing) {
  ServeSession serve(future_work("toys-box-shelf.yaml"), Mode::imitate, 0);
  json before = send(serve, {{"op", "state"}});
  EXPECT_EQ(refused(serve, {{"op", "observe"}}),
            "observe: expected \"world\" (the objects present) or \"state\" (what changed), one "
            "of them");
  EXPECT_EQ(refused(serve, {{"op", "observe"}, {"world", "[duck]"}, {"state", "[duck]"}}),
            "observe: expected \"world\" (the objects present) or \"state\" (what changed), one "
            "of them");
  EXPECT_EQ(refused(serve, {{"op", "observe"}, {"world", "[duck teddy]"}}),
            "\"world\": unknown object \"teddy\" (the task's objects are declared in its "
            "`objects:`)");
  EXPECT_EQ(send(serve, {{"op", "state"}}), before);
}

TEST(ServeParameters, ATaskWithoutParametersHasNoWorldAndNoObserve) {
  ServeSession serve(test::load_example("sim-1"), Mode::imitate, 0);
  json ops = send(serve, {{"op", "ops"}})["ops"];
  EXPECT_EQ(std::find(ops.begin(), ops.end(), "observe"), ops.end()) << ops.dump();
  EXPECT_FALSE(send(serve, {{"op", "state"}}).contains("world"));
  EXPECT_FALSE(send(serve, {{"op", "next"}})["step"].contains("arguments"));
  EXPECT_EQ(refused(serve, {{"op", "observe"}, {"world", "[a]"}}).rfind("unknown op \"observe\"", 0),
            0U);
}

TEST(ServeParameters, RecordKeepsAHelpersArgumentsAndTheRobotGoesOnFromThem) {
  ServeSession serve(future_work("toys-box-shelf.yaml"), Mode::imitate, 0);
  (void)send(serve, {{"op", "observe"}, {"world", "[banana frog box shelf]"}});
  ASSERT_EQ(send(serve, {{"op", "record"}, {"step", "Open"}, {"actor", "robot"}})["ok"], true);
  // The helper put the frog away, in the box: allowed (a place), not the rule's.
  json recorded = send(serve, {{"op", "record"},
                              {"step", {{"behavior", "Put"}, {"arguments", {{"toy", "frog"}, {"place", "box"}}}}},
                              {"actor", "helper"}});
  ASSERT_EQ(recorded["ok"], true) << recorded.dump();
  json state = send(serve, {{"op", "state"}});
  EXPECT_EQ(state["steps"][1]["arguments"], (json{{"toy", "frog"}, {"place", "box"}}));
  // The frog is done: the robot puts the banana away next.
  json next = send(serve, {{"op", "next"}});
  EXPECT_EQ(next["step"]["behavior"], "Put") << next.dump();
  EXPECT_EQ(next["step"]["arguments"], (json{{"toy", "banana"}, {"place", "box"}})) << next.dump();
  // Undo keeps the world observed before the step taken back.
  json undone = send(serve, {{"op", "undo"}});
  EXPECT_EQ(undone["world"].size(), 4U) << undone.dump();
  EXPECT_EQ(undone["steps"].size(), 1U);
}

TEST(ServeParameters, AStepNamingAnUndeclaredObjectIsRefused) {
  ServeSession serve(future_work("toys-box-shelf.yaml"), Mode::imitate, 0);
  (void)send(serve, {{"op", "record"}, {"step", "Open"}, {"actor", "robot"}});
  std::string error =
      refused(serve, {{"op", "record"}, {"step", "Put(toy=teddy, place=box)"}, {"actor", "helper"}});
  EXPECT_NE(error.find("teddy"), std::string::npos) << error;
  EXPECT_EQ(send(serve, {{"op", "state"}})["steps"].size(), 1U);
}

TEST(ServeParameters, AHelpersValueOutsideWhatWasLearnedIsAWarning) {
  ServeSession serve(future_work("blue-or-yellow-toy.yaml"), Mode::imitate, 0);
  json next = send(serve, {{"op", "next"}});
  EXPECT_EQ(next["step"]["behavior"], "Find") << next.dump();
  EXPECT_TRUE(next["step"].contains("arguments")) << next.dump();
  json recorded = send(serve, {{"op", "record"}, {"step", "Find(toy=red_toy)"}, {"actor", "helper"}});
  ASSERT_EQ(recorded["ok"], true) << recorded.dump();
  ASSERT_EQ(recorded["warnings"].size(), 1U) << recorded.dump();
  EXPECT_NE(recorded["warnings"][0].get<std::string>().find("red_toy"), std::string::npos)
      << recorded.dump();
}

TEST(ServeParameters, CheckReadsArgumentsAndStates) {
  ServeSession serve(future_work("blue-or-yellow-toy.yaml"), Mode::imitate, 0);
  json report = send(serve, {{"op", "check"}, {"steps", "Find(toy=red_toy) Clean(toy=red_toy) Store"}});
  ASSERT_EQ(report["ok"], true) << report.dump();
  EXPECT_EQ(report["check"]["consistent"], false) << report.dump();
  EXPECT_EQ(report["check"]["parameters"].size(), 2U) << report.dump();
  EXPECT_EQ(send(serve, {{"op", "check"}, {"steps", "Find(toy=blue_toy) Clean(toy=blue_toy) Store"}})
                ["check"]["consistent"],
            true);
  // The session's own steps, with their arguments.
  (void)send(serve, {{"op", "record"}, {"step", "Find(toy=red_toy)"}, {"actor", "helper"}});
  EXPECT_EQ(send(serve, {{"op", "check"}})["check"]["consistent"], false);
  // "All of them" in the world of the steps' own scene.
  ServeSession toys(future_work("toys-box-shelf.yaml"), Mode::generalize, 0);
  json left = send(toys, {{"op", "check"},
                         {"steps", "[duck car box shelf] Open Put(toy=duck, place=box) Close"}});
  EXPECT_NE(left["check"].dump().find("car was left out"), std::string::npos) << left.dump();
}

}  // namespace
}  // namespace precon
