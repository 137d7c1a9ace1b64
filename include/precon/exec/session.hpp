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
#include "precon/task/parameters.hpp"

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
  // As given: the robot's are choose_arguments' (exec/parameters.hpp), a
  // helper's what it said it used. Empty for a task without parameters.
  std::vector<Argument> arguments{};
};

// The step as it was given: its behavior, amount and arguments (no place in
// a file). What replay, the BT export of a run and serve's check read back.
[[nodiscard]] Step given_step(const ExecutedStep& done);

// A state sensed or told during a session (Session::observe): the world
// from then on, until the next one.
struct Observation {
  std::size_t step = 0;  // how many steps were done when it was observed
  WorldState world{};
  friend bool operator==(const Observation&, const Observation&) = default;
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
  // The worlds observed, in order (what replay() replays besides the steps).
  std::vector<Observation> observations;
  Outcome outcome = Outcome::in_progress;
  std::optional<Divergence> divergence;
  std::vector<std::string> warnings;

  // The member being done and what remains of it, when a unit is in progress.
  [[nodiscard]] Amount remaining() const;
};

// What the robot should do now.
struct Proposal {
  Step step;  // with its arguments, chosen in the session's world
  UnitId unit = 0;
  std::size_t member = 0;
  // The parameters the step has no value for in this world (no object of
  // their category present): the caller asks for them (missing_arguments).
  std::vector<std::string> missing_arguments{};
};

// One execution (OMPL's planner lifecycle): made from a model, a policy made
// for that model, and a seed; then next() and record() until the outcome is
// no longer in_progress. The session owns where the execution stands (the
// policy's cursor, the tie-break state, the units applicable now); the
// policy and the model are shared and never change. A copy is an
// independent session in the same state (for rollback, or to try a step).
//
// With what was learned of parameters (LearnedTask::parameters(), the one
// owner of it), the session also knows the world (docs/parameters.md,
// "Sessions with a world"): it starts as the task's `objects:` and changes
// only by observe(). Then next()'s steps carry their arguments, a
// quantified behavior is done once per object of its category present and
// not done yet, and a learned behavior choice decides among the behaviors
// the policy allows, in this world.
class Session {
 public:
  // Throws std::invalid_argument when either is missing or the policy was
  // made for another model. Without `parameters` (or with an empty model),
  // steps carry no arguments: the session is what it was before parameters.
  Session(std::shared_ptr<const Model> model, std::shared_ptr<const Policy> policy,
          std::uint64_t seed);
  Session(std::shared_ptr<const Model> model, std::shared_ptr<const Policy> policy,
          std::uint64_t seed, std::shared_ptr<const ParameterModel> parameters);

  // The state sensed or told now, before the next step: it replaces the
  // session's world (kept in state().observations, for replay).
  void observe(WorldState world);
  [[nodiscard]] const WorldState& world() const { return world_; }
  // What was learned of parameters; nullptr when the session has none.
  [[nodiscard]] const std::shared_ptr<const ParameterModel>& parameters() const {
    return parameters_;
  }

  // The step to do now, or nullopt when the outcome is not in_progress.
  // Calling it again without record() gives the same step.
  [[nodiscard]] std::optional<Proposal> next() const;
  // Reports a step done by the robot or a helper, with its arguments.
  // Returns the outcome; a step the model cannot place makes it diverged
  // (never an exception). An object it names is done: a quantified behavior
  // does not do it again. A value outside what was learned (another
  // category, out of range, done twice) is a warning (the helper is a
  // person: the session carries on); another allowed value is accepted.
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
    std::size_t observations_size_;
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
  // them when there are fewer) and the worlds observed before any later
  // step: undo, by replay (see replay()).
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
  // past the unit when all are; then updates the outcome, and passes a unit
  // with nothing to do in this world (pass_empty_option).
  void settle();
  void settle_progress();
  // The history grew by `unit`: the cursor, the tie-break and the options
  // follow it.
  void complete_unit(UnitId unit);
  void update_outcome();
  void diverge(std::string message);
  [[nodiscard]] std::string expected_now() const;

  // Parameters (none of these does anything without them).
  // The option next() starts when no unit is in progress.
  [[nodiscard]] Option chosen_option() const;
  // The steps done so far of `behavior`, with their arguments.
  [[nodiscard]] std::vector<Step> done_of(std::string_view behavior) const;
  // The objects of a quantified behavior's category present and not done
  // yet; nullopt for a behavior without a quantifier.
  [[nodiscard]] std::optional<std::size_t> objects_left(std::string_view behavior) const;
  // A member's target, `planned` for most; a quantified one's follows the
  // world: what is done of it and the objects left.
  [[nodiscard]] Amount target_of(const std::string& behavior, const Amount& planned,
                                 const Amount& done) const;
  void retarget_member();
  // Starts the option next() would take when its first member has nothing
  // to do in this world (a quantified behavior without objects left): it is
  // done without a step, settled next. True when it did; a unit already in
  // `passed` (this settling's) is not passed again.
  bool pass_empty_option(std::vector<UnitId>& passed);
  void check_arguments_of(const ExecutedStep& step);

  std::shared_ptr<const Model> model_;
  std::shared_ptr<const Policy> policy_;
  std::shared_ptr<const ParameterModel> parameters_;  // null: none
  WorldState world_;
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
// The same with what was learned of parameters, and the worlds observed
// (each before the step it names: Observation::step steps done).
[[nodiscard]] Session replay(std::shared_ptr<const Model> model,
                             std::shared_ptr<const Policy> policy, std::uint64_t seed,
                             std::shared_ptr<const ParameterModel> parameters,
                             std::span<const ExecutedStep> steps,
                             std::span<const Observation> observations);

}  // namespace precon
