// Normalizing demonstrations (Chapter 3), before any graph is built:
// repeats are aggregated (generalization 3), irrelevant behaviors removed
// (generalization 2), and always-consecutive behaviors merged into
// generalized behaviors (1.3.2).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "precon/amount.hpp"
#include "precon/demonstration.hpp"
#include "precon/event_log.hpp"
#include "precon/task.hpp"

namespace precon {

using UnitId = std::uint32_t;

// What the robot executes as one piece: a behavior, or a generalized
// behavior whose members always happen consecutively ("B+E+V").
struct Unit {
  std::string id;                    // members joined by '+'
  std::vector<std::string> members;  // in execution order
  std::size_t demonstrations = 0;    // how many demonstrations contain it
};

// One occurrence of a unit in a normalized demonstration, with the total
// amount each member reached there.
struct UnitStep {
  UnitId unit = 0;
  std::vector<Amount> amounts;  // one per member

  friend bool operator==(const UnitStep&, const UnitStep&) = default;
};

using UnitSequence = std::vector<UnitStep>;

// Consecutive steps of one behavior that became a single step (St St St).
struct Repeat {
  std::size_t demonstration = 0;  // 0-based
  std::string behavior;
  std::vector<Amount> parts;
  Amount total;
};

// A behavior dropped for appearing in too few demonstrations.
struct Removal {
  std::string behavior;
  std::size_t demonstrations = 0;  // how many contained it
  std::size_t of = 0;              // how many there were
};

struct Normalized {
  std::vector<Unit> units;  // ordered by the catalogue position of the first member
  std::vector<UnitSequence> demonstrations;
  // The demonstrations after removal and aggregation, before merging.
  std::vector<std::vector<Step>> aggregated;
  std::vector<Removal> removed;
  std::vector<Repeat> repeats;
};

// The normalized demonstrations in compact form: one 32-bit symbol per unit
// step, a symbol being a distinct UnitStep (a unit with its members' totals).
class UnitLog {
 public:
  // The symbol for `step`, added when new.
  std::uint32_t intern(const UnitStep& step);
  void push(std::uint32_t symbol) { steps_.push_back(symbol); }
  void end_demonstration() { starts_.push_back(steps_.size()); }
  // Room for this many steps and demonstrations: pages reserved but never
  // written cost no memory, and each growth of a large buffer costs fresh
  // pages for a copy.
  void reserve_steps(std::size_t steps, std::size_t demonstrations);

  [[nodiscard]] std::size_t demonstration_count() const { return starts_.size() - 1; }
  [[nodiscard]] std::size_t step_count() const { return steps_.size(); }
  [[nodiscard]] std::span<const std::uint32_t> demonstration(std::size_t d) const {
    return {steps_.data() + starts_[d], steps_.data() + starts_[d + 1]};
  }
  [[nodiscard]] std::size_t symbol_count() const { return symbols_.size(); }
  [[nodiscard]] const UnitStep& symbol(std::uint32_t s) const { return symbols_[s]; }
  [[nodiscard]] UnitId unit_of(std::uint32_t s) const { return symbols_[s].unit; }
  // Demonstration d as UnitSteps.
  [[nodiscard]] UnitSequence sequence(std::size_t d) const;

 private:
  struct StepHash {
    std::size_t operator()(const UnitStep& step) const noexcept;
  };
  std::vector<std::uint32_t> steps_;
  std::vector<std::uint64_t> starts_{0};
  std::vector<UnitStep> symbols_;
  std::unordered_map<UnitStep, std::uint32_t, StepHash> symbol_ids_;
};

// What learning keeps of the normalization: everything else in Normalized
// is derived from it and the event log on demand (normalized_view).
struct CompactNormalized {
  std::vector<Unit> units;
  std::shared_ptr<UnitLog> demonstrations;  // shared with the prefix index
  std::vector<Removal> removed;
};

// Chapter 3's normalization over an event log, in the thesis's order:
// relevance, repeats, generalized behaviors.
[[nodiscard]] CompactNormalized normalize_log(const EventLog& log,
                                              const Catalogue& catalogue,
                                              const Amount& threshold);

// The full Normalized of a compact one (aggregated steps, repeats).
[[nodiscard]] Normalized normalized_view(const std::vector<Unit>& units,
                                         const std::vector<Removal>& removed,
                                         const UnitLog& demonstrations,
                                         const EventLog& log, const Catalogue& catalogue);

// Consecutive steps of the same behavior become one step with their total.
[[nodiscard]] std::vector<Step> aggregate_repeats(
    const std::vector<Step>& steps, std::vector<std::vector<Amount>>* parts = nullptr);

// Behaviors that appear in fewer than `threshold` of the demonstrations.
[[nodiscard]] std::vector<Removal> irrelevant_behaviors(const Task& task);
[[nodiscard]] std::vector<Removal> irrelevant_behaviors(const EventLog& log,
                                                        const Catalogue& catalogue,
                                                        const Amount& threshold);

// Chains of behaviors x -> y where every x is immediately followed by y and
// every y immediately preceded by x. The thesis states only the first half;
// without the second, a demonstration where x occurs without y would be
// rewritten with a y it never had.
[[nodiscard]] std::vector<std::vector<std::string>> generalized_behaviors(
    const std::vector<std::vector<Step>>& demonstrations, const Catalogue& catalogue);

// All of the above, in the thesis's order.
[[nodiscard]] Normalized normalize(const Task& task);

}  // namespace precon
