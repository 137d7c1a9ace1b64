// Precondition graphs as pictures (Figures 3.1-3.5): Graphviz DOT text, and
// SVG or PNG drawn by Graphviz's `dot` program (docs/visualization.md).
#pragma once

#include <string>
#include <string_view>

#include "precon/learn/model.hpp"

namespace precon {

struct DotOptions {
  // Prefixes every id Graphviz writes into SVG (graph, clusters, nodes,
  // edges), so that several graphs can live in one HTML page. Empty: none.
  std::string id_prefix;
  // graph_dot: draw the unit's title (ID, names, support) above the graph.
  bool title = true;
};

// One unit's precondition graph as a DOT digraph: the root on top, one rank
// per level, thesis labels ("c3_1"), final states with a double border, the
// NULL node, and back edges to the root (Figure 3.4).
[[nodiscard]] std::string graph_dot(const Model& model, UnitId unit,
                                    const DotOptions& options = {});
// Every unit's graph side by side, one cluster each, in catalogue order.
[[nodiscard]] std::string graphs_dot(const Model& model, const DotOptions& options = {});

// A DOT double-quoted string for arbitrary text ("a \"b\"").
[[nodiscard]] std::string dot_quote(std::string_view text);

// The output formats of render_dot.
[[nodiscard]] bool is_render_format(std::string_view format);  // "svg" or "png"

// Draws DOT text with Graphviz: runs `program -T<format>` (no shell) and
// returns what it wrote. Throws Error when the program is missing or rejects
// the input (with Graphviz's message).
[[nodiscard]] std::string render_dot(std::string_view dot, std::string_view format,
                                     const std::string& program = "dot");

}  // namespace precon
