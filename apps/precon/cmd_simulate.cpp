// precon simulate TASK|MODEL: many runs in a simulated kitchen with a helper
// who joins in at random (docs/simulate.md).
#include <limits>

#include "apps/precon/cli_common.hpp"
#include "apps/precon/log_options.hpp"
#include "apps/precon/progress_bar.hpp"
#include "precon/exec/learned_task.hpp"
#include "precon/util/error.hpp"
#include "tools/kitchen.hpp"

namespace precon::cli {
namespace {

struct SimulateOptions {
  LogInput log;
  std::string source;
  std::size_t trials = 100;
  std::uint64_t seed = 0;
  std::string helper_rate = "0.25";
  std::string partial_rate = "0.5";
  HelperChoice helper_choice = HelperChoice::any;
  Format format = Format::text;
  Mode mode = Mode::imitate;
  bool quiet = false;
};

void run_simulate(const SimulateOptions& opt) {
  SimulationOptions options;
  options.trials = opt.trials;
  options.seed = opt.seed;
  options.helper_rate = parse_probability(opt.helper_rate, "--helper-rate");
  options.partial_rate = parse_probability(opt.partial_rate, "--partial-rate");
  options.helper_choice = opt.helper_choice;
  auto model = load(opt.source, opt.log);
  // What the trials share is made once: the policy (by the task's one
  // owner of what is learned) and the demonstrated bowls.
  LearnedTask task(model);
  const Simulation simulation(model, task.policy(opt.mode));
  SimulationReport report;
  {
    ProgressBar progress("simulate", "trials", opt.trials, opt.quiet);
    options.on_progress = progress.callback();
    report = simulation.run(options);
  }
  if (opt.format == Format::json) {
    emit(with_names(simulation_json(*model, report), *model).dump(2) + "\n");
  } else {
    emit(simulation_text(*model, report) + names_legend(*model));
  }
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto opt = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "simulate", "Run the task many times in a simulated kitchen with a helper");
  add_source_option(*cmd, opt->source);
  add_log_options(*cmd, opt->log);
  cmd->add_option("--trials", opt->trials, "How many runs")
      ->check(whole_number(1, 1000000000))
      ->capture_default_str();
  cmd->add_option(
         "--seed", opt->seed,
         "Seed of the first run; run i uses seed + i (ties and the helper; default 0, "
         "docs/cli.md, \"Seeds\")")
      ->check(whole_number(0, std::numeric_limits<std::uint64_t>::max()))
      ->capture_default_str();
  cmd->add_option("--helper-rate", opt->helper_rate,
                  "Chance (0..1, e.g. 0.25 or 1/3) that the helper acts before each "
                  "robot step")
      ->capture_default_str();
  cmd->add_option("--partial-rate", opt->partial_rate,
                  "Chance (0..1) that a helper step is only part of a step")
      ->capture_default_str();
  add_choice_option(*cmd, "--helper-choice", opt->helper_choice,
                    choices_of<HelperChoice>({"any", "robot"}, parse_helper_choice),
                    "What the helper may do: any (the robot's next step or anything "
                    "the recipe still lacks) or robot (only the robot's next step)");
  add_format_option(*cmd, opt->format, {Format::text, Format::json});
  add_mode_option(*cmd, opt->mode);
  add_quiet_option(*cmd, opt->quiet);
  cmd->callback([opt] { run_simulate(*opt); });
}

}  // namespace precon::cli
