#include "precon/learn/constraints.hpp"

#include <algorithm>
#include <map>

#include "precon/learn/model.hpp"
#include "precon/learn/normalize.hpp"
#include "precon/learn/unit_log.hpp"
#include "precon/util/error.hpp"

namespace precon {
namespace {

constexpr std::size_t kAbsent = static_cast<std::size_t>(-1);

// Strict reachability (paths of length >= 1) over n nodes.
std::vector<std::vector<bool>> reachability(const std::vector<std::vector<bool>>& edge) {
  const std::size_t n = edge.size();
  std::vector<std::vector<bool>> reach(n, std::vector<bool>(n, false));
  for (std::size_t s = 0; s < n; ++s) {
    std::vector<std::size_t> stack;
    for (std::size_t t = 0; t < n; ++t) {
      if (edge[s][t]) stack.push_back(t);
    }
    while (!stack.empty()) {
      std::size_t v = stack.back();
      stack.pop_back();
      if (reach[s][v]) continue;
      reach[s][v] = true;
      for (std::size_t t = 0; t < n; ++t) {
        if (edge[v][t] && !reach[s][t]) stack.push_back(t);
      }
    }
  }
  return reach;
}

// The most common of `seen`, ties to the earliest; empty when `seen` is.
// Counted in a map: comparing every pair is quadratic in the demonstrations.
std::vector<Amount> most_common(const std::vector<std::vector<Amount>>& seen) {
  std::map<std::vector<Amount>, std::size_t> votes;
  std::size_t best_votes = 0;
  for (const auto& candidate : seen)
    best_votes = std::max(best_votes, ++votes[candidate]);
  for (const auto& candidate : seen) {
    if (votes.at(candidate) == best_votes) return candidate;
  }
  return {};
}

}  // namespace

Amount Precedence::support() const {
  if (together == 0) return Amount{};
  return Amount(static_cast<std::int64_t>(holds), static_cast<std::int64_t>(together));
}

Amount parse_order_support(const std::string& text) {
  auto value = Amount::parse(text);
  if (!value || value->is_zero() || *value > Amount(1)) {
    throw InputError(
        "--order-support: expected a fraction S with 0 < S <= 1 (such as 0.8 or "
        "4/5), got '" +
        text + "'");
  }
  return *value;
}

Constraints Constraints::learn(const Model& model, const ConstraintOptions& options) {
  if (options.order_support.is_zero() || options.order_support > Amount(1)) {
    throw InputError("the order support must be in (0, 1]");
  }
  Constraints c;
  c.order_support_ = options.order_support;
  c.learn_instances(model);
  c.learn_precedence(model);
  c.break_cycles();
  c.index_precedence();
  c.learn_fixed_positions(model);
  c.classify(model);
  return c;
}

void Constraints::learn_instances(const Model& model) {
  const auto& demos = model.normalized().demonstrations;
  const std::size_t units = model.units().size();
  counts_.assign(units, 0);
  by_unit_.assign(units, {});
  unit_sizes_.clear();
  for (const auto& unit : model.units()) unit_sizes_.push_back(unit.members.size());

  // occurrences[d][u]: how many times demonstration d does unit u.
  std::vector<std::vector<std::size_t>> occurrences(demos.size(),
                                                    std::vector<std::size_t>(units, 0));
  for (std::size_t d = 0; d < demos.size(); ++d) {
    for (const auto& step : demos[d]) ++occurrences[d][step.unit];
  }
  // The most common count among the demonstrations that contain the unit;
  // ties to the smaller, so that a rare extra occurrence is not required.
  for (UnitId u = 0; u < units; ++u) {
    std::map<std::size_t, std::size_t> votes;
    for (const auto& per_demo : occurrences) {
      if (per_demo[u] > 0) ++votes[per_demo[u]];
    }
    std::size_t best = 0;
    std::size_t best_votes = 0;
    for (const auto& [count, n] : votes) {
      if (n > best_votes) {
        best = count;
        best_votes = n;
      }
    }
    counts_[u] = best;
  }
  for (UnitId u = 0; u < units; ++u) {
    const Unit& unit = model.unit(u);
    for (std::size_t k = 1; k <= counts_[u]; ++k) {
      Instance instance;
      instance.unit = u;
      instance.occurrence = k;
      instance.id = counts_[u] > 1 ? unit.id + "#" + std::to_string(k) : unit.id;
      by_unit_[u].push_back(instances_.size());
      instances_.push_back(std::move(instance));
    }
  }
  // Each demonstration as kept instances; the amounts each instance reached.
  std::vector<std::vector<std::vector<Amount>>> amounts(instances_.size());
  for (const auto& demo : demos) {
    std::vector<std::size_t> seen(units, 0);
    std::vector<InstanceId> sequence;
    for (const auto& step : demo) {
      std::size_t k = ++seen[step.unit];
      if (k > counts_[step.unit]) continue;  // an extra occurrence: no instance
      InstanceId id = by_unit_[step.unit][k - 1];
      sequence.push_back(id);
      amounts[id].push_back(step.amounts);
    }
    demonstrations_.push_back(std::move(sequence));
  }
  // Target totals: the most common; ties to the earliest demonstration.
  for (InstanceId i = 0; i < instances_.size(); ++i) {
    instances_[i].demonstrations = amounts[i].size();
    instances_[i].totals = most_common(amounts[i]);
  }
}

void Constraints::learn_precedence(const Model& model) {
  const std::size_t n = instances_.size();
  const auto& demos = model.normalized().demonstrations;
  // index[d][i]: where demonstration d has instance i in its unit sequence.
  std::vector<std::vector<std::size_t>> index(demos.size(),
                                              std::vector<std::size_t>(n, kAbsent));
  for (std::size_t d = 0; d < demos.size(); ++d) {
    std::vector<std::size_t> seen(model.units().size(), 0);
    for (std::size_t j = 0; j < demos[d].size(); ++j) {
      UnitId u = demos[d][j].unit;
      std::size_t k = ++seen[u];
      if (k <= counts_[u]) index[d][by_unit_[u][k - 1]] = j;
    }
  }
  precedes_.assign(n, std::vector<bool>(n, false));
  for (InstanceId x = 0; x < n; ++x) {
    for (InstanceId y = 0; y < n; ++y) {
      if (x == y) continue;
      Precedence p{x, y, 0, 0, 0};
      for (const auto& at : index) {
        if (at[x] == kAbsent || at[y] == kAbsent) continue;
        ++p.together;
        if (at[x] < at[y]) ++p.holds;
        if (at[x] + 1 == at[y]) ++p.adjacent;
      }
      if (p.together > 0 && p.support() >= order_support_) {
        precedence_.push_back(p);
        precedes_[x][y] = true;
      }
    }
  }
}

// Relaxed support or optional steps can make the relation cyclic; a cycle
// cannot be executed, so the weakest pair on a cycle goes until none is
// left. Pairs within one unit (U#1 before U#2) hold by definition and stay.
void Constraints::break_cycles() {
  for (;;) {
    auto reach = reachability(precedes_);
    std::optional<std::size_t> weakest;
    for (std::size_t e = 0; e < precedence_.size(); ++e) {
      const Precedence& p = precedence_[e];
      if (!reach[p.after][p.before]) continue;
      if (instances_[p.before].unit == instances_[p.after].unit) continue;
      if (!weakest) {
        weakest = e;
        continue;
      }
      const Precedence& w = precedence_[*weakest];
      auto order = p.support() <=> w.support();
      // Ties: fewer co-occurrences, then the later pair (deterministic).
      if (order < 0 || (order == 0 && p.together <= w.together)) weakest = e;
    }
    if (!weakest) return;
    const Precedence gone = precedence_[*weakest];
    precedes_[gone.before][gone.after] = false;
    precedence_.erase(precedence_.begin() + static_cast<std::ptrdiff_t>(*weakest));
    dropped_.push_back(gone);
  }
}

void Constraints::index_precedence() {
  const std::size_t n = instances_.size();
  predecessors_.assign(n, {});
  successors_.assign(n, {});
  for (InstanceId x = 0; x < n; ++x) {
    for (InstanceId y = 0; y < n; ++y) {
      if (!precedes_[x][y]) continue;
      successors_[x].push_back(y);
      predecessors_[y].push_back(x);
    }
  }
}

void Constraints::learn_fixed_positions(const Model& model) {
  const auto& demos = model.normalized().demonstrations;
  if (demos.empty()) return;
  // position[d][i]: the aggregated position of instance i in demonstration d.
  std::vector<std::vector<std::size_t>> position(
      demos.size(), std::vector<std::size_t>(instances_.size(), kAbsent));
  for (std::size_t d = 0; d < demos.size(); ++d) {
    std::vector<std::size_t> seen(model.units().size(), 0);
    std::size_t at = 1;
    for (const auto& step : demos[d]) {
      std::size_t k = ++seen[step.unit];
      if (k <= counts_[step.unit]) position[d][by_unit_[step.unit][k - 1]] = at;
      at += unit_sizes_[step.unit];
    }
  }
  for (InstanceId i = 0; i < instances_.size(); ++i) {
    std::size_t p = position[0][i];
    bool fixed = p != kAbsent;
    for (const auto& per_demo : position) fixed = fixed && per_demo[i] == p;
    if (fixed) fixed_.push_back(FixedPosition{i, p});
  }
}

void Constraints::classify(const Model& model) {
  const auto& demos = model.normalized().demonstrations;
  bool identical = true;
  for (const auto& demo : demos) {
    identical =
        identical && demo.size() == demos.front().size() &&
        std::equal(demo.begin(), demo.end(), demos.front().begin(),
                   [](const UnitStep& a, const UnitStep& b) { return a.unit == b.unit; });
  }
  if (identical) {
    class_ = "1.1";
    return;
  }
  bool ordered =
      std::any_of(precedence_.begin(), precedence_.end(), [&](const Precedence& p) {
        return instances_[p.before].unit != instances_[p.after].unit;
      });
  bool sequences = std::any_of(model.units().begin(), model.units().end(),
                               [](const Unit& u) { return u.members.size() > 1; });
  if (ordered) parts_.push_back("1.3.1");
  if (sequences) parts_.push_back("1.3.2");
  if (!fixed_.empty()) parts_.push_back("1.3.3");
  class_ = parts_.empty() ? "1.2" : "1.3";
}

std::optional<InstanceId> Constraints::instance_of(UnitId unit,
                                                   std::size_t occurrence) const {
  if (unit >= by_unit_.size() || occurrence == 0 || occurrence > by_unit_[unit].size())
    return std::nullopt;
  return by_unit_[unit][occurrence - 1];
}

std::size_t Constraints::size(InstanceId id) const {
  return unit_sizes_.at(instances_.at(id).unit);
}

bool Constraints::precedes(InstanceId before, InstanceId after) const {
  return precedes_.at(before).at(after);
}

std::optional<std::size_t> Constraints::fixed_position(InstanceId id) const {
  for (const auto& f : fixed_) {
    if (f.instance == id) return f.position;
  }
  return std::nullopt;
}

std::vector<Precedence> Constraints::reduction() const {
  auto reach = reachability(precedes_);
  std::vector<Precedence> out;
  for (const auto& p : precedence_) {
    bool implied = false;
    for (InstanceId c = 0; c < instances_.size() && !implied; ++c) {
      implied = c != p.after && precedes_[p.before][c] && reach[c][p.after];
    }
    if (!implied) out.push_back(p);
  }
  return out;
}

std::string Constraints::describe(const Precedence& p) const {
  return instances_.at(p.before).id + " before " + instances_.at(p.after).id;
}

}  // namespace precon
