// The prefix index: every demonstrated history as a path in one tree, so that
// the units applicable after a history are found by walking it once instead
// of scanning every precondition graph (Section 3.4 done fast).
//
// A unit u is applicable after history h exactly when h is a complete branch
// of u's graph, that is when some demonstration begins with h then u; the
// branch's final count is the number of such demonstrations.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "precon/normalize.hpp"

namespace precon {

struct PrefixEdge {
  UnitId unit = 0;
  std::size_t count = 0;        // demonstrations through this edge
  std::vector<Amount> targets;  // amounts they used (most common; tie: earliest)
  std::size_t child = 0;
};

struct PrefixNode {
  std::vector<PrefixEdge> edges;  // ordered by unit
  std::size_t ends = 0;           // demonstrations that end here
};

class PrefixIndex {
 public:
  PrefixIndex() = default;
  explicit PrefixIndex(const std::vector<UnitSequence>& demonstrations);

  [[nodiscard]] static constexpr std::size_t root() { return 0; }
  // The node after `history`, or nullopt when no demonstration begins with it.
  [[nodiscard]] std::optional<std::size_t> find(const std::vector<UnitId>& history) const;
  [[nodiscard]] std::optional<std::size_t> step(std::size_t node, UnitId unit) const;
  [[nodiscard]] const PrefixNode& node(std::size_t index) const { return nodes_[index]; }
  [[nodiscard]] std::size_t size() const { return nodes_.size(); }

 private:
  std::vector<PrefixNode> nodes_;
};

}  // namespace precon
