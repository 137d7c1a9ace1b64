#include "formats/dot/dot.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

#include "learn/precondition_graph.hpp"
#include "learn/parameter_words.hpp"
#include "learn/unit_log.hpp"
#include "precon/learn/model.hpp"
#include "precon/learn/parameters.hpp"
#include "precon/util/error.hpp"
#include "util/ascii.hpp"
#include "util/process.hpp"
#include "util/strings.hpp"

namespace precon {
namespace {

// Print-friendly colours: light fills, dark lines.
constexpr const char* kRootFill = "#dce8f5";
constexpr const char* kFinalFill = "#fdf3d7";
constexpr const char* kNullFill = "#eeeeee";
constexpr const char* kBackColor = "#b03a2e";

using detail::is_ascii_letter;

// The members' catalogue names ("F: Add Flour, St: Stir"), when there are any.
std::string member_names(const Model& model, const Unit& unit) {
  std::string names;
  for (const auto& member : unit.members) {
    const BehaviorSpec* spec = model.catalogue().find(member);
    if (spec == nullptr || spec->name.empty()) continue;
    names += (names.empty() ? "" : ", ") + member + ": " + spec->name;
  }
  return names;
}

// A number parameter as a graph names it: its target and the range seen
// ("10 cm (8–12)"), a constant's value, the values seen without a target,
// else its declaration ("number in cm").
std::string number_phrase(const ParameterSpec& spec, const LearnedParameter* learned) {
  const std::string unit = spec.unit.empty() ? "" : " " + spec.unit;
  if (learned == nullptr || (!learned->target && learned->seen.empty()))
    return "number" + (spec.unit.empty() ? "" : " in " + spec.unit);
  if (!learned->target) return detail::either(learned->seen, "or") + unit;
  std::string text = learned->target->to_string() + unit;
  if (!learned->constant && learned->low && learned->high)
    text += " (" + learned->low->to_string() + "\u2013" + learned->high->to_string() + ")";
  return text;
}

// An object parameter as a graph names it: its learned category ("toy
// that is blue or yellow", "any toy"), a constant's value, the values seen
// where a rule chooses ("box or shelf"), else its declared category ("toy").
std::string object_phrase(const Task& header, const ParameterSpec& spec,
                          const LearnedParameter* learned) {
  if (learned == nullptr) return describe_category(header, Category{}, spec.category);
  if (learned->constant) return *learned->constant;
  if (learned->rule) return detail::either(learned->seen, "or");
  const std::string noun = describe_category(header, learned->category, spec.category);
  return learned->any ? "any " + noun : noun;
}

// One parameter as a graph names it: "every toy" for a quantified one, else
// what was learned of it in a few words.
std::string parameter_phrase(const Model& model, const ParameterModel& parameters,
                             const std::string& behavior, const ParameterSpec& spec) {
  const Quantifier* q = parameters.quantifier(behavior);
  if (q != nullptr && q->parameter == spec.name)
    return "every " + describe_category(model.header(), q->category, spec.category);
  const LearnedParameter* learned = parameters.find(behavior, spec.name);
  return spec.kind == ParameterKind::number ? number_phrase(spec, learned)
                                            : object_phrase(model.header(), spec, learned);
}

// The members that take parameters, one a line ("Clean(toy: toy that is
// blue or yellow)"); empty without learned parameters.
std::string member_parameters(const Model& model, const Unit& unit,
                              const ParameterModel* parameters) {
  if (parameters == nullptr) return "";
  std::string lines;
  for (const auto& member : unit.members) {
    std::string label = behavior_with_parameters(model, *parameters, member);
    if (!label.empty()) lines += (lines.empty() ? "" : "\n") + label;
  }
  return lines;
}

// The heading of a unit's graph: ID, names, parameters, and how many
// demonstrations had it.
std::string unit_title(const Model& model, UnitId id, const ParameterModel* parameters) {
  const Unit& unit = model.unit(id);
  std::string title = unit.id;
  if (unit.members.size() > 1) title += "  (generalized behavior)";
  std::string names = member_names(model, unit);
  if (!names.empty()) title += "\n" + names;
  std::string arguments = member_parameters(model, unit, parameters);
  if (!arguments.empty()) title += "\n" + arguments;
  title += "\nin " + std::to_string(unit.demonstrations) + " of " +
           std::to_string(model.demonstration_count()) + " demonstrations";
  return title;
}

// Graphviz reads "&name;" in labels as an entity, so a literal '&' must be
// written as one too.
std::string label_text(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (c == '&') {
      out += "&amp;";
    } else {
      out += c;
    }
  }
  return out;
}

// Writes the nodes and edges of one unit's graph. Node names are
// "u<unit>n<index>" (indices into PreconditionGraph::nodes()).
class GraphWriter {
 public:
  GraphWriter(const Model& model, UnitId unit, const DotOptions& options,
              std::string indent)
      : GraphWriter(model, model.graphs().at(unit), options, std::move(indent)) {}
  GraphWriter(const Model& model, const PreconditionGraph& graph,
              const DotOptions& options, std::string indent)
      : model_(model),
        unit_(graph.root()),
        graph_(graph),
        options_(options),
        labels_(model.units()),
        indent_(std::move(indent)) {}

