#include "exec/generalize_policy.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <unordered_set>

#include "learn/unit_log.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"
#include "util/strings.hpp"

namespace precon {

namespace {

// The progress of an empty history.
Progress start_progress(const Model& model, const Constraints& c) {
  Progress p;
  p.done.assign(c.instances().size(), false);
  p.skipped.assign(c.instances().size(), false);
  p.started_at.assign(c.instances().size(), 0);
  p.occurrences.assign(model.units().size(), 0);
  for (InstanceId i = 0; i < c.instances().size(); ++i) {
    p.skipped[i] = !c.instance(i).planned;
    p.remaining += c.instance(i).planned ? 1 : 0;
  }
  return p;
}

// Marks an instance as no longer needed.
void skip(Progress& p, InstanceId i, std::vector<InstanceId>& settled) {
  if (p.skipped[i] || p.done[i]) return;
  p.skipped[i] = true;
  --p.remaining;
  settled.push_back(i);
}

// One more unit of the history; returns the instances it settles: the one
// it completes, if any, and the options of its choice it makes unneeded.
std::vector<InstanceId> advance_progress(Progress& p, const Model& model,
                                         const Constraints& c, UnitId u) {
  std::vector<InstanceId> settled;
  std::size_t k = ++p.occurrences.at(u);
  auto id = c.instance_of(u, k);
  if (id) {
    // instance_of gives each instance for one occurrence only.
    if (!p.skipped[*id]) --p.remaining;
    p.done[*id] = true;
    p.skipped[*id] = false;
    p.started_at[*id] = p.position;
    settled.push_back(*id);
    if (auto choice = c.instance(*id).choice) {
      for (InstanceId o : c.choices()[*choice].options) {
        if (o != *id) skip(p, o, settled);
      }
    }
  }
  p.position += model.unit(u).members.size();
  p.last = u;
  return settled;
}

}  // namespace

Progress progress_of(const Model& model, const Constraints& c,
                     const std::vector<UnitId>& history) {
  Progress p = start_progress(model, c);
  for (UnitId u : history) advance_progress(p, model, c, u);
  return p;
}

namespace {

// A set of instances, one bit each: the search's state is such a set, and
// words make testing, hashing and walking it cheap.
class InstanceSet {
 public:
  explicit InstanceSet(std::size_t n) : words_((n + 63) / 64, 0) {}

  [[nodiscard]] bool contains(InstanceId i) const {
    return (words_[i / 64] & bit(i)) != 0;
  }
  void insert(InstanceId i) { words_[i / 64] |= bit(i); }
  void erase(InstanceId i) { words_[i / 64] &= ~bit(i); }
  [[nodiscard]] const std::vector<std::uint64_t>& words() const { return words_; }

 private:
  static std::uint64_t bit(InstanceId i) { return std::uint64_t{1} << (i % 64); }
  std::vector<std::uint64_t> words_;
};

struct WordsHash {
  std::size_t operator()(const std::vector<std::uint64_t>& words) const {
    std::uint64_t h = 0x9E3779B97F4A7C15ULL;
    for (std::uint64_t w : words) h = (h ^ w) * 0x100000001B3ULL + (h >> 29);
    return static_cast<std::size_t>(h);
  }
};

// Depth-first search over the sets of remaining instances done so far, with
// a memo of the sets from which no completion exists. The position is a
// function of the set (the sizes add up), so (set, last unit) is the whole
// state: at most 2^m * units states for m remaining instances. Precedence
// alone never needs it (any topological order completes), so without live
// fixed positions or the adjacency rule every state succeeds on its first
// path; fixed positions make it a real search (filling the gap before a fixed
// instance exactly is a subset-sum problem when generalized behaviors have
// different sizes), pruned by counting what must and what can fit before each
// fixed instance.
//
// The answer for a first step is whether a completion exists, so how the
// search gets there is free: it keeps the set of instances whose predecessors
// are all done up to date move by move (instead of testing every pair), keeps
// the pruning sums the same way, and reuses the completions it has found: a
// step `a` that can start now also completes when a found completion, with
// `a` moved to the front, still keeps every fixed position and the adjacency
// rule (moving a ready step earlier never breaks a precedence).
class Search {
 public:
  Search(const Constraints& c, const Progress& progress,
         const std::vector<FixedPosition>& fixed, bool no_adjacent)
      : c_(c),
        no_adjacent_(no_adjacent),
        base_position_(progress.position),
        base_last_(progress.last),
        done_(c.instances().size()),
        ready_(c.instances().size()),
        position_(progress.position),
        last_(progress.last) {
    const std::size_t n = c.instances().size();
    size_.resize(n);
    unit_.resize(n);
    waiting_.assign(n, 0);
    fixed_at_.assign(n, 0);
    for (InstanceId i = 0; i < n; ++i) {
      size_[i] = c.size(i);
      unit_[i] = c.instance(i).unit;
      if (progress.done[i] || progress.skipped[i]) {
        done_.insert(i);
      } else {
        ++left_;
        remaining_size_ += size_[i];
      }
    }
    for (InstanceId i = 0; i < n; ++i) {
      for (InstanceId p : c.predecessors(i)) waiting_[i] += done_.contains(p) ? 0 : 1;
      if (!done_.contains(i) && waiting_[i] == 0) ready_.insert(i);
    }
    for (const auto& f : fixed) add_gap(f);
    path_.reserve(left_);
  }

