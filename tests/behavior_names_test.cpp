// Behaviors by name where the task names them (issue 33): serve's replies
// and the check JSON keep each ID as it was ("behavior") and add the
// catalogue's name beside it ("name"; the ID when it has none).
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "formats/json/json.hpp"
#include "precon/learn/model.hpp"
#include "serve/protocol.hpp"
#include "tests/test_support.hpp"

namespace precon {
namespace {

using nlohmann::json;

json ask_line(ServeSession& serve, const std::string& line) {
  return json::parse(serve.handle_line(line));
}

TEST(BehaviorNames, ServeNamesTheStepsItProposesAndRecords) {
  ServeSession serve(test::load_example("sim-1"), Mode::imitate, 0);
  json next = ask_line(serve, R"j({"op": "next"})j");
  EXPECT_EQ(next["step"]["behavior"], "F");
  EXPECT_EQ(next["step"]["name"], "Add Flour");
  ask_line(serve, R"j({"op": "record", "step": "F(1)", "actor": "robot"})j");
  json state = ask_line(serve, R"j({"op": "state"})j");
  EXPECT_EQ(state["in_progress"]["behavior"], "F");
  EXPECT_EQ(state["in_progress"]["name"], "Add Flour");
  EXPECT_EQ(state["steps"][0]["name"], "Add Flour");
}

TEST(BehaviorNames, ABehaviorWithoutANameIsNamedByItsId) {
  auto model = std::make_shared<const Model>(
      Model::learn(parse_logged_text("A B\nA B\n", "t.txt")));
  ServeSession serve(model, Mode::imitate, 0);
  json next = ask_line(serve, R"j({"op": "next"})j");
  EXPECT_EQ(next["step"], (json{{"behavior", "A"}, {"name", "A"}, {"amount", 1}}));
  ask_line(serve, R"j({"op": "record", "step": "Zz(1)", "actor": "helper"})j");
  EXPECT_EQ(ask_line(serve, R"j({"op": "state"})j")["steps"][0]["name"], "Zz");
}

TEST(BehaviorNames, TheCheckJsonNamesEachAmountsBehavior) {
  ServeSession serve(test::load_example("sim-1"), Mode::generalize, 0);
  json reply = ask_line(serve, R"j({"op": "check", "steps": "F(2) F(2)"})j");
  ASSERT_EQ(reply["ok"], true) << reply.dump();
  const json& amounts = reply["check"]["amounts"];
  ASSERT_FALSE(amounts.empty()) << reply.dump();
  EXPECT_EQ(amounts[0]["behavior"], "F");
  EXPECT_EQ(amounts[0]["name"], "Add Flour");
}

}  // namespace
}  // namespace precon
