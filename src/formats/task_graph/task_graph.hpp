// Task graphs: the learned precedence relation as a graph from START to END
// (`graph --precedence`), read from and compared with annotated task graphs
// (`precon compare`; docs/constraints.md).
#pragma once

#include <cstddef>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "precon/learn/fwd.hpp"
#include "precon/task/amount.hpp"

namespace precon {

// The precedence relation as a task graph: the transitive reduction, plus
// START -> every instance with no predecessor, every instance with no
// successor -> END. {"nodes": [...], "edges": [["START", "a"], ...]}.
[[nodiscard]] nlohmann::json precedence_graph_json(const Constraints& c);
// The same with "members": each generalized behavior's node and the steps it
// is made of, in order ({"W+T": ["W", "T"]}), so that the graph can be
// compared over single steps (expand_members).
[[nodiscard]] nlohmann::json precedence_graph_json(const Model& model,
                                                   const Constraints& c);
// The same graph in Graphviz DOT (render it with `dot -Tsvg`), in the font
// of every picture (kDotFont); `note`, when given, is its label (why it is
// only START -> END). `unit_notes`, when given, has a line or more per unit
// (by UnitId; empty for none) that its instances' nodes add under their ID:
// the behaviors with their parameters (unit_parameter_labels).
[[nodiscard]] std::string precedence_graph_dot(
    const Constraints& c, const std::string& title, std::string_view note = {},
    const std::vector<std::string>& unit_notes = {});
// The same graph as text: one "a -> b" line per edge.
[[nodiscard]] std::string precedence_graph_text(const Constraints& c);

// Edge precision, recall and F1 of a learned task graph against a reference.
struct GraphComparison {
  std::size_t learned = 0;    // edges in the learned graph
  std::size_t reference = 0;  // edges in the reference graph
  std::size_t matched = 0;    // edges in both
  std::vector<std::pair<std::string, std::string>> missing;  // reference only
  std::vector<std::pair<std::string, std::string>> extra;    // learned only

  // nullopt when the denominator is 0.
  [[nodiscard]] std::optional<Amount> precision() const;
  [[nodiscard]] std::optional<Amount> recall() const;
  [[nodiscard]] std::optional<Amount> f1() const;
};

// Reads a {"nodes", "edges"} task graph; throws InputError naming the file
// and what is wrong. Duplicate edges count once.
[[nodiscard]] std::vector<std::pair<std::string, std::string>> read_task_graph(
    const nlohmann::json& graph, const std::string& file);
// A task graph's "members" (empty when it has none); throws InputError when
// it is not an object of non-empty string lists.
[[nodiscard]] std::map<std::string, std::vector<std::string>> read_task_graph_members(
    const nlohmann::json& graph, const std::string& file);
// The edges over single steps: a node with members becomes the chain of its
// members, entered at the first and left at the last.
[[nodiscard]] std::vector<std::pair<std::string, std::string>> expand_members(
    const std::vector<std::pair<std::string, std::string>>& edges,
    const std::map<std::string, std::vector<std::string>>& members);
[[nodiscard]] GraphComparison compare_graphs(
    const std::vector<std::pair<std::string, std::string>>& learned,
    const std::vector<std::pair<std::string, std::string>>& reference);

}  // namespace precon