  // The remaining instances that can start now and leave a completion, in
  // instance order.
  std::vector<InstanceId> allowed() {
    std::vector<InstanceId> out;
    for_each_ready([&](InstanceId a) {
      if (!can_start(a)) return;
      if (completes_with_first(a)) {
        out.push_back(a);
        return;
      }
      place(a);
      bool ok = feasible();
      undo(a, base_last_);
      if (ok) out.push_back(a);
    });
    return out;
  }

 private:
  // A fixed instance still to come, with what the pruning counts about it.
  struct Gap {
    InstanceId instance = 0;
    std::size_t position = 0;
    InstanceSet before;            // remaining instances that must precede it
    InstanceSet after;             // remaining instances that must follow it
    std::size_t needed = 0;        // sizes of `before` not done yet
    std::size_t forced_after = 0;  // sizes of `after` not done yet
  };

  void add_gap(const FixedPosition& f) {
    fixed_at_[f.instance] = f.position;
    Gap gap{f.instance, f.position, reach(f.instance, true), reach(f.instance, false)};
    for (InstanceId i = 0; i < size_.size(); ++i) {
      if (gap.before.contains(i)) gap.needed += size_[i];
      if (gap.after.contains(i)) gap.forced_after += size_[i];
    }
    gaps_.push_back(std::move(gap));
  }

  // The remaining instances that must come before (or after) `from`, through
  // precedence among the remaining instances only; `from` itself excluded.
  InstanceSet reach(InstanceId from, bool backwards) const {
    InstanceSet seen(size_.size());
    std::vector<InstanceId> stack{from};
    while (!stack.empty()) {
      InstanceId x = stack.back();
      stack.pop_back();
      for (InstanceId y : backwards ? c_.predecessors(x) : c_.successors(x)) {
        if (done_.contains(y) || seen.contains(y)) continue;
        seen.insert(y);
        stack.push_back(y);
      }
    }
    seen.erase(from);
    return seen;
  }

  // Calls f on each ready instance, ascending. f may place and undo moves:
  // each word is read once and the set is the same again after f returns.
  template <typename F>
  void for_each_ready(F f) {
    for (std::size_t w = 0; w < ready_.words().size(); ++w) {
      for (std::uint64_t bits = ready_.words()[w]; bits != 0; bits &= bits - 1) {
        f(static_cast<InstanceId>(w * 64 +
                                  static_cast<std::size_t>(std::countr_zero(bits))));
      }
    }
  }

  // `a` is ready (its predecessors are done); may it start here?
  [[nodiscard]] bool can_start(InstanceId a) const {
    if (no_adjacent_ && last_ == unit_[a]) return false;
    if (fixed_at_[a] != 0 && fixed_at_[a] != position_) return false;
    // Starting a must not cover another fixed instance's position.
    for (const Gap& g : gaps_) {
      if (g.instance == a || done_.contains(g.instance)) continue;
      if (g.position >= position_ && g.position < position_ + size_[a]) return false;
    }
    return true;
  }

  void place(InstanceId a) {
    done_.insert(a);
    ready_.erase(a);
    for (InstanceId s : c_.successors(a)) {
      if (--waiting_[s] == 0 && !done_.contains(s)) ready_.insert(s);
    }
    for (Gap& g : gaps_) {
      if (g.before.contains(a)) g.needed -= size_[a];
      if (g.after.contains(a)) g.forced_after -= size_[a];
    }
    position_ += size_[a];
    remaining_size_ -= size_[a];
    last_ = unit_[a];
    --left_;
    path_.push_back(a);
  }

