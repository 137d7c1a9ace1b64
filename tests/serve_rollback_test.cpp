// serve's rollback (issue 20, item 9): a rejected request leaves the session
// exactly as it was, now that it is undone from a checkpoint instead of a
// copy of the whole session. Compared with a reference that never saw the
// rejected requests.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <string>

#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "serve/protocol.hpp"
#include "tests/test_support.hpp"

namespace precon {
namespace {

using nlohmann::json;

std::shared_ptr<const Model> model() {
  static auto m = test::learn_text("a b(2) c\nb(2) a c\na b(2) b(1) c d\n");
  return m;
}

// Ops that change the session and then fail: the dispatcher must undo the
// change. `fail_after_record` records the request's steps then throws;
// `fail_after_reset` resets, records, then throws.
void add_failing_ops(ServeSession& serve) {
  serve.add_op("fail_after_record", [](ServeSession& s, const json& request) -> json {
    for (const auto& step : request.at("steps"))
      s.session().record(parse_step(step.get<std::string>()), Actor::helper);
    throw ProtocolError("rejected after recording");
  });
  serve.add_op("fail_after_reset", [](ServeSession& s, const json& request) -> json {
    s.reset(request.at("seed").get<std::uint64_t>());
    for (const auto& step : request.at("steps"))
      s.session().record(parse_step(step.get<std::string>()), Actor::robot);
    throw ProtocolError("rejected after a reset");
  });
}

std::string state_of(ServeSession& serve) {
  json reply = serve.handle(json{{"op", "state"}});
  reply["next"] = serve.handle(json{{"op", "next"}});
  return reply.dump();
}

rc::Gen<std::string> step_text() {
  return rc::gen::apply(
      [](char behavior, int amount) {
        return std::string(1, behavior) + "(" + std::to_string(amount) + ")";
      },
      rc::gen::elementOf(std::string("abcdz")), rc::gen::inRange(1, 4));
}

RC_GTEST_PROP(ServeRollback, ARejectedRequestLeavesTheSessionAsItWas, ()) {
  ServeSession serve(model(), Mode::imitate, 0);
  ServeSession reference(model(), Mode::imitate, 0);
  add_failing_ops(serve);
  std::size_t requests = *rc::gen::inRange<std::size_t>(1, 40);
  for (std::size_t r = 0; r < requests; ++r) {
    int kind = *rc::gen::inRange(0, 5);
    json request;
    std::vector<std::string> steps =
        *rc::gen::container<std::vector<std::string>>(rc::gen::resize(4, step_text()));
    bool rejected = false;
    if (kind == 0) {
      request = {{"op", "record"}, {"step", *step_text()}, {"actor", "helper"}};
      // A diverged session takes no more steps (issue 34, item 5).
      rejected = serve.handle(json{{"op", "state"}})["outcome"] == "diverged";
    } else if (kind == 1) {
      request = {{"op", "next"}};
      json next = serve.handle(request);
      if (next["step"].is_object()) {
        request = {{"op", "record"}, {"step", next["step"]}, {"actor", "robot"}};
      }
    } else if (kind == 2) {
      request = {{"op", "reset"}, {"seed", *rc::gen::inRange(0, 3)}};
    } else if (kind == 3) {
      request = {{"op", "fail_after_record"}, {"steps", steps}};
      rejected = true;
    } else {
      request = {{"op", "fail_after_reset"}, {"seed", 7}, {"steps", steps}};
      rejected = true;
    }
    json reply = serve.handle(request);
    RC_ASSERT(reply["ok"].get<bool>() == !rejected);
    if (!rejected) (void)reference.handle(request);
    RC_ASSERT(state_of(serve) == state_of(reference));
  }
}

TEST(ServeRollback, ACheckpointDoesNotCopyTheSteps) {
  // A session of many steps: undoing one request restores its length.
  auto m = test::learn_text("a b(100000) c\n");
  ServeSession serve(m, Mode::imitate, 0);
  add_failing_ops(serve);
  for (int i = 0; i < 5000; ++i)
    (void)serve.handle(
        json{{"op", "record"}, {"step", i == 0 ? "a(1)" : "b(1)"}, {"actor", "robot"}});
  std::string before = state_of(serve);
  json reply = serve.handle(
      json{{"op", "fail_after_record"}, {"steps", {"b(1)", "b(1)", "c(1)", "z(1)"}}});
  EXPECT_FALSE(reply["ok"].get<bool>());
  EXPECT_EQ(state_of(serve), before);
}

}  // namespace
}  // namespace precon
