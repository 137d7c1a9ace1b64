// Policies choose the next unit to execute (OMPL's planner idea: the
// algorithm behind a small interface). The thesis's policy is Imitate.
//
// Lifecycle: a Policy is made once per model (it may precompute, as the
// generalize planner learns its constraints) and is immutable after that,
// so any number of sessions may share it. Each execution asks it for a
// cursor, start(), which holds where that execution stands and moves on one
// completed unit at a time, advance(). A cursor is a value: copying it
// copies the position, so a session copied for rollback keeps its own.
//
// Private: include "precon/exec/session.hpp", which includes this
// (docs/development.md, "The public API").
#pragma once
// IWYU pragma: private, include "precon/exec/session.hpp"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "precon/learn/fwd.hpp"
#include "precon/task/amount.hpp"

namespace precon {

class TieBreak;

// A unit that may start now, with the amount each member should reach.
struct Option {
  UnitId unit = 0;
  std::size_t weight = 0;  // how strongly the demonstrations favour it
  std::vector<Amount> targets;
  // Another option of a behavior choice the planner keeps open for the
  // world (docs/parameters.md, "Behavior choices by the world"): the world
  // decides it when it is next; where the world does not, the planned
  // options are the ones chosen among.
  bool open = false;
};

// A helper's step the plan did not offer, taken on (PolicyCursor::unplanned).
struct Unplanned {
  Option start;        // the option to start it with
  std::string broken;  // the rule it broke (the session warns); empty: none
};

// The position of one execution, for the policy that made it.
class PolicyCursor {
 public:
  // What a policy implements; PolicyCursor gives it value semantics.
  class State {
   public:
    virtual ~State() = default;
    [[nodiscard]] virtual std::unique_ptr<State> clone() const = 0;
    virtual void advance(UnitId unit) = 0;
    [[nodiscard]] virtual std::vector<Option> options() const = 0;
    [[nodiscard]] virtual bool complete() const = 0;
    [[nodiscard]] virtual std::optional<Unplanned> unplanned(UnitId unit) const;
    [[nodiscard]] virtual bool carries_on() const { return false; }
  };

  explicit PolicyCursor(std::unique_ptr<State> state);
  PolicyCursor(const PolicyCursor& other);
  PolicyCursor& operator=(const PolicyCursor& other);
  PolicyCursor(PolicyCursor&&) noexcept = default;
  PolicyCursor& operator=(PolicyCursor&&) noexcept = default;
  ~PolicyCursor();

  // The history grew by one completed unit.
  void advance(UnitId unit) { state_->advance(unit); }
  // The units applicable now, in unit order. Computed on each call (the
  // generalize planner searches): a caller that needs them twice keeps them.
  [[nodiscard]] std::vector<Option> options() const { return state_->options(); }
  // Whether the history so far is a complete execution of the task.
  [[nodiscard]] bool complete() const { return state_->complete(); }
  // A unit that a helper started although it is not among options(). A
  // policy that can carry on returns the option to start it with and the
  // rule the step broke (the session warns), none when the step breaks
  // nothing (an optional step the plan left out); nullopt makes the session
  // diverge. Imitate never carries on: no demonstration did this.
  [[nodiscard]] std::optional<Unplanned> unplanned(UnitId unit) const {
    return state_->unplanned(unit);
  }
  // Whether a helper may interrupt a generalized behavior in progress: the
  // session then warns, counts the behavior as done short and carries on.
  // Imitate does not: no demonstration broke one.
  [[nodiscard]] bool carries_on() const { return state_->carries_on(); }

 private:
  std::unique_ptr<State> state_;
};

class Policy {
 public:
  virtual ~Policy() = default;

  [[nodiscard]] virtual std::string_view name() const = 0;
  // A cursor at the empty history.
  [[nodiscard]] virtual PolicyCursor start() const = 0;
  // What a user should know before the first step, e.g. that the learned
  // constraints cannot all hold at once. A session starts with these warnings.
  [[nodiscard]] virtual std::vector<std::string> warnings() const { return {}; }
  // The model the policy was made for.
  [[nodiscard]] const std::shared_ptr<const Model>& model() const { return model_; }

 protected:
  // Throws std::invalid_argument without a model.
  explicit Policy(std::shared_ptr<const Model> model);

 private:
  std::shared_ptr<const Model> model_;
};

// Picks among non-empty options: the highest weight, ties broken by `tie`
// (Section 3.4: "picked at random in case of equality").
[[nodiscard]] std::size_t choose(const std::vector<Option>& options, const TieBreak& tie);

// `policy.start()` advanced over `history` (for tests, benchmarks and tools
// that ask about one history at a time).
[[nodiscard]] PolicyCursor cursor_after(const Policy& policy,
                                        const std::vector<UnitId>& history);

// Section 3.4 through the prefix index: a unit is applicable when the history
// is a complete branch of its precondition graph. A step costs one edge of
// the index.
class ImitatePolicy : public Policy {
 public:
  explicit ImitatePolicy(std::shared_ptr<const Model> model);

  [[nodiscard]] std::string_view name() const override { return "imitate"; }
  [[nodiscard]] PolicyCursor start() const override;
};

// Section 3.4 word for word: scans every graph's branches at every step.
// Slow; kept as the reference the fast policy is tested and measured against
// (not a mode of the CLI). The graphs store no amounts, so targets come from
// scanning the demonstrations.
class LiteralImitatePolicy : public Policy {
 public:
  explicit LiteralImitatePolicy(std::shared_ptr<const Model> model);

  [[nodiscard]] std::string_view name() const override { return "literal"; }
  [[nodiscard]] PolicyCursor start() const override;
};

}  // namespace precon
