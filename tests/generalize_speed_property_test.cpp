// The fast generalize planner (bitset search, reused completions, a memo of
// the last history) against a reference planner written from
// docs/constraints.md ("--mode generalize"): same allowed steps, same
// relaxations, same options and votes, same sessions, whatever the
// demonstrations and the history.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "exec/generalize_policy.hpp"
#include "learn/unit_log.hpp"
#include "precon/exec/run.hpp"
#include "precon/exec/session.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"
#include "tests/random_text.hpp"
#include "tests/same_state.hpp"
#include "tests/test_support.hpp"
#include "tools/generate.hpp"
#include "util/strings.hpp"

namespace precon {
namespace {

// ---- the reference: the planner as docs/constraints.md states it ----------
//
// Written from "--mode generalize" (not from src/exec): what the history
// did, the rules a next unit must keep (brute force over the constraint
// list), "no dead ends" as a plain search for a completion, the relaxations
// in the documented order, and each demonstration's vote.

// What a history did: the k-th occurrence of U is instance U#k; what the
// plan does not need (not planned, or another option of a choice made) is
// settled too, for nobody waits for it.
struct ReferenceState {
  std::vector<bool> did;                 // per instance
  std::vector<bool> settled;             // did, or not needed
  std::vector<std::size_t> started_at;   // per instance done: its position
  std::vector<std::size_t> occurrences;  // per unit
  std::size_t position = 1;              // 1-based, in aggregated steps
  std::optional<UnitId> last;
};

ReferenceState reference_state(const Model& model, const Constraints& c,
                               const std::vector<UnitId>& history) {
  const std::size_t n = c.instances().size();
  ReferenceState s{std::vector<bool>(n, false), std::vector<bool>(n, false),
                   std::vector<std::size_t>(n, 0),
                   std::vector<std::size_t>(model.units().size(), 0)};
  for (UnitId u : history) {
    if (auto i = c.instance_of(u, ++s.occurrences[u])) {
      s.did[*i] = true;
      s.started_at[*i] = s.position;
    }
    s.position += model.unit(u).members.size();
    s.last = u;
  }
  for (InstanceId i = 0; i < n; ++i) {
    const Instance& instance = c.instance(i);
    bool other_option_done = false;
    if (instance.choice) {
      for (InstanceId o : c.choices()[*instance.choice].options)
        other_option_done = other_option_done || (o != i && s.did[o]);
    }
    s.settled[i] = s.did[i] || !instance.planned || other_option_done;
  }
  return s;
}

// The same in the planner's own terms, to compare with progress_of.
Progress reference_progress_of(const Model& model, const Constraints& c,
                               const std::vector<UnitId>& history) {
  ReferenceState s = reference_state(model, c, history);
  Progress p;
  p.done = s.settled;
  p.skipped.assign(s.settled.size(), false);
  p.started_at = s.started_at;
  p.occurrences = s.occurrences;
  p.position = s.position;
  p.last = s.last;
  p.remaining =
      static_cast<std::size_t>(std::count(s.settled.begin(), s.settled.end(), false));
  return p;
}

// The rules a plan keeps: the required orders always; the fixed positions
// kept (after a relaxation, not all); the back-to-back rule or not.
struct ReferenceRules {
  std::vector<FixedPosition> fixed;
  bool apart = true;  // two occurrences of a unit never back to back
};

class ReferenceCompletion {
 public:
  ReferenceCompletion(const Constraints& c, const ReferenceState& state,
                      ReferenceRules rules)
      : c_(c), state_(state), rules_(std::move(rules)) {}

  // The next instances from which the rest can still be completed.
  std::vector<InstanceId> allowed() {
    std::vector<bool> left(state_.settled.size());
    for (std::size_t i = 0; i < left.size(); ++i) left[i] = !state_.settled[i];
    std::vector<InstanceId> out;
    for (InstanceId i = 0; i < left.size(); ++i) {
      if (!left[i] || !may_start(left, state_.position, state_.last, i)) continue;
      left[i] = false;
      if (completes(left, state_.position + c_.size(i), c_.instance(i).unit))
        out.push_back(i);
      left[i] = true;
    }
    return out;
  }

