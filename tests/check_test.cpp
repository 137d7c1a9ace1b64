// precon check: broken constraints with the step where they broke, missing
// and extra instances, amounts; and the imitate form.
#include "precon/exec/check.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <set>
#include <string>
#include <utility>
#include <vector>

#include "exec/pair_marks.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "present/check_output.hpp"
#include "tests/test_support.hpp"

namespace precon {
namespace {

CheckReport generalize(const std::string& id, const std::string& steps) {
  auto model = test::load_example(id);
  return check_generalize(*model, Constraints::learn(*model, test::always_before()),
                          parse_steps(steps));
}

const BrokenConstraint* find_broken(const CheckReport& r, const std::string& constraint) {
  for (const auto& b : r.generalize().broken) {
    if (b.constraint == constraint) return &b;
  }
  return nullptr;
}

// The kinds' names are the JSON's "kind" (docs/constraints.md): one name
// each, read back by the one parse.
TEST(Check, EachConstraintKindHasOneNameThatParsesBack) {
  for (ConstraintKind kind : {ConstraintKind::precedence, ConstraintKind::strict_sequence,
                              ConstraintKind::fixed_position}) {
    auto name = std::string(to_string(kind));
    ASSERT_TRUE(parse_constraint_kind(name).has_value()) << name;
    EXPECT_EQ(*parse_constraint_kind(name), kind);
  }
  EXPECT_FALSE(parse_constraint_kind("count").has_value());
  CheckReport r = generalize("sim-3", "CC(2) E(2) Sa(1)");
  ASSERT_FALSE(r.generalize().broken.empty());
  EXPECT_EQ(check_json(r)["broken"][0]["kind"], "precedence");
  EXPECT_EQ(check_json(r)["mode"], "generalize");
}

TEST(Check, EveryDemonstrationOfEveryScenarioBreaksNothing) {
  for (const auto& id : test::example_ids()) {
    auto model = test::load_example(id);
    Constraints c = Constraints::learn(*model, test::always_before());
    for (const auto& demo : model->build_task().demonstrations) {
      CheckReport r = check_generalize(*model, c, demo.steps);
      EXPECT_TRUE(r.generalize().broken.empty()) << id << ": " << check_text(r);
    }
  }
}

TEST(Check, NamesThePrecedenceAndTheStepWhereItBroke) {
  CheckReport r = generalize("sim-3", "CC(2) E(2) Sa(1)");
  const BrokenConstraint* b = find_broken(r, "Sa before E");
  ASSERT_NE(b, nullptr) << check_text(r);
  EXPECT_EQ(b->step, 2u);
  EXPECT_EQ(b->kind, ConstraintKind::precedence);
  EXPECT_FALSE(r.consistent);
  EXPECT_EQ(r.first_error, 2u);
}

TEST(Check, AConsistentPrefixIsNotComplete) {
  CheckReport r = generalize("sim-3", "CC(2) Sa(1)");
  EXPECT_TRUE(r.consistent) << check_text(r);
  EXPECT_FALSE(r.complete);
  EXPECT_EQ(r.generalize().missing.size(), 7u);
  EXPECT_FALSE(r.first_error.has_value());
}

TEST(Check, FixedPositionTakenByAnotherStep) {
  CheckReport r = generalize("sim-6", "CC(2) BSu(1) BSo(1) F(2) Su(0.5) B(2)");
  const BrokenConstraint* b = find_broken(r, "B always 5th");
  ASSERT_NE(b, nullptr) << check_text(r);
  EXPECT_EQ(b->step, 5u);
  EXPECT_EQ(b->kind, ConstraintKind::fixed_position);
}

TEST(Check, StrictSequenceBrokenInTheMiddle) {
  CheckReport r = generalize("sim-4", "B(2) E(2) Su(0.5) V(1)");
  const BrokenConstraint* b = find_broken(r, "B → E → V");
  ASSERT_NE(b, nullptr) << check_text(r);
  EXPECT_EQ(b->step, 3u);
  EXPECT_EQ(b->kind, ConstraintKind::strict_sequence);
}

// A member of a generalized behavior is a required step of its own: a
// strict sequence too weak to be a mistake lets other steps come between its
// members, not a member be skipped. Before, "a c d" (b never done) was
// "consistent and complete" at any confidence above the sequence's strength.
TEST(Check, ASkippedMemberIsMissingHoweverWeakItsSequence) {
  auto model =
      test::learn_text("d(1) a(1) b(1) c(1)\na(1) b(1) c(1) d(1)\nd(1) a(1) b(1) c(1)\n");
  for (bool lenient : {false, true}) {
    // The default confidence requires the sequence (strength 0.8); 0.95 makes
    // breaking it a note.
    ConstraintOptions options;
    if (lenient) options.confidence = Amount(95, 100);
    Constraints c = Constraints::learn(*model, options);
    ASSERT_LT(c.sequence_strength(model->locate("a")->unit), 0.95);
    CheckReport skipped = check_generalize(*model, c, parse_steps("a(1) c(1) d(1)"));
    EXPECT_EQ(skipped.generalize().missing, std::vector<std::string>{"b"})
        << check_text(skipped);
    EXPECT_FALSE(skipped.complete);
    // Interrupted but every member done: complete; a note or a mistake by
    // the sequence's strength alone.
    CheckReport interrupted =
        check_generalize(*model, c, parse_steps("a(1) d(1) b(1) c(1)"));
    EXPECT_TRUE(interrupted.generalize().missing.empty()) << check_text(interrupted);
    EXPECT_TRUE(interrupted.complete);
    EXPECT_EQ(interrupted.consistent, lenient) << check_text(interrupted);
    // Ending inside the sequence: still to do, not missing.
    CheckReport prefix = check_generalize(*model, c, parse_steps("d(1) a(1) b(1)"));
    EXPECT_TRUE(prefix.generalize().missing.empty()) << check_text(prefix);
    EXPECT_FALSE(prefix.complete);
  }
}

TEST(Check, AGeneralizedBehaviorInProgressIsAPrefix) {
  CheckReport r = generalize("sim-4", "B(2) E(2)");
  EXPECT_TRUE(r.consistent) << check_text(r);
  EXPECT_FALSE(r.complete);
}

TEST(Check, AmountsRepeatsAndExtras) {
  // Stirring 5, then 4 (short) and a third time (extra).
  CheckReport r = generalize("sim-7a",
                             "Su(0.5) Sa(1) BSo(1) F(2) CC(2) St(4) St(1) BSu(1) V(1) "
                             "B(2) E(2) St(4) N(1) St(2)");
  ASSERT_EQ(r.generalize().extra.size(), 1u) << check_text(r);
  EXPECT_EQ(r.generalize().extra[0].first, "N");  // never demonstrated in sim-7a
  ASSERT_EQ(r.generalize().amounts.size(), 1u) << check_text(r);
  // N is unknown and ignored for aggregation; St(4) St(2) are one step of 6.
  EXPECT_EQ(r.generalize().amounts[0].instance, "St#2");
  EXPECT_EQ(r.generalize().amounts[0].actual, Amount(6));
  EXPECT_EQ(r.generalize().amounts[0].target, Amount(5));
  EXPECT_EQ(r.generalize().amounts[0].step, 14u);  // St(2) took it over 5
  EXPECT_FALSE(r.generalize().amounts[0].pending);
  EXPECT_TRUE(r.generalize().missing.empty());
}

// The tea task of issue 34 (tests/data/tea.yaml): W is waited 2 to 3 minutes in all, P+W+R a
// strict sequence, "Bo before P+W+R" a habit (5 of 5, below the confidence).
CheckReport check_tea(const std::string& steps) {
  const Model model =
      Model::learn(load_task(test::source_dir() + "/tests/data/tea.yaml"));
  return check_generalize(model, Constraints::learn(model, ConstraintOptions{}),
                          parse_steps(steps));
}

// W(2) W(1) is 3 minutes, as demonstrated; the second W(1) (step 6) is the
// one that goes over, so that is where the sequence became wrong.
TEST(Check, AnAmountOverTheRangeIsWrongFromTheStepThatWentOver) {
  CheckReport r = check_tea("Bo T P W(2) W(1) W(1) R M Su");
  ASSERT_EQ(r.generalize().amounts.size(), 1u) << check_text(r);
  EXPECT_EQ(r.generalize().amounts[0].actual, Amount(4));
  EXPECT_EQ(r.generalize().amounts[0].step, 6u);
  EXPECT_EQ(r.first_error, 6u);
}

// Each constraint is reported once (docs/constraints.md), a habit too: P+W+R
// before Bo breaks it at step 2, and Bo after P+W+R would again at step 6.
TEST(Check, ABrokenHabitIsNotedOnce) {
  CheckReport r = check_tea("T P W(2) W(1) R Bo M Su");
  std::size_t habit_notes = 0;
  for (const std::string& note : r.notes) {
    if (note.find("a habit") != std::string::npos) {
      ++habit_notes;
      EXPECT_EQ(note.rfind("step 2: ", 0), 0u) << note;
    }
  }
  EXPECT_EQ(habit_notes, 1u) << check_text(r);
}

// A Checker works out a habit's explanation and a sequence's strength once
// and keeps them for the sequences after (issue 32: a file of sequences that
// break many orders): each report of a reused checker is the one-off's.
TEST(Check, AReusedCheckerReportsWhatOneOffChecksDo) {
  auto model = std::make_shared<const Model>(
      Model::learn(load_task(test::source_dir() + "/tests/data/tea.yaml")));
  auto c = std::make_shared<const Constraints>(Constraints::learn(*model));
  Checker checker(model, c, Mode::generalize);
  const std::vector<std::string> sequences = {
      "T P W(2) W(1) R Bo M Su", "Su M R W(1) W(2) P T Bo", "T P W(2) W(1) R Bo M Su",
      "W(2) P R Bo T", "Su M R W(1) W(2) P T Bo"};
  for (int round = 0; round < 2; ++round) {
    for (const auto& text : sequences) {
      const std::vector<Step> steps = parse_steps(text);
      EXPECT_EQ(check_text(checker.check(steps)),
                check_text(check_generalize(*model, *c, steps)))
          << text;
    }
  }
}

// The broken constraints of a step are listed by kind, then text
// (docs/constraints.md), whatever order they were found in: c first breaks
// z before c and a before c (found in that order: z is the first
// instance), and c always 3rd.
TEST(Check, TheBrokenConstraintsOfAStepAreListedByKindThenText) {
  std::string demonstrations;
  for (int i = 0; i < 6; ++i) demonstrations += "z a c\na z c\n";
  const Model model = Model::learn(parse_task_text(demonstrations, "za.txt"));
  const CheckReport r =
      check_generalize(model, Constraints::learn(model), parse_steps("c z a"));
  std::vector<std::pair<ConstraintKind, std::string>> broken;
  for (const auto& b : r.generalize().broken) {
    EXPECT_EQ(b.step, 1u);
    broken.emplace_back(b.kind, b.constraint);
  }
  const std::vector<std::pair<ConstraintKind, std::string>> expected = {
      {ConstraintKind::precedence, "a before c"},
      {ConstraintKind::precedence, "z before c"},
      {ConstraintKind::fixed_position, "c always 3rd"}};
  EXPECT_EQ(broken, expected) << check_text(r);
}

TEST(Check, AShortLastAmountMayStillBeInProgress) {
  CheckReport r = generalize("sim-7b", "Su(0.5) F(2)");
  ASSERT_EQ(r.generalize().amounts.size(), 1u);
  EXPECT_TRUE(r.generalize().amounts[0].pending);
  EXPECT_TRUE(r.consistent) << check_text(r);
}

TEST(Check, AnExtraOccurrenceIsNamed) {
  CheckReport r = generalize("sim-3", "CC(2) Sa(1) CC(2)");
  ASSERT_EQ(r.generalize().extra.size(), 1u) << check_text(r);
  EXPECT_EQ(r.generalize().extra[0], (std::pair<std::string, std::size_t>{"CC#2", 3}));
}

TEST(Check, RemovedBehaviorsAreIgnoredWithANote) {
  CheckReport r = generalize("sim-5a", "E(2) N(2) B(2)");
  EXPECT_TRUE(r.consistent) << check_text(r);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes[0].find("removed as irrelevant"), std::string::npos);
}

TEST(Check, ImitateFollowsTheLongestDemonstratedPrefix) {
  auto model = test::load_example("sim-3");
  CheckReport r = check_imitate(model, parse_steps("CC(2) Sa(1) E(2)"));
  EXPECT_FALSE(r.consistent);
  EXPECT_EQ(r.imitate().followed, 2u);
  EXPECT_EQ(r.imitate().demonstrations, 1u);
  EXPECT_EQ(r.imitate().first_demonstrations, std::vector<std::size_t>{1});
  EXPECT_EQ(r.first_error, 3u);
  EXPECT_NE(r.imitate().leaves.find("step 3"), std::string::npos) << r.imitate().leaves;
  CheckReport whole = check_imitate(
      model, parse_steps("BSo(1) F(2) BSu(1) Sa(1) CC(2) E(2) B(2) Su(0.5) V(1)"));
  EXPECT_TRUE(whole.consistent && whole.complete) << check_text(whole);
  EXPECT_EQ(whole.imitate().demonstrations, 1u);
  EXPECT_EQ(whole.imitate().first_demonstrations, std::vector<std::size_t>{2});
}

TEST(Check, JsonHasTheDocumentedKeys) {
  auto j = check_json(generalize("sim-3", "E(2)"));
  for (const char* key : {"mode", "ok", "consistent", "complete", "first_error", "broken",
                          "missing", "extra", "amounts"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["broken"][0]["step"], 1);
}

// The marks of check's broken orders and habits are a set of pairs that
// clear() empties, as bits (few instances) or as a hash set (many):
// checked against std::set over random marks and clears.
RC_GTEST_PROP(PairMarks, MarkOnceUntilClearedInBitsOrInASet, ()) {
  const auto instances = *rc::gen::inRange<std::size_t>(1, 40);
  const bool bits = *rc::gen::arbitrary<bool>();
  detail::PairMarks marks(instances, bits ? detail::PairMarks::kMaxBits : instances - 1);
  RC_ASSERT(marks.in_bits() == bits);
  std::set<std::uint64_t> oracle;
  const auto ops = *rc::gen::container<std::vector<std::size_t>>(
      rc::gen::inRange<std::size_t>(0, instances * instances + 1));
  for (std::size_t op : ops) {
    if (op == instances * instances) {  // one op in n*n+1: clear
      marks.clear();
      oracle.clear();
      continue;
    }
    RC_ASSERT(marks.mark(op) == oracle.insert(op).second);
  }
}

}  // namespace
}  // namespace precon
