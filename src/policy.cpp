#include "precon/policy.hpp"

#include <algorithm>

#include "precon/error.hpp"
#include "precon/generalize_policy.hpp"
#include "precon/random.hpp"

namespace precon {

std::size_t Policy::choose(const std::vector<Option>& options,
                           const std::vector<UnitId>& history, std::uint64_t seed) const {
  if (options.empty()) throw Error("internal: choose() called without options");
  std::size_t best = 0;
  std::size_t tied = 0;
  for (const auto& option : options) {
    if (option.weight > best) {
      best = option.weight;
      tied = 0;
    }
    if (option.weight == best) ++tied;
  }
  // A single best option needs no draw (and hashing the history would make
  // every step cost as much as the history is long).
  std::size_t pick = tied == 1 ? 0 : tie_break(seed, history, tied);
  for (std::size_t i = 0; i < options.size(); ++i) {
    if (options[i].weight == best && pick-- == 0) return i;
  }
  throw Error("internal: no option has the best weight");
}

std::optional<Option> Policy::unplanned(UnitId /*unit*/,
                                        const std::vector<UnitId>& /*history*/,
                                        std::string& /*broken*/) const {
  return std::nullopt;
}

ImitatePolicy::ImitatePolicy(std::shared_ptr<const Model> model)
    : model_(std::move(model)) {}

std::vector<Option> ImitatePolicy::options(const std::vector<UnitId>& history) const {
  std::vector<Option> out;
  const PrefixIndex& index = model_->prefix_index();
  auto at = find(history);
  if (!at) return out;
  for (const auto& edge : index.next(*at)) {
    out.push_back(
        Option{edge.unit, edge.count, index.demonstrations().symbol(edge.step).amounts});
  }
  return out;
}

bool ImitatePolicy::complete(const std::vector<UnitId>& history) const {
  auto at = find(history);
  return at && model_->prefix_index().ends(*at) > 0;
}

std::optional<PrefixIndex::Cursor> ImitatePolicy::find(
    const std::vector<UnitId>& history) const {
  const PrefixIndex& index = model_->prefix_index();
  std::lock_guard lock(memo_mutex_);
  bool extends = memo_history_.size() <= history.size() &&
                 std::equal(memo_history_.begin(), memo_history_.end(), history.begin());
  if (!extends) {
    memo_history_.clear();
    memo_at_ = PrefixIndex::root();
  }
  const std::size_t known = memo_history_.size();
  for (std::size_t i = known; i < history.size() && memo_at_; ++i) {
    memo_at_ = index.step(*memo_at_, history[i]);
  }
  memo_history_.insert(memo_history_.end(),
                       history.begin() + static_cast<std::ptrdiff_t>(known),
                       history.end());
  return memo_at_;
}

LiteralImitatePolicy::LiteralImitatePolicy(std::shared_ptr<const Model> model)
    : model_(std::move(model)) {}

namespace {

bool starts_with(const UnitSequence& demo, const std::vector<UnitId>& history,
                 UnitId next) {
  if (demo.size() <= history.size() || demo[history.size()].unit != next) return false;
  for (std::size_t i = 0; i < history.size(); ++i) {
    if (demo[i].unit != history[i]) return false;
  }
  return true;
}

// The amounts used by the demonstrations that begin with history + unit:
// the most common, ties to the earliest demonstration.
std::vector<Amount> literal_targets(const Model& model,
                                    const std::vector<UnitId>& history, UnitId unit) {
  const auto& demos = model.normalized().demonstrations;
  std::vector<Amount> best;
  std::size_t best_votes = 0;
  for (std::size_t d = 0; d < demos.size(); ++d) {
    if (!starts_with(demos[d], history, unit)) continue;
    const auto& amounts = demos[d][history.size()].amounts;
    std::size_t votes = 0;
    for (const auto& other : demos) {
      if (starts_with(other, history, unit) && other[history.size()].amounts == amounts)
        ++votes;
    }
    if (votes > best_votes) {
      best = amounts;
      best_votes = votes;
    }
  }
  return best;
}

}  // namespace

std::vector<Option> LiteralImitatePolicy::options(
    const std::vector<UnitId>& history) const {
  std::vector<Option> out;
  for (const auto& graph : model_->graphs()) {
    std::size_t count = graph.matching_count(history);
    if (count > 0) {
      out.push_back(
          Option{graph.root(), count, literal_targets(*model_, history, graph.root())});
    }
  }
  return out;
}

bool LiteralImitatePolicy::complete(const std::vector<UnitId>& history) const {
  for (const auto& demo : model_->normalized().demonstrations) {
    if (demo.size() != history.size()) continue;
    bool same = true;
    for (std::size_t i = 0; i < demo.size() && same; ++i)
      same = demo[i].unit == history[i];
    if (same) return true;
  }
  return false;
}

std::vector<std::string> policy_names() { return {"imitate", "generalize"}; }

std::unique_ptr<Policy> make_policy(std::string_view name,
                                    std::shared_ptr<const Model> model) {
  if (name == "imitate") return std::make_unique<ImitatePolicy>(std::move(model));
  if (name == "literal") return std::make_unique<LiteralImitatePolicy>(std::move(model));
  if (name == "generalize") return std::make_unique<GeneralizePolicy>(std::move(model));
  throw Error("unknown mode '" + std::string(name) + "' (expected: imitate, generalize)");
}

}  // namespace precon
