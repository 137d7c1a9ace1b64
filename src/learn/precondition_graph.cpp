#include "learn/precondition_graph.hpp"

#include <bit>
#include <functional>
#include <utility>

#include "learn/prefix_index.hpp"

namespace precon {

PreconditionGraph::PreconditionGraph(UnitId root) {
  nodes_.push_back(GraphNode{root, 0, 0, {}});
}

std::size_t PreconditionGraph::child(std::size_t parent, UnitId unit, std::size_t level) {
  for (std::size_t c : nodes_[parent].children) {
    if (nodes_[c].unit == unit) return c;
  }
  nodes_.push_back(GraphNode{unit, level, 0, {}});
  nodes_[parent].children.push_back(nodes_.size() - 1);
  return nodes_.size() - 1;
}

void PreconditionGraph::add_history(const std::vector<UnitId>& history) {
  std::size_t at = 0;
  if (history.empty()) {
    at = child(0, kNullUnit, 1);
  } else {
    for (std::size_t i = 0; i < history.size(); ++i) at = child(at, history[i], i + 1);
  }
  ++nodes_[at].final_count;
}

void PreconditionGraph::add_demonstrations(
    const std::vector<UnitSequence>& demonstrations) {
  for (const auto& demo : demonstrations) {
    std::vector<UnitId> history;
    for (const auto& step : demo) {
      if (step.unit == root()) add_history(history);
      history.push_back(step.unit);
    }
  }
}

const GraphNode* PreconditionGraph::find(const std::vector<UnitId>& history) const {
  std::size_t at = 0;
  auto descend = [&](UnitId unit) {
    for (std::size_t c : nodes_[at].children) {
      if (nodes_[c].unit == unit) {
        at = c;
        return true;
      }
    }
    return false;
  };
  if (history.empty()) return descend(kNullUnit) ? &nodes_[at] : nullptr;
  for (UnitId unit : history) {
    if (!descend(unit)) return nullptr;
  }
  return &nodes_[at];
}

std::size_t PreconditionGraph::matching_count(const std::vector<UnitId>& history) const {
  const GraphNode* node = find(history);
  return node == nullptr ? 0 : node->final_count;
}

std::vector<Branch> PreconditionGraph::branches() const {
  std::vector<Branch> out;
  std::vector<UnitId> path;
  std::function<void(std::size_t)> walk = [&](std::size_t at) {
    const GraphNode& node = nodes_[at];
    if (node.unit != kNullUnit) path.push_back(node.unit);
    if (node.final_count > 0) out.push_back(Branch{path, node.final_count});
    for (std::size_t c : node.children) walk(c);
    if (node.unit != kNullUnit) path.pop_back();
  };
  for (std::size_t c : nodes_[0].children) walk(c);
  return out;
}

bool PreconditionGraph::points_to_root(const GraphNode& node) const {
  return node.level > 0 && node.unit == root();
}

std::string PreconditionGraph::label(const GraphNode& node,
                                     const std::vector<Unit>& units) const {
  std::string name = node.unit == kNullUnit ? "NULL" : units.at(node.unit).id;
  if (node.level == 0) return name;
  name += std::to_string(node.level);
  if (node.final_count > 0) name += "_" + std::to_string(node.final_count);
  return name;
}

std::vector<PreconditionGraph> build_graphs(const Normalized& normalized) {
  std::vector<PreconditionGraph> graphs;
  for (UnitId u = 0; u < normalized.units.size(); ++u) graphs.emplace_back(u);
  for (const auto& demo : normalized.demonstrations) {
    std::vector<UnitId> history;
    for (const auto& step : demo) {
      graphs[step.unit].add_history(history);
      history.push_back(step.unit);
    }
  }
  return graphs;
}

namespace {

// graph_sizes: a state is the root, the NULL node when some
// demonstration begins with the unit, and each distinct prefix q (of at
// least one step) of a history before the unit: a prefix that some
// demonstration beginning with q continues with the unit at or after
// position |q|. The index's nodes are the prefixes two demonstrations
// share: each counts for the units its demonstrations do from its depth on.
// Past a node, a demonstration's tail is its own: its prefixes that end at
// positions k+1..j count for a unit last done at position j.
class GraphSizes {
 public:
  GraphSizes(const PrefixIndex& index, std::size_t units)
      : index_(index),
        log_(index_.demonstrations()),
        units_(units),
        words_((units_ + 63) / 64),
        sizes_(units_, 1),
        last_(units_, kNever) {}

