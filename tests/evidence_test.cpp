// What a few demonstrations can support (docs/constraints.md): optional
// instances, count and amount ranges, exclusive choices, one meaning of done,
// the strength of an order, and helpers that interrupt a generalized
// behavior in generalize mode.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "formats/task_graph/task_graph.hpp"
#include "learn/unit_log.hpp"
#include "precon/exec/check.hpp"
#include "precon/exec/policy_factory.hpp"
#include "precon/exec/run.hpp"
#include "precon/exec/session.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/present/explain.hpp"
#include "tests/own_demonstrations.hpp"
#include "tests/random_generate.hpp"
#include "tests/random_text.hpp"
#include "tests/test_support.hpp"
#include "tools/generate.hpp"

namespace precon {
namespace {

using test::learn;

// With a relevance threshold other than the thesis's 50%.
std::shared_ptr<const Model> learn(const std::string& text, const Amount& threshold) {
  Task task = parse_task_text(text, "t.txt");
  task.threshold = threshold;
  return std::make_shared<const Model>(Model::learn(std::move(task)));
}

bool contains(const std::vector<std::string>& lines, const std::string& part) {
  return std::any_of(lines.begin(), lines.end(), [&](const std::string& line) {
    return line.find(part) != std::string::npos;
  });
}

// The executed steps, helpers' included, in step notation.
std::string steps_text(const SessionState& state) {
  std::string out;
  for (const auto& s : state.steps)
    out += (out.empty() ? "" : " ") + format_step(s.behavior, s.amount);
  return out;
}

const Instance& instance_named(const Constraints& c, const std::string& id) {
  for (const auto& i : c.instances()) {
    if (i.id == id) return i;
  }
  throw std::runtime_error("no instance " + id);
}

rc::Gen<std::string> generated_with_optional_and_repeated_steps() {
  return rc::gen::map(test::random_generate_options(9, 12),
                      [](GenerateOptions o) { return generated_text(TaskGenerator(o)); });
}

RC_GTEST_PROP(OwnDemonstrations, AreAcceptedInBothModesFromRandomText, ()) {
  test::assert_accepts_its_demonstrations(learn(*test::random_demonstrations()));
}

RC_GTEST_PROP(OwnDemonstrations, AreAcceptedInBothModesFromGeneratedTasks, ()) {
  test::assert_accepts_its_demonstrations(
      learn(*generated_with_optional_and_repeated_steps()));
}

TEST(OwnDemonstrations, AreAcceptedInBothModesForEveryExample) {
  for (const auto& id : test::example_ids()) {
    SCOPED_TRACE(id);
    auto model = test::load_example(id);
    for (const ConstraintOptions& options :
         {ConstraintOptions{}, test::always_before()}) {
      Constraints c = Constraints::learn(*model, options);
      for (const auto& demo : model->build_task().demonstrations) {
        CheckReport g = check_generalize(*model, c, demo.steps);
        EXPECT_TRUE(g.consistent && g.complete);
        CheckReport i = check_imitate(model, demo.steps);
        EXPECT_TRUE(i.consistent && i.complete);
      }
    }
  }
}

// The issue's tea: milk in 3 of 5, sugar once taken twice.
constexpr const char* kEvidenceTea =
    "W(1) T(1) M(1) Su(1) St(1)\n"
    "W(1) T(1) Su(1) St(1)\n"
    "W(1) T(1) M(1) Su(1) Su(1) St(1)\n"
    "W(1) T(1) Su(1) M(1) St(1)\n"
    "W(1) T(1) Su(1) St(1)\n";

TEST(Tea, MilkIsOptionalSugarOneOrTwoAndEveryDemonstrationIsAccepted) {
  auto model = learn(kEvidenceTea);
  Constraints c = Constraints::learn(*model);
  const Instance& milk = instance_named(c, "M");
  EXPECT_FALSE(milk.required);
  EXPECT_EQ(milk.demonstrations, 3u);
  EXPECT_TRUE(milk.planned);  // most demonstrations add milk
  const Instance& sugar = instance_named(c, "Su");
  EXPECT_TRUE(sugar.required);
  EXPECT_EQ(sugar.totals, std::vector<Amount>{Amount(1)});
  EXPECT_EQ(sugar.lowest, std::vector<Amount>{Amount(1)});
  EXPECT_EQ(sugar.highest, std::vector<Amount>{Amount(2)});
  for (const auto& demo : model->build_task().demonstrations) {
    CheckReport r = check_generalize(*model, c, demo.steps);
    EXPECT_TRUE(r.consistent && r.complete) << r.generalize().missing.size();
    EXPECT_TRUE(check_imitate(model, demo.steps).complete);
  }
  CheckReport twice =
      check_generalize(*model, c, model->build_task().demonstrations[2].steps);
  EXPECT_TRUE(contains(twice.notes, "Su: 2, usually 1"));
  std::string text = explain_text(*model, c);
  EXPECT_NE(text.find("M optional: in 3 of 5 demonstrations"), std::string::npos) << text;
  // The robot plans sugar once: a generalize run does Su(1).
  SessionState run = execute(model, make_policy(Mode::generalize, model), 0);
  ASSERT_EQ(run.outcome, Outcome::done);
  std::size_t sugar_steps = 0;
  for (const auto& s : run.steps) sugar_steps += s.behavior == "Su" ? 1 : 0;
  EXPECT_EQ(sugar_steps, 1u);
}

TEST(Tea, WithoutARequiredStepIsMissingItButWithoutAnOptionalOneIsNot) {
  auto model = learn(kEvidenceTea);
  Constraints c = Constraints::learn(*model);
  CheckReport r = check_generalize(*model, c, parse_steps("W(1) T(1) M(1) St(1)"));
  EXPECT_FALSE(r.complete);
  EXPECT_EQ(r.generalize().missing, std::vector<std::string>{"Su"});
}

TEST(Done, InImitateCheckASequenceThatIsAWholeDemonstrationIsComplete) {
  auto model = learn("a b c d\na b c\n");
  CheckReport r = check_imitate(model, parse_steps("a(1) b(1) c(1)"));
  EXPECT_TRUE(r.consistent);
  EXPECT_TRUE(r.complete);
  EXPECT_FALSE(check_imitate(model, parse_steps("a(1) b(1)")).complete);
}

TEST(Choice, TwoStepsThatNeverMeetInTheSamePlaceAreOneChoice) {
  // L and M in half the demonstrations each (kept: the threshold is 1/2).
  auto model = learn("a L b\na M b\na L b\na M b\n");
  Constraints c = Constraints::learn(*model);
  ASSERT_EQ(c.choices().size(), 1u);
  EXPECT_EQ(c.describe(c.choices()[0]), "L or M");
  EXPECT_TRUE(c.choices()[0].required);
  // Neither is in most demonstrations, but the choice is in all: the first
  // of the equally common options is planned.
  EXPECT_TRUE(instance_named(c, "L").planned);
  EXPECT_FALSE(instance_named(c, "M").planned);
  EXPECT_TRUE(check_generalize(*model, c, parse_steps("a(1) M(1) b(1)")).complete);
  CheckReport none = check_generalize(*model, c, parse_steps("a(1) b(1)"));
  EXPECT_EQ(none.generalize().missing, std::vector<std::string>{"L or M"});
  // The robot does one of them.
  SessionState run = execute(model, make_policy(Mode::generalize, model), 0);
  ASSERT_EQ(run.outcome, Outcome::done);
  EXPECT_EQ(run.steps.size(), 3u);
}

// x always before y and nothing else ordered (a, b and x, y are never
// always adjacent): the free pair, p = 1/2.
constexpr const char* kFree = "x y a b\na x b y\nb x a y\nx a y b\n";

double strength_of_x_before_y(const std::shared_ptr<const Model>& m) {
  Constraints c = Constraints::learn(*m, test::always_before());
  return c
      .pair(*c.instance_of(*m->unit_by_id("x"), 1),
            *c.instance_of(*m->unit_by_id("y"), 1))
      .strength;
}

TEST(Evidence, TheSameOrderSeenTenTimesAsOftenIsStronger) {
  std::string forty;
  for (int k = 0; k < 10; ++k) forty += kFree;
  double few = strength_of_x_before_y(learn(kFree));
  double many = strength_of_x_before_y(learn(forty));
  EXPECT_GT(many, few);
  EXPECT_GT(few, 0.5);
  // Four demonstrations of a free pair: the odds are 5 to 1 (docs).
  EXPECT_NEAR(few, 5.0 / 6.0, 1e-9);
}

TEST(Evidence, AnOrderOtherStepsMakeLikelyAnywayIsWeakerThanAFreeOne) {
  // Likely anyway: a and b always come before y, so in a random order x
  // comes before y 3 times in 4.
  auto likely = learn("x a b y\na x b y\na b x y\nb a x y\n");
  EXPECT_GT(strength_of_x_before_y(learn(kFree)), strength_of_x_before_y(likely));
}

// The case the property below found: three one-off options are noise and
// removed (threshold 1/2); the same demonstrations twice make each recur,
// and they are kept as a choice.
TEST(Evidence, DoublingAChoiceOfOneOffsKeepsItsOptions) {
  const std::string text = "b0\nb2 b2\nb1\n";
  auto once = learn(text);
  auto twice = learn(text + text);
  EXPECT_EQ(once->removed().size(), 3u);
  EXPECT_TRUE(twice->removed().empty());
  Constraints c = Constraints::learn(*twice, test::always_before());
  ASSERT_EQ(c.choices().size(), 1u);
  EXPECT_EQ(c.choices().front().options.size(), 3u);
}

RC_GTEST_PROP(Evidence, RepeatingTheDemonstrationsNeverWeakensAnOrder, ()) {
  std::string text = *test::random_demonstrations();
  auto once = learn(text);
  auto twice = learn(text + text);
  Constraints c1 = Constraints::learn(*once, test::always_before());
  Constraints c2 = Constraints::learn(*twice, test::always_before());
  auto removed_ids = [](const Model& model) {
    std::vector<std::string> ids;
    for (const auto& removal : model.removed()) ids.push_back(removal.behavior);
    std::sort(ids.begin(), ids.end());
    return ids;
  };
  const std::vector<std::string> removed_once = removed_ids(*once);
  const std::vector<std::string> removed_twice = removed_ids(*twice);
  // Doubling can only keep more: a choice whose every option was done once
  // is noise (docs/constraints.md, "Relevance and choices"), and done twice
  // it recurs, so its options are kept (b0 / b2 b2 / b1 at threshold 1/2).
  RC_ASSERT(std::includes(removed_once.begin(), removed_once.end(), removed_twice.begin(),
                          removed_twice.end()));
  if (removed_once != removed_twice) return;
  // The same demonstrations twice, the same behaviors kept: the same units
  // and instances, the same candidates, twice the evidence for each.
  RC_ASSERT(c1.instances().size() == c2.instances().size());
  for (const auto& p : c1.precedence()) {
    if (c1.instance(p.before).unit == c1.instance(p.after).unit) continue;
    RC_ASSERT(c2.pair(p.before, p.after).strength >= p.strength);
  }
}

TEST(Check, TheFirstErrorIsTheMemberThatWentWrong) {
  // P W R always together; R(5) was never seen: the mistake is at step 3.
  auto model = learn("P(1) W(2) R(1) S(1)\nS(1) P(1) W(2) R(1)\nP(1) W(2) R(1) S(1)\n");
  Constraints c = Constraints::learn(*model);
  CheckReport r = check_generalize(*model, c, parse_steps("P(1) W(2) R(5) S(1)"));
  ASSERT_TRUE(r.first_error.has_value());
  EXPECT_EQ(*r.first_error, 3u);
}

TEST(Check, ASequenceThatEndsInsideAGeneralizedBehaviorSaysWhatIsStillToDo) {
  auto model = learn("P(1) W(2) R(1) S(1)\nS(1) P(1) W(2) R(1)\nP(1) W(2) R(1) S(1)\n");
  CheckReport r =
      check_generalize(*model, Constraints::learn(*model), parse_steps("S(1) P(1) W(2)"));
  EXPECT_TRUE(r.consistent);
  EXPECT_FALSE(r.complete);
  EXPECT_TRUE(contains(r.notes, "ends inside P → W → R: R still to do"));
}

TEST(Check, AWeakConstraintBrokenIsANoteAndAStrongOneAMistake) {
  auto model = test::load_example("sim-3");
  auto steps = parse_steps("CC(2) E(2)");
  CheckReport weak = check_generalize(*model, Constraints::learn(*model), steps);
  EXPECT_TRUE(weak.consistent);
  EXPECT_TRUE(contains(weak.notes, "breaks Sa before E, a habit"));
  CheckReport strong =
      check_generalize(*model, Constraints::learn(*model, test::always_before()), steps);
  EXPECT_FALSE(strong.consistent);
  ASSERT_FALSE(strong.generalize().broken.empty());
  EXPECT_EQ(strong.generalize().broken.front().step, 2u);
}

TEST(Helpers, InGeneralizeModeAHelperWhoInterruptsAGeneralizedBehaviorIsWarnedAbout) {
  auto model = learn("P(1) W(2) R(1) S(1)\nS(1) P(1) W(2) R(1)\nP(1) W(2) R(1) S(1)\n");
  ASSERT_TRUE(model->unit_by_id("P+W+R").has_value());
  // The robot starts P+W+R (the demonstrations' most common first step);
  // the helper does S after P.
  // The robot then does what the helper left undone of it: W and R.
  std::vector<HelperEvent> events{parse_helper_event("1: S(1)")};
  SessionState g = execute(model, make_policy(Mode::generalize, model), 0, events);
  EXPECT_EQ(g.outcome, Outcome::done);
  EXPECT_TRUE(
      contains(g.warnings, "helper step S(1) breaks P → W → R: W, R still to do"));
  EXPECT_EQ(steps_text(g), "P(1) S(1) W(2) R(1)");
  SessionState i = execute(model, make_policy(Mode::imitate, model), 0, events);
  EXPECT_EQ(i.outcome, Outcome::diverged);
  // A member begun and interrupted is left short; the rest still comes.
  auto halves = learn(
      "P(1) W(1) W(1) R(1) S(1)\nS(1) P(1) W(1) W(1) R(1)\n"
      "P(1) W(1) W(1) R(1) S(1)\n");
  std::vector<HelperEvent> partly{parse_helper_event("2: S(1)")};
  SessionState p = execute(halves, make_policy(Mode::generalize, halves), 0, partly);
  EXPECT_EQ(p.outcome, Outcome::done);
  EXPECT_TRUE(contains(p.warnings,
                       "helper step S(1) breaks P → W → R: W 1 short; R still to do"));
  EXPECT_EQ(steps_text(p), "P(1) W(1) S(1) R(1)");
}

TEST(Helpers, InGeneralizeModeALaterMemberSkipsAheadInItsBehavior) {
  auto model = learn("P(1) W(2) R(1) S(1)\nS(1) P(1) W(2) R(1)\nP(1) W(2) R(1) S(1)\n");
  // The helper does R while W is next: the robot does W after it.
  std::vector<HelperEvent> events{parse_helper_event("1: R(1)")};
  SessionState g = execute(model, make_policy(Mode::generalize, model), 0, events);
  EXPECT_EQ(g.outcome, Outcome::done);
  EXPECT_TRUE(contains(g.warnings, "breaks P → W → R: W still to do"));
  EXPECT_EQ(steps_text(g), "P(1) R(1) W(2) S(1)");
}

// A helper who does an optional step the plan leaves out (m, in 2 of 5
// demonstrations) breaks nothing: no warning. (Before, the warning said it
// broke "the rule that m is never done twice in a row".) Doing the other
// option of a choice already made names the choice.
TEST(Helpers, AnOptionalStepThePlanLeftOutBreaksNothing) {
  auto model = learn(
      "a(1) b(1) c(1)\na(1) m(1) b(1) c(1)\na(1) b(1) c(1)\n"
      "a(1) m(1) b(1) c(1)\na(1) b(1) c(1)\n",
      Amount(3, 10));
  Constraints c = Constraints::learn(*model);
  ASSERT_FALSE(instance_named(c, "m").planned);
  SessionState g = execute(model, make_policy(Mode::generalize, model), 0,
                           {parse_helper_event("1: m(1)")});
  EXPECT_EQ(g.outcome, Outcome::done);
  EXPECT_TRUE(g.warnings.empty()) << g.warnings.front();
  EXPECT_EQ(steps_text(g), "a(1) m(1) b(1) c(1)");

  auto choice = learn("a(1) l(1) c(1)\na(1) m(1) c(1)\na(1) l(1) c(1)\n", Amount(3, 10));
  SessionState both = execute(choice, make_policy(Mode::generalize, choice), 0,
                              {parse_helper_event("2: m(1)")});
  EXPECT_TRUE(
      contains(both.warnings, "l or m (l was done; each demonstration does one of them)"))
      << (both.warnings.empty() ? "" : both.warnings.front());
}

// A helper's step that breaks no order of its own but leaves two occurrences
// of another unit with nothing left to put between them names that unit.
// (Before: "breaks the rule that b2 is never done twice in a row", of the
// helper's b2, done once.)
TEST(Helpers, AStepThatLeavesAnotherUnitToFollowItselfNamesThatUnit) {
  auto model = learn(
      "b1(1) b1(1) b1(1)\nb2(1) b0(1) b0(1) b1(1) b0(1)\nb1(1) b1(1) b2(1)\n"
      "b1(1) b0(1) b0(1) b0(1)\nb2(1) b0(1) b0(1) b1(1) b0(1)\n");
  SessionState g = execute(model, make_policy(Mode::generalize, model), 0,
                           {parse_helper_event("1: b2(1)")});
  ASSERT_EQ(steps_text(g).substr(0, 11), "b1(1) b2(1)");
  ASSERT_EQ(g.warnings.size(), 1u);
  EXPECT_EQ(
      g.warnings.front(),
      "helper step b2(1) breaks the rule that b0 is never done twice in a row (what "
      "is left cannot keep its occurrences apart)");
}

// A helper's step that breaks no order of its own but leaves a fixed position
// that the rest cannot fill exactly: b2 third leaves p+w (2 steps) and x for
// positions 4 on, so x cannot be 5th.
TEST(Helpers, AStepThatPutsAFixedPositionOutOfReachSaysSo) {
  auto model =
      learn("b1(1) b0(1) p(1) w(1) x(1) b2(1)\nb2(1) p(1) w(1) b0(1) x(1) b1(1)\n");
  SessionState g =
      execute(model, make_policy(Mode::generalize, model), 0,
              {parse_helper_event("0: b1(1)"), parse_helper_event("1: b0(1)"),
               parse_helper_event("2: b2(1)")});
  EXPECT_EQ(steps_text(g), "b1(1) b0(1) b2(1) p(1) w(1) x(1)");
  EXPECT_EQ(g.warnings,
            std::vector<std::string>{
                "helper step b2(1) breaks x always 5th (out of reach after it)"});
}

// A helper's step after the task is done: generalize carries on as past any
// step out of order, imitate diverges. (Before, both diverged: "comes after
// the task was complete".) A step that starts a generalized behavior again
// makes its other members more to do.
TEST(Helpers, AStepAfterTheEndIsAWarningInGeneralizeAndDivergesInImitate) {
  auto model = learn("a(1) b(1) c(1)\na(1) c(1) b(1)\na(1) b(1) c(1)\n");
  SessionState g = execute(model, make_policy(Mode::generalize, model), 0,
                           {parse_helper_event("3: c(1)")});
  EXPECT_EQ(g.outcome, Outcome::done);
  EXPECT_EQ(steps_text(g), "a(1) b(1) c(1) c(1)");
  EXPECT_TRUE(contains(g.warnings, "helper step c(1) breaks c done at most once"))
      << (g.warnings.empty() ? "" : g.warnings.front());
  SessionState i = execute(model, make_policy(Mode::imitate, model), 0,
                           {parse_helper_event("3: c(1)")});
  EXPECT_EQ(i.outcome, Outcome::diverged);

  auto unit = learn("p(1) w(1) r(1)\np(1) w(1) r(1)\n");
  ASSERT_TRUE(unit->unit_by_id("p+w+r"));
  Session session(unit, make_policy(Mode::generalize, unit), 0);
  for (int k = 0; k < 3; ++k) session.record(session.next()->step, Actor::robot);
  ASSERT_EQ(session.outcome(), Outcome::done);
  EXPECT_EQ(session.record(Step{"w", Amount(1), {}}, Actor::helper),
            Outcome::in_progress);
  std::string rest;
  while (auto proposal = session.next()) {
    rest += proposal->step.behavior;
    session.record(proposal->step, Actor::robot);
  }
  EXPECT_EQ(rest, "rp");
  EXPECT_EQ(session.outcome(), Outcome::done);
}

// A helper who does a unit more times than any demonstration: the extra
// occurrence takes the amounts of the unit's last instance (b#2: 1), not of
// its first (b#1: 3), so each b(1) is a whole occurrence. (The planner's
// reference in generalize_speed_property_test.cpp took the first, and
// FastPlanner.RunsSessionsExactlyAsTheReference failed on such tasks.)
TEST(Helpers, AnOccurrenceBeyondEveryInstanceTakesTheLastInstancesAmounts) {
  auto model = learn("b(3) c(1)\nb(2)\nb(1) c(1) b(1)\n");
  Constraints c = Constraints::learn(*model);
  UnitId b = *model->unit_by_id("b");
  ASSERT_EQ(c.max_count(b), 2u);
  ASSERT_EQ(c.instance(*c.instance_of(b, 1)).totals, std::vector<Amount>{Amount(3)});
  ASSERT_EQ(c.instance(*c.instance_of(b, 2)).totals, std::vector<Amount>{Amount(1)});
  std::shared_ptr<const Policy> policy = make_policy(Mode::generalize, model);
  Session session(model, policy, 0);
  // b#1 (3), b#2 (1), then two occurrences beyond the instances.
  session.record(Step{"b", Amount(3), {}}, Actor::helper);
  for (int k = 0; k < 3; ++k) session.record(Step{"b", Amount(1), {}}, Actor::helper);
  EXPECT_EQ(session.state().history.size(), 4u);
}

TEST(TaskGraph, GeneralizedBehaviorsAreComparedAsTheChainsOfTheirMembers) {
  auto model = learn("a b c\na b c\nd a b c\n");
  Constraints c = Constraints::learn(*model);
  nlohmann::json g = precedence_graph_json(*model, c);
  ASSERT_TRUE(g.contains("members"));
  auto members = read_task_graph_members(g, "g.json");
  auto edges = expand_members(read_task_graph(g, "g.json"), members);
  // Whatever the order learned, the chain of the members is in the graph.
  for (const auto& [node, names] : members) {
    for (std::size_t k = 1; k < names.size(); ++k) {
      EXPECT_NE(
          std::find(edges.begin(), edges.end(), std::make_pair(names[k - 1], names[k])),
          edges.end());
    }
  }
  EXPECT_FALSE(members.empty());
  EXPECT_THROW((void)read_task_graph_members(nlohmann::json{{"members", 3}}, "g.json"),
               InputError);
}

}  // namespace
}  // namespace precon
