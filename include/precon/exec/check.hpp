// precon check: is a sequence of steps (complete, or a prefix of one in
// progress) consistent with what was learned? Mistake detection: the first
// step that breaks the task is named, with the rule it broke.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "precon/exec/mode.hpp"
#include "precon/learn/fwd.hpp"
#include "precon/learn/model.hpp"  // MemberRef
#include "precon/task/amount.hpp"
#include "precon/task/demonstration.hpp"

namespace precon {

struct ParameterModel;  // learn/parameters.hpp

// The kinds of learned constraint a sequence can break (docs/constraints.md).
enum class ConstraintKind {
  precedence,       // x before y (1.3.1)
  strict_sequence,  // members of a generalized behavior back to back (1.3.2)
  fixed_position,   // x always k-th (1.3.3)
};

// "precedence", "strict_sequence", "fixed_position": the JSON names.
[[nodiscard]] std::string_view to_string(ConstraintKind kind);
[[nodiscard]] std::optional<ConstraintKind> parse_constraint_kind(std::string_view text);

// A constraint the sequence broke, and the step (1-based) where it broke.
struct BrokenConstraint {
  ConstraintKind kind = ConstraintKind::precedence;
  std::string constraint;  // "Sa before E", "B always 5th", "B → E → V"
  std::size_t step = 0;
  std::string message;  // what happened there
  double strength = 1;  // of the constraint (at least the confidence)
};

// An instance whose amount is not its learned target.
struct AmountDifference {
  std::string instance;
  std::string behavior;
  Amount target;
  Amount actual;
  std::size_t step = 0;  // where the instance started
  bool pending = false;  // the last step, below target: may still be going on
  std::string name{};    // the behavior's catalogue name, or its ID without one
};

// What a check against the constraint model found (generalize mode).
struct GeneralizeFindings {
  std::vector<BrokenConstraint> broken;
  std::vector<std::string> missing;                        // instances not done
  std::vector<std::pair<std::string, std::size_t>> extra;  // instance or behavior, step
  std::vector<AmountDifference> amounts;
};

// What a check against the demonstrated histories found (imitate mode).
struct ImitateFindings {
  std::size_t followed = 0;  // steps that follow a demonstration
  // How many demonstrations it follows that far, and the first few of them
  // (at most kFirstDemonstrations, 1-based, ascending). Not the whole list:
  // near the root of 100 k demonstrations it would be most of the output.
  std::size_t demonstrations = 0;
  std::vector<std::size_t> first_demonstrations;
  std::string leaves;  // where and how it leaves them
};

// The verdict on one sequence: what every check says, and the findings of
// the mode it was checked in (a type per mode: an imitate report has no
// broken constraints to forget to look at).
struct CheckReport {
  std::size_t steps = 0;                   // primitive steps checked
  bool consistent = true;                  // nothing broken (a prefix may be fine)
  bool complete = false;                   // a whole execution, nothing missing
  std::optional<std::size_t> first_error;  // the first step that broke something
  std::vector<std::string> notes;          // removed behaviors ignored, and the like
  std::variant<ImitateFindings, GeneralizeFindings> findings;
  // What the steps' arguments break of what was learned of parameters
  // (exec/parameters.hpp's check_arguments: a value outside its category,
  // an object left out of "every ..."), in words; empty for a task without
  // parameters.
  std::vector<std::string> parameters{};

  // What it was checked against.
  [[nodiscard]] Mode mode() const {
    return std::holds_alternative<GeneralizeFindings>(findings) ? Mode::generalize
                                                                : Mode::imitate;
  }
  // The findings of its mode (std::bad_variant_access for the other).
  [[nodiscard]] const GeneralizeFindings& generalize() const {
    return std::get<GeneralizeFindings>(findings);
  }
  [[nodiscard]] GeneralizeFindings& generalize() {
    return std::get<GeneralizeFindings>(findings);
  }
  [[nodiscard]] const ImitateFindings& imitate() const {
    return std::get<ImitateFindings>(findings);
  }
  [[nodiscard]] ImitateFindings& imitate() { return std::get<ImitateFindings>(findings); }
};

// How many of the demonstrations an imitate check follows it names.
inline constexpr std::size_t kFirstDemonstrations = 5;

// Against the constraint model (one sequence; several: a Checker).
[[nodiscard]] CheckReport check_generalize(const Model& model, const Constraints& c,
                                           const std::vector<Step>& steps);
// Against the demonstrated histories (the thesis's execution, step by step).
[[nodiscard]] CheckReport check_imitate(const std::shared_ptr<const Model>& model,
                                        const std::vector<Step>& steps);
// Either of the above by mode; `c` is used in generalize mode only.
[[nodiscard]] CheckReport check(const std::shared_ptr<const Model>& model,
                                const Constraints& c, const std::vector<Step>& steps,
                                Mode mode);

// A step to check and where the model has its behavior (Checker::locate,
// nullopt when it has none). A log of many sequences repeats a few distinct
// steps: a caller that locates each once spares the checker a lookup per
// step. `step` must outlive the check.
struct LocatedStep {
  const Step* step = nullptr;
  std::optional<MemberRef> where;
};

// Checks one sequence after another against the same model, each as the
// functions above would. What depends only on the model and the constraints
// (per instance its habits, the orders it must keep as bit masks and its
// fixed position; the fixed positions by position) is built once, so that a
// check costs about its steps rather than the size of the model. It shares
// the model and the constraints it checks against (LearnedTask::checker
// makes one); check() reuses scratch space, so a Checker serves one thread
// at a time.
class Checker {
 public:
  // Against the demonstrated histories: no constraints needed.
  explicit Checker(std::shared_ptr<const Model> model);
  // By mode; `constraints` (of `model`) are needed in generalize mode only.
  Checker(std::shared_ptr<const Model> model,
          std::shared_ptr<const Constraints> constraints, Mode mode);
  Checker(Checker&&) noexcept;
  Checker& operator=(Checker&&) noexcept;
  ~Checker();

  [[nodiscard]] Mode mode() const { return mode_; }
  // The model it checks against (its header has the task's catalogue).
  [[nodiscard]] const Model& model() const { return *model_; }
  [[nodiscard]] CheckReport check(const std::vector<Step>& steps);
  // The same, each step's `where` as locate() gives it.
  [[nodiscard]] CheckReport check(std::span<const LocatedStep> steps);
  // Gives back a report done with (written out, say): the next checks write
  // their texts into its strings rather than allocating new ones, as a
  // check of many sequences writes some fifty of them per sequence.
  // Optional; the reports are the same either way.
  void recycle(CheckReport&& report);
  // Model::locate: where the checked model has `behavior`.
  [[nodiscard]] std::optional<MemberRef> locate(std::string_view behavior) const;
  // The behaviors `parameters` quantifies ("Put every toy"): how many times
  // each is done is the number of objects present, not a demonstrated
  // amount, so generalize mode no longer compares their amounts or their
  // counts with the demonstrations' (check_arguments judges them: an object
  // left out, one done twice). Their first occurrence is still the
  // constraints': required, ordered. LearnedTask::checker calls it.
  void quantify(const ParameterModel& parameters);

 private:
  class Generalize;
  class Imitate;
  friend CheckReport check_generalize(const Model& model, const Constraints& c,
                                      const std::vector<Step>& steps);

  Mode mode_;
  std::shared_ptr<const Model> model_;
  std::vector<LocatedStep> located_;  // check(steps)'s, reused
  std::unique_ptr<Generalize> generalize_;
  std::unique_ptr<Imitate> imitate_;
};

}  // namespace precon
