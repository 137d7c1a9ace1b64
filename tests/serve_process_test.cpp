// `precon serve` as a separate process over pipes: a script plays robot and
// helper, the way a robot controller would.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "precon/exec/run.hpp"
#include "precon/task/demonstration.hpp"
#include "tests/child_process.hpp"
#include "tests/test_support.hpp"
#include "tools/thesis.hpp"

namespace precon {
namespace {

using nlohmann::json;
using test::ChildProcess;

// Sends one request and reads its reply, which must be one JSON object.
json ask(ChildProcess& serve, const std::string& request) {
  serve.write_line(request);
  std::string line;
  EXPECT_TRUE(serve.read_line(line)) << "no reply to " << request;
  json reply = json::parse(line, nullptr, false);
  EXPECT_TRUE(reply.is_object()) << "reply is not one JSON object: " << line;
  EXPECT_TRUE(reply.contains("ok")) << line;
  return reply;
}

json ask_json(ChildProcess& serve, const json& request) {
  return ask(serve, request.dump());
}

std::string canonical(const std::string& steps) {
  return format_steps(parse_steps(steps));
}

struct Played {
  std::vector<std::string> all;
  std::vector<std::string> robot;
  std::string outcome;
};

// The thesis's helper run as a controller plays it: before each of the robot's
// steps, the helper does what its events say once K steps are done.
Played play(ChildProcess& serve, std::vector<HelperEvent> events) {
  std::stable_sort(
      events.begin(), events.end(),
      [](const HelperEvent& a, const HelperEvent& b) { return a.after < b.after; });
  Played played;
  std::size_t next_event = 0;
  for (int guard = 0; guard < 1000; ++guard) {
    while (next_event < events.size() && events[next_event].after <= played.all.size()) {
      const Step& step = events[next_event++].step;
      std::string text = format_step(step.behavior, step.amount);
      json reply =
          ask_json(serve, json{{"op", "record"}, {"step", text}, {"actor", "helper"}});
      EXPECT_EQ(reply["ok"], true) << reply;
      played.all.push_back(text);
    }
    json next = ask(serve, R"j({"op": "next"})j");
    EXPECT_EQ(next["ok"], true) << next;
    if (next["step"].is_null()) {
      played.outcome = next["outcome"].get<std::string>();
      return played;
    }
    // The controller echoes the step it was given, in the object form.
    json reply = ask_json(
        serve, json{{"op", "record"}, {"step", next["step"]}, {"actor", "robot"}});
    EXPECT_EQ(reply["ok"], true) << reply;
    std::string text = format_step(next["step"]["behavior"].get<std::string>(),
                                   *Amount::parse(next["step"]["amount"].dump()));
    played.all.push_back(text);
    played.robot.push_back(text);
  }
  ADD_FAILURE() << "the session never ended";
  return played;
}

std::string joined(const std::vector<std::string>& steps) {
  std::string out;
  for (const auto& s : steps) out += (out.empty() ? "" : " ") + s;
  return out;
}

TEST(ServeProcess, EveryThesisHelperRunGivesTheThesisSequence) {
  std::size_t runs = 0;
  for (const auto& id : test::example_ids()) {
    auto thesis = parse_thesis_scenario(test::read_text(test::example_path(id)), id);
    if (thesis.helper.empty()) continue;
    std::vector<HelperEvent> events;
    for (const auto& h : thesis.helper) events.push_back(parse_helper_event(h));
    for (std::uint64_t seed : {0, 7}) {
      SCOPED_TRACE(id + " seed " + std::to_string(seed));
      ChildProcess serve(
          {"serve", test::example_path(id), "--seed", std::to_string(seed)});
      Played played = play(serve, events);
      EXPECT_EQ(played.outcome, "done");
      if (!thesis.helper_output.empty())
        EXPECT_EQ(joined(played.all), canonical(thesis.helper_output));
      if (!thesis.helper_robot_steps.empty())
        EXPECT_EQ(joined(played.robot), canonical(thesis.helper_robot_steps));
      json state = ask(serve, R"j({"op": "state"})j");
      EXPECT_EQ(state["outcome"], "done");
      EXPECT_EQ(state["steps"].size(), played.all.size());
      EXPECT_EQ(serve.wait(), 0);
      ++runs;
    }
  }
  EXPECT_GE(runs, 2 * 11u) << "every thesis helper run, at two seeds";
}

TEST(ServeProcess, SurvivesMalformedLinesMixedWithValidOnesAndAnswersEach) {
  ChildProcess serve({"serve", test::example_path("sim-4")});
  const std::vector<std::string> bad = {
      "",
      "hello",
      "{",
      "[1, 2]",
      "42",
      "\"next\"",
      "{\"op\": 3}",
      "{\"no_op\": true}",
      "{\"op\": \"dance\"}",
      "{\"op\": \"record\"}",
      "{\"op\": \"record\", \"step\": \"E(\", \"actor\": \"helper\"}",
      "{\"op\": \"record\", \"step\": \"E(-1)\", \"actor\": \"helper\"}",
      "{\"op\": \"record\", \"step\": \"E(1) F(2)\", \"actor\": \"helper\"}",
      "{\"op\": \"record\", \"step\": \"E(1)\", \"actor\": \"dog\"}",
      "{\"op\": \"record\", \"step\": \"E(1)\"}",
      "{\"op\": \"record\", \"step\": {\"behavior\": \"1E\"}, \"actor\": \"robot\"}",
      "{\"op\": \"record\", \"step\": {\"behavior\": \"E\", \"amount\": \"x\"}, "
      "\"actor\": \"robot\"}",
      "{\"op\": \"reset\", \"seed\": \"three\"}",
      "{\"op\": \"reset\", \"seed\": 1.5}",
      "\xff\xfe{\"op\": \"next\"}",
      "{\"op\": \"next\"} trailing",
  };
  // Advance a little so that the state is not the initial one.
  json first = ask(serve, R"j({"op": "next"})j");
  ASSERT_EQ(first["ok"], true);
  ASSERT_EQ(
      ask_json(serve,
               json{{"op", "record"}, {"step", first["step"]}, {"actor", "robot"}})["ok"],
      true);
  json before = ask(serve, R"j({"op": "state"})j");
  json expected_next = ask(serve, R"j({"op": "next", "id": "n1"})j");
  ASSERT_EQ(expected_next["ok"], true);
  for (const auto& line : bad) {
    json reply = ask(serve, line);
    EXPECT_EQ(reply["ok"], false) << line;
    EXPECT_TRUE(reply["error"].is_string() && !reply["error"].get<std::string>().empty())
        << line;
    EXPECT_EQ(ask(serve, R"j({"op": "state"})j"), before) << "changed by: " << line;
    // A valid request between the bad ones is answered normally.
    EXPECT_EQ(ask(serve, R"j({"op": "next", "id": "n1"})j"), expected_next);
  }
  EXPECT_EQ(serve.wait(), 0);
}

TEST(ServeProcess, EndOfInputEndsCleanlyAndStdoutHoldsOnlyReplies) {
  ChildProcess serve({"serve", test::example_path("sim-1"), "--seed", "3"});
  serve.write_line(R"j({"op": "next"})j");
  serve.write_line(R"j({"op": "record", "step": "F(2)", "actor": "robot"})j");
  serve.write_line("not json");
  serve.close_input();
  std::string all = serve.read_all();
  EXPECT_EQ(serve.wait(), 0);
  std::size_t lines = 0;
  for (std::size_t begin = 0; begin < all.size();) {
    auto end = all.find('\n', begin);
    ASSERT_NE(end, std::string::npos) << "the last reply has no newline";
    EXPECT_TRUE(json::parse(all.substr(begin, end - begin), nullptr, false).is_object());
    ++lines;
    begin = end + 1;
  }
  EXPECT_EQ(lines, 3u);
}

TEST(ServeProcess, ABadTaskFileIsExitTwoWithNothingOnStdout) {
  namespace fs = std::filesystem;
  fs::path err =
      fs::temp_directory_path() / ("precon_serve_err_" + std::to_string(::getpid()));
  ChildProcess serve({"serve", "/nonexistent/task.yaml"}, err.string());
  EXPECT_EQ(serve.read_all(), "");
  EXPECT_EQ(serve.wait(), 2);
  EXPECT_FALSE(test::read_text(err.string()).empty());
  fs::remove(err);
}

TEST(ServeProcess, ADivergingStepIsAnsweredWithTheReason) {
  ChildProcess serve({"serve", test::example_path("sim-1")});
  json reply = ask(serve, R"j({"op": "record", "step": "CC(2)", "actor": "helper"})j");
  EXPECT_EQ(reply["ok"], true);
  EXPECT_EQ(reply["outcome"], "diverged");
  EXPECT_NE(reply["divergence"]["message"].get<std::string>().find("CC(2)"),
            std::string::npos);
  json next = ask(serve, R"j({"op": "next"})j");
  EXPECT_TRUE(next["step"].is_null());
  EXPECT_EQ(next["outcome"], "diverged");
  json reset = ask(serve, R"j({"op": "reset", "seed": 3})j");
  EXPECT_EQ(reset["ok"], true);
  EXPECT_EQ(reset["seed"], 3);
  EXPECT_EQ(ask(serve, R"j({"op": "next"})j")["step"],
            (json{{"behavior", "F"}, {"name", "Add Flour"}, {"amount", 2}}));
  EXPECT_EQ(serve.wait(), 0);
}

}  // namespace
}  // namespace precon