  void undo(InstanceId a, std::optional<UnitId> last) {
    path_.pop_back();
    ++left_;
    last_ = last;
    remaining_size_ += size_[a];
    position_ -= size_[a];
    for (Gap& g : gaps_) {
      if (g.before.contains(a)) g.needed += size_[a];
      if (g.after.contains(a)) g.forced_after += size_[a];
    }
    for (InstanceId s : c_.successors(a)) {
      if (waiting_[s]++ == 0 && !done_.contains(s)) ready_.erase(s);
    }
    done_.erase(a);
    ready_.insert(a);
  }

  // Quick necessary conditions for each fixed instance still to come.
  [[nodiscard]] bool hopeless() const {
    for (const Gap& g : gaps_) {
      if (done_.contains(g.instance)) continue;
      if (g.position < position_) return true;
      std::size_t gap = g.position - position_;
      // What is not forced after the fixed instance, apart from itself.
      std::size_t available = remaining_size_ - size_[g.instance] - g.forced_after;
      if (g.needed > gap || available < gap) return true;
    }
    return false;
  }

  [[nodiscard]] std::vector<std::uint64_t> key() const {
    std::vector<std::uint64_t> k = done_.words();
    k.push_back(no_adjacent_ && last_ ? *last_ + 1 : 0);
    return k;
  }

  bool feasible() {
    if (left_ == 0) {
      completions_.push_back(path_);
      return true;
    }
    if (hopeless()) return false;
    if (!failed_.empty() && failed_.count(key()) != 0) return false;
    const std::optional<UnitId> last = last_;
    bool ok = false;
    for_each_ready([&](InstanceId a) {
      if (ok || !can_start(a)) return;
      place(a);
      ok = feasible();
      undo(a, last);
    });
    if (!ok) failed_.insert(key());
    return ok;
  }

  // Whether a completion found so far, with `a` moved to its front, is
  // still one: every fixed instance at its position, no unit back to back.
  [[nodiscard]] bool completes_with_first(InstanceId a) const {
    for (const auto& completion : completions_) {
      std::size_t position = base_position_;
      std::optional<UnitId> last = base_last_;
      auto keeps = [&](InstanceId i) {
        if (no_adjacent_ && last == unit_[i]) return false;
        if (fixed_at_[i] != 0 && fixed_at_[i] != position) return false;
        position += size_[i];
        last = unit_[i];
        return true;
      };
      bool ok = keeps(a);
      for (std::size_t k = 0; k < completion.size() && ok; ++k) {
        if (completion[k] != a) ok = keeps(completion[k]);
      }
      if (ok) return true;
    }
    return false;
  }

