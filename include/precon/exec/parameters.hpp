// Executing and checking with what was learned of parameters, the world and
// "all of them" (learn/parameters.hpp, docs/parameters.md).
//
// The precondition graphs and constraints decide which behavior comes next,
// as always; this decides with which arguments, how many times a quantified
// behavior is done in this world, and which behavior a choice takes in this
// world. The world changes only by what is recorded (a sensed or told
// state): precon predicts no effects of a step.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "precon/exec/check.hpp"
#include "precon/learn/parameters.hpp"
#include "precon/task/task.hpp"

namespace precon {

// The arguments of the next `behavior` step in `world`, `done` being the
// steps done so far (with their arguments: a quantified behavior takes an
// object not done yet). Each parameter the behavior declares gets a value:
// its constant; else its rule's; else its choice among the objects of its
// category present (not yet used by this behavior, when it is quantified);
// a number its target. A parameter with no value to give (no qualifying
// object present) is left out: the caller says so (missing_arguments).
[[nodiscard]] std::vector<Argument> choose_arguments(const ParameterModel& model,
                                                     const Task& header,
                                                     std::string_view behavior,
                                                     const WorldState& world,
                                                     const std::vector<Step>& done);

// The parameters of `behavior` that `arguments` leave without a value.
[[nodiscard]] std::vector<std::string> missing_arguments(const Task& header,
                                                         std::string_view behavior,
                                                         const std::vector<Argument>& arguments);

// How many times a quantified `behavior` is done in `world`: the objects of
// its category present. nullopt for a behavior without a quantifier.
[[nodiscard]] std::optional<std::size_t> quantified_count(const ParameterModel& model,
                                                          std::string_view behavior,
                                                          const WorldState& world);

// The behavior of `candidates` (those the constraints allow next) that a
// learned choice takes in `world`, or nullopt when no learned choice is
// about them (then the policy's own tie-break decides).
[[nodiscard]] std::optional<std::string> choose_behavior(
    const ParameterModel& model, const std::vector<std::string>& candidates,
    const WorldState& world);

// A plan's steps (the policy's, without arguments) given their arguments in
// `world`, the run of each quantified behavior made one step per object of
// its category present (more or fewer steps than the plan had). A learned
// behavior choice is not made here: a Session made with the parameters
// makes it as it plans (session.hpp), and gives its steps their arguments
// itself; this is for a plan made without one.
[[nodiscard]] std::vector<Step> parameterize_plan(const ParameterModel& model,
                                                  const Task& header,
                                                  const std::vector<Step>& plan,
                                                  const WorldState& world);

// What a sequence of steps does against what was learned of parameters.
enum class ArgumentProblemKind {
  outside_category,  // a value not in the set learned ("a red toy: learned blue or yellow")
  out_of_range,      // a number outside the range seen
  against_rule,      // a value the learned rule would not give here (a note: allowed)
  left_out,          // an object of a quantified behavior's category never done
  done_twice,        // a quantified behavior done twice for one object
};

struct ArgumentProblem {
  ArgumentProblemKind kind;
  std::size_t step = 0;  // 0-based step it is about (left_out: the step count)
  std::string behavior;
  std::string parameter;
  std::string value;    // the value given (left_out: the object left out)
  std::string message;  // in words, for check's report
  // Whether it makes the sequence inconsistent (against_rule does not: a
  // helper's choice of another allowed value is accepted).
  [[nodiscard]] bool breaks() const { return kind != ArgumentProblemKind::against_rule; }
};

// The problems of `steps` done in the world of `states` (as a demonstration's).
// By step, then the behavior's parameters in declaration order; the objects
// left out last, by quantifier, then by name. Arguments of parameters the
// behavior does not declare are validation's (validate_step), not these.
[[nodiscard]] std::vector<ArgumentProblem> check_arguments(
    const ParameterModel& model, const Task& header, const std::vector<Step>& steps,
    const std::vector<StepState>& states);

// A problem as check writes its notes: "step 3: Clean's toy red_toy is not a
// toy that is blue or yellow" (the step 1-based); one left out has no step
// ("yellow_toy_3 was left out: Put is done for every yellow toy").
[[nodiscard]] std::string format_argument_problem(const ArgumentProblem& problem);

// Adds `problems` to a check's report: a breaking one makes the sequence
// inconsistent (its step the first error when it is earlier) and is listed
// in `parameters`; an object left out makes it incomplete (a prefix may do
// it later: listed with what is missing in generalize mode, as a note in
// imitate mode); a value against the rule is a note.
void add_argument_problems(CheckReport& report, const std::vector<ArgumentProblem>& problems);

}  // namespace precon
