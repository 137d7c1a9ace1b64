// Doing a total with the amounts a behavior can do in one step (Section 3.3:
// "add one cup of flour twice", not a quarter cup eight times).
#pragma once

#include <optional>
#include <vector>

#include "precon/task/amount.hpp"

namespace precon {

struct Decomposition {
  std::vector<Amount> parts;  // larger first
  Amount total;               // sum of parts
  bool exact = true;          // total equals the requested target
};

// The fewest steps from `allowed` (each usable any number of times) that sum
// to `target`, larger first; when no combination reaches it exactly, the
// largest reachable total below it. Exact (dynamic programming over the
// common denominator), not greedy, which fails for sets like {1, 3, 4}.
// Throws Error when the amounts are too fine to search exactly.
[[nodiscard]] Decomposition decompose(const Amount& target,
                                      const std::vector<Amount>& allowed);

// decompose(target, allowed).parts.front(), or nullopt when there are no
// parts; without listing the parts, so its cost does not grow with the
// number of steps (a session asks it once per step of a long repeat).
[[nodiscard]] std::optional<Amount> first_part(const Amount& target,
                                               const std::vector<Amount>& allowed);

}  // namespace precon
