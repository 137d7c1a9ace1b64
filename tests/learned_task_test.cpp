// One owner of what is learned (docs/development.md, "What is learned, and
// who owns it"): a LearnedTask learns each option set's constraint model
// once, whoever asks and however many sessions share it, and what it
// returns is what learning from scratch gives.
#include "precon/exec/learned_task.hpp"

#include <gtest/gtest.h>
#include <httplib.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "precon/exec/check.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "serve/protocol.hpp"
#include "serve/web.hpp"
#include "tests/parameters_support.hpp"
#include "tests/random_text.hpp"
#include "tests/test_support.hpp"

namespace precon {
namespace {

using nlohmann::json;

// The orders and their evidence, instance by instance: two constraint
// models that agree here decide every check and plan alike.
bool same_orders(const std::vector<Precedence>& x, const std::vector<Precedence>& y) {
  return std::equal(x.begin(), x.end(), y.begin(), y.end(),
                    [](const Precedence& p, const Precedence& q) {
                      return p.before == q.before && p.after == q.after &&
                             p.holds == q.holds && p.together == q.together;
                    });
}

bool same_constraints(const Constraints& a, const Constraints& b) {
  const bool same_instances = std::equal(
      a.instances().begin(), a.instances().end(), b.instances().begin(),
      b.instances().end(), [](const Instance& x, const Instance& y) {
        return x.id == y.id && x.required == y.required && x.totals == y.totals;
      });
  return same_instances && same_orders(a.precedence(), b.precedence()) &&
         same_orders(a.habitual(), b.habitual()) && same_orders(a.dropped(), b.dropped());
}

const char* const kTask =
    "F(2) Sa(1) BSo(1) E(2) E(2)\n"
    "F(2) BSo(1) Sa(1) E(2) E(2)\n"
    "Sa(1) F(2) BSo(1) E(2) E(2)\n"
    "F(2) Sa(1) E(2) BSo(1) E(2)\n";

TEST(LearnedTask, LearnsEachOptionSetOnceAndSharesIt) {
  auto model = test::learn(kTask);
  LearnedTask task(model);
  EXPECT_EQ(task.constraint_models_learned(), 0u);
  auto a = task.constraints();
  EXPECT_EQ(task.constraints(), a);
  EXPECT_EQ(task.policy(Mode::generalize), task.policy(Mode::generalize));
  Checker one = task.checker(Mode::generalize);
  Checker two = task.checker(Mode::generalize);
  EXPECT_EQ(task.constraint_models_learned(), 1u);
  auto strict = task.constraints(test::always_before());
  EXPECT_NE(strict, a);
  EXPECT_EQ(task.constraints(test::always_before()), strict);
  EXPECT_EQ(task.constraint_models_learned(), 2u);
  // Imitation learns no constraint model.
  LearnedTask imitating(model);
  (void)imitating.policy(Mode::imitate);
  (void)imitating.checker(Mode::imitate);
  EXPECT_EQ(imitating.constraint_models_learned(), 0u);
}

TEST(LearnedTask, ThreadsAskingAtOnceGetOneConstraintModel) {
  auto model = test::learn(kTask);
  LearnedTask task(model);
  std::vector<std::shared_ptr<const Constraints>> got(6);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < got.size(); ++i)
    threads.emplace_back([&, i] { got[i] = task.constraints(); });
  for (auto& t : threads) t.join();
  for (const auto& c : got) EXPECT_EQ(c, got.front());
  EXPECT_EQ(task.constraint_models_learned(), 1u);
}

// Policies, checkers and constraint models asked for at once, over several
// option sets, from many threads: each option set is learned once (one lock
// over the check and the learning: no window in which two threads both find
// it missing), and everyone gets the same objects.
TEST(LearnedTask, ThreadsAskingForPoliciesAndCheckersAtOnceLearnEachOptionSetOnce) {
  const std::vector<ConstraintOptions> options = {
      ConstraintOptions{}, test::always_before(), test::always_before(Amount(3, 4))};
  for (int round = 0; round < 20; ++round) {
    LearnedTask task(test::learn(kTask));
    constexpr std::size_t kThreads = 8;
    std::vector<std::shared_ptr<const Policy>> policies(kThreads);
    std::vector<std::shared_ptr<const Constraints>> constraints(kThreads);
    std::vector<std::thread> threads;
    for (std::size_t i = 0; i < kThreads; ++i) {
      threads.emplace_back([&, i] {
        const ConstraintOptions& o = options[i % options.size()];
        switch (i % 3) {
          case 0:
            policies[i] = task.policy(Mode::generalize, o);
            break;
          case 1:
            (void)task.checker(Mode::generalize, o);
            break;
          default:
            constraints[i] = task.constraints(o);
            break;
        }
        if (!policies[i]) policies[i] = task.policy(Mode::generalize, o);
      });
    }
    for (auto& t : threads) t.join();
    EXPECT_EQ(task.constraint_models_learned(), options.size());
    for (std::size_t i = 0; i < kThreads; ++i) {
      const ConstraintOptions& o = options[i % options.size()];
      EXPECT_EQ(policies[i], task.policy(Mode::generalize, o));
      if (constraints[i]) {
        EXPECT_EQ(constraints[i], task.constraints(o));
      }
    }
    EXPECT_EQ(task.constraint_models_learned(), options.size());
  }
}

// What `precon interactive` asks of its one LearnedTask (issue 36): the
// first mode's policy, the generalize command's, and the session's
// parameters. The parameters are learned once, for the generalize policy's
// open choices and for the session alike, and are what learning them from
// scratch gives.
TEST(LearnedTask, ThePoliciesAndTheSessionShareOneParameterModel) {
  for (Mode first : {Mode::imitate, Mode::generalize}) {
    auto model = std::make_shared<const Model>(
        Model::learn(parse_task_yaml(test::kToysOfAnUndeterminedCategory, "toys.yaml")));
    ASSERT_TRUE(model->has_parameters());
    LearnedTask task(model);
    EXPECT_EQ(task.parameter_models_learned(), 0u);
    (void)task.policy(first);
    auto parameters = task.parameters();
    (void)task.policy(Mode::generalize);
    EXPECT_EQ(task.parameters(), parameters);  // the same object
    EXPECT_EQ(task.parameter_models_learned(), 1u);
    EXPECT_EQ(*parameters, learn_parameters(model->build_task()));
  }
  // A task without parameters learns nothing of them for its policies.
  LearnedTask plain(test::learn(kTask));
  (void)plain.policy(Mode::generalize);
  EXPECT_EQ(plain.parameter_models_learned(), 0u);
}

TEST(LearnedTask, NeedsAModel) {
  EXPECT_THROW(LearnedTask(nullptr), std::invalid_argument);
}

// Whatever was learned first (and from a model file's counts or not), each
// option set's constraint model is the one learned from scratch.
RC_GTEST_PROP(LearnedTask, EveryOptionSetGivesWhatLearningFromScratchGives, ()) {
  auto model = test::learn(*test::random_demonstrations());
  const bool from_file = *rc::gen::arbitrary<bool>();
  if (from_file)
    model = std::make_shared<const Model>(load_model(save_model(*model), "model.json"));
  LearnedTask task(model);
  const std::vector<ConstraintOptions> options = {
      ConstraintOptions{}, test::always_before(), test::always_before(Amount(3, 4))};
  const auto order = *rc::gen::container<std::vector<std::size_t>>(
      5, rc::gen::inRange<std::size_t>(0, options.size()));
  for (std::size_t i : order) {
    auto learned = task.constraints(options[i]);
    RC_ASSERT(same_constraints(*learned, Constraints::learn(*model, options[i])));
  }
  std::vector<std::size_t> distinct(order);
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  RC_ASSERT(task.constraint_models_learned() == distinct.size());
}

// serve's sessions over one task: the generalize policy and every check op
// come from one constraint model.
TEST(LearnedTask, ServeSessionsShareOneConstraintModel) {
  auto task = std::make_shared<LearnedTask>(test::learn(kTask));
  std::vector<ServeSession> sessions;
  for (std::uint64_t seed = 0; seed < 3; ++seed)
    sessions.emplace_back(task, Mode::generalize, seed, ConstraintOptions{});
  for (auto& s : sessions) {
    json reply = json::parse(s.handle_line(json{{"op", "next"}}.dump()));
    EXPECT_TRUE(reply.contains("next") || reply.contains("outcome")) << reply;
    reply =
        json::parse(s.handle_line(json{{"op", "check"}, {"steps", "F(2) Sa(1)"}}.dump()));
    EXPECT_TRUE(reply.contains("check")) << reply;
  }
  EXPECT_EQ(task->constraint_models_learned(), 1u);
}

// A web server on 127.0.0.1 over one LearnedTask of kTask, generalize
// mode, serving on its own thread until the end of the scope.
class RunningWeb {
 public:
  RunningWeb() : task_(std::make_shared<LearnedTask>(test::learn(kTask))) {
    WebOptions options;
    options.task = task_;
    options.mode = Mode::generalize;
    options.port = 0;
    server_ = std::make_unique<WebServer>(std::move(options));
    port_ = server_->listen();
    serving_ = std::thread([this] { server_->serve(); });
  }
  RunningWeb(const RunningWeb&) = delete;
  RunningWeb& operator=(const RunningWeb&) = delete;
  ~RunningWeb() {
    server_->stop();
    serving_.join();
  }
  [[nodiscard]] const LearnedTask& task() const { return *task_; }
  [[nodiscard]] int port() const { return port_; }
  [[nodiscard]] httplib::Headers headers() const {
    return {{"X-Precon-Token", server_->token()}};
  }
  // A client with the tests' timeouts.
  [[nodiscard]] std::unique_ptr<httplib::Client> client() const {
    auto c = std::make_unique<httplib::Client>("127.0.0.1", port_);
    c->set_connection_timeout(60);
    c->set_read_timeout(60);
    return c;
  }

