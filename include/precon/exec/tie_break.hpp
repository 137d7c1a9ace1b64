// Deterministic tie-breaking: the same seed and history give the same choice
// on every platform and compiler (no std::uniform_int_distribution).
//
// Private: include "precon/exec/session.hpp", which includes this
// (docs/development.md, "The public API").
#pragma once
// IWYU pragma: private, include "precon/exec/session.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

#include "precon/learn/fwd.hpp"
#include "precon/task/parameters.hpp"
#include "precon/util/hash.hpp"

namespace precon {

// A choice among equal candidates as a function of the seed and of the
// history so far, kept up to date one unit at a time: a choice costs the
// same after a long history as after a short one, and asking again never
// changes the answer.
class TieBreak {
 public:
  explicit TieBreak(std::uint64_t seed) : hash_(mix64(seed)) {}

  // The history grew by `unit`.
  void advance(UnitId unit) {
    hash_ = mix64(hash_ ^ (static_cast<std::uint64_t>(unit) + 1));
    ++length_;
  }
  // One of n equal candidates, in [0, n).
  [[nodiscard]] std::size_t pick(std::size_t n) const {
    return scale_to(mix64(hash_ ^ (static_cast<std::uint64_t>(length_) << 32)), n);
  }

 private:
  std::uint64_t hash_;
  std::size_t length_ = 0;
};

struct Option;  // policy.hpp

// The policy's choice among non-empty `options` (choose(), policy.hpp),
// made first by the world where a learned behavior choice is about them
// (choose_behavior, exec/parameters.hpp): the options that start with the
// behavior it takes in `world` are the ones left to choose among. The
// options a planner keeps open for the world (Option::open) are taken only
// so: without a choice the world makes, the planned ones are chosen among.
// `parameters` may be null (nothing learned: choose() alone).
[[nodiscard]] Option choose_in_world(const Model& model, const std::vector<Option>& options,
                                     const TieBreak& tie, const ParameterModel* parameters,
                                     const WorldState& world);

// TieBreak(seed) advanced over `history`, then pick(n).
[[nodiscard]] std::size_t tie_break(std::uint64_t seed,
                                    const std::vector<UnitId>& history, std::size_t n);

}  // namespace precon
