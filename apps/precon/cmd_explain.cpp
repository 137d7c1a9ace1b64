// precon explain TASK|MODEL: the constraint model in plain words, JSON or
// Declare (.decl).
#include "apps/precon/cli_common.hpp"
#include "apps/precon/cli_warnings.hpp"
#include "apps/precon/constraints_cli.hpp"
#include "apps/precon/log_options.hpp"
#include "precon/exec/learned_task.hpp"
#include "precon/formats/declare.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/present/explain.hpp"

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

namespace {

struct ExplainOptions {
  LogInput log;
  std::string source;
  std::string format;
  std::string order_support;
  std::string confidence;
};

void run_explain(const ExplainOptions& opt) {
  auto model = load(opt.source, opt.log);
  warn_if_nothing_learned("explain", *model);
  LearnedTask task(model);
  std::shared_ptr<const Constraints> learned =
      task.constraints(constraint_options(opt.order_support, opt.confidence));
  const Constraints& c = *learned;
  if (opt.format == "json") {
    emit(with_names(explain_json(*model, c), *model).dump(2) + "\n");
  } else if (opt.format == "decl") {
    emit(declare_model(*model, c));
  } else {
    emit(explain_text(*model, c) + names_legend(*model));
  }
}

}  // namespace

void add_explain_command(CLI::App& app) {
  auto opt = std::make_shared<ExplainOptions>();
  CLI::App* cmd =
      app.add_subcommand("explain",
                         "Say what was learned: required orders, strict sequences, fixed "
                         "positions, dropped steps, repeats");
  add_source_option(*cmd, opt->source);
  add_log_options(*cmd, opt->log);
  add_format_option(*cmd, opt->format, {"text", "json", "decl"});
  add_order_support_option(*cmd, opt->order_support);
  add_confidence_option(*cmd, opt->confidence);
  cmd->callback([opt] { run_explain(*opt); });
}

}  // namespace precon::cli
