// precon eval: leave-one-demonstration-out on the user's own data. Would a
// model learned from the other demonstrations accept each one (per mode),
// which constraints rejected those it did not, and how acceptance and the
// number of constraints grow with the number of demonstrations: whether the
// user has shown enough (docs/cli.md, "precon eval").
// Private to precon (src/): not installed, not part of the public API.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "precon/exec/mode.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/fwd.hpp"
#include "precon/task/amount.hpp"
#include "precon/task/task.hpp"

namespace precon {

class LearnedTask;

struct EvaluateOptions {
  // How the constraints of every model are learned (as explain and check).
  ConstraintOptions constraints;
  // Leave-one-out holds out at most this many demonstrations (at least 1),
  // and each point of the learning curve checks at most this many: each
  // model learned costs O(N), so the whole costs
  // O((max_held_out + max_curve_points) · N) plus as many checks.
  std::size_t max_held_out = 50;
  // Points of the learning curve, at least 2 (1 and N-1 are always on it).
  // evaluate throws InputError for a limit below its minimum.
  std::size_t max_curve_points = 20;
  // Called with (0, total) first, then after each model learned.
  std::function<void(std::size_t done, std::size_t total)> progress;
};

// Why a held-out demonstration was rejected. The first three are the
// ConstraintKinds and have their names.
enum class RejectionKind {
  precedence,       // "Sa before E" broken
  strict_sequence,  // "B → E → V" interrupted
  fixed_position,   // "B always 5th" broken
  missing,          // an instance it never did ("CC", "St#2")
  extra,            // an occurrence beyond the count, or a behavior never learned
  amount,           // a total other than the target ("St#2 total 5")
  incomplete,       // nothing broken or missing, and still not a whole execution
  diverged,         // imitate: it leaves every demonstrated history
};

// "precedence", ..., "diverged": the JSON names.
[[nodiscard]] std::string_view to_string(RejectionKind kind);
[[nodiscard]] std::optional<RejectionKind> parse_rejection_kind(std::string_view text);

// One reason: the kind and what it names ("Sa before E", "CC#2", or for
// diverged the check's message without its step).
struct Rejection {
  RejectionKind kind = RejectionKind::precedence;
  std::string constraint;
  // What the held-out demonstration did, as its author would say it: "does
  // E before Sa", "does no CC", "does St in total 3 (the others 1)".
  std::string did;

  friend bool operator==(const Rejection&, const Rejection&) = default;
};

// How one mode judged one held-out demonstration.
struct Verdict {
  bool accepted = false;                   // the check's consistent && complete
  std::optional<std::size_t> first_error;  // the check's, 1-based
  std::vector<Rejection> reasons;          // empty when accepted
};

// A pair of values, one per Mode.
template <typename T>
struct ByMode {
  T imitate{};
  T generalize{};

  [[nodiscard]] T& operator[](Mode mode) {
    return mode == Mode::imitate ? imitate : generalize;
  }
  [[nodiscard]] const T& operator[](Mode mode) const {
    return mode == Mode::imitate ? imitate : generalize;
  }
};

struct HeldOut {
  std::size_t demonstration = 0;  // 0-based index into the task's demonstrations
  ByMode<Verdict> verdicts;
};

// One reason and the held-out demonstrations it rejected (0-based).
struct RejectionCount {
  Rejection reason;
  std::vector<std::size_t> demonstrations;
};

struct ModeSummary {
  std::size_t accepted = 0;
  std::size_t of = 0;  // held-out demonstrations checked
  // Most demonstrations first; ties in kind order, then by constraint.
  std::vector<RejectionCount> rejected_by;

  // accepted / of, exactly: the acceptance of models learned from N-1.
  [[nodiscard]] Amount acceptance() const;
};

// What the constraint model of one learned model holds.
struct ConstraintCounts {
  std::size_t precedence = 0;       // pairs in the transitive reduction
  std::size_t fixed_positions = 0;  // instances fixed at a position
  std::size_t generalized = 0;      // generalized behaviors (units of 2+ members)

  [[nodiscard]] std::size_t total() const {
    return precedence + fixed_positions + generalized;
  }
  friend bool operator==(const ConstraintCounts&, const ConstraintCounts&) = default;
};

// The model learned from the first `demonstrations`, checked against (at
// most max_held_out of) the ones after them.
struct CurvePoint {
  std::size_t demonstrations = 0;    // n, learned from
  std::vector<std::size_t> checked;  // 0-based, those checked
  ByMode<std::size_t> accepted;
  ConstraintCounts constraints;