 private:
  std::shared_ptr<LearnedTask> task_;
  std::unique_ptr<WebServer> server_;
  int port_ = 0;
  std::thread serving_;
};

// POSTs `body` as JSON; the reply's JSON, or null when there is none.
json post_json(httplib::Client& client, const httplib::Headers& headers,
               const std::string& path, const json& body) {
  httplib::Result r = client.Post(path, headers, body.dump(), "application/json");
  return r ? json::parse(r->body, nullptr, false) : json();
}

// precon web in this process: the page's task view, new generalize
// sessions, their checks and views all use one constraint model (before
// issue 30: one for the page, one per session, one per session's first check).
TEST(LearnedTask, TheWebPageAndEverySessionShareOneConstraintModel) {
  std::size_t learned = 0;
  {
    RunningWeb web;
    auto client = web.client();
    const httplib::Headers headers = web.headers();
    httplib::Result page = client->Get("/api/task", headers);
    ASSERT_TRUE(page);
    EXPECT_EQ(page->status, 200);
    for (int i = 0; i < 3; ++i) {
      json created = post_json(*client, headers, "/api/sessions", {{"seed", i}});
      const std::string id = created.value("id", "");
      ASSERT_FALSE(id.empty()) << created;
      EXPECT_TRUE(post_json(*client, headers, "/api/sessions/" + id + "/check",
                            {{"steps", "F(2)"}})
                      .contains("check"));
      httplib::Result view = client->Get("/api/sessions/" + id + "/view", headers);
      ASSERT_TRUE(view);
      EXPECT_EQ(view->status, 200);
    }
    learned = web.task().constraint_models_learned();
  }
  EXPECT_EQ(learned, 1u);
}

// Many browsers at once: sessions created and checked concurrently (the
// server's threads asking the one LearnedTask together) still learn the
// page's option set once.
TEST(LearnedTask, SessionsCreatedAtOnceOnTheWebShareOneConstraintModel) {
  RunningWeb web;
  const httplib::Headers headers = web.headers();
  constexpr int kBrowsers = 4;
  std::vector<int> checked(kBrowsers, 0);
  std::vector<std::thread> browsers;
  for (int b = 0; b < kBrowsers; ++b) {
    browsers.emplace_back([&, b] {
      auto client = web.client();
      for (int i = 0; i < 2; ++i) {
        json created = post_json(*client, headers, "/api/sessions", {{"seed", b * 10 + i}});
        const std::string id = created.value("id", "");
        if (id.empty()) continue;
        if (post_json(*client, headers, "/api/sessions/" + id + "/check", {{"steps", "F(2)"}})
                .contains("check"))
          ++checked[static_cast<std::size_t>(b)];
      }
    });
  }
  for (auto& b : browsers) b.join();
  for (int b = 0; b < kBrowsers; ++b)
    EXPECT_EQ(checked[static_cast<std::size_t>(b)], 2) << b;
  EXPECT_EQ(web.task().constraint_models_learned(), 1u);
}

}  // namespace
}  // namespace precon
