// precon explain TASK|MODEL: the constraint model in plain words or JSON.
#include "apps/precon/cli_common.hpp"
#include "apps/precon/cli_warnings.hpp"
#include "apps/precon/constraints_cli.hpp"
#include "precon/io/dot.hpp"
#include "precon/io/explain.hpp"
#include "precon/io/task_graph.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"

namespace precon::cli {

CLI::Option* add_order_support_option(CLI::App& command, std::string& text) {
  text = "1";
  return command
      .add_option("--order-support", text,
                  "Fraction S (0 < S <= 1) of the demonstrations containing both x and y "
                  "that must have x first for 'x before y' (relaxes 'every', for noisy "
                  "demonstrations)")
      ->capture_default_str();
}

CLI::Option* add_confidence_option(CLI::App& command, std::string& text) {
  text = kDefaultConfidence.to_string();
  return command
      .add_option("--confidence", text,
                  "Probability C (0 < C <= 1) an order needs of being required rather "
                  "than a habit; weaker orders are habits (notes in check)")
      ->capture_default_str();
}

ConstraintOptions constraint_options(const std::string& order_support,
                                     const std::string& confidence) {
  ConstraintOptions options;
  options.order_support = parse_order_support(order_support);
  if (!confidence.empty()) options.confidence = parse_confidence(confidence);
  return options;
}

std::string precedence_graph_output(const Model& model, const std::string& format,
                                    const std::string& order_support,
                                    const std::string& confidence) {
  Constraints c =
      Constraints::learn(model, constraint_options(order_support, confidence));
  if (format == "json") return precedence_graph_json(model, c).dump(2) + "\n";
  if (format == "text") return precedence_graph_text(c);
  std::string dot = precedence_graph_dot(
      c, model.header().name.empty() ? "precedence" : model.header().name);
  if (format == "dot") return dot;
  return render_dot(dot, format);
}

namespace {

struct ExplainOptions {
  std::string source;
  std::string format;
  std::string order_support;
  std::string confidence;
};

void run_explain(const ExplainOptions& opt) {
  auto model = load(opt.source);
  warn_if_nothing_learned("explain", *model);
  Constraints c =
      Constraints::learn(*model, constraint_options(opt.order_support, opt.confidence));
  emit(opt.format == "json" ? explain_json(*model, c).dump(2) + "\n"
                            : explain_text(*model, c));
}

}  // namespace

void add_explain_command(CLI::App& app) {
  auto opt = std::make_shared<ExplainOptions>();
  CLI::App* cmd =
      app.add_subcommand("explain",
                         "Say what was learned: required orders, strict sequences, fixed "
                         "positions, dropped steps, repeats");
  add_source_option(*cmd, opt->source);
  add_format_option(*cmd, opt->format, {"text", "json"});
  add_order_support_option(*cmd, opt->order_support);
  add_confidence_option(*cmd, opt->confidence);
  cmd->callback([opt] { run_explain(*opt); });
}

}  // namespace precon::cli
