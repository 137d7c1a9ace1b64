// Policies and their cursors (exec/policy.hpp): a cursor is a value that a
// session owns, so sessions that share a policy never disturb each other and
// a copied session is an independent one.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <vector>

#include "exec/generalize_policy.hpp"
#include "learn/unit_log.hpp"
#include "precon/exec/policy.hpp"
#include "precon/exec/policy_factory.hpp"
#include "precon/exec/run.hpp"
#include "precon/exec/session.hpp"
#include "precon/exec/tie_break.hpp"
#include "precon/learn/model.hpp"
#include "tests/random_text.hpp"
#include "tests/same_state.hpp"
#include "tests/test_support.hpp"

namespace precon {
namespace {

std::vector<UnitId> option_units(const std::vector<Option>& options) {
  std::vector<UnitId> out;
  for (const auto& o : options) out.push_back(o.unit);
  return out;
}

// The robot alone, to the end.
void run_to_end(Session& session) {
  for (int guard = 0; guard < 1000; ++guard) {
    auto next = session.next();
    if (!next) return;
    session.record(next->step, Actor::robot);
  }
}

RC_GTEST_PROP(PolicyCursor, ACopyMovesOnWithoutTheOriginal, (bool generalize)) {
  auto model = test::learn_text(*test::random_demonstrations());
  auto policy = make_policy(generalize ? Mode::generalize : Mode::imitate, model);
  PolicyCursor cursor = policy->start();
  const auto before = option_units(cursor.options());
  const bool complete_before = cursor.complete();
  PolicyCursor copy = cursor;
  for (const auto& o : cursor.options()) {
    copy.advance(o.unit);
    break;
  }
  RC_ASSERT(option_units(cursor.options()) == before);
  RC_ASSERT(cursor.complete() == complete_before);
  // Assigning a cursor gives back its position too.
  copy = cursor;
  RC_ASSERT(option_units(copy.options()) == before);
}

RC_GTEST_PROP(PolicyCursor, AdvancingOneUnitAtATimeIsStartingOverAfterTheHistory,
              (bool generalize)) {
  auto model = test::learn_text(*test::random_demonstrations());
  auto policy = make_policy(generalize ? Mode::generalize : Mode::imitate, model);
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  SessionState run =
      execute(model, std::shared_ptr<const Policy>(std::move(policy)), seed);
  auto again = make_policy(generalize ? Mode::generalize : Mode::imitate, model);
  PolicyCursor running = again->start();
  for (std::size_t i = 0; i <= run.history.size(); ++i) {
    std::vector<UnitId> prefix(run.history.begin(),
                               run.history.begin() + static_cast<std::ptrdiff_t>(i));
    PolicyCursor fresh = cursor_after(*again, prefix);
    RC_ASSERT(option_units(running.options()) == option_units(fresh.options()));
    RC_ASSERT(running.complete() == fresh.complete());
    if (i < run.history.size()) running.advance(run.history[i]);
  }
}

// The imitate policy used to keep one memo of the last history for all its
// sessions; interleaved sessions now each keep their own cursor.
RC_GTEST_PROP(PolicyCursor, SessionsSharingAPolicyRunAsIfAlone, (bool generalize)) {
  auto model = test::learn_text(*test::random_demonstrations());
  std::shared_ptr<const Policy> shared =
      make_policy(generalize ? Mode::generalize : Mode::imitate, model);
  const auto seed_a = *rc::gen::arbitrary<std::uint64_t>();
  const auto seed_b = *rc::gen::arbitrary<std::uint64_t>();
  Session a(model, shared, seed_a);
  Session b(model, shared, seed_b);
  for (int guard = 0; guard < 1000; ++guard) {
    auto next_a = a.next();
    auto next_b = b.next();
    if (!next_a && !next_b) break;
    if (next_a) a.record(next_a->step, Actor::robot);
    if (next_b) b.record(next_b->step, Actor::robot);
  }
  Session alone_a(
      model, make_policy(generalize ? Mode::generalize : Mode::imitate, model), seed_a);
  Session alone_b(
      model, make_policy(generalize ? Mode::generalize : Mode::imitate, model), seed_b);
  run_to_end(alone_a);
  run_to_end(alone_b);
  test::assert_same_state(a.state(), alone_a.state());
  test::assert_same_state(b.state(), alone_b.state());
}

RC_GTEST_PROP(Session, ACopyIsAnIndependentSessionForRollback, (bool generalize)) {
  auto model = test::learn_text(*test::random_demonstrations());
  std::shared_ptr<const Policy> policy =
      make_policy(generalize ? Mode::generalize : Mode::imitate, model);
  Session session(model, policy, *rc::gen::arbitrary<std::uint64_t>());
  const int before = *rc::gen::inRange(0, 4);
  for (int i = 0; i < before; ++i) {
    auto next = session.next();
    if (!next) break;
    session.record(next->step, Actor::robot);
  }
  Session saved = session;
  // The original takes a step no demonstration has (ignored, with a warning)
  // and runs to its end, its cursor moving on; the copy's must not.
  session.record(Step{"never_seen", Amount(1), {}}, Actor::helper);
  run_to_end(session);
  RC_ASSERT(session.state().warnings.size() > saved.state().warnings.size());
  Session rolled_back = saved;
  run_to_end(saved);
  run_to_end(rolled_back);
  test::assert_same_state(saved.state(), rolled_back.state());
  // And the copy runs exactly as a session that was never copied.
  Session straight(model, policy, session.seed());
  run_to_end(straight);
  test::assert_same_state(saved.state(), straight.state());
}

// Section 3.4's choice, as docs/algorithm.md defines it: the highest weight,
// ties broken by tie_break(seed, whole history, ties). The session keeps the
// tie-break up to date one unit at a time; it must choose the same.
RC_GTEST_PROP(Session, BreaksTiesByTheSeedAndTheWholeHistory, (bool generalize)) {
  auto model = test::learn_text(*test::random_demonstrations());
  std::shared_ptr<const Policy> policy =
      make_policy(generalize ? Mode::generalize : Mode::imitate, model);
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  Session session(model, policy, seed);
  for (int guard = 0; guard < 1000; ++guard) {
    auto next = session.next();
    if (!next) break;
    if (!session.state().in_progress) {
      const auto& history = session.state().history;
      auto options = cursor_after(*policy, history).options();
      std::size_t best = 0;
      for (const auto& o : options) best = std::max(best, o.weight);
      std::vector<UnitId> tied;
      for (const auto& o : options) {
        if (o.weight == best) tied.push_back(o.unit);
      }
      UnitId expected =
          tied.size() == 1 ? tied.front() : tied[tie_break(seed, history, tied.size())];
      RC_ASSERT(next->unit == expected);
    }
    session.record(next->step, Actor::robot);
  }
}

RC_GTEST_PROP(TieBreak, KeptUpToDateItPicksAsTheWholeHistoryDoes, ()) {
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  const auto history =
      *rc::gen::container<std::vector<UnitId>>(rc::gen::inRange<UnitId>(0, 50));
  const auto n = *rc::gen::inRange<std::size_t>(1, 10);
  TieBreak tie(seed);
  for (UnitId u : history) tie.advance(u);
  RC_ASSERT(tie.pick(n) == tie_break(seed, history, n));
  RC_ASSERT(tie.pick(n) < n);
}

// The values the tie-break gives are part of the output (same seed, same
// run everywhere): these are SplitMix64 over the history as docs/algorithm.md
// defines it, computed independently (in Python, with 64-bit masks).
TEST(TieBreak, GivesTheSameChoicesOnEveryPlatform) {
  EXPECT_EQ(tie_break(0, {}, 2), 1u);
  EXPECT_EQ(tie_break(0, {2}, 2), 1u);
  EXPECT_EQ(tie_break(7, {2, 0, 1}, 3), 1u);
  EXPECT_EQ(tie_break(12345, {4, 4, 1, 0, 3}, 7), 5u);
}

}  // namespace
}  // namespace precon
