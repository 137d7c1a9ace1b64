// `precon web` over HTTP (docs/protocol.md, "Over HTTP: precon web"): the
// program runs as a child process on a free port of 127.0.0.1, and the tests
// talk to it with cpp-httplib's client, every read with a timeout.
#include <gtest/gtest.h>
#include <httplib.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <fstream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

#include "formats/json/json.hpp"
#include "precon/exec/policy_factory.hpp"
#include "precon/exec/run.hpp"
#include "precon/learn/model.hpp"
#include "serve/protocol.hpp"
#include "tests/child_process.hpp"
#include "tests/web_process.hpp"
#include "tests/test_support.hpp"
#include "tools/thesis.hpp"

namespace precon {
namespace {

using nlohmann::json;

using test::WebProcess;
using test::web_temp_path;

std::string steps_text(const json& state) {
  std::vector<ExecutedStep> steps;
  for (const auto& s : state["steps"]) {
    steps.push_back(
        ExecutedStep{s["behavior"].get<std::string>(), amount_from_json(s["amount"]),
                     s["actor"] == "helper" ? Actor::helper : Actor::robot, false});
  }
  return format_execution(steps, true);
}

TEST(WebApi, EveryThesisHelperRunThroughTheApiGivesTheThesisSequence) {
  std::size_t runs = 0;
  for (const auto& id : test::example_ids()) {
    ThesisScenario thesis =
        parse_thesis_scenario(test::read_text(test::example_path(id)), id);
    if (thesis.helper.empty()) continue;
    SCOPED_TRACE(id);
    std::vector<HelperEvent> events;
    for (const auto& h : thesis.helper) events.push_back(parse_helper_event(h));
    std::stable_sort(events.begin(), events.end(),
                     [](const auto& a, const auto& b) { return a.after < b.after; });
    WebProcess web({test::example_path(id)});
    ASSERT_TRUE(web.started());
    auto model = test::load_example(id);
    for (std::uint64_t seed : {0, 7}) {
      json created = web.post("/api/sessions", {{"seed", seed}});
      ASSERT_EQ(created["ok"], true) << created.dump();
      std::string path = "/api/sessions/" + created["id"].get<std::string>();
      std::size_t next_event = 0;
      std::size_t steps = 0;
      for (int guard = 0; guard < 1000; ++guard) {
        while (next_event < events.size() && events[next_event].after <= steps) {
          const Step& s = events[next_event++].step;
          json r = web.post(
              path + "/record",
              {{"step", format_step(s.behavior, s.amount)}, {"actor", "helper"}});
          ASSERT_EQ(r["ok"], true) << r.dump();
          ++steps;
        }
        json next = web.post(path + "/next");
        ASSERT_EQ(next["ok"], true);
        if (next["step"].is_null()) break;
        json r = web.post(path + "/record", {{"step", next["step"]}, {"actor", "robot"}});
        ASSERT_EQ(r["ok"], true) << r.dump();
        ++steps;
      }
      json state = web.state(created["id"]);
      SessionState expected = execute(model, make_policy("imitate", model), seed, events);
      EXPECT_EQ(state["outcome"], "done");
      EXPECT_EQ(steps_text(state), format_execution(expected.steps, true));
      if (!thesis.helper_output.empty()) {
        std::string plain =
            std::regex_replace(steps_text(state), std::regex("[\\[\\]]"), "");
        EXPECT_EQ(plain, format_steps(parse_steps(thesis.helper_output)));
      }
      ++runs;
    }
    EXPECT_EQ(web.stop(), 0);
  }
  EXPECT_GE(runs, 8u);
}

class WebSim1 : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(web_.started()); }
  WebProcess web_{std::vector<std::string>{test::example_path("sim-1")}};
};