  std::string write() {
    parents_.assign(graph_.nodes().size(), 0);
    for (std::size_t i = 0; i < graph_.nodes().size(); ++i) {
      for (std::size_t c : graph_.nodes()[i].children) parents_[c] = i;
    }
    write_root();
    for (std::size_t i = 1; i < graph_.nodes().size(); ++i) {
      if (!graph_.points_to_root(graph_.nodes()[i])) write_node(i);
    }
    for (std::size_t i = 1; i < graph_.nodes().size(); ++i) write_edge(i);
    write_ranks();
    return out_;
  }

 private:
  [[nodiscard]] std::string name(std::size_t node) const {
    return "u" + std::to_string(unit_) + "n" + std::to_string(node);
  }

  // ", id=\"P-...\"" when ids are prefixed.
  [[nodiscard]] std::string id_attr(const std::string& local) const {
    if (options_.id_prefix.empty()) return "";
    return ", id=" + dot_quote(options_.id_prefix + "-" + local);
  }

  // The node a node is drawn as: a node that is the root again is drawn as
  // the root itself, so that what follows it continues from the root.
  [[nodiscard]] std::size_t drawn_as(std::size_t node) const {
    return graph_.points_to_root(graph_.nodes()[node]) ? 0 : node;
  }

  [[nodiscard]] std::string label(std::size_t node) const {
    return labels_(graph_.nodes()[node]);
  }

  // "a b c": the history from the root down to a node.
  [[nodiscard]] std::string history(std::size_t node) const {
    std::vector<UnitId> path;
    for (std::size_t at = node; at != 0; at = parents_[at]) {
      if (graph_.nodes()[at].unit != kNullUnit)
        path.insert(path.begin(), graph_.nodes()[at].unit);
    }
    return path.empty() ? "nothing" : model_.describe(path);
  }

  [[nodiscard]] std::string tooltip(std::size_t node) const {
    const GraphNode& n = graph_.nodes()[node];
    std::string root = model_.unit(unit_).id;
    std::string text =
        "after " + history(node) + " (level " + std::to_string(n.level) + ")";
    if (n.final_count > 0) {
      text += ": final state, " + root + " followed it " + std::to_string(n.final_count) +
              " " + plural(n.final_count, "time");
    }
    return text;
  }

  void write_root() {
    out_ +=
        indent_ + dot_quote(name(0)) + " [label=" + dot_quote(label_text(label(0))) +
        ", shape=box, style=\"rounded,filled,bold\", fillcolor=\"" + kRootFill +
        "\", class=\"root\", tooltip=" +
        dot_quote(label_text(model_.unit(unit_).id + ": the behavior whose "
                                                     "preconditions this graph holds")) +
        id_attr(name(0)) + "];\n";
  }

  void write_node(std::size_t node) {
    const GraphNode& n = graph_.nodes()[node];
    bool is_null = n.unit == kNullUnit;
    bool is_final = n.final_count > 0;
    std::string attrs = "label=" + dot_quote(label_text(label(node)));
    if (is_final) attrs += ", peripheries=2";
    if (is_null || is_final) {
      attrs += ", style=filled, fillcolor=\"" +
               std::string(is_null ? kNullFill : kFinalFill) + "\"";
    }
    std::string cls = is_null ? "null" : "";
    if (is_final) cls += std::string(cls.empty() ? "" : " ") + "final";
    if (!cls.empty()) attrs += ", class=" + dot_quote(cls);
    attrs += ", tooltip=" + dot_quote(label_text(tooltip(node)));
    out_ += indent_ + dot_quote(name(node)) + " [" + attrs + id_attr(name(node)) + "];\n";
  }

