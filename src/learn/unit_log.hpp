// Units and the unit log: what normalization (normalize.hpp) turns the
// demonstrations into, and what the precondition graphs and the prefix index
// are built over.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "precon/learn/fwd.hpp"
#include "precon/task/amount.hpp"

namespace precon {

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

// The normalized demonstrations in compact form: one 32-bit symbol per unit
// step, a symbol being a distinct UnitStep (a unit with its members' totals).
class UnitLog {
 public:
  // The symbol for `step`, added when new.
  std::uint32_t intern(const UnitStep& step);
  void push(std::uint32_t symbol) { steps_.push_back(symbol); }
  // Appends the steps [first, last) in one piece (a stored log read back).
  template <typename Steps>
  void push_all(Steps first, Steps last) {
    steps_.insert(steps_.end(), first, last);
  }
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

}  // namespace precon