TEST_F(WebSim1, MalformedRequestsGetA4xxJsonErrorAndLeaveTheSessionAsItWas) {
  json created = web_.post("/api/sessions");
  std::string id = created["id"];
  std::string path = "/api/sessions/" + id;
  ASSERT_EQ(web_.post(path + "/record", {{"step", "F(2)"}, {"actor", "robot"}})["ok"],
            true);
  json before = web_.state(id);
  static const char kNul[] = "{\"step\": \"E(1)\"\0}";
  struct Bad {
    std::string method, path, body;
    int status;
  };
  std::vector<Bad> bad = {
      {"POST", path + "/record", "hello", 400},
      {"POST", path + "/record", "[1, 2]", 400},
      {"POST", path + "/record", R"j({"step": "E(", "actor": "robot"})j", 400},
      {"POST", path + "/record", R"j({"step": "E(0)", "actor": "robot"})j", 400},
      {"POST", path + "/record", R"j({"step": "E(1) E(1)", "actor": "robot"})j", 400},
      {"POST", path + "/record", R"j({"step": "E(1)", "actor": "cat"})j", 400},
      {"POST", path + "/record", R"j({"step": "E(1)"})j", 400},
      {"POST", path + "/record", std::string(kNul, sizeof kNul - 1), 400},
      {"POST", path + "/reset", R"j({"seed": -1})j", 400},
      {"POST", path + "/check", R"j({"mode": "guess"})j", 400},
      {"POST", path + "/record", std::string(2 << 20, ' '), 413},
      {"POST", path + "/jump", "{}", 404},
      {"POST", "/api/sessions/s99/record", R"j({"step": "E(1)", "actor": "robot"})j",
       404},
      {"GET", path + "/record", "", 405},
      {"POST", "/api/task", "{}", 405},
      {"GET", "/api/nothing", "", 404},
      {"GET", "/api/graph?unit=Q", "", 404},
      {"GET", "/api/variants?limit=-3", "", 400},
      {"POST", "/api/sessions", R"j({"mode": "guess"})j", 400},
  };
  for (const auto& b : bad) {
    SCOPED_TRACE(b.method + " " + b.path + " " + b.body.substr(0, 60));
    auto [status, body] = web_.call(b.method, b.path, b.body);
    EXPECT_EQ(status, b.status);
    ASSERT_TRUE(body.is_object()) << "not a JSON object";
    EXPECT_EQ(body["ok"], false);
    EXPECT_TRUE(body["error"].is_string() && !body["error"].get<std::string>().empty());
    EXPECT_EQ(web_.state(id), before);
  }
  // The same message as serve gives.
  auto [status, body] =
      web_.call("POST", path + "/record", R"j({"step": "E(", "actor": "robot"})j");
  EXPECT_EQ(
      body["error"],
      "\"step\": \"E(\": expected ')' to close the amount, found the end of the line "
      "(column 3)");
  EXPECT_EQ(web_.get("/api/sessions")["sessions"].size(), 1u);
}

// A step the task's catalogue does not allow is refused with serve's message
// (issue 34, item 2): 400, and the session is as it was.
TEST_F(WebSim1, AStepTheCatalogueDoesNotAllowIsA400) {
  std::string path = "/api/sessions/" + web_.post("/api/sessions")["id"].get<std::string>();
  json before = web_.state(path.substr(path.rfind('/') + 1));
  auto [status, body] =
      web_.call("POST", path + "/record", R"j({"step": "E(3)", "actor": "helper"})j");
  EXPECT_EQ(status, 400);
  EXPECT_EQ(body["error"], "\"step\": behavior 'E' cannot do 3 in one step (allowed: 1, 2)");
  auto [unknown_status, unknown] =
      web_.call("POST", path + "/record", R"j({"step": "Qq", "actor": "helper"})j");
  EXPECT_EQ(unknown_status, 400);
  EXPECT_EQ(unknown["error"].get<std::string>().rfind("\"step\": unknown behavior 'Qq'", 0),
            0u)
      << unknown;
  EXPECT_EQ(web_.state(path.substr(path.rfind('/') + 1)), before);
}

TEST_F(WebSim1, EveryRequestNeedsTheToken) {
  httplib::Client c = web_.client();
  for (const std::string path : {"/", "/api/task", "/api/sessions", "/api/variants"}) {
    SCOPED_TRACE(path);
    auto none = c.Get(path);
    ASSERT_TRUE(none);
    EXPECT_EQ(none->status, 403);
    EXPECT_EQ(json::parse(none->body)["ok"], false);
    auto wrong = c.Get(path + "?token=" + std::string(32, '0'));
    ASSERT_TRUE(wrong);
    EXPECT_EQ(wrong->status, 403);
    auto header = c.Get(path, {{"X-Precon-Token", "nope"}});
    ASSERT_TRUE(header);
    EXPECT_EQ(header->status, 403);
    auto right = c.Get(path + "?token=" + web_.token());
    ASSERT_TRUE(right);
    EXPECT_EQ(right->status, 200);
  }
  auto post = c.Post("/api/sessions", "{}", "application/json");
  ASSERT_TRUE(post);
  EXPECT_EQ(post->status, 403);
  EXPECT_TRUE(web_.get("/api/sessions")["sessions"].empty()) << "a session was created";
  auto page = c.Get("/?token=" + web_.token());
  ASSERT_TRUE(page);
  EXPECT_NE(page->get_header_value("Content-Type").find("text/html"), std::string::npos);
  EXPECT_NE(page->body.find("<html"), std::string::npos);
}

TEST_F(WebSim1, TwoSessionsDoNotInterfere) {
  json a = web_.post("/api/sessions", {{"name", "left"}});
  json b = web_.post("/api/sessions", {{"name", "right"}, {"seed", 3}});
  ASSERT_NE(a["id"], b["id"]);
  json b_before = web_.state(b["id"]);
  for (const char* step : {"F(2)", "Sa(1)", "BSo(1)"})
    web_.post("/api/sessions/" + a["id"].get<std::string>() + "/record",
              {{"step", step}, {"actor", "robot"}});
  web_.post("/api/sessions/" + b["id"].get<std::string>() + "/record",
            {{"step", "E(2)"}, {"actor", "helper"}});
  json a_state = web_.state(a["id"]);
  json b_state = web_.state(b["id"]);
  EXPECT_EQ(a_state["steps"].size(), 3u);
  EXPECT_EQ(a_state["outcome"], "in_progress");
  EXPECT_EQ(b_state["steps"].size(), 1u);
  EXPECT_EQ(b_state["outcome"], "diverged");
  EXPECT_EQ(b_state["seed"], 3);
  web_.post("/api/sessions/" + b["id"].get<std::string>() + "/undo");
  EXPECT_EQ(web_.state(b["id"]), b_before);
  EXPECT_EQ(web_.state(a["id"]), a_state);
  json list = web_.get("/api/sessions")["sessions"];
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0]["name"], "left");
  EXPECT_EQ(list[0]["steps"], 3);
  EXPECT_EQ(list[1]["name"], "right");
}

