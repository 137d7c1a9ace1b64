// precon graph TASK|MODEL: the precondition graphs, as text, JSON, DOT, or a
// picture drawn by Graphviz (SVG, PNG); or the learned order as a
// BehaviorTree.CPP tree (btcpp).
#include <unistd.h>

#include <iostream>

#include "apps/precon/cli_common.hpp"
#include "apps/precon/cli_warnings.hpp"
#include "apps/precon/constraints_cli.hpp"
#include "apps/precon/log_options.hpp"
#include "apps/precon/process.hpp"
#include "precon/exec/learned_task.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"
#include "present/describe.hpp"
#include "present/graph_formats.hpp"
#include "util/files.hpp"
#include "util/strings.hpp"

namespace precon::cli {
namespace {

struct GraphOptions {
  LogInput log;
  std::string source;
  std::string behavior;
  GraphFormat format = GraphFormat::text;
  std::string output;
  bool precedence = false;  // the constraint model's task graph (issue 5)
  ConstraintOptions constraints;
};

void write_output(const GraphOptions& opt, const std::string& content) {
  if (opt.output.empty() || opt.output == "-") {
    // Binary data on a terminal is only noise: ask for a file instead.
    if (is_binary_graph_format(opt.format) && ::isatty(STDOUT_FILENO) == 1) {
      throw InputError("--format png: give -o FILE (or redirect stdout), not a terminal");
    }
    emit(content);
    return;
  }
  write_file_atomically(opt.output, content, &std::cout);
}

void run_graph(const GraphOptions& opt) {
  auto model = load(opt.source, opt.log);
  warn_if_nothing_learned("graph", *model);
  GraphFormat format = opt.format;
  GraphRequest request;
  request.precedence = opt.precedence;
  // Only the constraint model's outputs read the flags (as before btcpp).
  if (opt.precedence || format == GraphFormat::btcpp)
    request.constraints = opt.constraints;
  if (format == GraphFormat::svg || format == GraphFormat::png)
    request.rendering = dot_rendering();
  if (!opt.behavior.empty()) {
    if (opt.precedence) throw InputError("--precedence cannot be used with --behavior");
    request.only = find_unit(*model, opt.behavior, "--behavior");
  }
  LearnedTask task(model);
  write_output(opt, graph_output(task, format, request));
}

}  // namespace

void add_graph_command(CLI::App& app) {
  auto opt = std::make_shared<GraphOptions>();
  CLI::App* cmd = app.add_subcommand("graph", "Show the learned precondition graphs");
  add_source_option(*cmd, opt->source);
  add_log_options(*cmd, opt->log);
  cmd->add_option(
      "--behavior", opt->behavior,
      "Only this unit's graph (a behavior ID, or a generalized one like B+E+V)");
  add_choice_option(*cmd, "--format", opt->format,
                    choices_of<GraphFormat>(graph_format_names(), parse_graph_format),
                    "Output format: " + join(graph_format_names(), "|"));
  cmd->add_option("-o,--output", opt->output,
                  "Write to this file (atomically) instead of stdout");
  cmd->add_flag("--precedence", opt->precedence,
                "The learned precedence relation as a task graph (START/END, transitive "
                "reduction over instances; docs/constraints.md)");
  add_constraint_options(*cmd, opt->constraints);
  cmd->get_option("--confidence")
      ->description(
          "Probability C (0 < C <= 1) an order needs of being required rather than a "
          "habit. The task graph (--precedence) is the best estimate, the orders more "
          "likely required than not: default 1/2; otherwise (btcpp) the check's 19/25")
      ->default_str("");
  cmd->callback([opt, cmd] {
    // Two decisions, two defaults (docs/constraints.md, "Two decisions").
    if (opt->precedence && cmd->count("--confidence") == 0)
      opt->constraints.confidence = kGraphConfidence;
    run_graph(*opt);
  });
}

}  // namespace precon::cli