  const Constraints& c_;
  bool no_adjacent_;
  std::size_t base_position_;
  std::optional<UnitId> base_last_;
  std::vector<std::size_t> size_;      // per instance
  std::vector<UnitId> unit_;           // per instance
  std::vector<std::size_t> fixed_at_;  // per instance: its kept position, 0 if none
  std::vector<Gap> gaps_;              // the kept fixed positions
  // The state: what is done (before the search or by it), and what follows.
  InstanceSet done_;
  InstanceSet ready_;                 // not done, every predecessor done
  std::vector<std::size_t> waiting_;  // per instance: predecessors not done
  std::size_t position_;
  std::optional<UnitId> last_;
  std::size_t left_ = 0;            // remaining instances not done
  std::size_t remaining_size_ = 0;  // their sizes
  std::vector<InstanceId> path_;    // placed by the search, in order
  std::vector<std::vector<InstanceId>> completions_;
  std::unordered_set<std::vector<std::uint64_t>, WordsHash> failed_;
};

// The fixed positions still ahead of the history, earliest first.
std::vector<FixedPosition> live_fixed(const Constraints& c, const Progress& progress) {
  std::vector<FixedPosition> out;
  for (const auto& f : c.fixed_positions()) {
    if (!progress.done[f.instance] && !progress.skipped[f.instance] &&
        f.position >= progress.position)
      out.push_back(f);
  }
  std::sort(out.begin(), out.end(), [](const FixedPosition& a, const FixedPosition& b) {
    return a.position < b.position;
  });
  return out;
}

// The instances allowed after a history whose progress this is (plan_next).
PlanStep plan_from(const Constraints& c, const Progress& progress) {
  PlanStep out;
  if (progress.complete()) return out;
  std::vector<FixedPosition> fixed = live_fixed(c, progress);
  // Relax only as far as needed: first the adjacency rule, then the latest
  // fixed positions one by one. Precedence alone always has a completion.
  for (std::size_t keep = fixed.size() + 1; keep-- > 0;) {
    std::vector<FixedPosition> kept(fixed.begin(),
                                    fixed.begin() + static_cast<std::ptrdiff_t>(keep));
    for (bool no_adjacent : {true, false}) {
      out.allowed = Search(c, progress, kept, no_adjacent).allowed();
      if (!out.allowed.empty()) {
        out.relaxed_fixed = fixed.size() - keep;
        out.relaxed_adjacency = !no_adjacent;
        return out;
      }
    }
  }
  throw InternalError("the precedence relation has no completion");
}

}  // namespace

PlanStep plan_next(const Model& model, const Constraints& c,
                   const std::vector<UnitId>& history) {
  return plan_from(c, progress_of(model, c, history));
}

namespace {

// broken_by for a history whose progress this is.
std::string broken_after(const Model& model, const Constraints& c,
                         const Progress& progress, UnitId unit) {
  std::size_t k = progress.occurrences.at(unit) + 1;
  auto id = c.instance_of(unit, k);
  const std::string& name = model.unit(unit).id;
  std::vector<std::string> reasons;
  if (!id) {
    reasons.push_back(name + " done at most " + times_word(c.max_count(unit)) +
                      " in the demonstrations (this is the " + ordinal(k) + " time)");
  }
  for (InstanceId x = 0; x < c.instances().size() && id; ++x) {
    if (!progress.done[x] && !progress.skipped[x] && x != *id && c.precedes(x, *id))
      reasons.push_back(c.instance(x).id + " before " + c.instance(*id).id);
  }
  // An optional instance the plan left out, done after what it must precede.
  for (InstanceId y = 0; y < c.instances().size() && id; ++y) {
    if (progress.done[y] && y != *id && c.precedes(*id, y))
      reasons.push_back(c.instance(*id).id + " before " + c.instance(y).id);
  }
  if (auto p = id ? c.fixed_position(*id) : std::nullopt; p && *p != progress.position) {
    reasons.push_back(c.instance(*id).id + " always " + ordinal(*p));
  }
  const std::size_t size = model.unit(unit).members.size();
  for (const auto& f : live_fixed(c, progress)) {
    if (f.instance != id && f.position < progress.position + size)
      reasons.push_back(c.instance(f.instance).id + " always " + ordinal(f.position));
  }
  return join(reasons, "; ");
}

}  // namespace

std::string broken_by(const Model& model, const Constraints& c,
                      const std::vector<UnitId>& history, UnitId unit) {
  return broken_after(model, c, progress_of(model, c, history), unit);
}

namespace {

// The fixed positions a plan from `progress` gives up: the latest
// `plan.relaxed_fixed` of those still ahead.
std::vector<InstanceId> given_up(const Constraints& c, const Progress& progress,
                                 const PlanStep& plan) {
  std::vector<FixedPosition> fixed = live_fixed(c, progress);
  std::vector<InstanceId> out;
  for (std::size_t k = fixed.size() - plan.relaxed_fixed; k < fixed.size(); ++k)
    out.push_back(fixed[k].instance);
  return out;
}

// The units whose occurrences still to do outnumber what is left to keep them
// apart (each needs another unit between two of its occurrences, and before
// the first when it was the last done).
std::vector<UnitId> crowded_units(const Model& model, const Constraints& c,
                                  const Progress& progress) {
  std::vector<std::size_t> left(model.units().size(), 0);
  std::size_t all = 0;
  for (InstanceId i = 0; i < c.instances().size(); ++i) {
    if (progress.done[i] || progress.skipped[i]) continue;
    ++left[c.instance(i).unit];
    ++all;
  }
  std::vector<UnitId> out;
  for (UnitId u = 0; u < left.size(); ++u) {
    if (left[u] == 0) continue;
    const std::size_t separators = left[u] - (progress.last == u ? 0 : 1);
    if (separators > all - left[u]) out.push_back(u);
  }
  return out;
}

// unreachable_by for a history whose progress this is.
std::string unreachable_after(const Model& model, const Constraints& c,
                              const Progress& progress, UnitId unit) {
  auto twice = [](const std::string& who) {
    return "the rule that " + who + " is never done twice in a row";
  };
  if (progress.last == unit) return twice(model.unit(unit).id);
  Progress after = progress;
  advance_progress(after, model, c, unit);
  if (after.complete()) return {};
  // Only what the step costs: what the plan had given up already is not its
  // doing.
  const PlanStep now = plan_from(c, progress);
  const PlanStep then = plan_from(c, after);
  std::vector<std::string> reasons;
  const std::vector<InstanceId> lost = given_up(c, progress, now);
  for (InstanceId i : given_up(c, after, then)) {
    if (std::find(lost.begin(), lost.end(), i) != lost.end()) continue;
    reasons.push_back(c.instance(i).id + " always " + ordinal(*c.fixed_position(i)) +
                      " (out of reach after it)");
  }
  if (then.relaxed_adjacency && !now.relaxed_adjacency) {
    std::vector<std::string> names;
    for (UnitId u : crowded_units(model, c, after)) names.push_back(model.unit(u).id);
    reasons.push_back((names.empty() ? "the rule that no step is done twice in a row"
                                     : twice(join(names, ", "))) +
                      " (what is left cannot keep its occurrences apart)");
  }
  return join(reasons, "; ");
}

}  // namespace

std::string unreachable_by(const Model& model, const Constraints& c,
                           const std::vector<UnitId>& history, UnitId unit) {
  return unreachable_after(model, c, progress_of(model, c, history), unit);
}

// Where one execution stands against the constraint model. Besides the
// progress it keeps, per demonstration, the index of its first instance not
// done, and per instance the demonstrations whose first instance not done it
// is (its votes). Instances only become done as the history grows, so a
// demonstration moves on only when the instance it waits at is done: a whole
// execution moves each demonstration along once.
class GeneralizePolicy::Cursor : public PolicyCursor::State {
 public:
  Cursor(std::shared_ptr<const Model> model, std::shared_ptr<const Constraints> c,
         std::shared_ptr<const std::vector<bool>> open)
      : model_(std::move(model)),
        c_(std::move(c)),
        open_(std::move(open)),
        progress_(start_progress(*model_, *c_)),
        cursor_(c_->demonstrations().size(), 0),
        waiting_at_(c_->instances().size()) {
    const auto& demos = c_->demonstrations();
    for (std::size_t d = 0; d < demos.size(); ++d) {
      std::size_t& at = cursor_[d];
      while (at < demos[d].size() && settled(demos[d][at])) ++at;
      if (at < demos[d].size()) waiting_at_[demos[d][at]].push_back(d);
    }
  }