TEST_F(WebSim1, UndoRestoresThePreviousStateExactly) {
  std::string id = web_.post("/api/sessions")["id"];
  std::string path = "/api/sessions/" + id;
  EXPECT_EQ(web_.call("POST", path + "/undo").first, 400) << "nothing to undo";
  std::vector<json> states = {web_.state(id)};
  for (const char* step : {"F(2)", "Sa(1)", "E(1)"}) {
    web_.post(path + "/record", {{"step", step}, {"actor", "helper"}});
    states.push_back(web_.state(id));
  }
  // The third step diverged: nothing more is recorded (issue 34, item 5)...
  EXPECT_EQ(states[3]["outcome"], "diverged");
  for (const char* step : {"BSo(1)", "B(2)"}) {
    auto [status, body] = web_.call(
        "POST", path + "/record", json{{"step", step}, {"actor", "helper"}}.dump());
    EXPECT_EQ(status, 400);
    EXPECT_NE(body.value("error", "").find("diverged at step 3"), std::string::npos)
        << body;
    EXPECT_EQ(web_.state(id), states[3]);
  }
  // ...and undo goes back through the step that diverged.
  for (std::size_t i = states.size() - 1; i > 0; --i) {
    json undone = web_.post(path + "/undo");
    ASSERT_EQ(undone["ok"], true);
    json expected = states[i - 1];
    EXPECT_EQ(undone, expected);
    EXPECT_EQ(web_.state(id), expected);
  }
}

// The two tasks of issue 34, as a new user wrote them.
std::string data_task(const std::string& name) {
  return test::source_dir() + "/tests/data/" + name;
}

// Records `helper`'s steps, then lets the robot finish; the session's view.
json finished_view(const WebProcess& web, const std::string& id,
                   const std::vector<std::string>& helper) {
  std::string path = "/api/sessions/" + id;
  for (const auto& step : helper)
    EXPECT_EQ(web.post(path + "/record", {{"step", step}, {"actor", "helper"}})["ok"], true)
        << step;
  for (int guard = 0; guard < 100; ++guard) {
    json next = web.post(path + "/next");
    if (next["step"].is_null()) break;
    EXPECT_EQ(web.post(path + "/record", {{"step", next["step"]}, {"actor", "robot"}})["ok"],
              true);
  }
  return web.get(path + "/view");
}

