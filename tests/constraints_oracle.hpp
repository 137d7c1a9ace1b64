// The constraint model's counts as precon first learned them (issue 15):
// demonstration by demonstration over the normalized view, with a matrix per
// demonstration. Kept as the test oracle of the one-pass counting in
// src/learn/constraints.cpp (issue 16): the two must agree on every task.
// The exclusive choices are found as docs/constraints.md states the rule
// (each pair's places read off the demonstrations), not as the code does.
#pragma once

#include <cstddef>
#include <vector>

#include "precon/learn/constraints.hpp"
#include "precon/learn/fwd.hpp"

namespace precon::test {

struct OraclePair {
  std::size_t holds = 0;
  std::size_t together = 0;
  std::size_t adjacent = 0;
};

struct ConstraintCountsOracle {
  std::vector<Instance> instances;  // in Constraints' order (unit, occurrence)
  std::vector<std::size_t> counts;
  std::vector<std::size_t> min_counts;
  std::vector<std::size_t> max_counts;
  std::vector<Choice> choices;
  std::vector<std::vector<OraclePair>> pairs;  // [before][after]
  std::vector<FixedPosition> fixed;
  std::vector<std::vector<InstanceId>> demonstrations;
};

[[nodiscard]] ConstraintCountsOracle count_constraints_oracle(const Model& model);

}  // namespace precon::test