 private:
  // Instance i may start here: no order, fixed position or back-to-back rule
  // broken (what is settled waits for nothing and is waited for by none).
  bool may_start(const std::vector<bool>& left, std::size_t position,
                 std::optional<UnitId> last, InstanceId i) const {
    if (rules_.apart && last == c_.instance(i).unit) return false;
    for (InstanceId j = 0; j < left.size(); ++j) {
      if (j != i && left[j] && c_.precedes(j, i)) return false;
    }
    for (const FixedPosition& f : rules_.fixed) {
      if (f.instance == i && f.position != position) return false;
      bool covered = position <= f.position && f.position < position + c_.size(i);
      if (f.instance != i && left[f.instance] && covered) return false;
    }
    return true;
  }

  // Some order of what is left keeps every rule: tried one by one, with the
  // states known to fail remembered. (No step can pass a kept fixed position
  // while its instance is left: may_start forbids covering it.)
  bool completes(std::vector<bool>& left, std::size_t position,
                 std::optional<UnitId> last) {
    if (std::none_of(left.begin(), left.end(), [](bool b) { return b; })) return true;
    // Only the back-to-back rule reads the last unit.
    auto key = std::make_pair(left, rules_.apart ? last : std::nullopt);
    if (failed_.count(key) != 0) return false;
    for (InstanceId i = 0; i < left.size(); ++i) {
      if (!left[i] || !may_start(left, position, last, i)) continue;
      left[i] = false;
      bool ok = completes(left, position + c_.size(i), c_.instance(i).unit);
      left[i] = true;
      if (ok) return true;
    }
    failed_.insert(std::move(key));
    return false;
  }

  const Constraints& c_;
  const ReferenceState& state_;
  ReferenceRules rules_;
  std::set<std::pair<std::vector<bool>, std::optional<UnitId>>> failed_;
};

// Relaxing as little as it can, in the documented order: every rule; then
// without the back-to-back rule; then without the latest fixed position, with
// the back-to-back rule and without it; and so on. Fixed positions of settled
// instances, or already passed, are given up first.
PlanStep reference_plan_next(const Model& model, const Constraints& c,
                             const std::vector<UnitId>& history) {
  ReferenceState state = reference_state(model, c, history);
  PlanStep out;
  if (std::all_of(state.settled.begin(), state.settled.end(), [](bool b) { return b; }))
    return out;
  std::vector<FixedPosition> live;
  for (const FixedPosition& f : c.fixed_positions()) {
    if (!state.settled[f.instance] && f.position >= state.position) live.push_back(f);
  }
  std::stable_sort(live.begin(), live.end(),
                   [](const FixedPosition& a, const FixedPosition& b) {
                     return a.position < b.position;
                   });
  for (std::size_t given_up = 0; given_up <= live.size(); ++given_up) {
    std::vector<FixedPosition> kept(live.begin(),
                                    live.end() - static_cast<std::ptrdiff_t>(given_up));
    for (bool apart : {true, false}) {
      out.allowed = ReferenceCompletion(c, state, ReferenceRules{kept, apart}).allowed();
      if (out.allowed.empty()) continue;
      out.relaxed_fixed = given_up;
      out.relaxed_adjacency = !apart;
      return out;
    }
  }
  throw InternalError("the precedence relation has no completion");
}

// Among the allowed steps, each demonstration votes for its first instance
// not settled.
std::size_t reference_votes(const Constraints& c, const ReferenceState& state,
                            InstanceId i) {
  std::size_t votes = 0;
  for (std::size_t d = 0; d < c.demonstrations().size(); ++d) {
    auto demo = c.demonstrations()[d];
    auto first = std::find_if(demo.begin(), demo.end(),
                              [&](std::uint32_t j) { return !state.settled[j]; });
    votes += first != demo.end() && *first == i ? 1 : 0;
  }
  return votes;
}

// GeneralizePolicy as the documentation states it: everything recomputed
// from the whole history, which the reference cursor keeps.
class ReferenceCursor : public PolicyCursor::State {
 public:
  ReferenceCursor(std::shared_ptr<const Model> model,
                  std::shared_ptr<const Constraints> constraints)
      : model_(std::move(model)), c_(std::move(constraints)) {}

