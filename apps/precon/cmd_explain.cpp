// precon explain TASK|MODEL: the constraint model in plain words, JSON or
// Declare (.decl).
#include "apps/precon/cli_common.hpp"
#include "apps/precon/cli_warnings.hpp"
#include "apps/precon/constraints_cli.hpp"
#include "apps/precon/log_options.hpp"
#include "formats/declare/declare.hpp"
#include "precon/exec/learned_task.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/present/explain.hpp"

namespace precon::cli {

void add_constraint_options(CLI::App& command, ConstraintOptions& options) {
  const std::string group = "Constraint options";
  options = ConstraintOptions{};
  command
      .add_option_function<std::string>(
          "--order-support",
          [&options](const std::string& text) {
            options.order_support = parse_order_support(text);
          },
          "Fraction S (0 < S <= 1) of the demonstrations containing both x and y "
          "that must have x first for 'x before y' (relaxes 'every', for noisy "
          "demonstrations)")
      ->default_str(options.order_support.to_string())
      ->group(group);
  command
      .add_option_function<std::string>(
          "--confidence",
          [&options](const std::string& text) {
            options.confidence = parse_confidence(text);
          },
          "Probability C (0 < C <= 1) an order needs of being required rather "
          "than a habit; weaker orders are habits (notes in check)")
      ->default_str(options.confidence.to_string())
      ->group(group);
}

namespace {

struct ExplainOptions {
  LogInput log;
  std::string source;
  Format format = Format::text;
  ConstraintOptions constraints;
};

void run_explain(const ExplainOptions& opt) {
  auto model = load(opt.source, opt.log);
  warn_if_nothing_learned("explain", *model);
  LearnedTask task(model);
  std::shared_ptr<const Constraints> learned = task.constraints(opt.constraints);
  const Constraints& c = *learned;
  // What was learned of parameters (docs/parameters.md): nothing for a task
  // without them, so its output is what it always was.
  std::shared_ptr<const ParameterModel> parameters = task.parameters();
  if (opt.format == Format::json) {
    emit(with_names(explain_json(*model, c, *parameters), *model).dump(2) + "\n");
  } else if (opt.format == Format::decl) {
    // With parameters: their data conditions, checked on the demonstrations.
    emit(model->has_parameters() ? declare_model(*model, c, *parameters, model->build_task())
                                 : declare_model(*model, c));
  } else {
    emit(explain_text(*model, c, *parameters) + names_legend(*model));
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
  add_format_option(*cmd, opt->format, {Format::text, Format::json, Format::decl});
  add_constraint_options(*cmd, opt->constraints);
  cmd->callback([opt] { run_explain(*opt); });
}

}  // namespace precon::cli
