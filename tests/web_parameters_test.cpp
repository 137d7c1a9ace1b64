// `precon web` with parameters and a world (issue 36; docs/protocol.md,
// "Parameters and the world"): /api/task's parameters, the observe op over
// HTTP, and a session log that replays what was observed.
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/test_support.hpp"
#include "tests/web_process.hpp"

namespace precon::test {
namespace {

using nlohmann::json;

std::string toys() { return source_dir() + "/examples/future-work/toys-box-shelf.yaml"; }

TEST(WebParameters, TheTaskSaysItsParametersAndASessionObservesOverHttp) {
  WebProcess web({toys()});
  ASSERT_TRUE(web.started());
  json task = web.get("/api/task");
  for (const json& b : task["behaviors"]) {
    if (b["id"] == "Put") {
      EXPECT_EQ(b["parameters"],
                json::parse(R"([{"category":{"kind":"toy"},"kind":"object","name":"toy"},)"
                            R"({"category":{"kind":"place"},"kind":"object","name":"place"}])"));
    } else {
      EXPECT_FALSE(b.contains("parameters")) << b.dump();
    }
  }
  ASSERT_EQ(web.post("/api/sessions")["id"], "s1");
  auto [status, observed] =
      web.request("/api/sessions/s1/observe", {{"world", "[banana frog box shelf]"}});
  EXPECT_EQ(status, 200) << observed.dump();
  EXPECT_EQ(observed["world"].size(), 4U);
  EXPECT_EQ(web.get("/api/sessions/s1/view")["state"]["world"], observed["world"]);
  auto [bad, refused] = web.request("/api/sessions/s1/observe", {{"world", "[teddy]"}});
  EXPECT_EQ(bad, 400) << refused.dump();
  EXPECT_EQ(web.stop(), 0);
}

TEST(WebParameters, ASessionLogReplaysTheWorldObserved) {
  const std::string log = web_temp_path("parameters.jsonl");
  std::remove(log.c_str());
  json before;
  {
    WebProcess web({toys(), "--log", log});
    ASSERT_TRUE(web.started());
    ASSERT_EQ(web.post("/api/sessions")["id"], "s1");
    ASSERT_EQ(web.request("/api/sessions/s1/observe", {{"world", "[banana frog box shelf]"}}).first,
              200);
    ASSERT_EQ(web.request("/api/sessions/s1/record", {{"step", "Open"}, {"actor", "robot"}}).first,
              200);
    ASSERT_EQ(web.request("/api/sessions/s1/observe", {{"state", "box.open=true"}}).first, 200);
    before = web.get("/api/sessions/s1/view");
    EXPECT_EQ(before["next"]["step"]["arguments"]["toy"], "banana") << before.dump();
    EXPECT_EQ(web.stop(), 0);
  }
  WebProcess resumed({toys(), "--resume", log});
  ASSERT_TRUE(resumed.started());
  json after = resumed.get("/api/sessions/s1/view");
  EXPECT_EQ(after["state"], before["state"]);
  EXPECT_EQ(after["next"], before["next"]);
  EXPECT_EQ(after["state"]["world"]["box"]["open"], "true");
  EXPECT_EQ(resumed.stop(), 0);
  std::remove(log.c_str());
}

}  // namespace
}  // namespace precon::test
