// The generalize planner: every kept instance, its count times, obeying
// precedence and fixed positions, never into a dead end; carrying on past a
// helper's out-of-order step with a warning.
#include <gtest/gtest.h>

#include <set>

#include "exec/generalize_policy.hpp"
#include "precon/exec/check.hpp"
#include "precon/exec/policy_factory.hpp"
#include "precon/exec/run.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "present/check_output.hpp"
#include "tests/test_support.hpp"

namespace precon {
namespace {

std::vector<Step> steps_of(const SessionState& state) {
  std::vector<Step> out;
  for (const auto& s : state.steps) out.push_back(Step{s.behavior, s.amount, {}});
  return out;
}

SessionState run_generalize(const std::shared_ptr<const Model>& model, std::uint64_t seed,
                            const std::vector<std::string>& helpers = {}) {
  std::vector<HelperEvent> events;
  for (const auto& h : helpers) events.push_back(parse_helper_event(h));
  return execute(model, make_policy(Mode::generalize, model, test::always_before()), seed,
                 events);
}

TEST(Generalize, IsRegisteredAsAMode) {
  auto names = mode_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "generalize"), names.end());
  auto model = test::load_example("sim-3");
  EXPECT_EQ(make_policy(Mode::generalize, model, test::always_before())->name(),
            "generalize");
}

TEST(Generalize, EveryThesisScenarioIsCompletedConsistently) {
  for (const auto& id : test::example_ids()) {
    auto model = test::load_example(id);
    Constraints c = Constraints::learn(*model, test::always_before());
    for (std::uint64_t seed = 0; seed < 20; ++seed) {
      SessionState state = run_generalize(model, seed);
      ASSERT_EQ(state.outcome, Outcome::done) << id << " seed " << seed;
      EXPECT_TRUE(state.warnings.empty()) << id;
      CheckReport r = check_generalize(*model, c, steps_of(state));
      EXPECT_TRUE(r.consistent && r.complete)
          << id << " seed " << seed << ": " << check_text(r);
    }
  }
}

TEST(Generalize, WarnsBeforeTheFirstStepWhenTheConstraintsCannotAllHold) {
  // Found by Planner.NeverDeadEndsAndObeysEverythingWithoutAHelper: b0 is done
  // once (the most common count, tie to the smaller) and b1 twice, so nothing
  // can go between the two b1 and they read as one step.
  auto model = test::learn_text("b0 b0 b1 b0 b1 b0\nb0 b1 b0 b0 b0 b1\nb0\n");
  std::shared_ptr<const Policy> policy =
      make_policy(Mode::generalize, model, test::always_before());
  ASSERT_EQ(policy->warnings().size(), 1u);
  EXPECT_NE(policy->warnings()[0].find("back to back"), std::string::npos);
  SessionState state = execute(model, policy, 0);
  EXPECT_EQ(state.outcome, Outcome::done);
  EXPECT_EQ(state.warnings, policy->warnings());
  // Constraints that can hold give no warning.
  EXPECT_TRUE(make_policy("generalize", test::load_example("sim-6"))->warnings().empty());
}

TEST(Generalize, TakesOrdersNobodyDemonstrated) {
  // Only e last and c 3rd are required: generalize finds orders of a, b, d
  // that neither demonstration shows.
  auto model = test::learn_text("a b c d e\nd c b a e\n");
  std::set<std::string> seen;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    seen.insert(format_execution(run_generalize(model, seed).steps, false));
  }
  EXPECT_GT(seen.size(), 2u);
  for (const auto& s : seen) EXPECT_EQ(s.substr(s.size() - 4), "e(1)") << s;
}

TEST(Generalize, PrefersWhatMostDemonstrationsDoNext) {
  // No constraint separates a and b at the start, yet two of three start with b.
  auto model = test::learn_text("b a c\nb c a\na c b\n");
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    EXPECT_EQ(run_generalize(model, seed).steps.front().behavior, "b");
  }
}

