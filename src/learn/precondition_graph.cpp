#include "learn/precondition_graph.hpp"

#include <functional>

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

}  // namespace precon
