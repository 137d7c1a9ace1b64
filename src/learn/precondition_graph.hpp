// The precondition graph of one unit (Section 3.3): the histories that
// preceded it in the demonstrations, shared as a tree from the root.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "learn/normalize.hpp"

namespace precon {

// The NULL node's unit: nothing was done before the root.
inline constexpr UnitId kNullUnit = static_cast<UnitId>(-1);

struct GraphNode {
  UnitId unit = kNullUnit;            // for the root, the graph's own unit
  std::size_t level = 0;              // 0 for the root, 1 under it, ...
  std::size_t final_count = 0;        // times a history ended here ("final state")
  std::vector<std::size_t> children;  // indices into nodes()
};

// A root-to-final path: one history that preceded the unit, and how often.
struct Branch {
  std::vector<UnitId> history;  // empty for the NULL node
  std::size_t count = 0;
};

class PreconditionGraph {
 public:
  explicit PreconditionGraph(UnitId root);

  // Records that `history` preceded the root unit once more.
  void add_history(const std::vector<UnitId>& history);
  // Adds every occurrence of the root unit in the demonstrations.
  void add_demonstrations(const std::vector<UnitSequence>& demonstrations);

  [[nodiscard]] UnitId root() const { return nodes_.front().unit; }
  [[nodiscard]] const std::vector<GraphNode>& nodes() const { return nodes_; }
  // The node a history leads to, or nullopt if no branch starts with it.
  [[nodiscard]] const GraphNode* find(const std::vector<UnitId>& history) const;
  // Section 3.4: the history matches a complete branch (root to a final state).
  // Returns the final count, 0 when it does not match.
  [[nodiscard]] std::size_t matching_count(const std::vector<UnitId>& history) const;
  [[nodiscard]] std::vector<Branch> branches() const;

  // A node whose unit is the root itself: drawn as an edge back to the root
  // (Figure 3.4).
  [[nodiscard]] bool points_to_root(const GraphNode& node) const;
  // The thesis's label: unit, level, and "_count" on final states ("c3_1").
  [[nodiscard]] std::string label(const GraphNode& node,
                                  const std::vector<Unit>& units) const;

 private:
  std::size_t child(std::size_t parent, UnitId unit, std::size_t level);

  std::vector<GraphNode> nodes_;  // nodes_[0] is the root
};

// One graph per unit, built from the normalized demonstrations.
[[nodiscard]] std::vector<PreconditionGraph> build_graphs(const Normalized& normalized);
// One unit's graph alone, from the unit log: build_graphs(...)[unit] node for
// node, without the others. Together a large log's graphs are most of its
// memory (a gigabyte at 100,000 demonstrations of 17 units), and a page
// shows one or a few of them.
[[nodiscard]] PreconditionGraph build_graph(const UnitLog& log, UnitId unit);
// The number of states of each of the `units` graphs
// (build_graphs(...)[u].nodes().size()), counted on the prefix index of the
// same demonstrations without building a graph: one pass over the index's
// nodes and the demonstrations' tails.
[[nodiscard]] std::vector<std::size_t> graph_sizes(const PrefixIndex& index,
                                                   std::size_t units);

}  // namespace precon
