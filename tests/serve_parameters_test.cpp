// The serve protocol with parameters and a world (issue 36; docs/protocol.md,
// "Parameters and the world"): steps with arguments in and out, the
// `observe` op, and the replies of a task without parameters unchanged.
#include <gtest/gtest.h>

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

json ask(ServeSession& serve, const json& request) {
  return json::parse(serve.handle_line(request.dump()));
}

// The error of a rejected request (and that it was rejected).
std::string refused(ServeSession& serve, const json& request) {
  json reply = ask(serve, request);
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

}  // namespace
}  // namespace precon