  [[nodiscard]] std::unique_ptr<State> clone() const override {
    return std::make_unique<ReferenceCursor>(*this);
  }
  void advance(UnitId unit) override { history_.push_back(unit); }
  // The options in unit order (the seeded tie-break reads them in order).
  [[nodiscard]] std::vector<Option> options() const override {
    ReferenceState state = reference_state(*model_, *c_, history_);
    std::vector<Option> out;
    for (InstanceId i : reference_plan_next(*model_, *c_, history_).allowed) {
      const Instance& instance = c_->instance(i);
      out.push_back(
          Option{instance.unit, reference_votes(*c_, state, i), instance.totals});
    }
    std::sort(out.begin(), out.end(),
              [](const Option& a, const Option& b) { return a.unit < b.unit; });
    return out;
  }
  [[nodiscard]] bool carries_on() const override { return true; }
  [[nodiscard]] bool complete() const override {
    ReferenceState state = reference_state(*model_, *c_, history_);
    return std::all_of(state.settled.begin(), state.settled.end(),
                       [](bool b) { return b; });
  }
  // A helper's step: the warning's wording is the policy's (broken_by,
  // unreachable_by); what is reference here is when each applies. An
  // instance the plan left out breaks nothing, unless it is an option of a
  // choice already made, which the warning names.
  [[nodiscard]] std::optional<Unplanned> unplanned(UnitId unit) const override {
    std::string broken = broken_by(*model_, *c_, history_, unit);
    ReferenceState state = reference_state(*model_, *c_, history_);
    const std::size_t k = state.occurrences[unit] + 1;
    auto next = c_->instance_of(unit, k);
    if (next && state.settled[*next]) {
      std::optional<InstanceId> made;
      if (auto choice = c_->instance(*next).choice) {
        for (InstanceId o : c_->choices()[*choice].options) {
          if (o != *next && state.did[o] && !made) made = o;
        }
      }
      if (made) {
        broken += (broken.empty() ? "" : "; ") +
                  c_->describe(c_->choices()[*c_->instance(*next).choice]) + " (" +
                  c_->instance(*made).id +
                  " was done; each demonstration does one of them)";
      }
    } else if (broken.empty()) {
      broken = unreachable_by(*model_, *c_, history_, unit);
    }
    auto target = next ? next : c_->instance_of(unit, c_->max_count(unit));
    std::vector<Amount> targets;
    if (target) targets = c_->instance(*target).totals;
    return Unplanned{Option{unit, 0, targets}, std::move(broken)};
  }

 private:
  std::shared_ptr<const Model> model_;
  std::shared_ptr<const Constraints> c_;
  std::vector<UnitId> history_;
};

class ReferencePolicy : public Policy {
 public:
  ReferencePolicy(std::shared_ptr<const Model> model, Constraints constraints,
                  std::vector<std::string> warnings)
      : Policy(std::move(model)),
        c_(std::make_shared<const Constraints>(std::move(constraints))),
        warnings_(std::move(warnings)) {}

  [[nodiscard]] std::string_view name() const override { return "reference"; }
  [[nodiscard]] PolicyCursor start() const override {
    return PolicyCursor(std::make_unique<ReferenceCursor>(model(), c_));
  }
  [[nodiscard]] std::vector<std::string> warnings() const override { return warnings_; }

