// precon run TASK|MODEL: execute the learned task, with scripted helper events.
#include "apps/precon/cli_common.hpp"
#include "apps/precon/cli_warnings.hpp"
#include "apps/precon/constraints_cli.hpp"
#include "apps/precon/log_options.hpp"
#include "formats/btcpp/btcpp.hpp"
#include "formats/event_log/log_export.hpp"
#include "formats/json/json.hpp"
#include "precon/exec/policy_factory.hpp"
#include "precon/exec/session.hpp"
#include "precon/learn/constraints.hpp"
#include "present/describe.hpp"

namespace precon::cli {
namespace {

struct RunOptions {
  LogInput log;
  std::string source;
  std::uint64_t seed = 0;
  std::vector<std::string> helpers;
  Format format = Format::text;
  Mode mode = Mode::imitate;
  ConstraintOptions constraints;
};

void run_run(const RunOptions& opt) {
  auto model = load(opt.source, opt.log);
  warn_if_nothing_learned("run", *model);
  auto helpers = parse_helpers(opt.helpers);
  for (const HelperEvent& event : helpers) validate_steps("run", *model, {event.step});
  // Checked when parsed, in any mode, though only generalize uses it.
  const ConstraintOptions& constraints = opt.constraints;
  std::shared_ptr<const Policy> policy = make_policy(opt.mode, model, constraints);
  SessionState state = execute(model, policy, opt.seed, helpers);
  if (opt.format == Format::json) {
    nlohmann::json out = execution_json(state);
    out["seed"] = opt.seed;
    out["mode"] = std::string(to_string(opt.mode));
    emit(with_names(std::move(out), *model).dump(2) + "\n");
  } else if (opt.format == Format::xes || opt.format == Format::csv) {
    emit(execution_log(*model, state,
                       opt.format == Format::xes ? LogFormat::xes : LogFormat::csv));
  } else if (opt.format == Format::btcpp) {
    emit(btcpp_execution_tree(*model, state));
  } else {
    emit(execution_text(state) + names_legend(*model));
  }
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto opt = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Execute the learned task step by step");
  add_source_option(*cmd, opt->source);
  add_log_options(*cmd, opt->log);
  add_seed_option(*cmd, opt->seed);
  cmd->add_option("--helper", opt->helpers,
                  "\"K: STEP\": once K steps are done in total, the helper does STEP "
                  "(repeatable)");
  add_format_option(
      *cmd, opt->format,
      {Format::text, Format::json, Format::xes, Format::csv, Format::btcpp});
  add_mode_option(*cmd, opt->mode);
  add_constraint_options(*cmd, opt->constraints);
  cmd->callback([opt, cmd] {
    warn_if_constraint_flags_unused(*cmd, opt->mode);
    run_run(*opt);
  });
}

}  // namespace precon::cli