  void write_edge(std::size_t node) {
    const GraphNode& n = graph_.nodes()[node];
    std::size_t parent = parents_[node];
    std::string from = name(drawn_as(parent));
    std::string id = id_attr(name(parent) + "-" + name(node));
    if (graph_.points_to_root(n)) {
      // Figure 3.4: the parent points back up to the root; the edge carries the
      // label the node would have had, with its final count.
      out_ += indent_ + dot_quote(from) + " -> " + dot_quote(name(0)) +
              " [style=dashed, color=\"" + kBackColor + "\", fontcolor=\"" + kBackColor +
              "\", constraint=false, label=" + dot_quote(label_text(label(node))) +
              ", class=\"back\", tooltip=" +
              dot_quote(label_text(tooltip(node) + ": back to the root")) + id + "];\n";
      return;
    }
    if (graph_.points_to_root(graph_.nodes()[parent])) {
      // What followed the root's return continues from the root; minlen keeps
      // the node on the rank of its level.
      out_ += indent_ + dot_quote(from) + " -> " + dot_quote(name(node)) +
              " [style=dashed, color=\"" + kBackColor + "\", fontcolor=\"" + kBackColor +
              "\", dir=none, minlen=" + std::to_string(n.level) +
              ", label=" + dot_quote(label_text("after " + label(parent))) +
              ", class=\"continued\"" + id + "];\n";
      return;
    }
    out_ += indent_ + dot_quote(from) + " -> " + dot_quote(name(node)) + " [dir=none" +
            id + "];\n";
  }

  // One rank per level, as in the thesis's figures.
  void write_ranks() {
    std::map<std::size_t, std::vector<std::size_t>> levels;
    for (std::size_t i = 1; i < graph_.nodes().size(); ++i) {
      if (!graph_.points_to_root(graph_.nodes()[i])) {
        levels[graph_.nodes()[i].level].push_back(i);
      }
    }
    for (const auto& [level, nodes] : levels) {
      out_ += indent_ + "{rank=same;";
      for (std::size_t i : nodes) out_ += " " + dot_quote(name(i)) + ";";
      out_ += "}\n";
    }
  }

  const Model& model_;
  UnitId unit_;
  const PreconditionGraph& graph_;
  const DotOptions& options_;
  NodeLabels labels_;
  std::string indent_;
  std::vector<std::size_t> parents_;
  std::string out_;
};

std::string header(const std::string& title, const DotOptions& options) {
  std::string out = "digraph " + dot_quote(title) + " {\n" + dot_font_attributes();
  out += "  graph [nodesep=0.3, ranksep=0.45, ordering=out";
  if (!options.id_prefix.empty()) out += ", id=" + dot_quote(options.id_prefix);
  out += "];\n";
  out += "  node [shape=ellipse, height=0.35];\n";
  out += "  edge [arrowsize=0.7];\n";
  return out;
}

// Figure-style legend: one example of each kind of node and edge, labelled
// in the model's notation.
// Placed below the graphs (an invisible edge from `anchor`, a root, longer
// than the deepest level), so that it widens the picture no more than needed.
std::string legend_dot(const Model& model, const std::string& anchor,
                       const std::string& indent) {
  NodeLabels labels(model.units());
  std::size_t deepest = 0;
  for (const auto& graph : model.graphs()) {
    for (const auto& n : graph.nodes()) deepest = std::max(deepest, n.level);
  }
  auto node = [&](const std::string& name, const std::string& label,
                  const std::string& attrs) {
    return indent + "  " + dot_quote(name) + " [label=" + dot_quote(label_text(label)) +
           (attrs.empty() ? "" : ", " + attrs) + "];\n";
  };
  std::string x3 = labels.compose("x", 3, 0);
  std::string x3_2 = labels.compose("x", 3, 2);
  std::string null1 = labels.compose(labels.null_name(), 1, 1);
  std::string out = indent + "subgraph \"cluster_legend\" {\n";
  out += indent +
         "  graph [label=\"legend\", labelloc=t, style=\"rounded,dashed\", "
         "color=\"#999999\", fontsize=10, id=\"legend\"];\n";
  out += indent + "  node [fontsize=10];\n";
  out += node("legend_root", "R: the behavior whose\npreconditions the graph holds",
              "shape=box, style=\"rounded,filled,bold\", fillcolor=\"" +
                  std::string(kRootFill) + "\"");
  out += node(
      "legend_level",
      x3 + ": x done as step 3\nof the history (level 3;\nlevel 1 = the first step)", "");
  out +=
      node("legend_final",
           x3_2 + ": the history ended here\n(a final state) 2 times:\nthen R was done",
           "peripheries=2, style=filled, fillcolor=\"" + std::string(kFinalFill) + "\"");
  out +=
      node("legend_null", null1 + ": R was done first\n(nothing before it), once",
           "peripheries=2, style=filled, fillcolor=\"" + std::string(kNullFill) + "\"");
  out +=
      indent +
      "  \"legend_root\" -> \"legend_level\" [dir=none, label=\" history, top down\"];\n";
  out += indent + "  \"legend_level\" -> \"legend_final\" [dir=none];\n";
  out += indent + "  \"legend_root\" -> \"legend_null\" [dir=none];\n";
  out += indent + "  \"legend_final\" -> \"legend_root\" [style=dashed, color=\"" +
         std::string(kBackColor) + "\", fontcolor=\"" + kBackColor +
         "\", constraint=false, label=\"back to the root:\\nR again in the history\"];\n";
  out += indent + "}\n";
  return out + indent + dot_quote(anchor) +
         " -> \"legend_root\" [style=invis, minlen=" + std::to_string(deepest + 1) +
         "];\n";
}

}  // namespace