TEST(Generalize, RepeatsAnInstanceItsCountTimesWithItsTotal) {
  auto model = test::load_example("sim-7a");
  SessionState state = run_generalize(model, 3);
  ASSERT_EQ(state.outcome, Outcome::done);
  std::string s = format_execution(state.steps, false);
  EXPECT_EQ(
      std::count(state.history.begin(), state.history.end(), *model->unit_by_id("St")),
      2);
  EXPECT_NE(s.find("St(4) St(1)"), std::string::npos) << s;
}

TEST(Generalize, FixedPositionsAreKept) {
  auto model = test::load_example("sim-6");
  UnitId b = *model->unit_by_id("B");
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    SessionState state = run_generalize(model, seed);
    ASSERT_EQ(state.outcome, Outcome::done);
    EXPECT_EQ(state.history.at(4), b) << seed;
  }
}

TEST(Generalize, TheSearchExcludesStepsThatLeaveAFixedPositionUnreachable) {
  // X is 3rd everywhere; A+B is one generalized behavior of two steps.
  auto model = test::learn_text("A B X C E\nC E X A B\nE C X A B\n");
  Constraints c = Constraints::learn(*model, test::always_before());
  UnitId ab = *model->unit_by_id("A+B");
  UnitId cc = *model->unit_by_id("C");
  UnitId e = *model->unit_by_id("E");
  auto ids = [&](const std::vector<InstanceId>& list) {
    std::set<std::string> out;
    for (auto i : list) out.insert(c.instance(i).id);
    return out;
  };
  EXPECT_EQ(ids(plan_next(*model, c, {}).allowed),
            (std::set<std::string>{"A+B", "C", "E"}));
  // After C only one step fits before X: E, not the two of A+B.
  EXPECT_EQ(ids(plan_next(*model, c, {cc}).allowed), (std::set<std::string>{"E"}));
  EXPECT_EQ(ids(plan_next(*model, c, {ab}).allowed), (std::set<std::string>{"X"}));
  EXPECT_TRUE(plan_next(*model, c, {cc, e, *model->unit_by_id("X"), ab}).allowed.empty());
}

TEST(Generalize, AHelperOutOfOrderIsWarnedAboutAndTheTaskStillFinishes) {
  auto model = test::load_example("sim-3");
  // E before Sa breaks "Sa before E".
  SessionState state = run_generalize(model, 0, {"0: E(2)"});
  EXPECT_EQ(state.outcome, Outcome::done);
  ASSERT_FALSE(state.warnings.empty());
  EXPECT_NE(state.warnings.front().find("breaks Sa before E"), std::string::npos)
      << state.warnings.front();
  Constraints c = Constraints::learn(*model, test::always_before());
  CheckReport r = check_generalize(*model, c, steps_of(state));
  EXPECT_TRUE(r.generalize().missing.empty());
  for (const auto& b : r.generalize().broken) EXPECT_EQ(b.step, 1u) << b.constraint;
}

TEST(Generalize, AHelperTakingAFixedPositionRelaxesItInsteadOfGettingStuck) {
  auto model = test::load_example("sim-6");
  SessionState state = run_generalize(model, 1, {"4: CC(2)"});
  EXPECT_EQ(state.outcome, Outcome::done);
  bool named = false;
  for (const auto& w : state.warnings)
    named = named || w.find("B always 5th") != std::string::npos;
  EXPECT_TRUE(named);
}

TEST(Generalize, AnExtraOccurrenceIsAcceptedAndNamed) {
  auto model = test::load_example("sim-3");
  SessionState state = run_generalize(model, 0, {"0: CC(2)", "1: CC(2)"});
  EXPECT_EQ(state.outcome, Outcome::done);
  bool named = false;
  for (const auto& w : state.warnings)
    named = named || w.find("CC done at most once") != std::string::npos;
  EXPECT_TRUE(named);
}

TEST(Generalize, SameSeedSameExecution) {
  auto model = test::load_example("sim-4");
  EXPECT_EQ(format_execution(run_generalize(model, 7).steps, true),
            format_execution(run_generalize(model, 7).steps, true));
}

}  // namespace
}  // namespace precon
