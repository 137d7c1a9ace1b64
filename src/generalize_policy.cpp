#include "precon/generalize_policy.hpp"

#include <algorithm>
#include <unordered_set>

#include "precon/error.hpp"

namespace precon {

Progress progress_of(const Model& model, const Constraints& c,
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
  p.remaining = static_cast<std::size_t>(std::count(p.done.begin(), p.done.end(), false));
  return p;
}

namespace {

// Depth-first search over the sets of remaining instances done so far, with
// a memo of the sets from which no completion exists. The position is a
// function of the set (the sizes add up), so (set, last unit) is the whole
// state: at most 2^m * units states for m remaining instances, each tried
// with m successors. Precedence alone never needs it (any topological order
// completes), so without live fixed positions or the adjacency rule every
// state succeeds on its first path; fixed positions make it a real search
// (filling the gap before a fixed instance exactly is a subset-sum problem
// when generalized behaviors have different sizes), pruned by counting what
// must and what can fit before each fixed instance.
class Search {
 public:
  Search(const Constraints& c, const Progress& progress,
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
    // before_[b][a]: a must come before b, through live precedence among the
    // remaining instances (closed transitively).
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

  // The remaining instances that can start now and leave a completion.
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
    // Starting a must not cover another fixed instance's position.
    for (std::size_t b = 0; b < local_.size(); ++b) {
      if (b == a || mask[b] || fixed_[b] == 0) continue;
      if (fixed_[b] >= position && fixed_[b] < position + size_[a]) return false;
    }
    return true;
  }

  // Quick necessary conditions for each fixed instance still to come.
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
        if (!before_[a][j]) available += size_[a];  // not forced after j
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
  std::vector<std::size_t> fixed_;  // 0: not fixed
  std::vector<std::vector<bool>> before_;
  std::unordered_set<std::string> failed_;
};

// The fixed positions still ahead of the history, earliest first.
std::vector<FixedPosition> live_fixed(const Constraints& c, const Progress& progress) {
  std::vector<FixedPosition> out;
  for (const auto& f : c.fixed_positions()) {
    if (!progress.done[f.instance] && f.position >= progress.position) out.push_back(f);
  }
  std::sort(out.begin(), out.end(), [](const FixedPosition& a, const FixedPosition& b) {
    return a.position < b.position;
  });
  return out;
}

std::string join(const std::vector<std::string>& parts, const std::string& separator) {
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : separator) + p;
  return out;
}

}  // namespace

PlanStep plan_next(const Model& model, const Constraints& c,
                   const std::vector<UnitId>& history) {
  PlanStep out;
  Progress progress = progress_of(model, c, history);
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
  throw Error("internal: the precedence relation has no completion");
}

std::string broken_by(const Model& model, const Constraints& c,
                      const std::vector<UnitId>& history, UnitId unit) {
  Progress progress = progress_of(model, c, history);
  std::size_t k = progress.occurrences.at(unit) + 1;
  auto id = c.instance_of(unit, k);
  const std::string& name = model.unit(unit).id;
  std::vector<std::string> reasons;
  if (!id) {
    reasons.push_back(name + " done " + detail::times_word(c.count(unit)) +
                      " in the demonstrations (this is the " + detail::ordinal(k) +
                      " time)");
  }
  for (InstanceId x = 0; x < c.instances().size() && id; ++x) {
    if (!progress.done[x] && x != *id && c.precedes(x, *id))
      reasons.push_back(c.instance(x).id + " before " + c.instance(*id).id);
  }
  if (auto p = id ? c.fixed_position(*id) : std::nullopt; p && *p != progress.position) {
    reasons.push_back(c.instance(*id).id + " always " + detail::ordinal(*p));
  }
  const std::size_t size = model.unit(unit).members.size();
  for (const auto& f : live_fixed(c, progress)) {
    if (f.instance != id && f.position < progress.position + size)
      reasons.push_back(c.instance(f.instance).id + " always " +
                        detail::ordinal(f.position));
  }
  return join(reasons, "; ");
}

GeneralizePolicy::GeneralizePolicy(std::shared_ptr<const Model> model,
                                   const ConstraintOptions& options)
    : model_(std::move(model)) {
  if (!model_) throw Error("the generalize policy needs a model");
  constraints_ = Constraints::learn(*model_, options);
  // The search is exhaustive: if the first step needs a relaxation, no order
  // obeys every constraint, and the user should hear it before the robot starts.
  PlanStep first = plan_next(*model_, constraints_, {});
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

std::vector<Option> GeneralizePolicy::options(const std::vector<UnitId>& history) const {
  PlanStep plan = plan_next(*model_, constraints_, history);
  Progress progress = progress_of(*model_, constraints_, history);
  // Each demonstration votes for its first instance not yet done, so that
  // with nothing to enforce the execution still looks like them.
  std::vector<std::size_t> votes(constraints_.instances().size(), 0);
  for (const auto& demo : constraints_.demonstrations()) {
    for (InstanceId i : demo) {
      if (!progress.done[i]) {
        ++votes[i];
        break;
      }
    }
  }
  std::vector<Option> out;
  for (InstanceId i : plan.allowed) {
    const Instance& instance = constraints_.instance(i);
    out.push_back(Option{instance.unit, votes[i], instance.totals});
  }
  std::sort(out.begin(), out.end(),
            [](const Option& a, const Option& b) { return a.unit < b.unit; });
  return out;
}

bool GeneralizePolicy::complete(const std::vector<UnitId>& history) const {
  return progress_of(*model_, constraints_, history).complete();
}

std::optional<Option> GeneralizePolicy::unplanned(UnitId unit,
                                                  const std::vector<UnitId>& history,
                                                  std::string& broken) const {
  broken = broken_by(*model_, constraints_, history, unit);
  if (broken.empty()) {
    // Allowed on its own, yet it leaves a learned rule unreachable.
    auto progress = progress_of(*model_, constraints_, history);
    std::vector<std::string> ahead;
    for (const auto& f : live_fixed(constraints_, progress)) {
      ahead.push_back(constraints_.instance(f.instance).id + " always " +
                      detail::ordinal(f.position));
    }
    broken = ahead.empty() ? "the rule that " + model_->unit(unit).id +
                                 " is never done twice in a row"
                           : "what can still be reached of: " + join(ahead, "; ");
  }
  std::size_t k = progress_of(*model_, constraints_, history).occurrences.at(unit) + 1;
  auto id = constraints_.instance_of(unit, k);
  if (!id) id = constraints_.instance_of(unit, constraints_.count(unit));
  std::vector<Amount> targets;
  if (id) targets = constraints_.instance(*id).totals;
  return Option{unit, 0, targets};
}

}  // namespace precon
