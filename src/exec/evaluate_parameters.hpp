// precon eval for a task with parameters: how often what is learned of
// parameters, the world and "all of them" (learn/parameters.hpp) predicts
// the choices of a demonstration it was not learned from (issue 36: "`eval`
// reports how often it predicts the held-out choice"; docs/parameters.md,
// "How eval judges the rules").
//
// For each held-out demonstration, learn_parameters on the others; then, in
// the held-out one's recorded world (state_before each step), the value each
// of its arguments gets (the step's other arguments as given), how many
// times each quantified behavior is done, and which option of each behavior
// choice is taken, each against what it did, and against the most frequent
// value of the others (the baseline: what precon does without the rule).
// Private to precon (src/): not installed, not part of the public API.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "precon/learn/parameters.hpp"
#include "precon/task/task.hpp"

namespace precon {

// What decides a prediction, as the model learned from every demonstration
// has it (the same in every fold, so that the figures add up; the
// prediction itself is the fold's).
enum class PredictionKind {
  constant,    // an argument always the same value ("always chair_1")
  rule,        // an argument a decision list gives ("box when the toy is yellow")
  choice,      // an object a learned choice takes ("the nearest empty bowl")
  category,    // an object of a category, no rule: the first not used
  number,      // a number, no rule: its target
  quantifier,  // how many times a quantified behavior is done ("every toy")
  behavior,    // which option of a behavior choice is done
};

// "constant", "rule", ..., "behavior": the JSON names, in this order.
[[nodiscard]] std::string_view to_string(PredictionKind kind);

// The held-out choices of one parameter, quantifier or behavior choice.
struct PredictionCount {
  PredictionKind kind = PredictionKind::category;
  std::string behavior;   // "" for a behavior choice
  std::string parameter;  // "" for a quantifier and a behavior choice
  std::vector<std::string> options{};  // a behavior choice's
  std::size_t of = 0;                  // held-out choices
  std::size_t predicted = 0;           // the fold's learned rule gave the value done
  std::size_t baseline = 0;            // the most frequent value of the others did

  // "Put's place", "Put", "Tu or Ha".
  [[nodiscard]] std::string subject() const;
};

struct ParameterEvaluation {
  std::vector<std::size_t> held_out{};  // 0-based, as eval's leave-one-out
  // Arguments by behavior (catalogue order) and parameter (declaration
  // order), then quantifiers, then behavior choices, as the whole model has
  // them; only those with a held-out choice.
  std::vector<PredictionCount> counts{};
  // The same summed by kind, in kind order; only kinds with a choice.
  std::vector<PredictionCount> by_kind{};

  [[nodiscard]] bool empty() const { return counts.empty(); }
};

// The evaluation over `held_out` (0-based indices into task.demonstrations),
// `whole` being learn_parameters(task). Empty for a task without parameters
// (nothing is learned). Deterministic.
[[nodiscard]] ParameterEvaluation evaluate_parameters(const Task& task,
                                                      const ParameterModel& whole,
                                                      const std::vector<std::size_t>& held_out);
// The same, each fold's model made by `learn` from the task of the others
// (the tests: an oracle that knows the hidden rules).
using FoldLearner = std::function<ParameterModel(const Task& others)>;
[[nodiscard]] ParameterEvaluation evaluate_parameters(const Task& task,
                                                      const ParameterModel& whole,
                                                      const std::vector<std::size_t>& held_out,
                                                      const FoldLearner& learn);

}  // namespace precon
