#include "precon/exec/session.hpp"

#include <gtest/gtest.h>

#include "learn/unit_log.hpp"
#include "precon/exec/policy.hpp"
#include "precon/exec/policy_factory.hpp"
#include "precon/exec/run.hpp"
#include "precon/exec/tie_break.hpp"
#include "precon/learn/model.hpp"
#include "tests/test_support.hpp"

namespace precon {
namespace {

using test::learn_text;
using test::load_example;
using test::run_sequence;

struct Applicable {
  std::string unit;
  std::size_t weight;
  friend bool operator==(const Applicable&, const Applicable&) = default;
};

std::vector<Applicable> applicable(const Model& model, const Policy& policy,
                                   const std::vector<UnitId>& history) {
  std::vector<Applicable> out;
  for (const auto& o : cursor_after(policy, history).options())
    out.push_back({model.unit(o.unit).id, o.weight});
  return out;
}

// The option a session with this seed picks after `history`.
std::size_t chosen_after(const Policy& policy, const std::vector<UnitId>& history,
                         std::uint64_t seed) {
  TieBreak tie(seed);
  for (UnitId u : history) tie.advance(u);
  return choose(cursor_after(policy, history).options(), tie);
}

TEST(Imitate, TheSectionThreeFourWalkThrough) {
  auto model = learn_text("a b c d\nc a d b\nc d b a\n");
  ImitatePolicy policy(model);
  const UnitId a = 0, b = 1, c = 2, d = 3;
  // t0: a and c qualify; c occurred more often first.
  EXPECT_EQ(applicable(*model, policy, {}),
            (std::vector<Applicable>{{"a", 1}, {"c", 2}}));
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    auto options = policy.start().options();
    EXPECT_EQ(options[chosen_after(policy, {}, seed)].unit, c);
  }
  // t1: a and d, equally likely: both are chosen for some seed.
  EXPECT_EQ(applicable(*model, policy, {c}),
            (std::vector<Applicable>{{"a", 1}, {"d", 1}}));
  std::set<UnitId> chosen;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    auto options = cursor_after(policy, {c}).options();
    chosen.insert(options[chosen_after(policy, {c}, seed)].unit);
  }
  EXPECT_EQ(chosen, (std::set<UnitId>{a, d}));
  // t2, t3, then nothing: the task is done.
  EXPECT_EQ(applicable(*model, policy, {c, d}), (std::vector<Applicable>{{"b", 1}}));
  EXPECT_EQ(applicable(*model, policy, {c, d, b}), (std::vector<Applicable>{{"a", 1}}));
  EXPECT_TRUE(applicable(*model, policy, {c, d, b, a}).empty());
  EXPECT_TRUE(cursor_after(policy, {c, d, b, a}).complete());
  EXPECT_FALSE(cursor_after(policy, {c, d, b}).complete());
}

TEST(Session, NextIsAQueryThatDoesNotChangeTheSession) {
  auto model = learn_text("a b c d\nc a d b\nc d b a\n");
  Session session(model, make_policy("imitate", model), 7);
  session.record(Step{"c", Amount(1), {}}, Actor::robot);
  auto first = session.next();
  for (int i = 0; i < 5; ++i) EXPECT_EQ(session.next()->step, first->step);
}

TEST(Session, ARobotFollowingNextFinishesDone) {
  auto model = load_example("sim-7a");
  Session session(model, make_policy("imitate", model), 3);
  while (auto p = session.next()) session.record(p->step, Actor::robot);
  EXPECT_EQ(session.outcome(), Outcome::done);
  EXPECT_TRUE(session.state().warnings.empty());
}

TEST(Session, AHelperDoingPartOfAStepLeavesTheRestToTheRobot) {
  auto model = load_example("sim-1");
  Session session(model, make_policy("imitate", model), 0);
  for (int i = 0; i < 7; ++i) session.record(session.next()->step, Actor::robot);
  ASSERT_EQ(session.next()->step, (Step{"E", Amount(2), {}}));
  session.record(Step{"E", Amount(1), {}}, Actor::helper);
  EXPECT_EQ(session.state().remaining(), Amount(1));
  EXPECT_EQ(session.next()->step, (Step{"E", Amount(1), {}}));
}

TEST(Session, AHelperStartingAnApplicableUnitChangesThePath) {
  auto model = load_example("sim-3");
  EXPECT_EQ(run_sequence(model, 0, {"0: BSo(1)"}),
            "BSo(1) F(2) BSu(1) Sa(1) CC(2) E(2) B(2) Su(0.5) V(1)");
}

TEST(Session, AStepThatFitsNoDemonstrationDivergesAndSaysWhy) {
  auto model = learn_text("a b c d\nc a d b\nc d b a\n");
  Session session(model, make_policy("imitate", model), 0);
  EXPECT_EQ(session.record(Step{"b", Amount(1), {}}, Actor::helper), Outcome::diverged);
  ASSERT_TRUE(session.state().divergence.has_value());
  const std::string& why = session.state().divergence->message;
  EXPECT_NE(why.find("b(1) fits no demonstration"), std::string::npos) << why;
  EXPECT_NE(why.find("one of a, c"), std::string::npos) << why;
  EXPECT_FALSE(session.next().has_value());
}