  [[nodiscard]] std::unique_ptr<State> clone() const override {
    return std::make_unique<Cursor>(*this);
  }

  void advance(UnitId unit) override {
    for (InstanceId i : advance_progress(progress_, *model_, *c_, unit)) move_on(i);
  }

  [[nodiscard]] std::vector<Option> options() const override {
    PlanStep plan = plan_from(*c_, progress_);
    std::vector<Option> out;
    out.reserve(plan.allowed.size());
    for (InstanceId i : plan.allowed) {
      const Instance& instance = c_->instance(i);
      // Each demonstration votes for its first instance not yet done, so that
      // with nothing to enforce the execution still looks like them.
      out.push_back(Option{instance.unit, waiting_at_[i].size(), instance.totals});
    }
    add_open(plan, out);
    std::sort(out.begin(), out.end(),
              [](const Option& a, const Option& b) { return a.unit < b.unit; });
    return out;
  }

  [[nodiscard]] bool complete() const override { return progress_.complete(); }
  [[nodiscard]] bool carries_on() const override { return true; }

  // A helper's out-of-order step: accepted, with what it broke.
  [[nodiscard]] std::optional<Unplanned> unplanned(UnitId unit) const override {
    std::string broken = broken_after(*model_, *c_, progress_, unit);
    std::size_t k = progress_.occurrences.at(unit) + 1;
    auto id = c_->instance_of(unit, k);
    if (id && progress_.skipped[*id]) {
      // Left out of the plan: an optional step most demonstrations do
      // without (that breaks nothing), or an option of a choice already made.
      std::string choice = choice_made(*id);
      if (!choice.empty()) broken += (broken.empty() ? "" : "; ") + choice;
    } else if (broken.empty()) {
      // Allowed on its own, yet it leaves a learned rule unreachable.
      broken = unreachable_after(*model_, *c_, progress_, unit);
    }
    if (!id) id = c_->instance_of(unit, c_->max_count(unit));
    std::vector<Amount> targets;
    if (id) targets = c_->instance(*id).totals;
    return Unplanned{Option{unit, 0, targets}, std::move(broken)};
  }

