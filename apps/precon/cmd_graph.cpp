// precon graph TASK|MODEL: the precondition graphs, as text, JSON, DOT, or a
// picture drawn by Graphviz (SVG, PNG).
#include <unistd.h>

#include "apps/precon/cli_common.hpp"
#include "apps/precon/constraints_cli.hpp"
#include "precon/io/describe.hpp"
#include "precon/io/dot.hpp"
#include "precon/io/json.hpp"
#include "precon/io/model_io.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"
#include "precon/util/files.hpp"

namespace precon::cli {
namespace {

struct GraphOptions {
  std::string source;
  std::string behavior;
  std::string format;
  std::string output;
  bool precedence = false;  // the constraint model's task graph (issue 5)
  std::string order_support;
  std::string confidence;
};

// The graphs in the chosen format; `only` restricts them to one unit.
std::string graph_output(const Model& model, std::optional<UnitId> only,
                         const std::string& format) {
  if (format == "json") {
    nlohmann::json out = graph_json(model);
    if (only) out["units"] = nlohmann::json::array({unit_json(model, *only)});
    return out.dump(2) + "\n";
  }
  if (format == "text") return only ? graph_text(model, *only) : graphs_text(model);
  // A picture on its own explains its shapes and labels (docs/visualization.md).
  DotOptions options;
  options.legend = is_render_format(format);
  std::string dot = only ? graph_dot(model, *only, options) : graphs_dot(model, options);
  if (format == "dot") return dot;
  return render_dot(dot, format);
}

void write_output(const GraphOptions& opt, const std::string& content) {
  if (opt.output.empty() || opt.output == "-") {
    // Binary data on a terminal is only noise: ask for a file instead.
    if (opt.format == "png" && ::isatty(STDOUT_FILENO) == 1) {
      throw InputError("--format png: give -o FILE (or redirect stdout), not a terminal");
    }
    emit(content);
    return;
  }
  write_file_atomically(opt.output, content);
}

void run_graph(const GraphOptions& opt) {
  auto model = load(opt.source);
  if (opt.precedence) {
    if (!opt.behavior.empty())
      throw InputError("--precedence cannot be used with --behavior");
    write_output(opt, precedence_graph_output(*model, opt.format, opt.order_support,
                                              opt.confidence));
    return;
  }
  std::optional<UnitId> only;
  if (!opt.behavior.empty()) only = find_unit(*model, opt.behavior, "--behavior");
  write_output(opt, graph_output(*model, only, opt.format));
}

}  // namespace

void add_graph_command(CLI::App& app) {
  auto opt = std::make_shared<GraphOptions>();
  CLI::App* cmd = app.add_subcommand("graph", "Show the learned precondition graphs");
  add_source_option(*cmd, opt->source);
  cmd->add_option(
      "--behavior", opt->behavior,
      "Only this unit's graph (a behavior ID, or a generalized one like B+E+V)");
  add_format_option(*cmd, opt->format, {"text", "json", "dot", "svg", "png"});
  cmd->add_option("-o,--output", opt->output,
                  "Write to this file (atomically) instead of stdout");
  cmd->add_flag("--precedence", opt->precedence,
                "The learned precedence relation as a task graph (START/END, transitive "
                "reduction over instances; docs/constraints.md)");
  add_order_support_option(*cmd, opt->order_support);
  add_confidence_option(*cmd, opt->confidence);
  cmd->callback([opt] { run_graph(*opt); });
}

}  // namespace precon::cli
