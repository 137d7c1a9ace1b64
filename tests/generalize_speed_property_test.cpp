// The fast generalize planner (bitset search, reused completions, a memo of
// the last history) against the planner it replaced, kept here word for word
// as the reference: same allowed steps, same relaxations, same options and
// votes, same sessions, whatever the demonstrations and the history.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <unordered_set>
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

// ---- the reference: the planner before the speed-up ------------------------

Progress reference_progress_of(const Model& model, const Constraints& c,
                               const std::vector<UnitId>& history) {
  Progress p;
  p.done.assign(c.instances().size(), false);
  p.started_at.assign(c.instances().size(), 0);
  p.occurrences.assign(model.units().size(), 0);
  for (UnitId u : history) {
    std::size_t k = ++p.occurrences.at(u);
    if (auto id = c.instance_of(u, k)) {
      p.done[*id] = true;
      p.started_at[*id] = p.position;
    }
    p.position += model.unit(u).members.size();
  }
  if (!history.empty()) p.last = history.back();
  // What the plan does not need counts as done here: the unplanned
  // instances, and the other options of a choice the history made.
  std::vector<bool> needless(c.instances().size(), false);
  for (InstanceId i = 0; i < c.instances().size(); ++i)
    needless[i] = !c.instance(i).planned;
  for (const auto& choice : c.choices()) {
    for (InstanceId o : choice.options) {
      if (!p.done[o]) continue;
      for (InstanceId other : choice.options) needless[other] = other != o;
    }
  }
  for (InstanceId i = 0; i < c.instances().size(); ++i) {
    if (needless[i]) p.done[i] = true;
  }
  p.skipped.assign(c.instances().size(), false);
  p.remaining = static_cast<std::size_t>(std::count(p.done.begin(), p.done.end(), false));
  return p;
}

class ReferenceSearch {
 public:
  ReferenceSearch(const Constraints& c, const Progress& progress,
                  const std::vector<FixedPosition>& fixed, bool no_adjacent)
      : no_adjacent_(no_adjacent),
        base_position_(progress.position),
        base_last_(progress.last) {
    for (InstanceId i = 0; i < c.instances().size(); ++i) {
      if (progress.done[i]) continue;
      local_.push_back(i);
      size_.push_back(c.size(i));
      unit_.push_back(c.instance(i).unit);
    }
    const std::size_t m = local_.size();
    fixed_.assign(m, 0);
    for (const auto& f : fixed) {
      for (std::size_t a = 0; a < m; ++a) {
        if (local_[a] == f.instance) fixed_[a] = f.position;
      }
    }
    before_.assign(m, std::vector<bool>(m, false));
    for (std::size_t a = 0; a < m; ++a) {
      for (std::size_t b = 0; b < m; ++b) {
        if (a != b && c.precedes(local_[a], local_[b])) before_[b][a] = true;
      }
    }
    for (std::size_t k = 0; k < m; ++k) {
      for (std::size_t b = 0; b < m; ++b) {
        if (!before_[b][k]) continue;
        for (std::size_t a = 0; a < m; ++a) {
          if (before_[k][a]) before_[b][a] = true;
        }
      }
    }
  }

  std::vector<InstanceId> allowed() {
    std::vector<bool> mask(local_.size(), false);
    std::vector<InstanceId> out;
    for (std::size_t a = 0; a < local_.size(); ++a) {
      if (!can_start(mask, base_position_, base_last_, a)) continue;
      mask[a] = true;
      if (feasible(mask, base_position_ + size_[a], unit_[a], local_.size() - 1))
        out.push_back(local_[a]);
      mask[a] = false;
    }
    return out;
  }

 private:
  bool can_start(const std::vector<bool>& mask, std::size_t position,
                 std::optional<UnitId> last, std::size_t a) const {
    if (mask[a]) return false;
    if (no_adjacent_ && last == unit_[a]) return false;
    for (std::size_t b = 0; b < local_.size(); ++b) {
      if (before_[a][b] && !mask[b]) return false;
    }
    if (fixed_[a] != 0 && fixed_[a] != position) return false;
    for (std::size_t b = 0; b < local_.size(); ++b) {
      if (b == a || mask[b] || fixed_[b] == 0) continue;
      if (fixed_[b] >= position && fixed_[b] < position + size_[a]) return false;
    }
    return true;
  }

  bool hopeless(const std::vector<bool>& mask, std::size_t position) const {
    for (std::size_t j = 0; j < local_.size(); ++j) {
      if (mask[j] || fixed_[j] == 0) continue;
      if (fixed_[j] < position) return true;
      std::size_t gap = fixed_[j] - position;
      std::size_t needed = 0;
      std::size_t available = 0;
      for (std::size_t a = 0; a < local_.size(); ++a) {
        if (mask[a] || a == j) continue;
        if (before_[j][a]) needed += size_[a];
        if (!before_[a][j]) available += size_[a];
      }
      if (needed > gap || available < gap) return true;
    }
    return false;
  }

  std::string key(const std::vector<bool>& mask, std::optional<UnitId> last) const {
    std::string k((mask.size() + 7) / 8 + sizeof(UnitId) + 1, '\0');
    for (std::size_t a = 0; a < mask.size(); ++a) {
      if (mask[a]) k[a / 8] = static_cast<char>(k[a / 8] | (1 << (a % 8)));
    }
    if (no_adjacent_ && last) {
      std::size_t at = (mask.size() + 7) / 8;
      k[at] = 1;
      for (std::size_t b = 0; b < sizeof(UnitId); ++b)
        k[at + 1 + b] = static_cast<char>((*last >> (8 * b)) & 0xFF);
    }
    return k;
  }