  // accepted / checked, exactly.
  [[nodiscard]] Amount acceptance(Mode mode) const;
};

// Would more demonstrations still change the model? Judged on generalize,
// the mode that is meant to accept orders nobody showed.
enum class Sufficiency {
  // every held-out demonstration is accepted, and the last demonstration
  // did not change the constraint counts
  enough,
  // acceptance still rises along the curve (its last point above its half
  // point), or
  // the last demonstration changed the constraint counts
  show_more,
  // some are rejected, but acceptance no longer rises: the rejected ones
  // vary in ways the others do not, and more of the same will not settle it
  plateau,
};

// "enough", "show_more", "plateau".
[[nodiscard]] std::string_view to_string(Sufficiency s);

// Generalize acceptance along the learning curve as printed: from its half
// point to its last point (n = N-1).
enum class Trend { rises, flat, falls };

// "rises", "flat", "falls".
[[nodiscard]] std::string_view to_string(Trend t);

struct EvaluationReport {
  std::size_t demonstrations = 0;  // N
  // In increasing order; every demonstration unless N > max_held_out.
  std::vector<HeldOut> held_out;
  ByMode<ModeSummary> modes;
  std::vector<CurvePoint> curve;  // n increasing
  ConstraintCounts constraints;   // of the model learned from all N
  Sufficiency sufficiency = Sufficiency::show_more;
  // Index into curve: the point with the largest n <= N/2, what the curve's
  // last point is compared with. Twice the demonstrations is a step large
  // enough to see a trend. Both are rows of the printed curve, so that the
  // verdict says what the table shows.
  std::size_t half = 0;
  // Generalize acceptance from the half point to the last point.
  Trend trend = Trend::flat;
  // trend == Trend::rises.
  bool still_rising = false;
  // The constraint counts learned from the first N-1 differ from all N's.
  bool changed_by_last = false;

  // True when fewer than all demonstrations were held out.
  [[nodiscard]] bool sampled() const { return held_out.size() < demonstrations; }
};

// The demonstrations (0-based) held out of N: all when N <= k, else k evenly
// spaced ones, ⌊i·N/k⌋ for i = 0 .. k-1.
[[nodiscard]] std::vector<std::size_t> evenly_spaced(std::size_t n, std::size_t k);
// The n of the learning curve for N demonstrations: 1 .. N-1 when they are at
// most `points`, else `points` of them evenly spaced, always 1 and N-1:
// 1 + ⌊(i·(N-2) + ⌊(points-1)/2⌋) / (points-1)⌋ for i = 0 .. points-1.
[[nodiscard]] std::vector<std::size_t> curve_sizes(std::size_t n, std::size_t points);

// The task with only the demonstrations listed (0-based, in that order),
// keeping its name, threshold and catalogue: a model learned from it knows
// every behavior of the whole task and its allowed amounts.
[[nodiscard]] Task task_with(const Task& task, const std::vector<std::size_t>& keep);

// How a mode judges `steps` against `model` (its constraints learned with
// `c`): what evaluate records for one held-out demonstration.
[[nodiscard]] Verdict judge(const std::shared_ptr<const Model>& model,
                            const Constraints& c, const std::vector<Step>& steps,
                            Mode mode);
[[nodiscard]] ConstraintCounts count_constraints(const Model& model,
                                                 const Constraints& c);
// The accepted count and each reason's demonstrations over the held-out
// demonstrations, for one mode.
[[nodiscard]] ModeSummary summarize(const std::vector<HeldOut>& held_out, Mode mode);

// Throws InputError when the task has fewer than 2 demonstrations.
[[nodiscard]] EvaluationReport evaluate(const Task& task,
                                        const EvaluateOptions& options = {});
// The task a LearnedTask was learned from, its demonstrations as the model
// keeps them (the whole model's constraints come from `learned`).
[[nodiscard]] EvaluationReport evaluate(LearnedTask& learned,
                                        const EvaluateOptions& options = {});

namespace detail {
// For tests: the constraint statistics evaluate gives each fold, asked in
// this order, of the model's demonstrations cut into blocks at `held` and
// `sizes` as evaluate cuts them. A fold is all but held-out demonstration
// `demonstration` (`leave_out`) or the first `demonstration` of them (a
// curve size). nullopt where the fold is counted again (other units).
struct FoldAsked {
  std::size_t demonstration = 0;
  bool leave_out = false;
};
[[nodiscard]] std::vector<std::optional<ConstraintStatistics>> fold_statistics(
    const std::shared_ptr<const Model>& model, const std::vector<std::size_t>& held,
    const std::vector<std::size_t>& sizes, const std::vector<FoldAsked>& folds);
}  // namespace detail

}  // namespace precon