// Issue 34, item 6: tea in generalize mode, the helper removes the tea bag
// before the water is poured. The robot finishes, but not as demonstrated:
// done with mistakes, a state of its own.
TEST(WebApi, ADoneSessionWithAMistakeIsDoneWithMistakesNotDone) {
  std::string task = data_task("tea.yaml");
  WebProcess web({task, "--mode", "generalize"});
  ASSERT_TRUE(web.started());
  std::string id = web.post("/api/sessions")["id"];
  json view = finished_view(web, id, {"Bo", "T", "R"});
  EXPECT_EQ(view["state"]["outcome"], "done");
  EXPECT_EQ(view["check"]["consistent"], false);
  EXPECT_EQ(view["check"]["first_error"], 3);
  EXPECT_EQ(view["status"], "done_with_mistakes");
  for (const auto& [node, state] : view["precedence_states"].items())
    EXPECT_NE(state, "allowed") << node;
  json listed = web.get("/api/sessions")["sessions"][0];
  EXPECT_EQ(listed["outcome"], "done");
  EXPECT_EQ(listed["status"], "done_with_mistakes");
  // Done as demonstrated is plain done.
  std::string clean = web.post("/api/sessions")["id"];
  json right = finished_view(web, clean, {});
  EXPECT_EQ(right["check"]["consistent"], true);
  EXPECT_EQ(right["status"], "done");
  EXPECT_EQ(web.get("/api/sessions")["sessions"][1]["status"], "done");
  EXPECT_EQ(web.stop(), 0);
}

// Issue 34, item 6: the sandwich done without butter (an optional step):
// after the end, butter is left out, not "allowed now".
TEST(WebApi, AfterTheEndWhatWasNotDoneIsSkippedNotAllowed) {
  std::string task = data_task("sandwich.yaml");
  WebProcess web({task, "--mode", "generalize"});
  ASSERT_TRUE(web.started());
  std::string id = web.post("/api/sessions")["id"];
  json view = finished_view(web, id, {"Br", "Ha", "Ch", "Le", "To", "Br", "Cu"});
  EXPECT_EQ(view["status"], "done");
  ASSERT_TRUE(view["precedence_states"].contains("Bu"));
  EXPECT_EQ(view["precedence_states"]["Bu"], "skipped");
  for (const auto& [node, state] : view["precedence_states"].items())
    EXPECT_TRUE(state == "done" || state == "skipped") << node << ": " << state;
  // While in progress, it is allowed.
  std::string other = web.post("/api/sessions")["id"];
  web.post("/api/sessions/" + other + "/record", {{"step", "Br"}, {"actor", "helper"}});
  EXPECT_EQ(web.get("/api/sessions/" + other + "/view")["precedence_states"]["Bu"],
            "allowed");
  EXPECT_EQ(web.stop(), 0);
}

TEST_F(WebSim1, TheTaskTheGraphAndTheViewDescribeTheSession) {
  json task = web_.get("/api/task");
  ASSERT_EQ(task["ok"], true);
  EXPECT_EQ(task["demonstrations"], 3);
  EXPECT_EQ(task["units"], json::array({"F+Sa+BSo+B+BSu+Su+V+E+CC"}));
  // The catalogue in the task file's order, with names, units and amounts.
  EXPECT_EQ(task["behaviors"].size(), 11u);
  EXPECT_EQ(task["behaviors"][3]["id"], "F");
  EXPECT_EQ(task["behaviors"][3]["name"], "Add Flour");
  EXPECT_EQ(task["behaviors"][3]["unit"], "cup");
  EXPECT_EQ(task["behaviors"][3]["amounts"], json::array({0.5, 1, 2}));
  EXPECT_TRUE(task["explain"].is_object());
  EXPECT_TRUE(task["precedence"]["nodes"].is_array());
  json graph = web_.get("/api/graph?unit=E");
  EXPECT_EQ(graph["unit"]["id"], "F+Sa+BSo+B+BSu+Su+V+E+CC");
  std::string id = web_.post("/api/sessions")["id"];
  json view = web_.get("/api/sessions/" + id + "/view");
  EXPECT_EQ(view["unit"], "F+Sa+BSo+B+BSu+Su+V+E+CC");
  EXPECT_EQ(view["next"]["step"]["behavior"], "F");
  EXPECT_EQ(view["matched"], json::array({0}));
  EXPECT_EQ(view["agreeing"]["count"], 3);
  EXPECT_EQ(view["precedence_states"]["START"], "done");
  EXPECT_EQ(view["precedence_states"]["END"], "waiting");
  EXPECT_EQ(view["check"]["consistent"], true) << view["check"].dump();
  EXPECT_EQ(view["check"]["steps"], 0);
  for (const char* step :
       {"F(2)", "Sa(1)", "BSo(1)", "B(2)", "BSu(1)", "Su(0.5)", "V(1)", "E(2)", "CC(2)"})
    web_.post("/api/sessions/" + id + "/record", {{"step", step}, {"actor", "robot"}});
  view = web_.get("/api/sessions/" + id + "/view");
  EXPECT_EQ(view["state"]["outcome"], "done");
  EXPECT_TRUE(view["unit"].is_null());
  EXPECT_EQ(view["precedence_states"]["END"], "done");
  for (const auto& [node, state] : view["precedence_states"].items())
    EXPECT_EQ(state, "done") << node;
}

