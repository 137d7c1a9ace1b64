// Precondition graphs as pictures (Figures 3.1-3.5): Graphviz DOT text, and
// SVG or PNG drawn by Graphviz's `dot` program (docs/visualization.md).
#pragma once

#include <chrono>
#include <string>
#include <string_view>
#include <vector>

#include "learn/precondition_graph.hpp"
#include "precon/learn/model.hpp"
#include "precon/learn/parameters.hpp"

namespace precon {

struct DotOptions {
  // Prefixes every id Graphviz writes into SVG (graph, clusters, nodes,
  // edges), so that several graphs can live in one HTML page. Empty: none.
  std::string id_prefix;
  // graph_dot: draw the unit's title (ID, names, support) above the graph.
  bool title = true;
  // Draw a legend of the shapes, colours and labels beside the graphs (for a
  // picture on its own: `graph --format svg`).
  bool legend = false;
  // graphs_dot: the picture's label, wrapped; says why a model with no unit
  // has no graph (otherwise Graphviz draws an empty, silent picture).
  std::string note;
  // What was learned of the behaviors' parameters (issue 36): each unit's
  // title names its members that take some, with them
  // (behavior_with_parameters). Null, or a catalogue without parameters:
  // the titles of before.
  const ParameterModel* parameters = nullptr;
};

// A behavior with what was learned of its parameters, as the graphs label
// it: "Clean(toy: toy that is blue or yellow)", "Put(toy: every toy, place:
// box or shelf)", "Push(chair: chair_1, distance: 10 cm (8–12))"; empty for a
// behavior that declares none (docs/visualization.md).
[[nodiscard]] std::string behavior_with_parameters(const Model& model,
                                                   const ParameterModel& parameters,
                                                   const std::string& behavior);
// Per unit of the model (by UnitId), its members that take parameters so
// labelled, one a line ("" for a unit without): what the precedence task
// graph's nodes add under their ID.
[[nodiscard]] std::vector<std::string> unit_parameter_labels(
    const Model& model, const ParameterModel& parameters);

// The font of every picture precon draws: the precondition graphs and the
// task graph (`graph --precedence`, the report's) alike.
inline constexpr std::string_view kDotFont = "Helvetica";
// `graph [...]`, `node [...]` and `edge [...]` lines setting kDotFont (12
// points, 10 on edges), each starting with `indent`.
[[nodiscard]] std::string dot_font_attributes(std::string_view indent = "  ");
// `text` as a DOT label of lines of about `width` characters, broken at
// spaces: a long note stays readable in a picture.
[[nodiscard]] std::string wrapped_label(std::string_view text, std::size_t width = 72);

// How the nodes of a model's precondition graphs are labelled
// (docs/visualization.md). The thesis's "c3_1" (c at level 3, a final state
// once) when it cannot be misread: every unit ID ends in a letter and none is
// NULL. Otherwise, for every graph of the model, the ID and the level are
// separated by ':', which no ID contains ("b12:1", "b12:1_2"), so that b12 at
// level 1 and b1 at level 21 differ.
class NodeLabels {
 public:
  explicit NodeLabels(const std::vector<Unit>& units);
  [[nodiscard]] bool thesis() const { return thesis_; }
  // The label of one node ("c3_1"; the root: its unit's ID; "NULL1_2").
  [[nodiscard]] std::string operator()(const GraphNode& node) const;
  // What the NULL node is called: "NULL", or "(none)" if a unit is NULL.
  [[nodiscard]] const std::string& null_name() const { return null_name_; }
  // A label made of these parts, in this model's notation.
  [[nodiscard]] std::string compose(const std::string& id, std::size_t level,
                                    std::size_t final_count) const;

 private:
  const std::vector<Unit>* units_;
  bool thesis_ = true;
  std::string null_name_ = "NULL";
};

// One unit's precondition graph as a DOT digraph: the root on top, one rank
// per level, thesis labels ("c3_1"), final states with a double border, the
// NULL node, and back edges to the root (Figure 3.4).
[[nodiscard]] std::string graph_dot(const Model& model, UnitId unit,
                                    const DotOptions& options = {});
// The same for a graph of one of the model's units built by the caller (as
// build_graphs builds it): a page that draws a few small graphs of a large
// model need not build every graph.
[[nodiscard]] std::string graph_dot(const Model& model, const PreconditionGraph& graph,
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

// How Graphviz is run: which program, and how long it may take before it
// (and all it started) is stopped: a hung `dot` must not hang precon. The
// front end decides (the program: PRECON_DOT_TIMEOUT); `wait_longer`, when
// not empty, ends the timeout's message with how its user waits longer.
struct DotRendering {
  std::string program = "dot";
  std::chrono::milliseconds timeout = std::chrono::seconds(60);
  std::string wait_longer;  // "PRECON_DOT_TIMEOUT=SECONDS waits longer"
};
[[nodiscard]] std::string render_dot(std::string_view dot, std::string_view format,
                                     const DotRendering& rendering);

}  // namespace precon
