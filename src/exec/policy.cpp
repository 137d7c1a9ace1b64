#include "precon/exec/policy.hpp"

#include <algorithm>
#include <stdexcept>

#include "learn/normalize.hpp"
#include "learn/precondition_graph.hpp"
#include "learn/prefix_index.hpp"
#include "learn/unit_log.hpp"
#include "precon/exec/tie_break.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"

namespace precon {

std::optional<Unplanned> PolicyCursor::State::unplanned(UnitId /*unit*/) const {
  return std::nullopt;
}

PolicyCursor::PolicyCursor(std::unique_ptr<State> state) : state_(std::move(state)) {
  if (!state_) throw std::invalid_argument("a policy cursor needs a state");
}
PolicyCursor::PolicyCursor(const PolicyCursor& other) : state_(other.state_->clone()) {}
PolicyCursor& PolicyCursor::operator=(const PolicyCursor& other) {
  if (this != &other) state_ = other.state_->clone();
  return *this;
}
PolicyCursor::~PolicyCursor() = default;

Policy::Policy(std::shared_ptr<const Model> model) : model_(std::move(model)) {
  if (!model_) throw std::invalid_argument("a policy needs a model");
}

std::size_t choose(const std::vector<Option>& options, const TieBreak& tie) {
  if (options.empty()) throw InternalError("choose() called without options");
  std::size_t best = 0;
  std::size_t tied = 0;
  for (const auto& option : options) {
    if (option.weight > best) {
      best = option.weight;
      tied = 0;
    }
    if (option.weight == best) ++tied;
  }
  std::size_t pick = tied == 1 ? 0 : tie.pick(tied);
  for (std::size_t i = 0; i < options.size(); ++i) {
    if (options[i].weight == best && pick-- == 0) return i;
  }
  throw InternalError("no option has the best weight");
}

PolicyCursor cursor_after(const Policy& policy, const std::vector<UnitId>& history) {
  PolicyCursor cursor = policy.start();
  for (UnitId u : history) cursor.advance(u);
  return cursor;
}

namespace {

// Where the history leads in the prefix index; nullopt once it left every
// demonstration (nothing is applicable then, and it is not complete).
class ImitateCursor : public PolicyCursor::State {
 public:
  explicit ImitateCursor(std::shared_ptr<const Model> model) : model_(std::move(model)) {}

  [[nodiscard]] std::unique_ptr<State> clone() const override {
    return std::make_unique<ImitateCursor>(*this);
  }
  void advance(UnitId unit) override {
    if (at_) at_ = model_->prefix_index().step(*at_, unit);
  }
  [[nodiscard]] std::vector<Option> options() const override {
    std::vector<Option> out;
    if (!at_) return out;
    const PrefixIndex& index = model_->prefix_index();
    for (const auto& edge : index.next(*at_)) {
      out.push_back(Option{edge.unit, edge.count,
                           index.demonstrations().symbol(edge.step).amounts});
    }
    return out;
  }
  [[nodiscard]] bool complete() const override {
    return at_ && model_->prefix_index().ends(*at_) > 0;
  }

 private:
  std::shared_ptr<const Model> model_;
  std::optional<PrefixIndex::Cursor> at_ = PrefixIndex::root();
};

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

// The whole history, matched against every graph at every question.
class LiteralCursor : public PolicyCursor::State {
 public:
  explicit LiteralCursor(std::shared_ptr<const Model> model) : model_(std::move(model)) {}

  [[nodiscard]] std::unique_ptr<State> clone() const override {
    return std::make_unique<LiteralCursor>(*this);
  }
  void advance(UnitId unit) override { history_.push_back(unit); }
  [[nodiscard]] std::vector<Option> options() const override {
    std::vector<Option> out;
    for (const auto& graph : model_->graphs()) {
      std::size_t count = graph.matching_count(history_);
      if (count > 0) {
        out.push_back(Option{graph.root(), count,
                             literal_targets(*model_, history_, graph.root())});
      }
    }
    return out;
  }
  [[nodiscard]] bool complete() const override {
    for (const auto& demo : model_->normalized().demonstrations) {
      if (demo.size() != history_.size()) continue;
      bool same = true;
      for (std::size_t i = 0; i < demo.size() && same; ++i)
        same = demo[i].unit == history_[i];
      if (same) return true;
    }
    return false;
  }

 private:
  std::shared_ptr<const Model> model_;
  std::vector<UnitId> history_;
};

}  // namespace

ImitatePolicy::ImitatePolicy(std::shared_ptr<const Model> model)
    : Policy(std::move(model)) {}

PolicyCursor ImitatePolicy::start() const {
  return PolicyCursor(std::make_unique<ImitateCursor>(model()));
}

LiteralImitatePolicy::LiteralImitatePolicy(std::shared_ptr<const Model> model)
    : Policy(std::move(model)) {}

PolicyCursor LiteralImitatePolicy::start() const {
  return PolicyCursor(std::make_unique<LiteralCursor>(model()));
}

}  // namespace precon