TEST(WebApi, VariantsGroupCountFilterAndPage) {
  std::string task = web_temp_path("variants.txt");
  std::ofstream(task)
      << "a(1) b(1) c(1)\nb(1) a(1) c(1)\na(1) b(1) c(1)\nc(1) a(1) b(1)\n"
         "b(1) a(1) c(1)\na(1) b(1) c(1)\n";
  WebProcess web({task});
  ASSERT_TRUE(web.started());
  json all = web.get("/api/variants");
  EXPECT_EQ(all["total_demonstrations"], 6);
  EXPECT_EQ(all["distinct"], 3);
  EXPECT_EQ(all["matching"], 3);
  ASSERT_EQ(all["items"].size(), 3u);
  EXPECT_EQ(all["items"][0]["steps"], "a(1) b(1) c(1)");
  EXPECT_EQ(all["items"][0]["count"], 3);
  EXPECT_EQ(all["items"][0]["first"], 1);
  EXPECT_EQ(all["items"][1]["steps"], "b(1) a(1) c(1)");
  EXPECT_EQ(all["items"][1]["first"], 2);
  EXPECT_EQ(all["items"][2]["count"], 1);
  EXPECT_EQ(all["items"][0]["units"].size(), 3u);
  json page = web.get("/api/variants?offset=1&limit=1");
  ASSERT_EQ(page["items"].size(), 1u);
  EXPECT_EQ(page["items"][0]["steps"], "b(1) a(1) c(1)");
  json filtered = web.get("/api/variants?filter=a(1)%20b");
  EXPECT_EQ(filtered["matching"], 2);
  EXPECT_EQ(filtered["items"][0]["steps"], "a(1) b(1) c(1)");
  EXPECT_EQ(filtered["items"][1]["steps"], "c(1) a(1) b(1)");
  EXPECT_EQ(web.get("/api/variants?filter=x")["matching"], 0);
  EXPECT_EQ(web.get("/api/variants?limit=100000")["limit"], 500);
  // A text task has no case IDs: no first_case.
  EXPECT_FALSE(all["items"][0].contains("first_case"));
  EXPECT_EQ(web.stop(), 0);
  std::remove(task.c_str());
}

TEST(WebApi, VariantsNameTheirFirstCaseByItsCaseId) {
  // CSV cases, in case order (numeric-aware: 2 before 10).
  std::string log = web_temp_path("variants.csv");
  std::ofstream(log) << "case:concept:name,concept:name\n10,a\n10,b\n2,b\n2,a\n7,a\n7,b\n";
  WebProcess web({log});
  ASSERT_TRUE(web.started());
  json all = web.get("/api/variants");
  ASSERT_EQ(all["items"].size(), 2u);
  EXPECT_EQ(all["items"][0]["steps"], "a(1) b(1)");
  EXPECT_EQ(all["items"][0]["count"], 2);
  EXPECT_EQ(all["items"][0]["first"], 2);
  EXPECT_EQ(all["items"][0]["first_case"], "7");
  EXPECT_EQ(all["items"][1]["first_case"], "2");
  EXPECT_EQ(web.stop(), 0);
  std::remove(log.c_str());
}