NodeLabels::NodeLabels(const std::vector<Unit>& units) : units_(&units) {
  for (const auto& unit : units) {
    if (unit.id.empty() || !is_ascii_letter(unit.id.back())) thesis_ = false;
    if (unit.id == "NULL") {
      thesis_ = false;
      null_name_ = "(none)";
    }
  }
}

std::string NodeLabels::compose(const std::string& id, std::size_t level,
                                std::size_t final_count) const {
  if (level == 0) return id;
  std::string out = id + (thesis_ ? "" : ":") + std::to_string(level);
  if (final_count > 0) out += "_" + std::to_string(final_count);
  return out;
}

std::string NodeLabels::operator()(const GraphNode& node) const {
  const std::string& id = node.unit == kNullUnit ? null_name_ : units_->at(node.unit).id;
  return compose(id, node.level, node.final_count);
}

std::string dot_font_attributes(std::string_view indent) {
  std::string font = dot_quote(kDotFont);
  std::string in(indent);
  return in + "graph [fontname=" + font + ", fontsize=12];\n" + in +
         "node [fontname=" + font + ", fontsize=12];\n" + in + "edge [fontname=" + font +
         ", fontsize=10];\n";
}

std::string wrapped_label(std::string_view text, std::size_t width) {
  std::string out;
  std::size_t line = 0;  // characters on the current line
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find(' ', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view word = text.substr(start, end - start);
    if (line > 0 && line + 1 + word.size() > width) {
      out += '\n';
      line = 0;
    } else if (line > 0) {
      out += ' ';
      ++line;
    }
    out += word;
    line += word.size();
    start = end + 1;
  }
  return out;
}

std::string dot_quote(std::string_view text) {
  std::string out = "\"";
  for (char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
      case '\t':
        out += ' ';
        break;
      default:
        // Other control characters have no place in a label.
        if (static_cast<unsigned char>(c) >= 0x20) out += c;
    }
  }
  return out + "\"";
}

std::string behavior_with_parameters(const Model& model, const ParameterModel& parameters,
                                     const std::string& behavior) {
  const BehaviorSpec* spec = model.catalogue().find(behavior);
  if (spec == nullptr || spec->parameters.empty()) return "";
  std::string list;
  for (const ParameterSpec& p : spec->parameters)
    list += (list.empty() ? "" : ", ") + p.name + ": " +
            parameter_phrase(model, parameters, behavior, p);
  return behavior + "(" + list + ")";
}

std::vector<std::string> unit_parameter_labels(const Model& model,
                                               const ParameterModel& parameters) {
  std::vector<std::string> out;
  for (const Unit& unit : model.units())
    out.push_back(member_parameters(model, unit, &parameters));
  return out;
}

