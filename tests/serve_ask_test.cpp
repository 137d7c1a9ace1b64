// Asking the teacher over the serve protocol (issue 31): the `questions`,
// `answer` and `told` ops, end to end through handle_line.
#include <gtest/gtest.h>

#include "precon/exec/learned_task.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "serve/protocol.hpp"
#include "tests/parameters_support.hpp"
#include "tests/test_support.hpp"

namespace precon {
namespace {

using nlohmann::json;

json ask(ServeSession& serve, const json& request) {
  return json::parse(serve.handle_line(request.dump()));
}

bool asks(const json& questions, const std::string& kind, const std::string& behavior) {
  for (const auto& q : questions)
    if (q["kind"] == kind && q["behavior"] == behavior) return true;
  return false;
}

// robot-3: "What must be done before CC?" first (St and Su before it, both
// at strength 0.8), then "Is F needed every time?".
ServeSession robot3(Mode mode = Mode::imitate) {
  return ServeSession(test::load_example("robot-3"), mode, 0);
}

TEST(ServeAsk, QuestionsAreTheCurrentQuestionsBestFirst) {
  auto serve = robot3();
  json all = ask(serve, {{"op", "questions"}});
  ASSERT_EQ(all["ok"], true) << all;
  ASSERT_GE(all["questions"].size(), 2u);
  EXPECT_EQ(all["count"], all["questions"].size());
  EXPECT_EQ(all["questions"][0]["text"], "What must be done before CC?");
  EXPECT_EQ(all["questions"][0]["kind"], "preconditions");
  EXPECT_FALSE(all["questions"][0]["candidates"].empty());
  json one = ask(serve, {{"op", "questions"}, {"max", 1}});
  ASSERT_EQ(one["questions"].size(), 1u);
  EXPECT_EQ(one["questions"][0], all["questions"][0]);
  EXPECT_EQ(one["count"], all["count"]);
  EXPECT_EQ(ask(serve, {{"op", "told"}})["told"], (json{{"preconditions", json::array()},
                                                        {"required", json::array()},
                                                        {"optional", json::array()}}));
}

TEST(ServeAsk, AnAnswerIsToldAndNotAskedAgain) {
  auto serve = robot3();
  json before = ask(serve, {{"op", "questions"}});
  json answer = ask(serve, {{"op", "answer"},
                            {"kind", "preconditions"},
                            {"behavior", "CC"},
                            {"needs", {"St"}}});
  ASSERT_EQ(answer["ok"], true) << answer;
  EXPECT_EQ(answer["told"]["preconditions"],
            (json::array({{{"behavior", "CC"}, {"needs", {"St"}}}})));
  // The reply names the next question, which is the next of the old list.
  ASSERT_EQ(answer["questions"].size(), 1u);
  EXPECT_NE(answer["questions"][0]["text"], "What must be done before CC?");
  json after = ask(serve, {{"op", "questions"}});
  EXPECT_FALSE(asks(after["questions"], "preconditions", "CC"));
  EXPECT_EQ(after["questions"][0], answer["questions"][0]);
  EXPECT_EQ(after["count"], answer["count"]);
  EXPECT_EQ(serve.model().told().preconditions.size(), 1u);
  EXPECT_EQ(ask(serve, {{"op", "told"}})["told"], answer["told"]);

  json required = ask(serve, {{"op", "answer"},
                              {"kind", "required"},
                              {"behavior", "F"},
                              {"required", false}});
  ASSERT_EQ(required["ok"], true) << required;
  EXPECT_EQ(required["told"]["optional"], json::array({"F"}));
  EXPECT_EQ(required["told"]["preconditions"],
            (json::array({{{"behavior", "CC"}, {"needs", {"St"}}}})));
  EXPECT_FALSE(asks(ask(serve, {{"op", "questions"}})["questions"], "required", "F"));
}

// The sandwich (tests/data): "Are Ha and Tu alternatives?" answered yes is
// a told choice; answered no on its own session, told not alternatives.
// Either way the question is not asked again.
TEST(ServeAsk, AnAlternativesAnswerIsToldAndNotAskedAgain) {
  for (bool yes : {true, false}) {
    auto model = std::make_shared<const Model>(
        Model::learn(load_task(test::source_dir() + "/tests/data/sandwich.yaml")));
    ServeSession serve(model, Mode::generalize, 0);
    json before = ask(serve, {{"op", "questions"}});
    ASSERT_TRUE(asks(before["questions"], "alternatives", "Ha")) << before;
    json q;
    for (const auto& each : before["questions"])
      if (each["kind"] == "alternatives") q = each;
    EXPECT_EQ(q["text"], "Are Ha and Tu alternatives?");
    EXPECT_EQ(q["options"][1]["behavior"], "Tu");
    EXPECT_EQ(q["choice"], true);
    json answer = ask(serve, {{"op", "answer"},
                              {"kind", "alternatives"},
                              {"behavior", "Ha"},
                              {"options", {"Ha", "Tu"}},
                              {"alternatives", yes}});
    ASSERT_EQ(answer["ok"], true) << answer;
    EXPECT_EQ(answer["told"][yes ? "alternatives" : "not_alternatives"],
              json::array({json::array({"Ha", "Tu"})}));
    EXPECT_FALSE(asks(ask(serve, {{"op", "questions"}})["questions"], "alternatives", "Ha"));
    EXPECT_EQ(serve.model().told().alternatives.size(), yes ? 1u : 0u);
  }
  // Refused: one option, the question's behavior not first, not a boolean.
  auto model = std::make_shared<const Model>(
      Model::learn(load_task(test::source_dir() + "/tests/data/sandwich.yaml")));
  ServeSession serve(model, Mode::generalize, 0);
  for (const json& bad :
       {json{{"options", {"Ha"}}, {"alternatives", true}},
        json{{"options", {"Tu", "Ha"}}, {"alternatives", true}},
        json{{"options", {"Ha", "Tu"}}, {"alternatives", "yes"}},
        json{{"options", {"Ha", "Xx"}}, {"alternatives", true}}}) {
    json request = bad;
    request["op"] = "answer";
    request["kind"] = "alternatives";
    request["behavior"] = "Ha";
    EXPECT_EQ(ask(serve, request)["ok"], false) << request;
  }
  EXPECT_TRUE(serve.model().told().empty());
}

// Issue 36: "Would blue_medium do as Clean's toy?" answered over serve is a
// told fits (or does_not_fit), and not asked again.
TEST(ServeAsk, ACategoryAnswerIsToldAndNotAskedAgain) {
  const std::string toys = test::kToysOfAnUndeterminedCategory;
  for (bool yes : {true, false}) {
    auto model =
        std::make_shared<const Model>(Model::learn(parse_task_yaml(toys, "toys.yaml")));
    ServeSession serve(model, Mode::imitate, 0);
    json before = ask(serve, {{"op", "questions"}});
    json q;
    for (const auto& each : before["questions"])
      if (each["kind"] == "category") q = each;
    ASSERT_FALSE(q.is_null()) << before;
    EXPECT_EQ(q["text"], "Would blue_medium do as Clean's toy?");
    EXPECT_EQ(q["parameter"], "toy");
    EXPECT_EQ(q["object"], "blue_medium");
    EXPECT_EQ(q["hypotheses"].size(), 3u);
    json answer = ask(serve, {{"op", "answer"},
                              {"kind", "category"},
                              {"behavior", "Clean"},
                              {"parameter", "toy"},
                              {"object", "blue_medium"},
                              {"fits", yes}});
    ASSERT_EQ(answer["ok"], true) << answer;
    EXPECT_EQ(answer["told"][yes ? "fits" : "does_not_fit"],
              json::array({json{{"parameter", "Clean.toy"}, {"objects", {"blue_medium"}}}}));
    // Kept: a range over a member of the temporary reply would read freed
    // memory (the reply dies before the loop).
    const json after = ask(serve, {{"op", "questions"}});
    for (const auto& each : after["questions"])
      EXPECT_FALSE(each["kind"] == "category" && each["object"] == "blue_medium") << each;
    // Refused: an unknown parameter or object, a fits that is not a boolean.
    EXPECT_EQ(ask(serve, {{"op", "answer"},
                          {"kind", "category"},
                          {"behavior", "Clean"},
                          {"parameter", "toy"},
                          {"object", "car"},
                          {"fits", true}})["ok"],
              false);
    EXPECT_EQ(ask(serve, {{"op", "answer"},
                          {"kind", "category"},
                          {"behavior", "Clean"},
                          {"parameter", "cup"},
                          {"object", "red_small"},
                          {"fits", true}})["ok"],
              false);
    EXPECT_EQ(ask(serve, {{"op", "answer"},
                          {"kind", "category"},
                          {"behavior", "Clean"},
                          {"parameter", "toy"},
                          {"object", "red_small"},
                          {"fits", "yes"}})["ok"],
              false);
  }
}

TEST(ServeAsk, ABadAnswerIsRefusedAndNothingChanges) {
  auto serve = robot3();
  ASSERT_EQ(ask(serve, {{"op", "record"}, {"step", "Su(1)"}, {"actor", "robot"}})["ok"],
            true);
  json questions = ask(serve, {{"op", "questions"}});
  json state = ask(serve, {{"op", "state"}});
  const Model* model = &serve.model();
  auto refused = [&](const json& request, const std::string& says) {
    json reply = ask(serve, request);
    EXPECT_EQ(reply["ok"], false) << request;
    EXPECT_NE(reply.value("error", "").find(says), std::string::npos)
        << reply << " should say " << says;
    EXPECT_EQ(&serve.model(), model);
    EXPECT_EQ(ask(serve, {{"op", "questions"}}), questions);
    EXPECT_EQ(ask(serve, {{"op", "state"}}), state);
  };
  json base = {{"op", "answer"}, {"kind", "preconditions"}, {"behavior", "CC"}};
  refused({{"op", "answer"}, {"behavior", "CC"}, {"needs", json::array()}}, "missing \"kind\"");
  refused({{"op", "answer"}, {"kind", "maybe"}, {"behavior", "CC"}},
          "\"kind\" must be \"preconditions\", \"required\", \"alternatives\" or "
          "\"category\"");
  refused(base, "missing \"needs\"");
  json bad = base;
  bad["needs"] = "St";
  refused(bad, "\"needs\": expected a list");
  bad["needs"] = {"Nope"};
  refused(bad, "Nope");
  bad["needs"] = {"CC"};
  refused(bad, "answer refused, nothing changed");
  bad["needs"] = {"St", "St"};
  refused(bad, "named twice");
  refused({{"op", "answer"}, {"kind", "required"}, {"behavior", "F"}, {"required", "yes"}},
          "expected true or false");
  refused({{"op", "answer"}, {"kind", "required"}, {"behavior", "Zz"}, {"required", true}},
          "Zz");
  // A second answer that contradicts the first is refused.
  ASSERT_EQ(ask(serve, {{"op", "answer"},
                        {"kind", "required"},
                        {"behavior", "F"},
                        {"required", true}})["ok"],
            true);
  questions = ask(serve, {{"op", "questions"}});
  state = ask(serve, {{"op", "state"}});
  model = &serve.model();
  refused({{"op", "answer"}, {"kind", "required"}, {"behavior", "F"}, {"required", false}},
          "answer refused");
  // A cycle of told preconditions.
  ASSERT_EQ(ask(serve, {{"op", "answer"},
                        {"kind", "preconditions"},
                        {"behavior", "CC"},
                        {"needs", {"St"}}})["ok"],
            true);
  questions = ask(serve, {{"op", "questions"}});
  state = ask(serve, {{"op", "state"}});
  model = &serve.model();
  refused({{"op", "answer"}, {"kind", "preconditions"}, {"behavior", "St"}, {"needs", {"CC"}}},
          "answer refused");
}

TEST(ServeAsk, ARunningSessionKeepsItsStepsUnderTheNewModel) {
  for (Mode mode : {Mode::imitate, Mode::generalize}) {
    auto serve = robot3(mode);
    std::vector<json> recorded;
    for (int i = 0; i < 2; ++i) {
      json next = ask(serve, {{"op", "next"}});
      ASSERT_FALSE(next["step"].is_null()) << next;
      ASSERT_EQ(ask(serve, {{"op", "record"}, {"step", next["step"]}, {"actor", "robot"}})["ok"],
                true);
    }
    json steps = ask(serve, {{"op", "state"}})["steps"];
    ASSERT_EQ(steps.size(), 2u);
    json answer = ask(serve, {{"op", "answer"},
                              {"kind", "preconditions"},
                              {"behavior", "CC"},
                              {"needs", {"St", "Su"}}});
    ASSERT_EQ(answer["ok"], true) << answer;
    json state = ask(serve, {{"op", "state"}});
    EXPECT_EQ(state["steps"], steps) << to_string(mode);
    EXPECT_EQ(state["mode"], std::string(to_string(mode)));
    // The session is the replay of its steps under the new model, and it
    // goes on: undo and next work on it.
    ServeSession fresh(std::make_shared<const Model>(serve.model()), mode, 0);
    for (const auto& s : steps)
      ASSERT_EQ(ask(fresh, {{"op", "record"},
                            {"step", {{"behavior", s["behavior"]}, {"amount", s["amount"]}}},
                            {"actor", s["actor"]}})["ok"],
                true);
    EXPECT_EQ(ask(fresh, {{"op", "state"}}), state);
    EXPECT_EQ(ask(fresh, {{"op", "next"}}), ask(serve, {{"op", "next"}}));
    json undone = ask(serve, {{"op", "undo"}});
    ASSERT_EQ(undone["ok"], true);
    EXPECT_EQ(undone["steps"].size(), 1u);
    // reset starts over under the new model, with the answer kept.
    ASSERT_EQ(ask(serve, {{"op", "reset"}})["ok"], true);
    EXPECT_EQ(serve.model().told().preconditions.size(), 1u);
    EXPECT_EQ(ask(serve, {{"op", "check"}})["ok"], true);
  }
}

TEST(ServeAsk, OpsListsTheAskingOps) {
  auto serve = robot3();
  json ops = ask(serve, {{"op", "ops"}})["ops"];
  for (const char* op : {"questions", "answer", "told"})
    EXPECT_NE(std::find(ops.begin(), ops.end(), op), ops.end()) << op;
}

}  // namespace
}  // namespace precon