// Reads `event: state` events from the stream until `want` arrived or 5 s
// passed; the stream is cancelled then, so the test never hangs.
class EventReader {
 public:
  EventReader(const WebProcess& web, const std::string& id, std::size_t want)
      : thread_([this, &web, id, want] {
          httplib::Client c = web.client();
          c.Get("/api/sessions/" + id + "/events?token=" + web.token(),
                [&](const char* data, std::size_t size) {
                  std::lock_guard lock(mutex_);
                  buffer_.append(data, size);
                  for (std::size_t end;
                       (end = buffer_.find("\n\n")) != std::string::npos;) {
                    std::string event = buffer_.substr(0, end);
                    buffer_.erase(0, end + 2);
                    if (event.rfind("event: state\ndata: ", 0) == 0)
                      events_.push_back(json::parse(event.substr(19), nullptr, false));
                  }
                  changed_.notify_all();
                  return events_.size() < want;
                });
          std::lock_guard lock(mutex_);
          ended_ = true;
          changed_.notify_all();
        }) {}
  ~EventReader() { thread_.join(); }
  // The events once `count` arrived (or the stream ended, or 60 s passed:
  // a hang fails the test's assertions, a busy machine does not).
  std::vector<json> wait_for(std::size_t count) {
    std::unique_lock lock(mutex_);
    changed_.wait_for(lock, std::chrono::seconds(60),
                      [&] { return ended_ || events_.size() >= count; });
    return events_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::string buffer_;
  std::vector<json> events_;
  bool ended_ = false;
  std::thread thread_;
};

TEST_F(WebSim1, TheEventStreamDeliversAViewOnEveryChange) {
  std::string id = web_.post("/api/sessions")["id"];
  std::string other = web_.post("/api/sessions")["id"];
  EventReader reader(web_, id, 4);
  ASSERT_EQ(reader.wait_for(1).size(), 1u) << "no first event";
  web_.post("/api/sessions/" + id + "/record", {{"step", "F(2)"}, {"actor", "robot"}});
  reader.wait_for(2);
  // Not a change: nothing is sent for these.
  web_.post("/api/sessions/" + id + "/next");
  web_.post("/api/sessions/" + id + "/record", {{"step", "F("}, {"actor", "robot"}});
  web_.post("/api/sessions/" + other + "/record", {{"step", "F(2)"}, {"actor", "robot"}});
  web_.post("/api/sessions/" + id + "/record", {{"step", "Sa(1)"}, {"actor", "helper"}});
  reader.wait_for(3);
  web_.post("/api/sessions/" + id + "/undo");
  std::vector<json> events = reader.wait_for(4);
  ASSERT_EQ(events.size(), 4u);
  EXPECT_EQ(events[0]["state"]["steps"].size(), 0u);
  EXPECT_EQ(events[1]["state"]["steps"].size(), 1u);
  EXPECT_EQ(events[2]["state"]["steps"].size(), 2u);
  EXPECT_EQ(events[2]["state"]["steps"][1]["actor"], "helper");
  EXPECT_EQ(events[3]["state"]["steps"].size(), 1u);
  EXPECT_EQ(events[3], web_.get("/api/sessions/" + id + "/view"));
}

TEST(WebApi, TheSessionLogReplaysToTheSameSessionsAndStates) {
  std::string log = web_temp_path("sessions.jsonl");
  std::remove(log.c_str());
  std::string task = test::example_path("sim-3");
  json sessions;
  std::vector<json> states;
  {
    WebProcess web({task, "--log", log});
    ASSERT_TRUE(web.started());
    EXPECT_EQ(web.get("/api/log")["path"], log);
    json a = web.post("/api/sessions", {{"name", "one"}, {"seed", 5}});
    json b = web.post("/api/sessions", {{"mode", "generalize"}});
    std::string pa = "/api/sessions/" + a["id"].get<std::string>();
    std::string pb = "/api/sessions/" + b["id"].get<std::string>();
    web.post(pa + "/record", {{"step", "BSo(1)"}, {"actor", "helper"}});
    web.post(pa + "/record", {{"step", "F(2)"}, {"actor", "robot"}});
    web.post(pa + "/record", {{"step", "Q("}, {"actor", "robot"}});  // refused
    web.post(pa + "/undo");
    web.post(pb + "/record", {{"step", "CC(2)"}, {"actor", "robot"}});
    web.post(pb + "/reset", {{"seed", 9}});
    web.post(pb + "/record", {{"step", "Su(0.5)"}, {"actor", "robot"}});
    sessions = web.get("/api/sessions");
    states = {web.state(a["id"]), web.state(b["id"])};
    EXPECT_EQ(web.stop(SIGINT), 0);
  }
  // A server stopped while writing leaves half a line: it is ignored.
  std::ofstream(log, std::ios::app) << R"j({"session":"s1","op":"rec)j";
  WebProcess resumed({task, "--resume", log});
  ASSERT_TRUE(resumed.started());
  EXPECT_EQ(resumed.get("/api/sessions"), sessions);
  EXPECT_EQ(resumed.state("s1"), states[0]);
  EXPECT_EQ(resumed.state("s2"), states[1]);
  // And it goes on: new sessions get new ids, changes are appended.
  EXPECT_EQ(resumed.post("/api/sessions")["id"], "s3");
  resumed.post("/api/sessions/s1/record", {{"step", "F(2)"}, {"actor", "robot"}});
  json s1 = resumed.state("s1");
  EXPECT_EQ(resumed.stop(), 0);
  WebProcess again({task, "--resume", log});
  ASSERT_TRUE(again.started());
  EXPECT_EQ(again.state("s1"), s1);
  EXPECT_EQ(again.get("/api/sessions")["sessions"].size(), 3u);
  EXPECT_EQ(again.stop(), 0);
  // Another task's log cannot be replayed: a clear error, exit 2.
  std::string err = web_temp_path("resume.err");
  WebProcess wrong({test::example_path("sim-1"), "--resume", log}, err);
  EXPECT_FALSE(wrong.started());
  EXPECT_EQ(wrong.stop(), 2);
  EXPECT_NE(test::read_text(err).find(log + ":"), std::string::npos)
      << test::read_text(err);
  std::remove(log.c_str());
  std::remove(err.c_str());
}

