// precon run TASK|MODEL: execute the learned task, with scripted helper events.
#include <algorithm>

#include "apps/precon/cli_common.hpp"
#include "apps/precon/world_option.hpp"
#include "precon/exec/learned_task.hpp"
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

// The run's steps with their arguments, as the session gave them (the
// robot's chosen in the session's world, a helper's as it said); the
// execution's own text (execution_text) writes them without, as always.
std::vector<Step> steps_with_arguments(const SessionState& state) {
  std::vector<Step> out;
  for (const auto& done : state.steps) {
    if (done.ignored) continue;
    Step step;
    step.behavior = done.behavior;
    step.amount = done.amount;
    step.arguments = done.arguments;
    out.push_back(std::move(step));
  }
  return out;
}

// A helper's told state names objects of the task (when it declares any).
void check_told_objects(const HelperEvent& event, const std::string& text,
                        const Task& header) {
  if (header.objects.empty()) return;
  for (const ObjectState& told : event.state) {
    auto declared = std::find_if(header.objects.begin(), header.objects.end(),
                                 [&](const WorldObject& o) { return o.name == told.object; });
    if (declared == header.objects.end()) {
      throw InputError("--helper \"" + text + "\": unknown object '" + told.object +
                       "' (the task's objects are declared in its `objects:`)");
    }
  }
}

void run_run(const RunOptions& opt) {
  auto model = load(opt.source, opt.log);
  warn_if_nothing_learned("run", *model);
  check_world_option(opt.world, *model);
  auto helpers = parse_helpers(opt.helpers);
  for (std::size_t k = 0; k < helpers.size(); ++k) {
    validate_steps("run", *model, {helpers[k].step});
    check_told_objects(helpers[k], opt.helpers[k], model->header());
  }
  // Checked when parsed, in any mode, though only generalize uses it.
  const ConstraintOptions& constraints = opt.constraints;
  std::shared_ptr<const Policy> policy;
  std::optional<std::vector<Step>> with_arguments;
  std::shared_ptr<const ParameterModel> parameters;
  SessionState state;
  if (model->has_parameters()) {
    // The session knows the world (--world, else the task's objects) and
    // gives each step its arguments (docs/parameters.md).
    LearnedTask task(model);
    parameters = task.parameters();
    // The policy of the same task: what it keeps open for the world comes
    // from these parameters, learned once.
    policy = task.policy(opt.mode, constraints);
    Session session(model, policy, opt.seed, parameters);
    if (!opt.world.empty()) {
      const Task& header = model->header();
      session.observe(initial_state(header.objects, world_states(opt.world, header)));
    }
    state = execute(std::move(session), helpers);
    with_arguments = steps_with_arguments(state);
  } else {
    policy = make_policy(opt.mode, model, constraints);
    state = execute(model, policy, opt.seed, helpers);
  }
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
  } else if (opt.format == Format::btcpp && parameters) {
    // The ports of each robot step the values the session gave it.
    std::vector<std::vector<Argument>> arguments;
    for (const auto& step : state.steps) arguments.push_back(step.arguments);
    emit(btcpp_execution_tree(*model, state, *parameters, model->header(), arguments));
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