 private:
  // The other options of each open choice whose planned option `plan`
  // allows (the choice is not made yet: its other options are skipped, not
  // done), each where the plan with it planned instead would start it now:
  // the world decides among them when the step is next (Session::next).
  void add_open(const PlanStep& plan, std::vector<Option>& out) const {
    for (InstanceId i : plan.allowed) {
      auto choice = c_->instance(i).choice;
      if (!choice || !(*open_)[*choice]) continue;
      for (InstanceId o : c_->choices()[*choice].options) {
        if (o == i || progress_.done[o] || !progress_.skipped[o]) continue;
        Progress swapped = progress_;
        swapped.skipped[i] = true;
        swapped.skipped[o] = false;
        const PlanStep then = plan_from(*c_, swapped);
        if (std::find(then.allowed.begin(), then.allowed.end(), o) == then.allowed.end())
          continue;
        const Instance& instance = c_->instance(o);
        out.push_back(
            Option{instance.unit, waiting_at_[o].size(), instance.totals, true});
      }
    }
  }

  // "L or M (L was done; ...)" when `i` is an option of a choice another
  // option of which was done; empty otherwise.
  [[nodiscard]] std::string choice_made(InstanceId i) const {
    auto choice = c_->instance(i).choice;
    if (!choice) return {};
    for (InstanceId o : c_->choices()[*choice].options) {
      if (o != i && progress_.done[o]) {
        return c_->describe(c_->choices()[*choice]) + " (" + c_->instance(o).id +
               " was done; each demonstration does one of them)";
      }
    }
    return {};
  }

  // Done, or not needed: a demonstration no longer waits for it.
  [[nodiscard]] bool settled(InstanceId i) const {
    return progress_.done[i] || progress_.skipped[i];
  }

  // The demonstrations waiting at an instance just settled move on.
  void move_on(InstanceId instance) {
    const auto& demos = c_->demonstrations();
    for (std::size_t d : waiting_at_[instance]) {
      std::size_t& at = cursor_[d];
      while (at < demos[d].size() && settled(demos[d][at])) ++at;
      if (at < demos[d].size()) waiting_at_[demos[d][at]].push_back(d);
    }
    waiting_at_[instance].clear();
  }

  std::shared_ptr<const Model> model_;
  std::shared_ptr<const Constraints> c_;
  std::shared_ptr<const std::vector<bool>> open_;  // per choice: kept open
  Progress progress_;
  std::vector<std::size_t> cursor_;                   // per demonstration
  std::vector<std::vector<std::size_t>> waiting_at_;  // per instance
};

namespace {

// Per choice of the constraint model: whether two or more of its options
// start with behaviors of one learned behavior choice (its options).
std::vector<bool> open_choices_of(const Model& model, const Constraints& c,
                                  const std::vector<std::vector<std::string>>& learned) {
  std::vector<bool> out(c.choices().size(), false);
  for (std::size_t k = 0; k < c.choices().size(); ++k) {
    for (const auto& options : learned) {
      std::size_t among = 0;
      for (InstanceId o : c.choices()[k].options) {
        const std::string& first = model.unit(c.instance(o).unit).members.front();
        among +=
            std::find(options.begin(), options.end(), first) != options.end() ? 1 : 0;
      }
      if (among >= 2) out[k] = true;
    }
  }
  return out;
}

}  // namespace

GeneralizePolicy::GeneralizePolicy(
    std::shared_ptr<const Model> model, std::shared_ptr<const Constraints> constraints,
    const std::vector<std::vector<std::string>>& open_choices)
    : Policy(std::move(model)),
      constraints_(std::move(constraints)),
      open_(open_choices_of(*this->model(), *constraints_, open_choices)),
      start_(std::make_unique<Cursor>(this->model(), constraints_,
                                      std::make_shared<const std::vector<bool>>(open_))) {
  // The search is exhaustive: if the first step needs a relaxation, no order
  // obeys every constraint, and the user should hear it before the robot starts.
  PlanStep first = plan_next(*this->model(), *constraints_, {});
  if (first.relaxed_adjacency) {
    warnings_.push_back(
        "the demonstrations disagree too much for every learned constraint to hold: two "
        "instances of one behavior must be done back to back (they read as one step)");
  }
  if (first.relaxed_fixed > 0) {
    warnings_.push_back(
        "the demonstrations disagree too much for every learned constraint "
        "to hold: " +
        std::to_string(first.relaxed_fixed) + " fixed position(s) cannot be kept");
  }
}

GeneralizePolicy::~GeneralizePolicy() = default;

PolicyCursor GeneralizePolicy::start() const { return PolicyCursor(start_->clone()); }

}  // namespace precon