// A log of a server before issue 34 can hold steps recorded after a
// divergence; this server refuses those, so the replay leaves them out.
TEST(WebApi, AResumedLogSkipsStepsRecordedAfterADivergence) {
  std::string log = web_temp_path("diverged.jsonl");
  std::remove(log.c_str());
  std::string task = test::example_path("sim-1");
  json state;
  {
    WebProcess web({task, "--log", log});
    ASSERT_TRUE(web.started());
    std::string id = web.post("/api/sessions")["id"];
    web.post("/api/sessions/" + id + "/record", {{"step", "E(2)"}, {"actor", "helper"}});
    state = web.state(id);
    ASSERT_EQ(state["outcome"], "diverged");
    EXPECT_EQ(web.stop(SIGINT), 0);
  }
  std::ofstream(log, std::ios::app)
      << R"j({"op":"record","request":{"actor":"robot","step":"F(2)"},"session":"s1"})j"
      << "\n";
  WebProcess resumed({task, "--resume", log});
  ASSERT_TRUE(resumed.started());
  EXPECT_EQ(resumed.state("s1"), state);
  EXPECT_EQ(resumed.stop(), 0);
  std::remove(log.c_str());
}

// Asking the teacher (issue 31): the questions, one answer for every
// session, the told facts to save, and the answer kept by the session log.
TEST(WebApi, AnAnswerChangesTheModelForEverySessionAndIsLogged) {
  std::string log = web_temp_path("answers.jsonl");
  std::remove(log.c_str());
  std::string task = test::example_path("robot-3");
  json told;
  json state;
  {
    WebProcess web({task, "--log", log});
    ASSERT_TRUE(web.started());
    json questions = web.get("/api/questions");
    ASSERT_EQ(questions["ok"], true) << questions;
    EXPECT_EQ(questions["model"], 0);
    ASSERT_FALSE(questions["questions"].empty());
    EXPECT_EQ(questions["questions"][0]["text"], "What must be done before CC?");
    EXPECT_EQ(web.get("/api/questions?max=1")["questions"].size(), 1u);
    json session = web.post("/api/sessions");
    std::string path = "/api/sessions/" + session["id"].get<std::string>();
    ASSERT_EQ(web.post(path + "/record", {{"step", "Su(1)"}, {"actor", "robot"}})["ok"], true);
    json steps = web.state(session["id"])["steps"];
    EXPECT_EQ(web.get(path + "/view")["model"], 0);

    // A bad answer: 400, nothing changed.
    auto [status, refused] = web.call(
        "POST", "/api/answer",
        json{{"kind", "preconditions"}, {"behavior", "CC"}, {"needs", {"Nope"}}}.dump());
    EXPECT_EQ(status, 400);
    EXPECT_EQ(refused["ok"], false);
    EXPECT_NE(refused.value("error", "").find("Nope"), std::string::npos) << refused;
    EXPECT_EQ(web.get("/api/questions"), questions);
    EXPECT_EQ(web.call("GET", "/api/answer").first, 405);

    json answer = web.post("/api/answer",
                           {{"kind", "preconditions"}, {"behavior", "CC"}, {"needs", {"St"}}});
    ASSERT_EQ(answer["ok"], true) << answer;
    EXPECT_EQ(answer["model"], 1);
    EXPECT_EQ(answer["told"]["preconditions"],
              (json::array({{{"behavior", "CC"}, {"needs", {"St"}}}})));
    json after = web.get("/api/questions");
    EXPECT_EQ(after["model"], 1);
    for (const auto& q : after["questions"])
      EXPECT_FALSE(q["kind"] == "preconditions" && q["behavior"] == "CC") << q;
    ASSERT_FALSE(after["questions"].empty());
    EXPECT_EQ(after["questions"][0], answer["questions"][0]);
    // The open session continues under the new model, its steps kept.
    json view = web.get(path + "/view");
    EXPECT_EQ(view["model"], 1);
    EXPECT_EQ(view["state"]["steps"], steps);
    told = web.get("/api/told")["told"];
    EXPECT_EQ(told, answer["told"]);
    ASSERT_EQ(web.post("/api/answer", {{"kind", "required"}, {"behavior", "F"}, {"required", true}})
                  ["ok"],
              true);
    told = web.get("/api/told")["told"];
    EXPECT_EQ(told["required"], json::array({"F"}));
    state = web.state(session["id"]);
    EXPECT_EQ(web.stop(), 0);
  }
  // --resume replays the answers in order with the sessions.
  WebProcess resumed({task, "--resume", log});
  ASSERT_TRUE(resumed.started());
  EXPECT_EQ(resumed.get("/api/told")["told"], told);
  EXPECT_EQ(resumed.state("s1"), state);
  EXPECT_EQ(resumed.get("/api/questions")["model"], 2);
  EXPECT_EQ(resumed.stop(), 0);
  std::remove(log.c_str());
}