TEST(Session, AStepOfAnotherUnitWhileOneIsInProgressDiverges) {
  auto model = load_example("sim-4");  // B+E+V is a generalized behavior
  Session session(model, make_policy("imitate", model), 0);
  session.record(Step{"B", Amount(2), {}}, Actor::helper);
  EXPECT_EQ(session.state().in_progress->member, 1u);
  EXPECT_EQ(session.record(Step{"Su", Amount(1, 2), {}}, Actor::helper),
            Outcome::diverged);
  EXPECT_NE(session.state().divergence->message.find("expected E"), std::string::npos);
}

TEST(Session, StartingAGeneralizedBehaviorInTheMiddleDiverges) {
  auto model = load_example("sim-4");
  Session session(model, make_policy("imitate", model), 0);
  EXPECT_EQ(session.record(Step{"E", Amount(2), {}}, Actor::helper), Outcome::diverged);
}

TEST(Session, RemovedAndUnknownBehaviorsAreReportedAndIgnored) {
  auto model = load_example("sim-5a");
  Session session(model, make_policy("imitate", model), 0);
  EXPECT_EQ(session.record(Step{"N", Amount(2), {}}, Actor::helper),
            Outcome::in_progress);
  EXPECT_EQ(session.record(Step{"Xyz", Amount(1), {}}, Actor::helper),
            Outcome::in_progress);
  ASSERT_EQ(session.state().warnings.size(), 2u);
  EXPECT_NE(session.state().warnings[0].find("removed as irrelevant (in 1 of 3"),
            std::string::npos);
  EXPECT_NE(session.state().warnings[1].find("never demonstrated"), std::string::npos);
  EXPECT_TRUE(session.state().steps[0].ignored);
  EXPECT_TRUE(session.state().history.empty());
}

TEST(Session, DoingMoreThanTheTargetCompletesTheStepWithAWarning) {
  auto model = load_example("sim-7a");
  Session session(model, make_policy("imitate", model), 0);
  session.record(Step{"B", Amount(2), {}}, Actor::helper);
  for (int i = 0; i < 4; ++i) session.record(session.next()->step, Actor::robot);
  ASSERT_EQ(session.next()->step.behavior, "St");
  session.record(Step{"St", Amount(4), {}}, Actor::helper);
  session.record(Step{"St", Amount(4), {}}, Actor::helper);  // target is 5
  EXPECT_EQ(session.outcome(), Outcome::in_progress);
  ASSERT_FALSE(session.state().warnings.empty());
  EXPECT_NE(session.state().warnings.back().find("more than the 1 remaining"),
            std::string::npos);
  EXPECT_EQ(session.next()->step.behavior, "F");
}

TEST(Session, AStepAfterTheTaskIsDoneDiverges) {
  auto model = learn_text("a b\n");
  Session session(model, make_policy("imitate", model), 0);
  session.record(Step{"a", Amount(1), {}}, Actor::robot);
  session.record(Step{"b", Amount(1), {}}, Actor::robot);
  EXPECT_EQ(session.outcome(), Outcome::done);
  EXPECT_EQ(session.record(Step{"a", Amount(1), {}}, Actor::helper), Outcome::diverged);
}

TEST(Run, HelperEventsAreParsedAndCheckedWithTheirErrors) {
  auto e = parse_helper_event("7: E(1)");
  EXPECT_EQ(e.after, 7u);
  EXPECT_EQ(e.step, (Step{"E", Amount(1), {}}));
  EXPECT_EQ(parse_helper_event(" 0 :F").after, 0u);
  for (const char* bad : {"E(1)", "-1: E(1)", "x: E(1)", "1.5: E(1)",
                          "3:", "3: E(1) F(1)", "3: E(0)", ": E(1)"}) {
    EXPECT_THROW((void)parse_helper_event(bad), Error) << bad;
  }
}

TEST(Run, EventsNeverReachedAreWarnedAbout) {
  auto model = learn_text("a b\n");
  auto state =
      execute(model, make_policy("imitate", model), 0, {parse_helper_event("9: a(1)")});
  EXPECT_EQ(state.outcome, Outcome::done);
  ASSERT_EQ(state.warnings.size(), 1u);
  EXPECT_NE(state.warnings[0].find("never reached"), std::string::npos);
}

TEST(Run, TargetsFollowTheDemonstrationsThatReachThatPoint) {
  // After x the demonstrations used F(2) twice and F(1) once; after z, the reverse.
  auto model = learn_text("x F(2) y\nx F(1) y\nx F(2) y\nz F(1) y\nz F(2) y\nz F(1) y\n");
  EXPECT_EQ(run_sequence(model, 0, {"0: x(1)"}), "x(1) F(2) y(1)");
  EXPECT_EQ(run_sequence(model, 0, {"0: z(1)"}), "z(1) F(1) y(1)");
  // A tie goes to the earliest demonstration.
  auto tie = learn_text("x F(1) y\nx F(2) y\n");
  EXPECT_EQ(run_sequence(tie, 0), "x(1) F(1) y(1)");
}

}  // namespace
}  // namespace precon
