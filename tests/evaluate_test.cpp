// precon eval's library part (exec/evaluate.hpp): leave-one-out verdicts,
// what rejected them, the learning curve's points, the limits, and a
// property that every verdict is what learning from the others and checking
// gives.
#include "exec/evaluate.hpp"

#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "precon/exec/check.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"
#include "tests/random_text.hpp"

namespace precon {
namespace {

Task task(const std::string& text) { return parse_task_text(text, "test.txt"); }

std::string repeat(const std::string& line, int times) {
  std::string out;
  for (int i = 0; i < times; ++i) out += line + "\n";
  return out;
}

const RejectionCount* find_reason(const ModeSummary& s, RejectionKind kind,
                                  const std::string& constraint) {
  for (const auto& r : s.rejected_by) {
    if (r.reason.kind == kind && r.reason.constraint == constraint) return &r;
  }
  return nullptr;
}

TEST(Evaluate, TheSameSequenceEverywhereIsAcceptedInBothModes) {
  EvaluationReport r = evaluate(task(repeat("a(1) b(2) c(1)", 4)));
  EXPECT_EQ(r.demonstrations, 4u);
  ASSERT_EQ(r.held_out.size(), 4u);
  EXPECT_FALSE(r.sampled());
  for (Mode mode : {Mode::imitate, Mode::generalize}) {
    EXPECT_EQ(r.modes[mode].accepted, 4u);
    EXPECT_EQ(r.modes[mode].of, 4u);
    EXPECT_TRUE(r.modes[mode].rejected_by.empty());
  }
  for (const auto& h : r.held_out) EXPECT_TRUE(h.verdicts.generalize.reasons.empty());
  EXPECT_EQ(r.sufficiency, Sufficiency::enough);
  EXPECT_FALSE(r.still_rising);
  EXPECT_FALSE(r.changed_by_last);
}

TEST(Evaluate, ABehaviorNoOtherDemonstrationHasIsNamedAsRejecting) {
  EvaluationReport r =
      evaluate(task(repeat("a(1) b(1) c(1)", 3) + "a(1) x(1) b(1) c(1)\n"));
  const ModeSummary& g = r.modes.generalize;
  EXPECT_EQ(g.accepted, 3u);
  EXPECT_EQ(g.of, 4u);
  const RejectionCount* x = find_reason(g, RejectionKind::extra, "x");
  ASSERT_NE(x, nullptr);
  EXPECT_EQ(x->demonstrations, std::vector<std::size_t>{3});
  EXPECT_FALSE(r.held_out[3].verdicts.generalize.accepted);
  EXPECT_EQ(r.held_out[3].verdicts.generalize.first_error, 2u);
  EXPECT_EQ(r.held_out[3].verdicts.generalize.reasons.at(0).did, "does x");
  // The curve falls, 67% → 50% → 0% (each later one checked includes x's):
  // more of the same will not teach x.
  EXPECT_EQ(r.trend, Trend::falls);
  EXPECT_EQ(r.sufficiency, Sufficiency::plateau);
}

// Issue 34, item 8: the trend was leave-one-out's acceptance against the
// half point's, a number the curve does not print, so the verdict said
// "rises" over a curve that falls, and "67% from all but one" over one
// whose last row is 100%.
TEST(Evaluate, TheTrendIsReadOffTheCurveRowsAsPrinted) {
  EvaluationReport r = evaluate(task("F(2) St(1)\nF(2) St(1) CC(2)\nSt(1) F(2) CC(2)\n"));
  ASSERT_EQ(r.curve.size(), 2u);
  EXPECT_EQ(r.curve[r.half].acceptance(Mode::generalize), Amount(0));
  EXPECT_EQ(r.curve.back().acceptance(Mode::generalize), Amount(1));
  EXPECT_EQ(r.modes.generalize.acceptance(), Amount(2, 3));
  EXPECT_EQ(r.trend, Trend::rises);
  EXPECT_TRUE(r.still_rising);

  r = evaluate(task(repeat("a(1) b(1) c(1)", 3) + "a(1) x(1) b(1) c(1)\n"));
  ASSERT_EQ(r.curve.size(), 3u);
  EXPECT_EQ(r.curve[r.half].acceptance(Mode::generalize), Amount(1, 2));
  EXPECT_EQ(r.curve.back().acceptance(Mode::generalize), Amount(0));
  EXPECT_EQ(r.modes.generalize.acceptance(), Amount(3, 4));  // above 1/2
  EXPECT_EQ(r.trend, Trend::falls);
  EXPECT_FALSE(r.still_rising);

  r = evaluate(task(repeat("a(1) b(2) c(1)", 4)));
  EXPECT_EQ(r.trend, Trend::flat);
}

// Each reason says what the held-out demonstration did, not only the rule.
TEST(Evaluate, AReasonSaysWhatTheDemonstrationDid) {
  EvaluationReport r = evaluate(task("F(2) St(1)\nF(2) St(1)\nSt(1) F(2)\nF(2) St(3)\n"));
  const Verdict& swapped = r.held_out[2].verdicts.generalize;
  ASSERT_FALSE(swapped.accepted);
  EXPECT_EQ(swapped.reasons.at(0).kind, RejectionKind::strict_sequence);
  EXPECT_EQ(swapped.reasons.at(0).constraint, "F → St");
  EXPECT_EQ(swapped.reasons.at(0).did, "does St at step 1 without F right before it");
  const Verdict& more = r.held_out[3].verdicts.generalize;
  ASSERT_FALSE(more.accepted);
  EXPECT_EQ(more.reasons.at(0).kind, RejectionKind::amount);
  EXPECT_EQ(more.reasons.at(0).did, "does St in total 3 where the others did 1");

  r = evaluate(task("F(2) St(1)\nF(2) St(1) CC(2)\nSt(1) F(2) CC(2)\n"));
  const Verdict& short_of = r.held_out[0].verdicts.generalize;
  ASSERT_FALSE(short_of.accepted);
  EXPECT_EQ(short_of.reasons.at(0).kind, RejectionKind::missing);
  EXPECT_EQ(short_of.reasons.at(0).did, "does no CC");
}

TEST(Evaluate, AnOrderTheOthersAgreeOnRejectsTheOneThatBreaksIt) {
  // F anywhere, so that nothing is a generalized behavior or fixed; enough
  // of them that the order is required, not a habit.
  EvaluationReport r =
      evaluate(task(repeat("Sa(1) E(1) F(1)\nF(1) Sa(1) E(1)\nSa(1) F(1) E(1)", 10) +
                    "E(1) Sa(1) F(1)\n"));
  const RejectionCount* order =
      find_reason(r.modes.generalize, RejectionKind::precedence, "Sa before E");
  ASSERT_NE(order, nullptr);
  EXPECT_EQ(order->demonstrations, std::vector<std::size_t>{30});
  EXPECT_EQ(r.modes.generalize.accepted, 30u);
  // Imitate: it leaves every demonstrated history at its first step.
  const Verdict& v = r.held_out[30].verdicts.imitate;
  EXPECT_FALSE(v.accepted);
  ASSERT_FALSE(v.reasons.empty());
  EXPECT_EQ(v.reasons[0].kind, RejectionKind::diverged);
  EXPECT_EQ(v.reasons[0].constraint.find("step "), std::string::npos);
}

TEST(Evaluate, MostRejectingReasonsComeFirstThenInKindOrder) {
  auto rejected = [](std::size_t d, std::vector<Rejection> reasons) {
    HeldOut h{d, {}};
    h.verdicts.generalize = Verdict{false, 1, std::move(reasons)};
    h.verdicts.imitate.accepted = true;
    return h;
  };
  const Rejection x{RejectionKind::extra, "x", "does x"};
  const Rejection order{RejectionKind::precedence, "a before b", "does b before a"};
  const Rejection total{RejectionKind::amount, "a total 1",
                        "does a in total 2 where the others did 1"};
  std::vector<HeldOut> held = {rejected(0, {x}), rejected(2, {total, order}),
                               rejected(3, {total})};
  held.insert(held.begin() + 1,
              HeldOut{1, {Verdict{true, {}, {}}, Verdict{true, {}, {}}}});
  ModeSummary g = summarize(held, Mode::generalize);
  EXPECT_EQ(g.accepted, 1u);
  EXPECT_EQ(g.of, 4u);
  ASSERT_EQ(g.rejected_by.size(), 3u);
  // A count is of a rule: what each demonstration did may differ.
  auto rule = [](Rejection r) {
    r.did.clear();
    return r;
  };
  EXPECT_EQ(g.rejected_by[0].reason, rule(total));
  EXPECT_EQ(g.rejected_by[0].demonstrations, (std::vector<std::size_t>{2, 3}));
  EXPECT_EQ(g.rejected_by[1].reason, rule(order));  // precedence before extra
  EXPECT_EQ(g.rejected_by[2].reason, rule(x));
  ModeSummary i = summarize(held, Mode::imitate);
  EXPECT_EQ(i.accepted, 4u);
  EXPECT_TRUE(i.rejected_by.empty());
}

TEST(Evaluate, CurveSizesAreOneToNMinusOneOrEvenlySpacedBetweenThem) {
  EXPECT_EQ(curve_sizes(2, 20), (std::vector<std::size_t>{1}));
  EXPECT_EQ(curve_sizes(5, 20), (std::vector<std::size_t>{1, 2, 3, 4}));
  EXPECT_EQ(curve_sizes(21, 20).size(), 20u);
  EXPECT_EQ(curve_sizes(7, 3), (std::vector<std::size_t>{1, 4, 6}));
  for (std::size_t n : {22u, 23u, 50u, 200u, 1001u}) {
    auto sizes = curve_sizes(n, 20);
    ASSERT_EQ(sizes.size(), 20u) << n;
    EXPECT_EQ(sizes.front(), 1u);
    EXPECT_EQ(sizes.back(), n - 1);
    EXPECT_TRUE(std::adjacent_find(sizes.begin(), sizes.end(), std::greater_equal<>()) ==
                sizes.end())
        << n;
  }
}

TEST(Evaluate, HeldOutDemonstrationsAreAllOrEvenlySpaced) {
  EXPECT_EQ(evenly_spaced(3, 5), (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(evenly_spaced(10, 3), (std::vector<std::size_t>{0, 3, 6}));
  EXPECT_EQ(evenly_spaced(1000, 50).back(), 980u);
}

TEST(Evaluate, TheCurveLearnsFromTheFirstNAndChecksTheLaterOnes) {
  EvaluateOptions options;
  options.max_held_out = 3;
  options.max_curve_points = 4;
  EvaluationReport r =
      evaluate(task(repeat("a(1) b(1)", 4) + repeat("b(1) a(1)", 4)), options);
  EXPECT_TRUE(r.sampled());
  std::vector<std::size_t> held;
  for (const auto& h : r.held_out) held.push_back(h.demonstration);
  EXPECT_EQ(held, (std::vector<std::size_t>{0, 2, 5}));
  ASSERT_EQ(r.curve.size(), 4u);
  std::vector<std::size_t> sizes;
  for (const auto& p : r.curve) sizes.push_back(p.demonstrations);
  EXPECT_EQ(sizes, curve_sizes(8, 4));
  EXPECT_EQ(sizes, (std::vector<std::size_t>{1, 3, 5, 7}));
  EXPECT_EQ(r.half, 1u);  // n = 3, the largest n <= 8/2
  // n = 1: 7 later ones, at most 3 checked, evenly spaced among them.
  EXPECT_EQ(r.curve[0].checked, (std::vector<std::size_t>{1, 3, 5}));
  EXPECT_EQ(r.curve[3].checked, (std::vector<std::size_t>{7}));
  // Learned from "a b" alone, a and b are one generalized behavior, on the
  // evidence of one demonstration (strength 2/3, below the default
  // confidence): "b a" breaks it as a note, doing both. (Before, "b a" was
  // rejected as ending inside a → b, though b had been done.)
  EXPECT_EQ(r.curve[0].accepted.generalize, 3u);
  EXPECT_EQ(r.curve[0].acceptance(Mode::generalize), Amount(1));
  EXPECT_EQ(r.curve[3].accepted.generalize, 1u);
}

TEST(Evaluate, RejectionsThatDoNotFallWithMoreDemonstrationsAreAPlateau) {
  // Every other demonstration does a step of its own: half of them are
  // rejected whatever the number learned from.
  std::string text;
  for (int d = 0; d < 8; ++d)
    text += d % 2 == 0 ? "a(1) b(1)\n" : "a(1) b(1) x" + std::to_string(d) + "(1)\n";
  EvaluationReport r = evaluate(task(text));
  EXPECT_EQ(r.modes.generalize.accepted, 4u);
  EXPECT_EQ(r.curve[r.half].demonstrations, 4u);
  EXPECT_EQ(r.curve[r.half].acceptance(Mode::generalize), Amount(1, 2));
  EXPECT_FALSE(r.still_rising);
  EXPECT_FALSE(r.changed_by_last);
  EXPECT_EQ(r.sufficiency, Sufficiency::plateau);
}

TEST(Evaluate, ProgressCountsEveryModelLearned) {
  std::vector<std::pair<std::size_t, std::size_t>> calls;
  EvaluateOptions options;
  options.progress = [&](std::size_t done, std::size_t total) {
    calls.emplace_back(done, total);
  };
  EvaluationReport r = evaluate(task(repeat("a(1) b(1)", 5)), options);
  const std::size_t total = r.held_out.size() + r.curve.size();
  ASSERT_EQ(calls.size(), total + 1);
  for (std::size_t i = 0; i < calls.size(); ++i) {
    EXPECT_EQ(calls[i].first, i);
    EXPECT_EQ(calls[i].second, total);
  }
}

TEST(Evaluate, FewerThanTwoDemonstrationsIsAnInputError) {
  try {
    (void)evaluate(task("a(1) b(1)\n"));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("eval needs at least 2 demonstrations"),
              std::string::npos)
        << e.what();
  }
  EvaluateOptions options;
  options.max_curve_points = 1;
  EXPECT_THROW((void)evaluate(task(repeat("a(1)", 3)), options), InputError);
}

TEST(Evaluate, RejectionKindsParseBackFromTheirNames) {
  for (RejectionKind kind :
       {RejectionKind::precedence, RejectionKind::strict_sequence,
        RejectionKind::fixed_position, RejectionKind::missing, RejectionKind::extra,
        RejectionKind::amount, RejectionKind::incomplete, RejectionKind::diverged}) {
    EXPECT_EQ(parse_rejection_kind(to_string(kind)), kind);
  }
  // The constraint kinds of check keep their names.
  for (ConstraintKind kind : {ConstraintKind::precedence, ConstraintKind::strict_sequence,
                              ConstraintKind::fixed_position}) {
    EXPECT_TRUE(parse_rejection_kind(to_string(kind)).has_value());
  }
  EXPECT_FALSE(parse_rejection_kind("nothing").has_value());
}

// The verdict, recomputed without evaluate: the task without demonstration
// d, learned and checked directly.
bool accepted_without(const Task& full, std::size_t d, Mode mode) {
  Task rest = full;
  rest.demonstrations.erase(rest.demonstrations.begin() + static_cast<std::ptrdiff_t>(d));
  auto model = std::make_shared<const Model>(Model::learn(rest));
  Constraints c = Constraints::learn(*model);
  CheckReport r = check(model, c, full.demonstrations[d].steps, mode);
  return r.consistent && r.complete;
}

RC_GTEST_PROP(Evaluate, EveryVerdictIsLearningFromTheOthersAndCheckingAndCountsAddUp,
              ()) {
  Task full = task(*test::random_demonstrations());
  RC_PRE(full.demonstrations.size() >= 2);
  EvaluationReport r = evaluate(full);
  RC_ASSERT(r.held_out.size() == full.demonstrations.size());
  for (Mode mode : {Mode::imitate, Mode::generalize}) {
    std::set<std::size_t> rejected;
    for (const auto& h : r.held_out) {
      const Verdict& v = h.verdicts[mode];
      RC_ASSERT(v.accepted == accepted_without(full, h.demonstration, mode));
      RC_ASSERT(v.accepted == v.reasons.empty());
      if (!v.accepted) rejected.insert(h.demonstration);
      // Each reason counts this demonstration.
      for (const auto& reason : v.reasons) {
        const RejectionCount* c =
            find_reason(r.modes[mode], reason.kind, reason.constraint);
        RC_ASSERT(c != nullptr);
        RC_ASSERT(std::count(c->demonstrations.begin(), c->demonstrations.end(),
                             h.demonstration) == 1);
      }
    }
    const ModeSummary& s = r.modes[mode];
    RC_ASSERT(s.of == r.held_out.size());
    RC_ASSERT(s.accepted + rejected.size() == s.of);
    std::set<std::size_t> counted;
    for (const auto& c : s.rejected_by) {
      RC_ASSERT(!c.demonstrations.empty());
      counted.insert(c.demonstrations.begin(), c.demonstrations.end());
    }
    RC_ASSERT(counted == rejected);
  }
  // The last point learns from all but the last demonstration, as its
  // leave-one-out fold does.
  RC_ASSERT(r.curve.back().demonstrations == full.demonstrations.size() - 1);
  for (Mode mode : {Mode::imitate, Mode::generalize}) {
    RC_ASSERT(r.curve.back().accepted[mode] ==
              (r.held_out.back().verdicts[mode].accepted ? 1u : 0u));
  }
  auto whole = Model::learn(full);
  RC_ASSERT(r.constraints == count_constraints(whole, Constraints::learn(whole)));
}

// The old path, kept as the oracle of the report: every fold relearned from
// a Task of its demonstrations (task_with), each checked demonstration
// judged as the task's steps.
struct OracleReport {
  std::vector<HeldOut> held_out;
  std::vector<CurvePoint> curve;
};

OracleReport evaluate_by_relearning(const Task& full, const EvaluateOptions& options) {
  const std::size_t n = full.demonstrations.size();
  auto fold = [&](const std::vector<std::size_t>& keep) {
    auto model = std::make_shared<const Model>(Model::learn(task_with(full, keep)));
    return std::make_pair(model, Constraints::learn(*model, options.constraints));
  };
  OracleReport out;
  for (std::size_t d : evenly_spaced(n, options.max_held_out)) {
    std::vector<std::size_t> keep;
    for (std::size_t k = 0; k < n; ++k) {
      if (k != d) keep.push_back(k);
    }
    auto [model, c] = fold(keep);
    HeldOut h{d, {}};
    for (Mode mode : {Mode::imitate, Mode::generalize})
      h.verdicts[mode] = judge(model, c, full.demonstrations[d].steps, mode);
    out.held_out.push_back(std::move(h));
  }
  for (std::size_t size : curve_sizes(n, options.max_curve_points)) {
    std::vector<std::size_t> keep(size);
    for (std::size_t k = 0; k < size; ++k) keep[k] = k;
    auto [model, c] = fold(keep);
    CurvePoint point;
    point.demonstrations = size;
    for (std::size_t d : evenly_spaced(n - size, options.max_held_out)) {
      point.checked.push_back(d + size);
      for (Mode mode : {Mode::imitate, Mode::generalize}) {
        if (judge(model, c, full.demonstrations[d + size].steps, mode).accepted)
          ++point.accepted[mode];
      }
    }
    point.constraints = count_constraints(*model, c);
    out.curve.push_back(std::move(point));
  }
  return out;
}

bool same_verdict(const Verdict& a, const Verdict& b) {
  return a.accepted == b.accepted && a.first_error == b.first_error &&
         a.reasons == b.reasons;
}

// Every verdict, reason and curve point of eval is relearning's.
void expect_the_oracle(const Task& full, const EvaluateOptions& options) {
  EvaluationReport r = evaluate(full, options);
  OracleReport oracle = evaluate_by_relearning(full, options);
  RC_ASSERT(r.held_out.size() == oracle.held_out.size());
  for (std::size_t i = 0; i < r.held_out.size(); ++i) {
    RC_ASSERT(r.held_out[i].demonstration == oracle.held_out[i].demonstration);
    for (Mode mode : {Mode::imitate, Mode::generalize})
      RC_ASSERT(
          same_verdict(r.held_out[i].verdicts[mode], oracle.held_out[i].verdicts[mode]));
  }
  RC_ASSERT(r.curve.size() == oracle.curve.size());
  for (std::size_t i = 0; i < r.curve.size(); ++i) {
    RC_ASSERT(r.curve[i].demonstrations == oracle.curve[i].demonstrations);
    RC_ASSERT(r.curve[i].checked == oracle.curve[i].checked);
    RC_ASSERT(r.curve[i].constraints == oracle.curve[i].constraints);
    for (Mode mode : {Mode::imitate, Mode::generalize})
      RC_ASSERT(r.curve[i].accepted[mode] == oracle.curve[i].accepted[mode]);
  }
}

// eval learns each fold from the model's event log, never from a Task, and
// builds only the checked demonstrations' steps: its report is the old
// path's, verdict for verdict and point for point, with the held-out and
// curve limits sampling (or not) and the constraint options varied.
RC_GTEST_PROP(Evaluate, TheReportIsRelearningEachFoldFromTheTask, ()) {
  Task full = task(*test::random_demonstrations({7, 14, 9, 4}));
  RC_PRE(full.demonstrations.size() >= 2);
  EvaluateOptions options;
  options.max_held_out = *rc::gen::inRange<std::size_t>(1, 16);
  options.max_curve_points = *rc::gen::inRange<std::size_t>(2, 16);
  if (*rc::gen::arbitrary<bool>()) options.constraints.order_support = Amount(3, 4);
  if (*rc::gen::arbitrary<bool>()) options.constraints.confidence = Amount(19, 20);
  expect_the_oracle(full, options);
}

// Found by the property above (RapidCheck, seed 2): the fold of the first
// five demonstrations removes b1 (in 2 of 5, under the threshold of 1/2)
// where the whole log keeps it (3 of 6). The held-out fold before it had
// read the choice evidence of its own blocks only, and this fold's plan then
// took that part as all of it: b1 stayed as an alternative, nothing removed
// said to read the rest, and the sixth demonstration was rejected where
// relearning the five accepts it.
TEST(Evaluate, AFoldPlansWithAllOrNoneOfItsBlocksChoices) {
  const Task full = task(
      "b2(1)\nb0(1) b2(1) b0(1) b0(1)\nb0(1) b2(2)\nb1(1)\nb0(1) b1(1) b0(1) b1(1) b0(2)\n"
      "b1(1) b2(1) b0(2)\n");
  EvaluateOptions options;
  options.max_held_out = 1;
  options.max_curve_points = 4;
  const EvaluationReport r = evaluate(full, options);
  const OracleReport oracle = evaluate_by_relearning(full, options);
  ASSERT_EQ(r.curve.size(), oracle.curve.size());
  for (std::size_t i = 0; i < r.curve.size(); ++i) {
    for (Mode mode : {Mode::imitate, Mode::generalize})
      EXPECT_EQ(r.curve[i].accepted[mode], oracle.curve[i].accepted[mode])
          << r.curve[i].demonstrations;
  }
  ASSERT_EQ(r.curve.back().demonstrations, 5U);
  EXPECT_EQ(r.curve.back().accepted[Mode::generalize], 1U);
}

// eval learns each fold by assembling blocks of demonstrations (cut at the
// held-out ones and the curve sizes) as shards, counting a block's
// neighbours and unit log again only when the fold removes other behaviors
// or finds other units: the same report as relearning, over tasks whose
// folds do that (a threshold that removes behaviors or not, a declared
// catalogue with a behavior nobody does, told facts, few behaviors and
// many demonstrations per block).
// A task whose folds remove other behaviors or find other units or not (a
// threshold that removes behaviors or not, a declared catalogue with a
// behavior nobody does, told facts, few behaviors and many demonstrations
// per block).
Task random_block_task() {
  const int behaviors = *rc::gen::inRange(1, 5);
  const std::string demonstrations =
      *test::random_demonstrations({behaviors + 1, 40, 7, 3});
  std::string yaml =
      "threshold: " + *rc::gen::element<std::string>("0", "0.25", "0.5", "0.75", "1") +
      "\n";
  const bool catalogue = *rc::gen::arbitrary<bool>();
  if (catalogue) {
    yaml += "behaviors:\n";
    for (int b = 0; b < behaviors; ++b)
      yaml += "  b" + std::to_string(b) + ": {amounts: [1, 2], unit: cup}\n";
    yaml += "  z: {name: Never done}\n";
    if (*rc::gen::arbitrary<bool>()) yaml += "optional: [b0]\n";
  }
  yaml += "demonstrations:\n";
  std::size_t from = 0;
  for (auto to = demonstrations.find('\n'); to != std::string::npos;
       to = demonstrations.find('\n', from)) {
    yaml += "  - " + demonstrations.substr(from, to - from) + "\n";
    from = to + 1;
  }
  return parse_task_yaml(yaml, "test.yaml");
}

RC_GTEST_PROP(Evaluate, TheBlocksOfAFoldAreRelearningIt, ()) {
  Task full = random_block_task();
  RC_PRE(full.demonstrations.size() >= 2);
  EvaluateOptions options;
  options.max_held_out = *rc::gen::inRange<std::size_t>(1, 6);
  options.max_curve_points = *rc::gen::inRange<std::size_t>(2, 6);
  expect_the_oracle(full, options);
}

// A fold's constraint statistics are its blocks' added up: the curve's as a
// running sum, a leave-one-out fold's as the blocks before and after the
// held-out one. Whatever order the folds are asked in (the running sum
// started again when a curve point comes after a larger one), they are the
// statistics counted from the fold's demonstrations relearned.
RC_GTEST_PROP(Evaluate, AFoldsStatisticsAreCountingItsDemonstrations, ()) {
  Task full = random_block_task();
  const std::size_t n = full.demonstrations.size();
  RC_PRE(n >= 2);
  const auto model = std::make_shared<const Model>(Model::learn(full));
  const std::vector<std::size_t> held =
      evenly_spaced(n, *rc::gen::inRange<std::size_t>(1, 8));
  const std::vector<std::size_t> sizes =
      curve_sizes(n, *rc::gen::inRange<std::size_t>(2, 8));
  std::vector<detail::FoldAsked> folds;
  for (std::size_t d : held) folds.push_back({d, true});
  for (std::size_t size : sizes) folds.push_back({size, false});
  if (*rc::gen::arbitrary<bool>()) {  // else in eval's order
    const auto keys =
        *rc::gen::container<std::vector<int>>(folds.size(), rc::gen::inRange(0, 4));
    std::vector<std::size_t> order(folds.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return keys[a] < keys[b]; });
    std::vector<detail::FoldAsked> shuffled;
    for (std::size_t i : order) shuffled.push_back(folds[i]);
    folds = std::move(shuffled);
  }
  const auto statistics = detail::fold_statistics(model, held, sizes, folds);
  RC_ASSERT(statistics.size() == folds.size());
  std::size_t counted = 0;
  for (std::size_t i = 0; i < folds.size(); ++i) {
    if (!statistics[i]) continue;
    std::vector<std::size_t> keep;
    for (std::size_t d = 0; d < (folds[i].leave_out ? n : folds[i].demonstration); ++d) {
      if (!folds[i].leave_out || d != folds[i].demonstration) keep.push_back(d);
    }
    const Model relearned = Model::learn(task_with(full, keep));
    RC_ASSERT(*statistics[i] == Constraints::count(relearned));
    ++counted;
  }
  RC_CLASSIFY(counted > 0, "some fold not counted again");
}

}  // namespace
}  // namespace precon