TEST(WebApi, APortInUseIsAClearErrorAndSignalsStopTheServerCleanly) {
  WebProcess first({test::example_path("sim-1")});
  ASSERT_TRUE(first.started());
  std::string err = web_temp_path("port.err");
  test::ChildProcess second(
      {"web", test::example_path("sim-1"), "--port", std::to_string(first.port())}, err);
  std::string line;
  if (second.read_line(line)) {
    ::kill(second.pid(), SIGKILL);
    FAIL() << "a second server started on the same port: " << line;
  }
  EXPECT_EQ(second.wait(), 2);
  EXPECT_NE(test::read_text(err).find(std::to_string(first.port())), std::string::npos)
      << test::read_text(err);
  EXPECT_EQ(first.stop(SIGINT), 0);
  std::remove(err.c_str());
}

// In-process: whatever was recorded, undo after a record gives the state
// before it, and the session goes on from there as if the step never was.
RC_GTEST_PROP(WebUndo, UndoAfterRecordGivesTheStateBefore, ()) {
  static const auto model = test::load_example("sim-7a");
  // Each behavior with an amount its catalogue allows, and "Zz(1)", which
  // the catalogue does not have: refused, nothing changes (issue 34, item 2).
  static const std::vector<std::string> steps = [] {
    std::vector<std::string> out;
    for (const auto& b : model->catalogue().behaviors())
      for (const auto& a : b.amounts) out.push_back(b.id + "(" + a.to_string() + ")");
    out.push_back("Zz(1)");
    return out;
  }();
  ServeSession serve(model, *rc::gen::element(Mode::imitate, Mode::generalize),
                     *rc::gen::inRange<std::uint64_t>(0, 5));
  int length = *rc::gen::inRange(1, 25);
  std::vector<json> states = {serve.handle({{"op", "state"}})};
  for (int i = 0; i < length; ++i) {
    int choice = *rc::gen::inRange(0, 4);
    if (choice == 0 && states.size() > 1) {
      json undone = serve.handle({{"op", "undo"}});
      RC_ASSERT(undone["ok"] == true);
      states.pop_back();
      undone.erase("ok");
      json expected = states.back();
      expected.erase("ok");
      RC_ASSERT(undone == expected);
      continue;
    }
    json step;
    if (choice == 1) {
      step = serve.handle({{"op", "next"}})["step"];
      if (step.is_null()) continue;
    } else {
      step = *rc::gen::elementOf(steps);
    }
    json before = states.back();
    json recorded = serve.handle(
        {{"op", "record"}, {"step", step}, {"actor", choice == 1 ? "robot" : "helper"}});
    if (before["outcome"] == "diverged" || step == "Zz(1)") {
      // Refused, and nothing changed (issue 34, item 5).
      RC_ASSERT(recorded["ok"] == false);
      RC_ASSERT(serve.handle({{"op", "state"}}) == before);
      continue;
    }
    RC_ASSERT(recorded["ok"] == true);
    json after = serve.handle({{"op", "state"}});
    json undone = serve.handle({{"op", "undo"}});
    RC_ASSERT(undone["ok"] == true);
    RC_ASSERT(serve.handle({{"op", "state"}}) == before);
    // Redo it: the same state as after the first time.
    json again = serve.handle(
        {{"op", "record"}, {"step", step}, {"actor", choice == 1 ? "robot" : "helper"}});
    RC_ASSERT(again == recorded);
    RC_ASSERT(serve.handle({{"op", "state"}}) == after);
    states.push_back(after);
  }
}

}  // namespace
}  // namespace precon
