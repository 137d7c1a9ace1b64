// precon run TASK|MODEL: execute the learned task, with scripted helper events.
#include "apps/precon/cli_common.hpp"
#include "apps/precon/world_option.hpp"
#include "precon/exec/learned_task.hpp"
#include "precon/exec/parameters.hpp"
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
  std::string world;  // --world: the scene (docs/parameters.md)
};

// The run's steps given their arguments in the world (the task's objects
// all present without --world): what parameters.hpp's rules choose, and a
// quantified behavior done once per object of its category present.
std::vector<Step> parameterized_steps(const std::shared_ptr<const Model>& model,
                                      const SessionState& state, const std::string& world) {
  LearnedTask task(model);
  std::vector<Step> plan;
  for (const auto& step : state.steps) {
    if (!step.ignored) plan.push_back(Step{step.behavior, step.amount, {}});
  }
  const std::vector<StepState> scene = world_states(world, model->header());
  return parameterize_plan(*task.parameters(), model->header(), plan,
                           initial_state(model->header().objects, scene));
}

void run_run(const RunOptions& opt) {
  auto model = load(opt.source, opt.log);
  warn_if_nothing_learned("run", *model);
  check_world_option(opt.world, *model);
  auto helpers = parse_helpers(opt.helpers);
  for (const HelperEvent& event : helpers) validate_steps("run", *model, {event.step});
  // Checked when parsed, in any mode, though only generalize uses it.
  const ConstraintOptions& constraints = opt.constraints;
  std::shared_ptr<const Policy> policy = make_policy(opt.mode, model, constraints);
  SessionState state = execute(model, policy, opt.seed, helpers);
  std::optional<std::vector<Step>> with_arguments;
  if (model->has_parameters()) with_arguments = parameterized_steps(model, state, opt.world);
  if (opt.format == Format::json) {
    nlohmann::json out = execution_json(state);
    out["seed"] = opt.seed;
    out["mode"] = std::string(to_string(opt.mode));
    if (with_arguments) {
      nlohmann::json steps = nlohmann::json::array();
      for (const auto& step : *with_arguments) steps.push_back(format_step(step));
      out["with_arguments"] = std::move(steps);
    }
    emit(with_names(std::move(out), *model).dump(2) + "\n");
  } else if (opt.format == Format::xes || opt.format == Format::csv) {
    emit(execution_log(*model, state,
                       opt.format == Format::xes ? LogFormat::xes : LogFormat::csv));
  } else if (opt.format == Format::btcpp) {
    emit(btcpp_execution_tree(*model, state));
  } else {
    std::string text = execution_text(state);
    if (with_arguments) text = "with arguments: " + format_steps(*with_arguments) + "\n" + text;
    emit(text + names_legend(*model));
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
  cmd->add_option("--world", opt->world,
                  "The scene to run in, for a task with parameters: the objects present "
                  "and their attributes, \"[t1 t2 box.open=true]\" or a file holding it "
                  "(default: the task's objects)");
  cmd->callback([opt, cmd] {
    warn_if_constraint_flags_unused(*cmd, opt->mode);
    run_run(*opt);
  });
}

}  // namespace precon::cli