  bool feasible(std::vector<bool>& mask, std::size_t position, std::optional<UnitId> last,
                std::size_t left) {
    if (left == 0) return true;
    if (hopeless(mask, position)) return false;
    std::string k = key(mask, last);
    if (failed_.count(k) != 0) return false;
    for (std::size_t a = 0; a < local_.size(); ++a) {
      if (!can_start(mask, position, last, a)) continue;
      mask[a] = true;
      bool ok = feasible(mask, position + size_[a], unit_[a], left - 1);
      mask[a] = false;
      if (ok) return true;
    }
    failed_.insert(std::move(k));
    return false;
  }

  bool no_adjacent_;
  std::size_t base_position_;
  std::optional<UnitId> base_last_;
  std::vector<InstanceId> local_;
  std::vector<std::size_t> size_;
  std::vector<UnitId> unit_;
  std::vector<std::size_t> fixed_;
  std::vector<std::vector<bool>> before_;
  std::unordered_set<std::string> failed_;
};

std::vector<FixedPosition> reference_live_fixed(const Constraints& c,
                                                const Progress& progress) {
  std::vector<FixedPosition> out;
  for (const auto& f : c.fixed_positions()) {
    if (!progress.done[f.instance] && f.position >= progress.position) out.push_back(f);
  }
  std::sort(out.begin(), out.end(), [](const FixedPosition& a, const FixedPosition& b) {
    return a.position < b.position;
  });
  return out;
}

PlanStep reference_plan_next(const Model& model, const Constraints& c,
                             const std::vector<UnitId>& history) {
  PlanStep out;
  Progress progress = reference_progress_of(model, c, history);
  if (progress.complete()) return out;
  std::vector<FixedPosition> fixed = reference_live_fixed(c, progress);
  for (std::size_t keep = fixed.size() + 1; keep-- > 0;) {
    std::vector<FixedPosition> kept(fixed.begin(),
                                    fixed.begin() + static_cast<std::ptrdiff_t>(keep));
    for (bool no_adjacent : {true, false}) {
      out.allowed = ReferenceSearch(c, progress, kept, no_adjacent).allowed();
      if (!out.allowed.empty()) {
        out.relaxed_fixed = fixed.size() - keep;
        out.relaxed_adjacency = !no_adjacent;
        return out;
      }
    }
  }
  throw InternalError("the precedence relation has no completion");
}

// GeneralizePolicy as it was: everything recomputed from the whole history,
// which the reference cursor keeps.
class ReferenceCursor : public PolicyCursor::State {
 public:
  ReferenceCursor(std::shared_ptr<const Model> model,
                  std::shared_ptr<const Constraints> constraints)
      : model_(std::move(model)), c_(std::move(constraints)) {}

  [[nodiscard]] std::unique_ptr<State> clone() const override {
    return std::make_unique<ReferenceCursor>(*this);
  }
  void advance(UnitId unit) override { history_.push_back(unit); }
  [[nodiscard]] std::vector<Option> options() const override {
    PlanStep plan = reference_plan_next(*model_, *c_, history_);
    Progress progress = reference_progress_of(*model_, *c_, history_);
    std::vector<std::size_t> votes(c_->instances().size(), 0);
    for (std::size_t d = 0; d < c_->demonstrations().size(); ++d) {
      for (InstanceId i : c_->demonstrations()[d]) {
        if (!progress.done[i]) {
          ++votes[i];
          break;
        }
      }
    }
    std::vector<Option> out;
    for (InstanceId i : plan.allowed) {
      const Instance& instance = c_->instance(i);
      out.push_back(Option{instance.unit, votes[i], instance.totals});
    }
    std::sort(out.begin(), out.end(),
              [](const Option& a, const Option& b) { return a.unit < b.unit; });
    return out;
  }
  [[nodiscard]] bool carries_on() const override { return true; }
  [[nodiscard]] bool complete() const override {
    return reference_progress_of(*model_, *c_, history_).complete();
  }
  [[nodiscard]] std::optional<Unplanned> unplanned(UnitId unit) const override {
    std::string broken = broken_by(*model_, *c_, history_, unit);
    auto progress = reference_progress_of(*model_, *c_, history_);
    auto next = c_->instance_of(unit, progress.occurrences.at(unit) + 1);
    // The instances the history did (progress.done also holds the needless).
    std::set<InstanceId> did;
    std::map<UnitId, std::size_t> times;
    for (UnitId u : history_) {
      if (auto id = c_->instance_of(u, ++times[u])) did.insert(*id);
    }
    auto choice = next ? c_->instance(*next).choice : std::nullopt;
    auto made = [&](InstanceId o) { return o != *next && did.count(o) != 0; };
    bool chosen = choice && std::any_of(c_->choices()[*choice].options.begin(),
                                        c_->choices()[*choice].options.end(), made);
    if (next && (!c_->instance(*next).planned || chosen)) {
      // Not planned: nothing more is broken, unless a choice was made.
      for (InstanceId o :
           chosen ? c_->choices()[*choice].options : std::vector<InstanceId>{}) {
        if (!made(o)) continue;
        broken += (broken.empty() ? "" : "; ") + c_->describe(c_->choices()[*choice]) +
                  " (" + c_->instance(o).id +
                  " was done; each demonstration does one of them)";
        break;
      }
    } else if (broken.empty()) {
      broken = unreachable_by(*model_, *c_, history_, unit);
    }
    std::size_t k = progress.occurrences.at(unit) + 1;
    auto id = c_->instance_of(unit, k);
    if (!id) id = c_->instance_of(unit, c_->max_count(unit));
    std::vector<Amount> targets;
    if (id) targets = c_->instance(*id).totals;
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
