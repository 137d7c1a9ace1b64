// Normalizing demonstrations (Chapter 3), before any graph is built:
// repeats are aggregated (generalization 3), irrelevant behaviors removed
// (generalization 2), and always-consecutive behaviors merged into
// generalized behaviors (1.3.2).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "precon/amount.hpp"
#include "precon/demonstration.hpp"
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

// Consecutive steps of the same behavior become one step with their total.
[[nodiscard]] std::vector<Step> aggregate_repeats(
    const std::vector<Step>& steps, std::vector<std::vector<Amount>>* parts = nullptr);

// Behaviors that appear in fewer than `threshold` of the demonstrations.
[[nodiscard]] std::vector<Removal> irrelevant_behaviors(const Task& task);

// Chains of behaviors x -> y where every x is immediately followed by y and
// every y immediately preceded by x. The thesis states only the first half;
// without the second, a demonstration where x occurs without y would be
// rewritten with a y it never had.
[[nodiscard]] std::vector<std::vector<std::string>> generalized_behaviors(
    const std::vector<std::vector<Step>>& demonstrations, const Catalogue& catalogue);

// All of the above, in the thesis's order.
[[nodiscard]] Normalized normalize(const Task& task);

}  // namespace precon