 private:
  std::shared_ptr<const Constraints> c_;
  std::vector<std::string> warnings_;
};

// ---- random tasks ------------------------------------------------------------

// Uniform in [lo, hi) at every test size (inRange is scaled by the size).
int uniform(int lo, int hi) { return *rc::gen::resize(100, rc::gen::inRange(lo, hi)); }

// Chunks of behaviors always done together (generalized behaviors of
// different sizes), shuffled, some left out, some done twice: fixed
// positions, subset-sum gaps and back-to-back relaxations all occur.
rc::Gen<std::string> chunky_demonstrations() {
  return rc::gen::exec([] {
    int behaviors = uniform(1, 11);
    std::vector<std::vector<int>> chunks;
    for (int b = 0; b < behaviors;) {
      int size = std::min(behaviors - b, *rc::gen::inRange(1, 4));
      std::vector<int> chunk;
      for (int k = 0; k < size; ++k) chunk.push_back(b++);
      chunks.push_back(chunk);
    }
    int count = uniform(1, 5);
    std::string text;
    for (int d = 0; d < count; ++d) {
      std::vector<std::size_t> order;
      for (std::size_t k = 0; k < chunks.size(); ++k) {
        if (*rc::gen::inRange(0, 6) != 0) order.push_back(k);
        if (*rc::gen::inRange(0, 8) == 0) order.push_back(k);
      }
      if (order.empty()) order.push_back(0);
      auto keys =
          *rc::gen::container<std::vector<int>>(order.size(), rc::gen::inRange(0, 1000));
      std::vector<std::size_t> index(order.size());
      for (std::size_t k = 0; k < index.size(); ++k) index[k] = k;
      std::stable_sort(index.begin(), index.end(),
                       [&](std::size_t a, std::size_t b) { return keys[a] < keys[b]; });
      for (std::size_t k : index) {
        for (int b : chunks[order[k]]) text += "b" + std::to_string(b) + " ";
      }
      text += "\n";
    }
    return text;
  });
}

// A generated task (precon generate): chains, optional and repeated steps.
rc::Gen<std::string> generated_demonstrations() {
  return rc::gen::exec([] {
    GenerateOptions o;
    o.behaviors = static_cast<std::size_t>(uniform(1, 20));
    o.demonstrations = static_cast<std::size_t>(uniform(1, 6));
    o.seed = *rc::gen::arbitrary<std::uint64_t>();
    return generated_text(TaskGenerator(o));
  });
}

rc::Gen<std::string> any_demonstrations() {
  return rc::gen::oneOf(chunky_demonstrations(), test::random_demonstrations(),
                        generated_demonstrations());
}

using test::learn;

// ---- comparisons -------------------------------------------------------------

// Done, or not needed by the plan (the reference folds the two together).
std::vector<bool> settled(const Progress& p) {
  std::vector<bool> out = p.done;
  for (std::size_t i = 0; i < out.size() && i < p.skipped.size(); ++i)
    out[i] = out[i] || p.skipped[i];
  return out;
}

void assert_same(const Progress& a, const Progress& b) {
  RC_ASSERT(settled(a) == settled(b));
  RC_ASSERT(a.started_at == b.started_at);
  RC_ASSERT(a.occurrences == b.occurrences);
  RC_ASSERT(a.position == b.position);
  RC_ASSERT(a.last == b.last);
  RC_ASSERT(a.remaining == b.remaining);
}

void assert_same(const PlanStep& a, const PlanStep& b) {
  RC_ASSERT(a.allowed == b.allowed);
  RC_ASSERT(a.relaxed_fixed == b.relaxed_fixed);
  RC_ASSERT(a.relaxed_adjacency == b.relaxed_adjacency);
}

void assert_same(const std::vector<Option>& a, const std::vector<Option>& b) {
  RC_ASSERT(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    RC_ASSERT(a[i].unit == b[i].unit);
    RC_ASSERT(a[i].weight == b[i].weight);
    RC_ASSERT(a[i].targets == b[i].targets);
  }
}

// A random history of units: in order, out of order, with extra occurrences.
std::vector<UnitId> random_history(const Model& model, const Constraints& c) {
  const auto units = static_cast<UnitId>(model.units().size());
  auto length = *rc::gen::inRange<std::size_t>(0, c.instances().size() + 3);
  return *rc::gen::container<std::vector<UnitId>>(length,
                                                  rc::gen::inRange<UnitId>(0, units));
}

RC_GTEST_PROP(FastPlanner, PlansExactlyAsTheReferenceAfterAnyHistory, ()) {
  auto model = learn(*any_demonstrations());
  auto shared = test::constraints_of(*model, test::always_before());
  const Constraints& c = *shared;
  GeneralizePolicy policy(model, shared);
  ReferencePolicy reference(model, c, policy.warnings());
  RC_CLASSIFY(!c.fixed_positions().empty(), "fixed positions");
  RC_CLASSIFY(!policy.warnings().empty(), "constraints cannot all hold");
  RC_CLASSIFY(c.instances().size() > 8, "more than 8 instances");
  // A cursor moved along each history one unit at a time, and one made
  // afresh for each prefix, against the reference.
  for (int round = 0; round < 6; ++round) {
    std::vector<UnitId> history = random_history(*model, c);
    PolicyCursor running = policy.start();
    for (std::size_t length = 0; length <= history.size(); ++length) {
      std::vector<UnitId> prefix(history.begin(),
                                 history.begin() + static_cast<std::ptrdiff_t>(length));
      assert_same(progress_of(*model, c, prefix),
                  reference_progress_of(*model, c, prefix));
      assert_same(plan_next(*model, c, prefix), reference_plan_next(*model, c, prefix));
      PolicyCursor expected = cursor_after(reference, prefix);
      assert_same(running.options(), expected.options());
      assert_same(cursor_after(policy, prefix).options(), expected.options());
      RC_ASSERT(running.complete() == expected.complete());
      if (length < history.size()) running.advance(history[length]);
    }
  }
}

RC_GTEST_PROP(FastPlanner, WarnsExactlyAsTheReference, ()) {
  auto model = learn(*any_demonstrations());
  auto shared = test::constraints_of(*model, test::always_before());
  const Constraints& c = *shared;
  GeneralizePolicy policy(model, shared);
  PlanStep first = reference_plan_next(*model, c, {});
  RC_ASSERT(policy.warnings().size() ==
            static_cast<std::size_t>(first.relaxed_adjacency) +
                static_cast<std::size_t>(first.relaxed_fixed > 0));
}

// Sessions with and without random helpers, with the fast policy and with
// the reference, in lockstep: every proposal and the final state agree.
RC_GTEST_PROP(FastPlanner, RunsSessionsExactlyAsTheReference, ()) {
  auto model = learn(*any_demonstrations());
  auto policy = std::make_shared<GeneralizePolicy>(
      model, test::constraints_of(*model, test::always_before()));
  auto reference =
      std::make_shared<ReferencePolicy>(model, policy->constraints(), policy->warnings());
  const int helper_rate = *rc::gen::inRange(0, 4);  // 0: no helper
  for (int run = 0; run < 3; ++run) {
    auto seed = *rc::gen::arbitrary<std::uint64_t>();
    Session fast(model, policy, seed);
    Session slow(model, reference, seed);
    for (int guard = 0; fast.outcome() == Outcome::in_progress && guard < 200; ++guard) {
      auto proposal = fast.next();
      auto expected = slow.next();
      RC_ASSERT(proposal.has_value() == expected.has_value());
      bool helper = !fast.state().in_progress && helper_rate != 0 &&
                    *rc::gen::inRange(0, 2 * helper_rate) == 0;
      if (helper) {
        UnitId u =
            *rc::gen::inRange<UnitId>(0, static_cast<UnitId>(model->units().size()));
        const std::string& behavior = model->unit(u).members.front();
        Step step{behavior, model->allowed_amounts(behavior).front(), {}};
        fast.record(step, Actor::helper);
        slow.record(step, Actor::helper);
      } else {
        RC_ASSERT(proposal.has_value());
        RC_ASSERT(proposal->unit == expected->unit);
        RC_ASSERT(proposal->member == expected->member);
        RC_ASSERT(proposal->step.behavior == expected->step.behavior);
        RC_ASSERT(proposal->step.amount == expected->step.amount);
        fast.record(proposal->step, Actor::robot);
        slow.record(expected->step, Actor::robot);
      }
      RC_ASSERT(fast.outcome() == slow.outcome());
    }
    test::assert_same_state(fast.state(), slow.state());
  }
}

// The benchmark's task, smaller: whole executions agree seed by seed.
TEST(FastPlanner, GeneratedTaskExecutionsMatchTheReference) {
  GenerateOptions o;
  o.behaviors = 40;
  o.demonstrations = 60;
  auto model = learn(generated_text(TaskGenerator(o)));
  auto policy = std::make_shared<GeneralizePolicy>(
      model, test::constraints_of(*model, test::always_before()));
  auto reference =
      std::make_shared<ReferencePolicy>(model, policy->constraints(), policy->warnings());
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    SessionState a = execute(model, policy, seed);
    SessionState b = execute(model, reference, seed);
    EXPECT_EQ(a.history, b.history) << "seed " << seed;
    EXPECT_EQ(a.warnings, b.warnings) << "seed " << seed;
    EXPECT_EQ(a.outcome, Outcome::done);
  }
}

}  // namespace
}  // namespace precon