std::string graph_dot(const Model& model, UnitId unit, const DotOptions& options) {
  if (unit >= model.units().size()) throw InputError("graph_dot: no such unit");
  return graph_dot(model, model.graphs().at(unit), options);
}

std::string graph_dot(const Model& model, const PreconditionGraph& graph,
                      const DotOptions& options) {
  const UnitId unit = graph.root();
  if (unit >= model.units().size()) throw InputError("graph_dot: no such unit");
  std::string out = header(model.unit(unit).id, options);
  if (options.title) {
    out += "  graph [label=" + dot_quote(label_text(unit_title(model, unit, options.parameters))) +
           ", labelloc=t];\n";
  }
  out += GraphWriter(model, graph, options, "  ").write();
  if (options.legend) out += legend_dot(model, "u" + std::to_string(unit) + "n0", "  ");
  return out + "}\n";
}

std::string graphs_dot(const Model& model, const DotOptions& options) {
  std::string title =
      model.header().name.empty() ? "precondition graphs" : model.header().name;
  std::string out = header(title, options);
  for (UnitId u = 0; u < model.units().size(); ++u) {
    out += "  subgraph " + dot_quote("cluster_u" + std::to_string(u)) + " {\n";
    out += "    graph [label=" + dot_quote(label_text(unit_title(model, u, options.parameters))) +
           ", labelloc=t, style=rounded, color=\"#999999\"";
    if (!options.id_prefix.empty()) {
      out += ", id=" + dot_quote(options.id_prefix + "-cluster-u" + std::to_string(u));
    }
    out += "];\n";
    out += GraphWriter(model, u, options, "    ").write();
    out += "  }\n";
  }
  // Invisible links from each root to the next keep the clusters in catalogue
  // order from left to right.
  for (UnitId u = 1; u < model.units().size(); ++u) {
    out += "  \"u" + std::to_string(u - 1) + "n0\" -> \"u" + std::to_string(u) +
           "n0\" [style=invis, constraint=false];\n";
  }
  if (options.legend && !model.units().empty()) out += legend_dot(model, "u0n0", "  ");
  if (!options.note.empty())
    out += "  graph [label=" + dot_quote(label_text(wrapped_label(options.note))) +
           ", labelloc=t];\n";
  return out + "}\n";
}

bool is_render_format(std::string_view format) {
  return format == "svg" || format == "png";
}

std::string render_dot(std::string_view dot, std::string_view format,
                       const std::string& program) {
  DotRendering rendering;
  rendering.program = program;
  return render_dot(dot, format, rendering);
}

std::string render_dot(std::string_view dot, std::string_view format,
                       const DotRendering& rendering) {
  if (!is_render_format(format)) {
    throw InputError("cannot draw graphs as '" + std::string(format) +
                     "' (expected svg or png)");
  }
  const std::string& program = rendering.program;
  std::chrono::milliseconds timeout = rendering.timeout;
  ProcessResult result;
  try {
    result = run_process({program, "-T" + std::string(format)}, dot, timeout);
  } catch (const SystemError& e) {
    throw SystemError(program,
                      "cannot draw the graphs: Graphviz's program is not available "
                      "(install the Debian package graphviz: scripts/setup.sh)",
                      e.code().value());
  }
  if (result.timed_out) {
    std::ostringstream seconds;
    seconds << static_cast<double>(timeout.count()) / 1000;
    throw SystemError(
        program,
        "did not finish drawing the graphs in " + seconds.str() + " s and was stopped" +
            (rendering.wait_longer.empty() ? "" : " (" + rendering.wait_longer + ")"),
        std::error_code(ETIMEDOUT, std::system_category()));
  }
  if (result.exit_code != 0 || result.out.empty()) {
    std::string why = result.err.empty() ? "no output" : result.err;
    while (!why.empty() && (why.back() == '\n' || why.back() == ' ')) why.pop_back();
    throw InputError("Graphviz '" + program + "' failed to draw the graphs (" +
                     (result.signal != 0
                          ? "killed by signal " + std::to_string(result.signal)
                          : "exit code " + std::to_string(result.exit_code)) +
                     "): " + why);
  }
  return result.out;
}

}  // namespace precon
