// Policies choose the next unit to execute (OMPL's planner idea: the
// algorithm behind a small interface). The thesis's policy is Imitate.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "precon/model.hpp"

namespace precon {

// A unit that may start now, with the amount each member should reach.
struct Option {
  UnitId unit = 0;
  std::size_t weight = 0;  // how strongly the demonstrations favour it
  std::vector<Amount> targets;
};

class Policy {
 public:
  virtual ~Policy() = default;

  [[nodiscard]] virtual std::string_view name() const = 0;
  // Units applicable after `history`, in unit order.
  [[nodiscard]] virtual std::vector<Option> options(
      const std::vector<UnitId>& history) const = 0;
  // Whether `history` is a complete execution of the task.
  [[nodiscard]] virtual bool complete(const std::vector<UnitId>& history) const = 0;
  // Picks among non-empty options: the highest weight, ties broken by the
  // seeded tie_break (Section 3.4: "picked at random in case of equality").
  [[nodiscard]] virtual std::size_t choose(const std::vector<Option>& options,
                                           const std::vector<UnitId>& history,
                                           std::uint64_t seed) const;
  // A unit that a helper started although it is not among options(history).
  // A policy that can carry on returns the option to start it with and sets
  // `broken` to the rule the step broke (the session warns); nullopt makes
  // the session diverge. Imitate never carries on: no demonstration did this.
  [[nodiscard]] virtual std::optional<Option> unplanned(
      UnitId unit, const std::vector<UnitId>& history, std::string& broken) const;
  // What a user should know before the first step, e.g. that the learned
  // constraints cannot all hold at once. A session starts with these warnings.
  [[nodiscard]] virtual std::vector<std::string> warnings() const { return {}; }
};

// Section 3.4 through the prefix index: a unit is applicable when the history
// is a complete branch of its precondition graph.
class ImitatePolicy : public Policy {
 public:
  explicit ImitatePolicy(std::shared_ptr<const Model> model);

  [[nodiscard]] std::string_view name() const override { return "imitate"; }
  [[nodiscard]] std::vector<Option> options(
      const std::vector<UnitId>& history) const override;
  [[nodiscard]] bool complete(const std::vector<UnitId>& history) const override;

 private:
  // Where `history` leads in the prefix index. A session asks about its
  // history a few times per step, each time the same or one step longer:
  // the last answer is kept, so a step costs one edge, not the whole walk.
  [[nodiscard]] std::optional<PrefixIndex::Cursor> find(
      const std::vector<UnitId>& history) const;

  std::shared_ptr<const Model> model_;
  mutable std::mutex memo_mutex_;
  mutable std::vector<UnitId> memo_history_;
  mutable std::optional<PrefixIndex::Cursor> memo_at_ = PrefixIndex::root();
};

// Section 3.4 word for word: scans every graph's branches at every step.
// Slow; kept as the reference the fast policy is tested and measured against.
// The graphs store no amounts, so targets come from scanning the demonstrations.
class LiteralImitatePolicy : public Policy {
 public:
  explicit LiteralImitatePolicy(std::shared_ptr<const Model> model);

  [[nodiscard]] std::string_view name() const override { return "literal"; }
  [[nodiscard]] std::vector<Option> options(
      const std::vector<UnitId>& history) const override;
  [[nodiscard]] bool complete(const std::vector<UnitId>& history) const override;

 private:
  std::shared_ptr<const Model> model_;
};

// The policy names the CLI accepts, and a factory for them.
[[nodiscard]] std::vector<std::string> policy_names();
[[nodiscard]] std::unique_ptr<Policy> make_policy(std::string_view name,
                                                  std::shared_ptr<const Model> model);

}  // namespace precon
