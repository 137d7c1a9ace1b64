// The catalogue: which behaviors the robot has and what amounts each can do
// in one step (Table 4.1: flour 0.5, 1 or 2 cups; stir 1-4 times).
//
// Private: include "precon/task/task.hpp", which includes this
// (docs/development.md, "The public API").
#pragma once
// IWYU pragma: private, include "precon/task/task.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "precon/task/amount.hpp"
#include "precon/task/parameters.hpp"
#include "precon/util/hash.hpp"

namespace precon {

struct BehaviorSpec {
  std::string id;               // "F"
  std::string name;             // "Add Flour" (may be empty)
  std::vector<Amount> amounts;  // allowed in one step, ascending, distinct
  std::string unit;             // "cup" (may be empty)
  // The parameters its steps give values to, in declaration order
  // (parameters.hpp); none for a behavior of the thesis.
  std::vector<ParameterSpec> parameters{};

  // Whether one step of it can do `amount` (one of `amounts`).
  [[nodiscard]] bool allows(const Amount& amount) const;
};

class Catalogue {
 public:
  // Adds a behavior; throws Error if its ID is declared already or invalid.
  void add(BehaviorSpec spec);
  // Adds an amount to a behavior's allowed set, declaring it if needed.
  void allow(std::string_view id, const Amount& amount);
  // Gives a declared behavior these parameters (the ones validate() infers
  // for a task without a catalogue); throws InternalError if it is not declared.
  void set_parameters(std::string_view id, std::vector<ParameterSpec> parameters);

  [[nodiscard]] const BehaviorSpec* find(std::string_view id) const;
  [[nodiscard]] std::optional<std::size_t> index_of(std::string_view id) const;
  [[nodiscard]] const std::vector<BehaviorSpec>& behaviors() const { return behaviors_; }
  [[nodiscard]] bool empty() const { return behaviors_.empty(); }
  [[nodiscard]] bool allows(std::string_view id, const Amount& amount) const;

 private:
  std::vector<BehaviorSpec> behaviors_;  // in declaration order
  // ID -> position: index_of is called once per step when learning.
  StringMap<std::size_t> index_;
};

// "5 times", "2.5 cups", "1 minute", "0.5 cup", "2 tsp": an amount in a
// behavior's unit, in the plural above 1 (English rules: "2 pinches");
// abbreviations (no vowel, under three letters, tsp, min, ...) stay as they are.
[[nodiscard]] std::string format_quantity(const Amount& amount, const std::string& unit);

}  // namespace precon
