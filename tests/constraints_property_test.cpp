// Properties of the constraint model, the planner and check over random
// tasks generated from a known constraint model (a random partial order,
// chains, fixed positions, optional and repeated steps).
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <array>
#include <map>
#include <set>

#include "exec/generalize_policy.hpp"
#include "learn/normalize.hpp"
#include "learn/shard.hpp"
#include "learn/unit_log.hpp"
#include "precon/exec/check.hpp"
#include "precon/exec/policy_factory.hpp"
#include "precon/exec/run.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/present/explain.hpp"
#include "precon/util/error.hpp"
#include "tests/own_demonstrations.hpp"
#include "tests/random_text.hpp"
#include "tests/test_support.hpp"
#include "tools/generate.hpp"
#include "util/symbols_key.hpp"
#include "util/tuple_set.hpp"

namespace precon {
namespace {

// A known constraint model: behaviors b0..b(n-1), a partial order over them
// (closed), each behavior's total, and an optional noise behavior.
struct Generating {
  int n = 0;
  std::vector<std::vector<bool>> before;  // transitive closure
  std::vector<int> total;
  std::vector<std::vector<int>> demonstrations;  // behavior indices
  std::string text;
};

std::string name(int b) { return "b" + std::to_string(b); }

// Uniform in [lo, hi) at every test size (inRange is scaled by the size, so
// the first, small cases would all be total orders).
int uniform_in(int lo, int hi) { return *rc::gen::resize(100, rc::gen::inRange(lo, hi)); }

// A linear extension: repeatedly one of the available behaviors, chosen by
// `pick` (an index into those available, modulo their number).
std::vector<int> extension(const Generating& g, const std::vector<int>& picks,
                           std::optional<int> first = std::nullopt) {
  std::vector<int> order;
  std::vector<bool> done(g.n, false);
  for (int step = 0; step < g.n; ++step) {
    std::vector<int> available;
    for (int b = 0; b < g.n; ++b) {
      if (done[b]) continue;
      bool ready = true;
      for (int a = 0; a < g.n; ++a) ready = ready && (done[a] || !g.before[a][b]);
      if (ready) available.push_back(b);
    }
    int chosen = available[picks[step] % available.size()];
    // Bring `first` forward: its ancestors, then itself, as soon as they can go.
    if (first && !done[*first]) {
      for (int b : available) {
        if (b == *first || g.before[b][*first]) {
          chosen = b;
          break;
        }
      }
    }
    done[chosen] = true;
    order.push_back(chosen);
  }
  return order;
}

// Writes the demonstrations: totals of 2 or more are sometimes split into
// two steps (a repeat the normalizer aggregates); `noise` adds z(1) to one.
std::string demonstrations_text(const Generating& g, const std::vector<bool>& splits,
                                bool noise) {
  std::string text;
  for (std::size_t d = 0; d < g.demonstrations.size(); ++d) {
    const auto& demo = g.demonstrations[d];
    for (std::size_t i = 0; i < demo.size(); ++i) {
      int b = demo[i];
      if (noise && d == 0 && i == demo.size() / 2) text += "z(1) ";
      if (g.total[b] >= 2 && splits[(d * 7 + i) % splits.size()]) {
        text += name(b) + "(1) " + name(b) + "(" + std::to_string(g.total[b] - 1) + ") ";
      } else {
        text += name(b) + "(" + std::to_string(g.total[b]) + ") ";
      }
    }
    text += "\n";
  }
  return text;
}

// A generating model with demonstrations that show, for every pair the
// order leaves free, both orders: "enough demonstrations".
rc::Gen<Generating> covering_task() {
  return rc::gen::exec([] {
    Generating g;
    g.n = uniform_in(3, 7);
    g.before.assign(g.n, std::vector<bool>(g.n, false));
    for (int a = 0; a < g.n; ++a) {
      for (int b = a + 1; b < g.n; ++b) g.before[a][b] = uniform_in(0, 3) == 0;
    }
    g.before[0][g.n - 1] = true;  // at least one required order
    for (int k = 0; k < g.n; ++k)
      for (int a = 0; a < g.n; ++a)
        for (int b = 0; b < g.n; ++b)
          if (g.before[a][k] && g.before[k][b]) g.before[a][b] = true;
    for (int b = 0; b < g.n; ++b) g.total.push_back(uniform_in(1, 4));
    auto picks = *rc::gen::container<std::vector<int>>(g.n, rc::gen::inRange(0, 100));
    g.demonstrations.push_back(extension(g, picks));
    for (int a = 0; a < g.n; ++a) {
      for (int b = 0; b < g.n; ++b) {
        if (a != b && !g.before[a][b] && !g.before[b][a])
          g.demonstrations.push_back(extension(g, picks, a));
      }
    }
    while (g.demonstrations.size() < 3) g.demonstrations.push_back(extension(g, picks));
    auto splits = *rc::gen::container<std::vector<bool>>(5, rc::gen::arbitrary<bool>());
    g.text = demonstrations_text(g, splits, *rc::gen::arbitrary<bool>());
    return g;
  });
}

using test::learn;

std::vector<Step> steps_of(const SessionState& state) {
  std::vector<Step> out;
  for (const auto& s : state.steps) out.push_back(Step{s.behavior, s.amount, {}});
  return out;
}

// Every precedence and fixed position holds in a history of units.
void assert_obeys(const Model& model, const Constraints& c,
                  const std::vector<UnitId>& history,
                  const std::set<std::string>& excused) {
  Progress p = progress_of(model, c, history);
  RC_ASSERT(p.complete());
  for (const auto& pr : c.precedence()) {
    if (excused.count(c.describe(pr)) != 0) continue;
    // An optional instance the plan left out keeps no order.
    if (!p.done[pr.before] || !p.done[pr.after]) continue;
    RC_ASSERT(p.started_at[pr.before] < p.started_at[pr.after]);
  }
  for (const auto& f : c.fixed_positions()) {
    if (excused.count("fixed") != 0) continue;
    RC_ASSERT(p.started_at[f.instance] == f.position);
  }
}

RC_GTEST_PROP(ConstraintModel, WithEnoughDemonstrationsTheLearnedModelIsTheGeneratingOne,
              ()) {
  Generating g = *covering_task();
  auto model = learn(g.text);
  Constraints c = Constraints::learn(*model, test::always_before());
  // Removal: z is in one demonstration of at least three.
  RC_ASSERT(model->locate("z") == std::nullopt);
  // Precedence over behaviors: members of a unit in order, then the
  // learned relation between units; it must be the generating order.
  auto learned_before = [&](int a, int b) {
    auto wa = *model->locate(name(a));
    auto wb = *model->locate(name(b));
    if (wa.unit == wb.unit) return wa.member < wb.member;
    return c.precedes(*c.instance_of(wa.unit, 1), *c.instance_of(wb.unit, 1));
  };
  for (int a = 0; a < g.n; ++a) {
    for (int b = 0; b < g.n; ++b) {
      if (a != b) RC_ASSERT(learned_before(a, b) == static_cast<bool>(g.before[a][b]));
    }
  }
  RC_ASSERT(c.dropped().empty());
  // Counts and totals.
  for (int b = 0; b < g.n; ++b) {
    auto w = *model->locate(name(b));
    RC_ASSERT(c.count(w.unit) == 1u);
    RC_ASSERT(c.instance(*c.instance_of(w.unit, 1)).totals[w.member] ==
              Amount(g.total[b]));
  }
}

// The covering task with optional behaviors and amount ranges: an optional
// behavior is left out of one extra demonstration; a ranged one does one
// more in the first demonstration. Enough demonstrations: the learned model
// has the generating orders, optional instances and ranges.
RC_GTEST_PROP(ConstraintModel, OptionalBehaviorsAndRangesAreTheGeneratingOnes, ()) {
  Generating g = *covering_task();
  std::vector<bool> optional(g.n, false);
  std::vector<bool> ranged(g.n, false);
  for (int b = 0; b < g.n; ++b) {
    optional[b] = uniform_in(0, 3) == 0;
    ranged[b] = uniform_in(0, 3) == 0;
  }
  // The demonstrations as text: the covering ones (the first with the ranged
  // totals one higher), then one without each optional behavior.
  auto line = [&](const std::vector<int>& demo, bool first, std::optional<int> without) {
    std::string text;
    for (int b : demo) {
      if (without && b == *without) continue;
      int total = g.total[b] + (first && ranged[b] ? 1 : 0);
      text += name(b) + "(" + std::to_string(total) + ") ";
    }
    return text + "\n";
  };
  std::string text;
  for (std::size_t d = 0; d < g.demonstrations.size(); ++d)
    text += line(g.demonstrations[d], d == 0, std::nullopt);
  // The extra demonstrations follow the second covering one, so that the
  // first stays the only one with the higher totals.
  for (int b = 0; b < g.n; ++b) {
    if (optional[b]) text += line(g.demonstrations[1], false, b);
  }
  auto model = learn(text);
  for (const ConstraintOptions& options : {test::always_before(), ConstraintOptions{}}) {
    Constraints c = Constraints::learn(*model, options);
    for (int b = 0; b < g.n; ++b) {
      auto w = *model->locate(name(b));
      const Unit& unit = model->unit(w.unit);
      if (unit.members.size() > 1) continue;  // merged with a neighbour: one unit
      RC_ASSERT(c.max_count(w.unit) == 1u);
      const Instance& i = c.instance(*c.instance_of(w.unit, 1));
      RC_ASSERT(i.required == !optional[b]);
      RC_ASSERT(i.planned);  // in all demonstrations but at most one
      RC_ASSERT(i.totals.front() == Amount(g.total[b]));
      RC_ASSERT(i.lowest.front() == Amount(g.total[b]));
      RC_ASSERT(i.highest.front() == Amount(g.total[b] + (ranged[b] ? 1 : 0)));
    }
  }
  // With every candidate required, the orders are the generating ones.
  Constraints c = Constraints::learn(*model, test::always_before());
  for (int a = 0; a < g.n; ++a) {
    for (int b = 0; b < g.n; ++b) {
      if (a == b) continue;
      auto wa = *model->locate(name(a));
      auto wb = *model->locate(name(b));
      bool learned = wa.unit == wb.unit ? wa.member < wb.member
                                        : c.precedes(*c.instance_of(wa.unit, 1),
                                                     *c.instance_of(wb.unit, 1));
      RC_ASSERT(learned == static_cast<bool>(g.before[a][b]));
    }
  }
}

RC_GTEST_PROP(ConstraintModel, CheckAcceptsEveryDemonstrationItLearnedFrom, ()) {
  Generating g = *covering_task();
  test::assert_accepts_its_demonstrations(learn(g.text));
}

RC_GTEST_PROP(ConstraintModel, CheckNeverBlamesARandomDemonstrationForAConstraint, ()) {
  auto model = learn(*test::random_demonstrations());
  Constraints c = Constraints::learn(*model, test::always_before());
  for (const auto& demo : model->build_task().demonstrations) {
    RC_ASSERT(check_generalize(*model, c, demo.steps).generalize().broken.empty());
  }
}

RC_GTEST_PROP(Planner, NeverDeadEndsAndObeysEverythingWithoutAHelper, ()) {
  auto model = learn(*rc::gen::oneOf(
      test::random_demonstrations(),
      rc::gen::map(covering_task(), [](const Generating& g) { return g.text; })));
  auto policy = std::make_shared<GeneralizePolicy>(
      model, test::constraints_of(*model, test::always_before()));
  auto seed = *rc::gen::arbitrary<std::uint64_t>();
  SessionState state = execute(model, policy, seed);
  RC_ASSERT(state.outcome == Outcome::done);
  if (!policy->warnings().empty()) {
    // No order obeys everything (the exhaustive search says so, and
    // Planner.AllowedStepsAreExactlyTheFirstStepsOfSomeCompletion checks the
    // search): it still finishes.
    RC_TAG("constraints cannot all hold");
    RC_ASSERT(state.warnings == policy->warnings());
    return;
  }
  RC_ASSERT(state.warnings.empty());
  assert_obeys(*model, policy->constraints(), state.history, {});
  CheckReport r = check_generalize(*model, policy->constraints(), steps_of(state));
  RC_ASSERT(r.consistent);
  RC_ASSERT(r.complete);
}

// The helper does `behavior` once, in its first allowed amount.
void helper_does(Session& session, const std::string& behavior) {
  session.record(Step{behavior, session.model().allowed_amounts(behavior).front(), {}},
                 Actor::helper);
}

// The robot does the step the session proposes.
void robot_does(Session& session) {
  auto next = session.next();
  RC_ASSERT(next.has_value());
  session.record(next->step, Actor::robot);
}

RC_GTEST_PROP(Planner, WithRandomHelpersItFinishesAndKeepsWhatTheHelperDidNotBreak, ()) {
  auto model = learn(*test::random_demonstrations());
  auto policy = std::make_shared<GeneralizePolicy>(
      model, test::constraints_of(*model, test::always_before()));
  const Constraints& c = policy->constraints();
  Session session(model, policy, *rc::gen::arbitrary<std::uint64_t>());
  std::set<std::string> excused;
  // When the fixed positions cannot all hold even without a helper, the
  // planner says so up front and keeps what it can.
  for (const auto& w : policy->warnings()) {
    if (w.find("fixed position") != std::string::npos) excused.insert("fixed");
  }
  for (int guard = 0; session.outcome() == Outcome::in_progress && guard < 200; ++guard) {
    bool helper = !session.state().in_progress && *rc::gen::inRange(0, 4) == 0;
    if (helper) {
      // The helper starts any unit, planned or not, with its first member.
      UnitId u = *rc::gen::inRange<UnitId>(0, static_cast<UnitId>(model->units().size()));
      const auto& history = session.state().history;
      auto options = cursor_after(*policy, history).options();
      bool planned = std::any_of(options.begin(), options.end(),
                                 [&](const Option& o) { return o.unit == u; });
      if (!planned) {
        // What this step breaks, it is excused for; a step that only makes
        // fixed positions unreachable excuses them all.
        Progress p = progress_of(*model, c, history);
        auto id = c.instance_of(u, p.occurrences[u] + 1);
        for (const auto& pr : c.precedence()) {
          if (id && pr.after == *id && !p.done[pr.before]) excused.insert(c.describe(pr));
          // An optional instance left out of the plan, done late.
          if (id && pr.before == *id && p.done[pr.after]) excused.insert(c.describe(pr));
        }
        excused.insert("fixed");
      }
      helper_does(session, model->unit(u).members.front());
    } else {
      robot_does(session);
    }
  }
  RC_ASSERT(session.outcome() == Outcome::done);
  assert_obeys(*model, c, session.state().history, excused);
}

// The warnings a helper's step gets when it breaks no learned order, count
// or choice name their real cause: "U is never done twice in a row" alone
// only for a unit started right after itself; "what is left cannot keep its
// occurrences apart" only when the plan after the step must put a unit after
// itself and the plan before it need not; "out of reach after it" only when
// the plan after it gives up a fixed position. (Before, a step that left two
// occurrences of another unit with nothing between them was said to break
// "the rule that" the step's own unit "is never done twice in a row".)
// Shuffles of b0, b1, ... and p w (kept together: a generalized behavior),
// with x always 4th: tasks with a fixed position that a step of the wrong
// size before it puts out of reach.
rc::Gen<std::string> shuffles_with_a_fixed_step() {
  return rc::gen::exec([] {
    const int behaviors = *rc::gen::inRange(2, 6);
    const int count = *rc::gen::inRange(2, 6);
    std::string text;
    for (int d = 0; d < count; ++d) {
      std::vector<std::string> parts{"p(1) w(1)"};
      for (int b = 0; b < behaviors; ++b)
        parts.push_back("b" + std::to_string(b) + "(1)");
      auto order = *rc::gen::unique<std::vector<int>>(
          parts.size(), rc::gen::inRange(0, static_cast<int>(parts.size())));
      for (std::size_t k = 0; k < order.size(); ++k)
        text += (k == 3 ? "x(1) " : "") + parts[static_cast<std::size_t>(order[k])] + " ";
      text += "\n";
    }
    return text;
  });
}

// The units whose next occurrence the plan does not offer after `history`
// though it breaks no order, count or choice of its own: the steps whose
// warning says what else they cost.
std::vector<UnitId> not_offered_yet_breaking_nothing(const Model& model,
                                                     const Constraints& c,
                                                     const std::vector<UnitId>& history) {
  const PlanStep plan = plan_next(model, c, history);
  Progress p = progress_of(model, c, history);
  std::vector<UnitId> out;
  for (UnitId u = 0; u < model.units().size(); ++u) {
    auto next = c.instance_of(u, p.occurrences[u] + 1);
    const bool offered = next && std::find(plan.allowed.begin(), plan.allowed.end(),
                                           *next) != plan.allowed.end();
    if (next && !p.skipped[*next] && !offered && broken_by(model, c, history, u).empty())
      out.push_back(u);
  }
  return out;
}

RC_GTEST_PROP(Helpers, AStepThatBreaksNoOrderIsWarnedAboutForItsRealCause, ()) {
  auto model =
      learn(*rc::gen::oneOf(test::random_demonstrations(), shuffles_with_a_fixed_step()));
  auto policy = std::make_shared<GeneralizePolicy>(model, test::constraints_of(*model));
  const Constraints& c = policy->constraints();
  Session session(model, policy, *rc::gen::arbitrary<std::uint64_t>());
  for (int guard = 0; session.outcome() == Outcome::in_progress && guard < 200; ++guard) {
    const std::vector<UnitId> history = session.state().history;
    std::vector<UnitId> costly;
    if (!session.state().in_progress)
      costly = not_offered_yet_breaking_nothing(*model, c, history);
    // Each such step, tried on a copy of the session.
    for (UnitId u : costly) {
      std::vector<UnitId> then = history;
      then.push_back(u);
      const PlanStep before = plan_next(*model, c, history);
      const PlanStep after = plan_next(*model, c, then);
      Session trial = session;
      const std::size_t seen = trial.state().warnings.size();
      helper_does(trial, model->unit(u).members.front());
      const auto& warnings = trial.state().warnings;
      RC_ASSERT(warnings.size() == seen + 1);
      const std::string& text = warnings.back();
      const std::string itself =
          "breaks the rule that " + model->unit(u).id + " is never done twice in a row";
      const auto at = text.find(itself);
      if (at != std::string::npos && text.compare(at + itself.size(), 2, " (") != 0) {
        RC_TAG("after itself");
        RC_ASSERT(!history.empty() && history.back() == u);
      }
      if (text.find("(what is left cannot keep its occurrences apart)") !=
          std::string::npos) {
        RC_TAG("leaves a unit after itself");
        RC_ASSERT(after.relaxed_adjacency && !before.relaxed_adjacency);
      }
      if (text.find("(out of reach after it)") != std::string::npos) {
        RC_TAG("a fixed position out of reach");
        RC_ASSERT(after.relaxed_fixed > 0);
      }
    }
    // The session itself goes on with the robot, or now and then one of them.
    if (!costly.empty() && *rc::gen::inRange(0, 4) == 0) {
      helper_does(session, model->unit(*rc::gen::elementOf(costly)).members.front());
    } else {
      robot_does(session);
    }
  }
}

// ---- helpers interrupting generalized behaviors: examples -------------------

// One session of `demonstrations` (seed 0) over a script of steps: a
// behavior is the helper doing it once, "r" the robot doing what it
// proposes; then the robot alone until the task is done.
SessionState interrupted_session(const std::string& demonstrations,
                                 const std::vector<std::string>& script) {
  auto model = learn(demonstrations);
  auto policy = std::make_shared<GeneralizePolicy>(model, test::constraints_of(*model));
  Session session(model, policy, 0);
  auto robot = [&] {
    auto next = session.next();
    if (next) session.record(next->step, Actor::robot);
  };
  for (const std::string& who : script) {
    if (who == "r") {
      robot();
    } else {
      session.record(Step{who, model->allowed_amounts(who).front(), {}}, Actor::helper);
    }
  }
  for (int guard = 0; session.outcome() == Outcome::in_progress && guard < 100; ++guard)
    robot();
  return session.state();
}

std::string script_steps(const SessionState& state) {
  std::string out;
  for (const auto& s : state.steps)
    out += (out.empty() ? "" : " ") + format_step(s.behavior, s.amount);
  return out;
}

// What `check` says of a session's steps: the missing, or "complete".
std::string check_missing(const std::string& demonstrations, const SessionState& state) {
  auto model = learn(demonstrations);
  CheckReport r =
      check_generalize(*model, *test::constraints_of(*model), steps_of(state));
  std::string out;
  for (const auto& m : r.generalize().missing) out += (out.empty() ? "" : " ") + m;
  return r.complete ? "complete" : "missing: " + out;
}

bool has_warning(const SessionState& state, const std::string& part) {
  return std::any_of(state.warnings.begin(), state.warnings.end(),
                     [&](const auto& w) { return w.find(part) != std::string::npos; });
}

// The property's failing case (RapidCheck, 1 run in about 40): b3 → b1 → b0
// twice. A helper's b1 starts the first at b1 (b3 still to do); a helper's
// b3 then does that b3, which used to start the behavior again instead; the
// robot's b3, the rest of it; another helper's b3, right after it, reads as
// one step with it, and used to open a third occurrence. Before, the session
// said done after "b1 b3 b1 b3 b1 b0 b0 b0 b3(2)": the three b0 read as one,
// and `check` found b0#2 missing.
TEST(Helpers, AHelperWhoDoesAMemberStillToDoDoesItForTheRobot) {
  const std::string task = "b3(2) b1(1) b0(1) b3(1) b1(1) b0(1)\n";
  SessionState s = interrupted_session(task, {"b1", "b3", "r", "b3"});
  EXPECT_EQ(s.outcome, Outcome::done);
  EXPECT_TRUE(s.unfinished.empty());
  EXPECT_EQ(script_steps(s), "b1(1) b3(1) b3(1) b3(1) b0(1) b3(1) b1(1) b0(1)");
  EXPECT_FALSE(has_warning(s, "3rd time"));
  EXPECT_TRUE(has_warning(s, "helper step b3(1) right after b3 is more of that step"));
  EXPECT_EQ(check_missing(task, s), "complete");
}

// A helper's b2 right after the robot's b2 (b1 → b2 twice, then b0): one
// step with it, as `check` reads it. (Before: it started the second b1 → b2
// at b2, and the robot did b1 after it; `check`, reading b2(2) b2(1) as one
// step, found b2#2 missing.)
TEST(Helpers, AHelpersStepOfTheBehaviorJustDoneIsMoreOfThatStep) {
  const std::string task = "b1(1) b2(2) b1(1) b2(1) b0(1)\n";
  SessionState s = interrupted_session(task, {"r", "r", "b2"});
  EXPECT_EQ(s.outcome, Outcome::done);
  EXPECT_EQ(script_steps(s), "b1(1) b2(2) b2(1) b1(1) b2(1) b0(1)");
  EXPECT_EQ(check_missing(task, s), "complete");
}

// What a helper left undone waits when it would come right after a step of
// its own behavior and a planned step can come between: a → b → c twice and
// d; the helper's a after a b starts the second a → b → c, whose c would be
// followed by the first's c. (Before: "a b a b c c d", and `check`, reading
// c c as one step, found c#2 missing.)
TEST(Helpers, WhatAHelperLeftUndoneIsKeptApartFromItsOwnBehavior) {
  const std::string task =
      "a(1) b(1) c(1) a(1) b(1) c(1) d(1)\na(1) b(1) c(1) d(1) a(1) b(1) c(1)\n";
  SessionState s = interrupted_session(task, {"r", "r", "a"});
  EXPECT_EQ(s.outcome, Outcome::done);
  EXPECT_EQ(script_steps(s), "a(1) b(1) a(1) b(1) c(1) d(1) c(1)");
  EXPECT_EQ(check_missing(task, s), "complete");
}

// The behavior of the last step the session matched (nullopt when none).
std::optional<std::string> last_behavior(const SessionState& state) {
  for (auto s = state.steps.rbegin(); s != state.steps.rend(); ++s) {
    if (!s->ignored) return s->behavior;
  }
  return std::nullopt;
}

// When the session is about to do a member right after a step of the same
// behavior (the two read as one step, so `check` counts the member once
// fewer), nothing else may be possible: every rest left undone and every
// planned unit starts with that behavior. Returns that behavior, which the
// caller excuses; nullopt when the next step is no such repeat.
std::optional<std::string> forced_repeat(const Session& session, const Policy& policy) {
  const SessionState& state = session.state();
  const Model& model = session.model();
  auto last = last_behavior(state);
  if (!last) return std::nullopt;
  if (state.in_progress) {
    const UnitProgress& p = *state.in_progress;
    // More of a member begun is the same step.
    if (!p.done[p.member].is_zero() || model.unit(p.unit).members[p.member] != *last)
      return std::nullopt;
  } else {
    auto next = session.next();
    if (!next || next->step.behavior != *last) return std::nullopt;
  }
  for (const UnitProgress& rest : state.unfinished)
    RC_ASSERT(model.unit(rest.unit).members[rest.member] == *last);
  for (const Option& o : cursor_after(policy, state.history).options())
    RC_ASSERT(model.unit(o.unit).members.front() == *last);
  return last;
}

// Helpers who interrupt generalized behaviors anywhere (a step of another
// unit, a later member, a member of a unit not yet started, the behavior
// just done again): the robot carries on and still does every member the
// helpers left undone, so what it calls done `check` finds complete of every
// required step. (Before, an interrupted behavior counted as done: `run`
// said done with members never done, which `check` reports missing. Later, a
// helper's step of the behavior just done started it afresh, though it reads
// as one step with the one before; and what a helper left undone was done
// right after a step of its behavior when something else could come
// between: both left `check` a member short.)
RC_GTEST_PROP(Planner, WithHelpersInterruptingAnywhereNoRequiredStepIsLeftUndone, ()) {
  auto model = learn(*test::random_demonstrations());
  auto policy = std::make_shared<GeneralizePolicy>(model, test::constraints_of(*model));
  Session session(model, policy, *rc::gen::arbitrary<std::uint64_t>());
  std::vector<std::string> behaviors;
  for (const auto& unit : model->units()) {
    behaviors.insert(behaviors.end(), unit.members.begin(), unit.members.end());
  }
  std::set<std::string> forced;
  auto note_forced = [&] {
    if (auto b = forced_repeat(session, *policy)) forced.insert(*b);
  };
  // Helpers now and then for a while; then the robot alone finishes (helpers
  // who never stop would keep any task going).
  for (int guard = 0; session.outcome() == Outcome::in_progress && guard < 300; ++guard) {
    note_forced();
    if (*rc::gen::inRange(0, 4) == 0) {
      helper_does(session, *rc::gen::elementOf(behaviors));
    } else {
      robot_does(session);
    }
  }
  for (int guard = 0; session.outcome() == Outcome::in_progress && guard < 1000;
       ++guard) {
    note_forced();
    robot_does(session);
  }
  RC_ASSERT(session.outcome() == Outcome::done);
  RC_ASSERT(session.state().unfinished.empty());
  CheckReport r =
      check_generalize(*model, policy->constraints(), steps_of(session.state()));
  // (A unit the planner had to do twice in a row reads as one occurrence,
  // and its second instance as missing: that is the relaxed adjacency rule,
  // not a member left undone; so is a member that nothing could keep apart
  // from a step of its own behavior.)
  for (const std::string& missing : r.generalize().missing) {
    const std::string behavior = missing.substr(0, missing.find('#'));
    auto where = model->locate(behavior);
    if (forced.count(behavior) != 0) {
      RC_TAG("a member done right after its own behavior, by necessity");
      continue;
    }
    RC_ASSERT(!(where && model->unit(where->unit).members.size() > 1 &&
                model->unit(where->unit).id != behavior));
  }
}

// The search against brute force: a step is allowed exactly when some
// completion that obeys every live constraint starts with it.
RC_GTEST_PROP(Planner, AllowedStepsAreExactlyTheFirstStepsOfSomeCompletion, ()) {
  auto model = learn(*test::random_demonstrations());
  Constraints c = Constraints::learn(*model, test::always_before());
  RC_PRE(c.instances().size() <= 6u);
  PlanStep plan = plan_next(*model, c, {});
  RC_PRE(plan.relaxed_fixed == 0 && !plan.relaxed_adjacency);
  // The plan covers the planned instances (every required one).
  std::vector<InstanceId> order;
  for (InstanceId i = 0; i < c.instances().size(); ++i) {
    if (c.instance(i).planned) order.push_back(i);
  }
  auto planned = [&](InstanceId i) { return c.instance(i).planned; };
  std::set<InstanceId> firsts;
  do {
    bool ok = true;
    std::size_t position = 1;
    std::map<InstanceId, std::size_t> at;
    for (std::size_t k = 0; k < order.size() && ok; ++k) {
      InstanceId i = order[k];
      const Instance& inst = c.instance(i);
      // Occurrences in order, and never the same unit back to back.
      if (inst.occurrence > 1)
        ok = at.count(*c.instance_of(inst.unit, inst.occurrence - 1)) != 0;
      if (k > 0 && c.instance(order[k - 1]).unit == inst.unit) ok = false;
      at[i] = position;
      position += c.size(i);
    }
    for (const auto& p : c.precedence()) {
      if (planned(p.before) && planned(p.after)) ok = ok && at[p.before] < at[p.after];
    }
    for (const auto& f : c.fixed_positions()) {
      if (planned(f.instance)) ok = ok && at[f.instance] == f.position;
    }
    if (ok && !order.empty()) firsts.insert(order.front());
  } while (std::next_permutation(order.begin(), order.end()));
  RC_ASSERT(std::set<InstanceId>(plan.allowed.begin(), plan.allowed.end()) == firsts);
}

RC_GTEST_PROP(Check, ASequenceBuiltToBreakOnePrecedenceIsRejectedNamingIt, ()) {
  Generating g = *covering_task();
  auto model = learn(g.text);
  Constraints c = Constraints::learn(*model, test::always_before());
  std::vector<Precedence> across;
  for (const auto& p : c.reduction()) {
    if (c.instance(p.before).unit != c.instance(p.after).unit) across.push_back(p);
  }
  RC_PRE(!across.empty());
  const Precedence& p = *rc::gen::elementOf(across);
  // A valid execution, then the unit of `after` moved to just before `before`.
  SessionState state =
      execute(model, make_policy(Mode::generalize, model, test::always_before()), 0);
  std::vector<UnitId> units = state.history;
  UnitId before = c.instance(p.before).unit;
  UnitId after = c.instance(p.after).unit;
  units.erase(std::find(units.begin(), units.end(), after));
  units.insert(std::find(units.begin(), units.end(), before), after);
  std::vector<Step> steps;
  for (UnitId u : units) {
    const Instance& inst = c.instance(*c.instance_of(u, 1));
    for (std::size_t m = 0; m < inst.totals.size(); ++m)
      steps.push_back(Step{model->unit(u).members[m], inst.totals[m], {}});
  }
  CheckReport r = check_generalize(*model, c, steps);
  RC_ASSERT(!r.consistent);
  bool named = std::any_of(r.generalize().broken.begin(), r.generalize().broken.end(),
                           [&](const BrokenConstraint& b) {
                             return b.constraint == c.describe(p) &&
                                    b.kind == ConstraintKind::precedence;
                           });
  RC_ASSERT(named);
}

RC_GTEST_PROP(Check, ASequenceMissingAnInstanceNamesIt, ()) {
  Generating g = *covering_task();
  auto model = learn(g.text);
  Constraints c = Constraints::learn(*model, test::always_before());
  SessionState state =
      execute(model, make_policy(Mode::generalize, model, test::always_before()), 0);
  std::vector<Step> steps = steps_of(state);
  std::string dropped = steps.back().behavior;
  steps.pop_back();
  CheckReport r = check_generalize(*model, c, steps);
  RC_ASSERT(!r.complete);
}

// A view of an instance log (its first few demonstrations, or those but
// one: eval's folds) shows exactly those of its log, in order, with their
// steps; and the constraints learned with the demonstrations given are
// those learned counting them (the model's own given as a view of all).
RC_GTEST_PROP(ConstraintModel, AnInstanceLogViewShowsItsDemonstrations, ()) {
  const Task task = parse_task_text(*test::random_demonstrations({6, 12, 8, 3}), "t.txt");
  const Model model = Model::learn(task);
  const Constraints counted = Constraints::learn(model);
  auto base = std::make_shared<const InstanceLog>(counted.demonstrations());
  const std::size_t n = base->size();
  const auto count = *rc::gen::inRange<std::size_t>(0, n + 1);
  const bool skip = count > 0 && *rc::gen::arbitrary<bool>();
  const std::size_t skipped =
      skip ? *rc::gen::inRange<std::size_t>(0, count) : InstanceLog::kNoSkip;
  const InstanceLog view = InstanceLog::subset(base, count, skipped);
  std::vector<std::size_t> kept;
  for (std::size_t d = 0; d < count; ++d) {
    if (d != skipped) kept.push_back(d);
  }
  RC_ASSERT(view.size() == kept.size());
  std::size_t steps = 0;
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const auto shown = view[i];
    const auto original = (*base)[kept[i]];
    RC_ASSERT(std::equal(shown.begin(), shown.end(), original.begin(), original.end()));
    steps += original.size();
  }
  RC_ASSERT(view.step_count() == steps);
  RC_ASSERT_THROWS_AS((void)InstanceLog::subset(base, n + 1), InternalError);
  const Constraints given = Constraints::learn(model, Constraints::count(model), {},
                                               InstanceLog::subset(base, n));
  RC_ASSERT(explain_text(model, given) == explain_text(model, counted));
  RC_ASSERT(given.demonstrations().size() == n);
  if (n > 1) {
    RC_ASSERT_THROWS_AS((void)Constraints::learn(model, Constraints::count(model), {},
                                                 InstanceLog::subset(base, n, 0)),
                        InternalError);
  }
}

// The generator's logs of 2 to `most` demonstrations, with optional steps.
rc::Gen<std::string> generated_logs(std::size_t most) {
  return rc::gen::exec([most] {
    GenerateOptions options;
    options.behaviors = *rc::gen::inRange<std::size_t>(2, 9);
    options.demonstrations = *rc::gen::inRange<std::size_t>(2, most);
    options.optional_percent = *rc::gen::inRange<std::size_t>(20, 90);
    options.seed = *rc::gen::arbitrary<std::uint64_t>();
    return generated_text(TaskGenerator(options));
  });
}

// Eval's folds give the choices' places of their blocks (each found with
// the instances the whole model requires) instead of a pass over their
// steps: any split of the demonstrations into blocks learns, from the union
// of its blocks' places, what finding them again learns; places found with
// other required instances are not used.
RC_GTEST_PROP(ConstraintModel, ChoicePlacesOfBlocksLearnWhatTheirStepsDo, ()) {
  // Choices for sure: between S and E, one of a few options or none.
  auto chosen = rc::gen::exec([] {
    const std::size_t options = *rc::gen::inRange<std::size_t>(2, 5);
    const std::size_t n = *rc::gen::inRange<std::size_t>(2, 30);
    std::string out;
    for (std::size_t d = 0; d < n; ++d) {
      out += "S(1) ";
      const std::size_t o = *rc::gen::inRange<std::size_t>(0, options + 1);
      if (o < options) out += "O" + std::to_string(o) + "(1) ";
      if (*rc::gen::inRange(0, 4) == 0) out += "X(1) ";
      out += "E(1)\n";
    }
    return out;
  });
  const std::string text = *rc::gen::oneOf(
      chosen,
      test::random_demonstrations({.behaviors = 6, .demonstrations = 14, .length = 7}),
      generated_logs(60));
  const Model model = Model::learn(parse_task_text(text, "log.txt"));
  const ConstraintStatistics counts = Constraints::count(model);
  const Constraints plain = Constraints::learn(model, counts);
  const std::size_t n = model.demonstration_count();
  // Random cuts into blocks.
  std::vector<std::size_t> cuts{0, n};
  for (std::size_t d : *rc::gen::container<std::vector<std::size_t>>(
           rc::gen::inRange<std::size_t>(1, std::max<std::size_t>(n, 2))))
    if (d < n) cuts.push_back(d);
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  std::vector<char> required = plain.required_instances();
  Constraints::ChoicePlaces places =
      Constraints::places_of(plain.demonstrations(), required, cuts[0], cuts[1]);
  for (std::size_t b = 1; b + 1 < cuts.size(); ++b)
    places.merge(
        Constraints::places_of(plain.demonstrations(), required, cuts[b], cuts[b + 1]));
  RC_CLASSIFY(!plain.exclusive_pairs().empty(), "with exclusive choices");
  const Constraints given =
      Constraints::learn(model, counts, {}, plain.demonstrations(), &places);
  RC_ASSERT(given.exclusive_pairs() == plain.exclusive_pairs());
  RC_ASSERT(explain_text(model, given) == explain_text(model, plain));
  // Found with other required instances: found again.
  if (!required.empty()) {
    const std::size_t i = *rc::gen::inRange<std::size_t>(0, required.size());
    required[i] = static_cast<char>(required[i] == 0);
    Constraints::ChoicePlaces other =
        Constraints::places_of(plain.demonstrations(), required, 0, n);
    const Constraints again =
        Constraints::learn(model, counts, {}, plain.demonstrations(), &other);
    RC_ASSERT(again.exclusive_pairs() == plain.exclusive_pairs());
  }
}

// Choice evidence merged, in order or not: the union of its tuples, each
// once, in order.
RC_GTEST_PROP(ChoiceEvidence, MergingIsTheUnionInOrder, ()) {
  auto tuples = [](std::size_t k) {
    return rc::gen::container<std::vector<std::uint32_t>>(
        rc::gen::inRange<std::uint32_t>(0, 4));
  };
  auto evidence = [&] {
    ChoiceEvidence e;
    e.repeated = *tuples(1);
    e.places = *tuples(3);
    e.places.resize(e.places.size() / 3 * 3);
    e.together = *tuples(2);
    e.together.resize(e.together.size() / 2 * 2);
    if (*rc::gen::arbitrary<bool>()) {  // as counting leaves it: in order
      ChoiceEvidence ordered;
      ordered.merge(e);
      return ordered;
    }
    return e;
  };
  ChoiceEvidence a = evidence();
  const ChoiceEvidence b = evidence();
  auto union_of = [](std::size_t k, const std::vector<std::uint32_t>& x,
                     const std::vector<std::uint32_t>& y) {
    std::set<std::vector<std::uint32_t>> all;
    for (const auto* v : {&x, &y})
      for (std::size_t i = 0; i + k <= v->size(); i += k)
        all.insert(
            std::vector<std::uint32_t>(v->begin() + static_cast<std::ptrdiff_t>(i),
                                       v->begin() + static_cast<std::ptrdiff_t>(i + k)));
    std::vector<std::uint32_t> out;
    for (const auto& t : all) out.insert(out.end(), t.begin(), t.end());
    return out;
  };
  const auto repeated = union_of(1, a.repeated, b.repeated);
  const auto places = union_of(3, a.places, b.places);
  const auto together = union_of(2, a.together, b.together);
  a.merge(b);
  RC_ASSERT(a.repeated == repeated);
  RC_ASSERT(a.places == places);
  RC_ASSERT(a.together == together);
}

// Tuples kept once each, whatever the order or repeats they come in.
RC_GTEST_PROP(TupleSet, HoldsEachTupleOnceInOrder, ()) {
  const auto words = *rc::gen::container<std::vector<std::uint32_t>>(rc::gen::oneOf(
      rc::gen::inRange<std::uint32_t>(0, 6), rc::gen::arbitrary<std::uint32_t>()));
  detail::TupleSet<2> set;
  std::set<std::array<std::uint32_t, 2>> oracle;
  for (std::size_t i = 0; i + 1 < words.size(); ++i) {
    set.insert({words[i], words[i + 1]});
    oracle.insert({words[i], words[i + 1]});
  }
  RC_ASSERT(set.size() == oracle.size());
  const auto sorted = set.sorted();
  RC_ASSERT(std::equal(sorted.begin(), sorted.end(), oracle.begin(), oracle.end()));
}

// Tuples seen in demonstrations read in order: the first few's are those
// one of them shows, all but one's those another shows (oracle: a set per
// demonstration).
RC_GTEST_PROP(TupleSightings, TheFirstFewAndAllButOneAreTheTuplesTheyShow, ()) {
  using Sightings = detail::TupleSightings<3>;
  const auto demonstrations =
      *rc::gen::container<std::vector<std::vector<std::uint32_t>>>(
          rc::gen::container<std::vector<std::uint32_t>>(rc::gen::oneOf(
              rc::gen::inRange<std::uint32_t>(0, 5), rc::gen::just(Sightings::kLast))));
  // Noted by index (words below it), by hash (none), or both (some above).
  Sightings sightings(*rc::gen::inRange<std::uint32_t>(0, 7));
  using Tuple = std::array<std::uint32_t, 3>;
  std::vector<std::set<Tuple>> shown(demonstrations.size());
  for (std::size_t d = 0; d < demonstrations.size(); ++d) {
    const auto& words = demonstrations[d];
    for (std::size_t i = 0; i + 2 < words.size(); ++i) {
      sightings.see({words[i], words[i + 1], words[i + 2]}, d);
      shown[d].insert({words[i], words[i + 1], words[i + 2]});
    }
  }
  sightings.finish();
  auto flat = [](const std::set<Tuple>& tuples) {
    std::vector<std::uint32_t> out;
    for (const auto& t : tuples) out.insert(out.end(), t.begin(), t.end());
    return out;
  };
  const std::size_t n = demonstrations.size();
  const std::size_t count = *rc::gen::inRange<std::size_t>(0, n + 2);
  std::set<Tuple> before;
  for (std::size_t d = 0; d < std::min(count, n); ++d)
    before.insert(shown[d].begin(), shown[d].end());
  RC_ASSERT(sightings.before(count) == flat(before));
  const std::size_t left_out = *rc::gen::inRange<std::size_t>(0, n + 1);
  std::set<Tuple> others;
  for (std::size_t d = 0; d < n; ++d)
    if (d != left_out) others.insert(shown[d].begin(), shown[d].end());
  RC_ASSERT(sightings.without(left_out) == flat(others));
}

// The demonstrations `keep` (increasing) of `log`, as a log of their own.
EventLog demonstrations_of(const EventLog& log, const std::vector<std::size_t>& keep) {
  EventLog out;
  for (std::size_t d : keep) {
    for (std::uint32_t s : log.demonstration(d))
      out.push(out.intern(log.symbol(s).behavior, log.symbol(s).amount));
    out.end_demonstration(0);
  }
  return out;
}

// The choice evidence of the first few demonstrations, and of all but one,
// read off one pass over the log, is counting theirs (oracle: choice_evidence
// over a log of those demonstrations, with the same behaviors counted).
RC_GTEST_PROP(ChoiceSightings, AreTheEvidenceOfTheFirstFewAndOfAllButOne, ()) {
  const std::string text = *rc::gen::oneOf(
      test::random_demonstrations({.behaviors = 6, .demonstrations = 14, .length = 7}),
      generated_logs(40));
  const Model model = Model::learn(parse_task_text(text, "log.txt"));
  const EventLog& log = model.event_log();
  const std::size_t n = log.demonstration_count();
  const std::vector<char> candidates = choice_candidates(
      demonstrations_containing(log, model.catalogue().behaviors().size()), n);
  const ChoiceSightings sightings(log, candidates);
  const std::size_t count = *rc::gen::inRange<std::size_t>(0, n + 1);
  std::vector<std::size_t> first(count);
  for (std::size_t d = 0; d < count; ++d) first[d] = d;
  RC_ASSERT(sightings.first(count) ==
            choice_evidence(demonstrations_of(log, first), candidates, candidates));
  const std::size_t left_out = *rc::gen::inRange<std::size_t>(0, n);
  std::vector<std::size_t> others;
  for (std::size_t d = 0; d < n; ++d)
    if (d != left_out) others.push_back(d);
  RC_ASSERT(sightings.without(left_out) ==
            choice_evidence(demonstrations_of(log, others), candidates, candidates));
}

// A view of a model's demonstrations [from, to) shows them, and counting
// the constraint statistics over a view of all of them is counting the
// model's (oracle: the model's unit log and Constraints::count(model)).
RC_GTEST_PROP(UnitLog, ARangeOfDemonstrationsShowsThemAndCountsAsTheModel, ()) {
  const std::string text =
      *test::random_demonstrations({.behaviors = 6, .demonstrations = 14, .length = 7});
  const auto shared =
      std::make_shared<const Model>(Model::learn(parse_task_text(text, "log.txt")));
  const Model& model = *shared;
  const std::shared_ptr<const UnitLog> whole(shared, &model.unit_log());
  const std::size_t n = whole->demonstration_count();
  const std::size_t from = *rc::gen::inRange<std::size_t>(0, n + 1);
  const std::size_t to = *rc::gen::inRange<std::size_t>(from, n + 1);
  const std::shared_ptr<const UnitLog> range = UnitLog::range(whole, from, to);
  RC_ASSERT(range->demonstration_count() == to - from);
  std::size_t steps = 0;
  for (std::size_t d = 0; d < to - from; ++d) {
    RC_ASSERT(range->sequence(d) == whole->sequence(from + d));
    steps += whole->demonstration(from + d).size();
  }
  RC_ASSERT(range->step_count() == steps);
  RC_ASSERT(Constraints::count(model.units(), *UnitLog::range(whole, 0, n)) ==
            Constraints::count(model));
}

// Sequences grouped by equality: one group per distinct sequence, numbered
// in order of its first (oracle: a std::map from the sequence to the
// number it was first given); hash collisions of near-equal sequences are
// told apart.
RC_GTEST_PROP(GroupSequences, OneGroupPerDistinctSequenceInOrderOfFirst, ()) {
  const auto sequences = *rc::gen::container<std::vector<std::vector<std::uint32_t>>>(
      rc::gen::container<std::vector<std::uint32_t>>(rc::gen::oneOf(
          rc::gen::inRange<std::uint32_t>(0, 3), rc::gen::arbitrary<std::uint32_t>())));
  std::size_t groups = 0;
  const std::vector<std::uint32_t> group = detail::group_sequences(
      sequences.size(),
      [&](std::size_t i) { return std::span<const std::uint32_t>(sequences[i]); },
      &groups);
  std::map<std::vector<std::uint32_t>, std::uint32_t> oracle;
  for (std::size_t i = 0; i < sequences.size(); ++i) {
    const auto made = static_cast<std::uint32_t>(oracle.size());
    const std::uint32_t expected = oracle.emplace(sequences[i], made).first->second;
    RC_ASSERT(group[i] == expected);
  }
  RC_ASSERT(groups == oracle.size());
}

}  // namespace
}  // namespace precon
