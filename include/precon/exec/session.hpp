// Executing a learned task step by step, together with a helper (Sections
// 3.4 and 4.1): ask next(), do it, record() it; record() also takes what a
// helper did, fully or partly, and the robot carries on from there.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "precon/exec/policy.hpp"
#include "precon/exec/tie_break.hpp"
#include "precon/learn/fwd.hpp"
#include "precon/task/demonstration.hpp"

namespace precon {

enum class Actor { robot, helper };
enum class Outcome {
  in_progress,  // there is more to do
  done,         // the history is a whole demonstration
  diverged,     // a recorded step matches no demonstration
  stuck,        // nothing applicable, yet the task is not complete
};

[[nodiscard]] std::string_view to_string(Actor actor);
[[nodiscard]] std::string_view to_string(Outcome outcome);
[[nodiscard]] std::optional<Actor> parse_actor(std::string_view text);

// A primitive step that was done, by whom, and whether the model placed it.
struct ExecutedStep {
  std::string behavior;
  Amount amount;
  Actor actor = Actor::robot;
  bool ignored = false;  // a removed or unknown behavior, not matched
};

// The unit being executed: its members' targets and what is done so far.
struct UnitProgress {
  UnitId unit = 0;
  std::size_t member = 0;       // the member being done
  std::vector<Amount> targets;  // per member
  std::vector<Amount> done;     // per member
  // The members to do are [member, end): all of them, or (for the rest of a
  // generalized behavior a helper interrupted) the ones it left undone.
  std::size_t end = 0;
  // Already in the history: the unit was completed for the policy when it
  // was interrupted, and what remains of it is done later.
  bool counted = false;
};

struct Divergence {
  std::size_t step = 0;  // index into the executed steps
  std::string message;   // which step, and what was expected
};

struct SessionState {
  std::vector<UnitId> history;  // units completed
  std::optional<UnitProgress> in_progress;
  // Generalize: what helpers' steps left undone of generalized behaviors
  // (members not started), done after the step that interrupted them, the
  // latest first -- except a rest that would come right after a step of its
  // own behavior (the two would read as one step), which waits while
  // something else can come between; empty otherwise.
  std::vector<UnitProgress> unfinished;
  std::vector<ExecutedStep> steps;
  Outcome outcome = Outcome::in_progress;
  std::optional<Divergence> divergence;
  std::vector<std::string> warnings;

  // The member being done and what remains of it, when a unit is in progress.
  [[nodiscard]] Amount remaining() const;
};

// What the robot should do now.
struct Proposal {
  Step step;
  UnitId unit = 0;
  std::size_t member = 0;
};

// One execution (OMPL's planner lifecycle): made from a model, a policy made
// for that model, and a seed; then next() and record() until the outcome is
// no longer in_progress. The session owns where the execution stands (the
// policy's cursor, the tie-break state, the units applicable now); the
// policy and the model are shared and never change. A copy is an
// independent session in the same state (for rollback, or to try a step).
class Session {
 public:
  // Throws std::invalid_argument when either is missing or the policy was
  // made for another model.
  Session(std::shared_ptr<const Model> model, std::shared_ptr<const Policy> policy,
          std::uint64_t seed);

  // The step to do now, or nullopt when the outcome is not in_progress.
  // Calling it again without record() gives the same step.
  [[nodiscard]] std::optional<Proposal> next() const;
  // Reports a step done by the robot or a helper. Returns the outcome; a step
  // the model cannot place makes it diverged (never an exception).
  Outcome record(const Step& step, Actor actor);

  [[nodiscard]] const SessionState& state() const { return state_; }
  [[nodiscard]] Outcome outcome() const { return state_.outcome; }
  [[nodiscard]] const Model& model() const { return *model_; }
  [[nodiscard]] std::uint64_t seed() const { return seed_; }

  // What record() may change, kept to undo it (serve's rollback of a
  // rejected request). The steps, warnings and history only grow, so their
  // lengths are kept, not their contents: a checkpoint costs what the
  // cursor and the options cost, never what the session's length does.
  class Checkpoint {
   private:
    friend class Session;
    Checkpoint(const Session& session);
    std::size_t history_size_;
    std::size_t steps_size_;
    std::size_t warnings_size_;
    std::optional<UnitProgress> in_progress_;
    std::vector<UnitProgress> unfinished_;
    Outcome outcome_;
    std::optional<Divergence> divergence_;
    PolicyCursor cursor_;
    TieBreak tie_;
    std::vector<Option> options_;
  };
  [[nodiscard]] Checkpoint checkpoint() const { return Checkpoint(*this); }
  // Puts the session back as it was at `checkpoint`, which must have been
  // taken of this session, with only record() called since.
  void restore(Checkpoint checkpoint);

  // The session as it was after only the first `count` of its steps (all of
  // them when there are fewer): undo, by replay (see replay()).
  [[nodiscard]] Session replayed(std::size_t count) const;

 private:
  [[nodiscard]] bool continues(const MemberRef& where) const;
  [[nodiscard]] std::string chain(UnitId unit) const;
  void interrupt(const Step& step, Actor actor, const MemberRef& where);
  // Keeps members [from, to) of `p`'s unit to do later (none done of them);
  // returns them in words ("W, R"), empty when there are none.
  std::string leave_unfinished(const UnitProgress& p, std::size_t from, std::size_t to);
  bool start(const Step& step, Actor actor, const MemberRef& where);
  void start_unit(const Option& option);
  void apply(const Step& step);
  // Moves past members that are done (or cannot be completed exactly), and
  // past the unit when all are; then updates the outcome.
  void settle();
  // The history grew by `unit`: the cursor, the tie-break and the options
  // follow it.
  void complete_unit(UnitId unit);
  void update_outcome();
  void diverge(std::string message);
  [[nodiscard]] std::string expected_now() const;

  std::shared_ptr<const Model> model_;
  std::shared_ptr<const Policy> policy_;
  std::uint64_t seed_;
  PolicyCursor cursor_;
  TieBreak tie_;
  std::vector<Option> options_;  // cursor_.options(), asked once per history
  SessionState state_;
};

// The session `steps` lead to from a fresh start with this model, policy and
// seed. A session is deterministic (model, policy, seed, steps), so replaying
// the steps gives exactly the state they left: undo (`precon interactive`,
// the `undo` op of `precon serve`) costs only when a step is taken back.
[[nodiscard]] Session replay(std::shared_ptr<const Model> model,
                             std::shared_ptr<const Policy> policy, std::uint64_t seed,
                             std::span<const ExecutedStep> steps);

}  // namespace precon
