// Units and the unit log: what normalization (normalize.hpp) turns the
// demonstrations into, and what the precondition graphs and the prefix index
// are built over.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "precon/learn/fwd.hpp"
#include "precon/task/amount.hpp"
#include "precon/task/event_log.hpp"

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
  // A view of some of `whole`'s demonstrations, renumbered in their order:
  // the first `count` when `left_out` is `count` or more, otherwise all but
  // `left_out` (then `count` is whole's number less one). It shares whole's
  // steps (no copy: eval's folds, exec/evaluate.cpp) and has its symbols,
  // numbered as whole numbers them (some perhaps unused). A view is read,
  // never written; `whole` is no view.
  [[nodiscard]] static std::shared_ptr<const UnitLog> view(
      std::shared_ptr<const UnitLog> whole, std::size_t count, std::size_t left_out);
  // A view of `whole`'s demonstrations [from, to), renumbered from 0 (eval's
  // blocks), as above.
  [[nodiscard]] static std::shared_ptr<const UnitLog> range(
      std::shared_ptr<const UnitLog> whole, std::size_t from, std::size_t to);

  // The symbol for `step`, added when new.
  std::uint32_t intern(const UnitStep& step);
  void push(std::uint32_t symbol) { steps_.push_back(symbol); }
  // Appends the steps [first, last) in one piece (a stored log read back).
  template <typename Steps>
  void push_all(Steps first, Steps last) {
    steps_.insert(steps_.end(), first, last);
  }
  // Appends `steps` of another log, each symbol s as `symbols[s]`.
  void push_translated(std::span<const std::uint32_t> steps,
                       const std::uint32_t* symbols) {
    detail::push_translated(steps_, steps, symbols);
  }
  void end_demonstration() { starts_.push_back(steps_.size()); }
  // Room for this many steps and demonstrations: pages reserved but never
  // written cost no memory, and each growth of a large buffer costs fresh
  // pages for a copy.
  void reserve_steps(std::size_t steps, std::size_t demonstrations);

  [[nodiscard]] std::size_t demonstration_count() const {
    return view_ ? view_->count : starts_.size() - 1;
  }
  [[nodiscard]] std::size_t step_count() const {
    return view_ ? view_->steps : steps_.size();
  }
  [[nodiscard]] std::span<const std::uint32_t> demonstration(std::size_t d) const {
    if (view_) [[unlikely]]
      return view_->whole->demonstration(view_->first +
                                         (d < view_->left_out ? d : d + 1));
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
  struct View {
    std::shared_ptr<const UnitLog> whole;
    std::size_t first = 0;  // whole's number of the view's first demonstration
    std::size_t count = 0;
    std::size_t left_out = 0;
    std::size_t steps = 0;
  };
  // Set for a view (its steps_ and starts_ then unused; symbols_ copied).
  std::shared_ptr<const View> view_;
  [[nodiscard]] static std::shared_ptr<const UnitLog> viewing(
      std::shared_ptr<const UnitLog> whole, View v);
  std::vector<std::uint32_t> steps_;
  std::vector<std::uint64_t> starts_{0};
  std::vector<UnitStep> symbols_;
  std::unordered_map<UnitStep, std::uint32_t, StepHash> symbol_ids_;
};

}  // namespace precon