  std::vector<std::size_t> count() {
    for (const PrefixEdge& e : index_.next(PrefixIndex::root())) ++sizes_[e.unit];
    std::vector<std::uint64_t> below(words_, 0);
    walk(PrefixIndex::root(), 0, below);
    return sizes_;
  }

 private:
  static constexpr std::size_t kNever = static_cast<std::size_t>(-1);

  struct Frame {
    PrefixIndex::Cursor at;
    std::size_t depth = 0;
    std::vector<PrefixEdge> edges;
    std::size_t next = 0;
    std::vector<std::uint64_t> below;  // units done from `depth` on
  };

  static void mark(std::vector<std::uint64_t>& set, UnitId u) {
    set[u / 64] |= std::uint64_t{1} << (u % 64);
  }

  // Explicitly stacked: a prefix shared by two long demonstrations is as
  // deep as they are.
  void walk(PrefixIndex::Cursor root, std::size_t depth, std::vector<std::uint64_t>& out) {
    std::vector<Frame> stack;
    stack.push_back(Frame{root, depth, index_.next(root), 0, out});
    while (true) {
      Frame& top = stack.back();
      if (top.next == top.edges.size()) {
        Frame done = std::move(stack.back());
        stack.pop_back();
        if (done.depth > 0) add_node(done.below);
        if (stack.empty()) {
          out = std::move(done.below);
          return;
        }
        for (std::size_t w = 0; w < words_; ++w) stack.back().below[w] |= done.below[w];
        continue;
      }
      const PrefixEdge e = top.edges[top.next++];
      mark(top.below, e.unit);
      auto child = index_.step(top.at, e.unit);
      if (!child) continue;
      if (child->demo != PrefixIndex::Cursor::kNoDemo) {
        add_tail(child->demo, top.depth, top.below);
        continue;
      }
      stack.push_back(
          Frame{*child, top.depth + 1, index_.next(*child), 0,
                std::vector<std::uint64_t>(words_, 0)});
    }
  }

  void add_node(const std::vector<std::uint64_t>& below) {
    for (std::size_t w = 0; w < words_; ++w) {
      for (std::uint64_t bits = below[w]; bits != 0; bits &= bits - 1)
        ++sizes_[w * 64 + static_cast<std::size_t>(std::countr_zero(bits))];
    }
  }

  // Demonstration d's own tail, from position k on.
  void add_tail(std::uint32_t d, std::size_t k, std::vector<std::uint64_t>& below) {
    auto steps = log_.demonstration(d);
    touched_.clear();
    for (std::size_t p = k; p < steps.size(); ++p) {
      UnitId u = log_.unit_of(steps[p]);
      if (last_[u] == kNever) touched_.push_back(u);
      last_[u] = p;
    }
    for (UnitId u : touched_) {
      mark(below, u);
      sizes_[u] += last_[u] - k;
      last_[u] = kNever;
    }
  }

  const PrefixIndex& index_;
  const UnitLog& log_;
  std::size_t units_;
  std::size_t words_;
  std::vector<std::size_t> sizes_;
  std::vector<std::size_t> last_;  // per unit: its last position in a tail
  std::vector<UnitId> touched_;
};

}  // namespace

std::vector<std::size_t> graph_sizes(const PrefixIndex& index, std::size_t units) {
  return GraphSizes(index, units).count();
}

PreconditionGraph build_graph(const UnitLog& log, UnitId unit) {
  PreconditionGraph graph(unit);
  std::vector<UnitId> history;
  for (std::size_t d = 0; d < log.demonstration_count(); ++d) {
    history.clear();
    for (std::uint32_t s : log.demonstration(d)) {
      const UnitId u = log.unit_of(s);
      if (u == unit) graph.add_history(history);
      history.push_back(u);
    }
  }
  return graph;
}

}  // namespace precon
