#include "present/graph_formats.hpp"

#include <algorithm>
#include <array>
#include <memory>
#include <vector>

#include "formats/btcpp/btcpp.hpp"
#include "formats/dot/dot.hpp"
#include "formats/json/json.hpp"
#include "formats/task_graph/task_graph.hpp"
#include "precon/exec/learned_task.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"
#include "present/describe.hpp"
#include "util/choice.hpp"

namespace precon {
namespace {

constexpr std::array<GraphFormat, 6> kFormats = {GraphFormat::text, GraphFormat::json,
                                                 GraphFormat::dot,  GraphFormat::svg,
                                                 GraphFormat::png,  GraphFormat::btcpp};

std::string precedence_output(LearnedTask& task, GraphFormat format,
                              const GraphRequest& request) {
  const Model& model = task.model();
  std::shared_ptr<const Constraints> learned = task.constraints(request.constraints);
  const Constraints& c = *learned;
  if (format == GraphFormat::json) return precedence_graph_json(model, c).dump(2) + "\n";
  if (format == GraphFormat::text) return precedence_graph_text(c);
  std::string nothing = nothing_learned_text(model);
  // A task with parameters names its behaviors with them (dot.hpp).
  const std::vector<std::string> notes =
      model.has_parameters() ? unit_parameter_labels(model, *task.parameters())
                             : std::vector<std::string>{};
  std::string dot = precedence_graph_dot(
      c, model.header().name.empty() ? "precedence" : model.header().name,
      nothing.empty() ? "" : "no task graph: " + nothing, notes);
  if (format == GraphFormat::dot) return dot;
  return render_dot(dot, graph_format_name(format), request.rendering);
}

std::string precondition_output(LearnedTask& task, GraphFormat format,
                                const GraphRequest& request) {
  const Model& model = task.model();
  const auto& only = request.only;
  if (format == GraphFormat::json) {
    nlohmann::json out = graph_json(model);
    if (only) out["units"] = nlohmann::json::array({unit_json(model, *only)});
    return out.dump(2) + "\n";
  }
  // A model with no unit has no graph: the text says why, a picture says it
  // in its label (JSON stays {"units": []} with its "removed").
  std::string nothing = nothing_learned_text(model);
  if (format == GraphFormat::text) {
    if (!nothing.empty()) return "no precondition graphs: " + nothing + "\n";
    return only ? graph_text(model, *only) : graphs_text(model);
  }
  DotOptions options;
  options.legend = request.legend && format != GraphFormat::dot;
  if (!nothing.empty()) options.note = "no precondition graphs: " + nothing;
  // Learned only for a task with parameters: the graphs of one without are
  // drawn as before, without learning anything more.
  std::shared_ptr<const ParameterModel> parameters =
      model.has_parameters() ? task.parameters() : nullptr;
  options.parameters = parameters.get();
  std::string dot = only ? graph_dot(model, *only, options) : graphs_dot(model, options);
  if (format == GraphFormat::dot) return dot;
  return render_dot(dot, graph_format_name(format), request.rendering);
}

}  // namespace

const std::vector<std::string>& graph_format_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (GraphFormat f : kFormats) out.emplace_back(graph_format_name(f));
    return out;
  }();
  return names;
}

std::optional<GraphFormat> parse_graph_format(std::string_view name) {
  for (GraphFormat f : kFormats)
    if (graph_format_name(f) == name) return f;
  return std::nullopt;
}

GraphFormat graph_format_from_name(std::string_view name) {
  return parse_choice(name, "format", graph_format_names(), parse_graph_format);
}

std::string_view graph_format_name(GraphFormat format) {
  switch (format) {
    case GraphFormat::text:
      return "text";
    case GraphFormat::json:
      return "json";
    case GraphFormat::dot:
      return "dot";
    case GraphFormat::svg:
      return "svg";
    case GraphFormat::png:
      return "png";
    case GraphFormat::btcpp:
      return "btcpp";
  }
  return "text";
}

bool is_binary_graph_format(GraphFormat format) { return format == GraphFormat::png; }

std::string graph_output(LearnedTask& task, GraphFormat format,
                         const GraphRequest& request) {
  if (format == GraphFormat::btcpp) {
    if (request.only)
      throw InputError(
          "format btcpp is the whole task's learned order: it shows no single "
          "behavior's graph");
    return btcpp_task_tree(task, request.constraints);
  }
  if (request.precedence) return precedence_output(task, format, request);
  return precondition_output(task, format, request);
}

}  // namespace precon
