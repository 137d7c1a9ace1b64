// precon check TASK|MODEL "STEPS": is a sequence (or a prefix of one)
// consistent with what was learned? --file checks one sequence per line,
// streaming (check_sequences, present/check_output.hpp).
#include <unistd.h>

#include <iostream>
#include <string_view>

#include "apps/precon/cli_common.hpp"
#include "apps/precon/world_option.hpp"
#include "precon/exec/parameters.hpp"
#include "apps/precon/cli_warnings.hpp"
#include "apps/precon/constraints_cli.hpp"
#include "apps/precon/log_options.hpp"
#include "precon/exec/check.hpp"
#include "precon/exec/learned_task.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"
#include "present/check_output.hpp"
#include "util/files.hpp"

namespace precon::cli {
namespace {

struct CheckOptions {
  LogInput log;
  std::string source;
  std::string steps;
  std::string file;
  Mode mode = Mode::imitate;
  Format format = Format::text;
  ConstraintOptions constraints;
  std::string world;  // --world: the scene the steps were done in
};

// Standard output, every write checked: a full disk or a closed pipe is an
// error (exit 2), not a silently short report.
void write_stdout(std::string_view text) {
  if (int error = write_all(STDOUT_FILENO, text); error != 0)
    throw standard_output_error(error);
}

void run_check(const CheckOptions& opt) {
  if (opt.steps.empty() == opt.file.empty()) {
    throw InputError("check: give either STEPS or --file FILE (one of them)");
  }
  Mode mode = opt.mode;
  auto model = load(opt.source, opt.log);
  warn_if_nothing_learned("check", *model);
  check_world_option(opt.world, *model);
  const ConstraintOptions& options = opt.constraints;
  // Imitate mode follows the histories: the constraint model is not learned.
  LearnedTask task(model);
  Checker checker = task.checker(mode, options);
  if (!opt.file.empty()) {
    // A task with parameters has its arguments and states checked as STEPS'
    // are; one without pays nothing for them.
    ArgumentCheck arguments;
    std::shared_ptr<const ParameterModel> parameters;
    if (model->has_parameters()) {
      parameters = task.parameters();
      arguments.model = parameters.get();
      arguments.world = world_states(opt.world, model->header());
    }
    if (check_log_file(checker, opt.file, opt.log, opt.format == Format::json, arguments))
      return;
    std::cout.flush();  // anything written through emit() goes first
    check_sequences(checker, opt.file,
                    opt.format == Format::json ? CheckFormat::json : CheckFormat::text,
                    input_limit(), write_stdout,
                    [](const std::string& text) { note("check", text); }, arguments);
    return;
  }
  // Steps in the plain-text notation: with arguments, and with the states
  // recorded before them in brackets (docs/parameters.md).
  Demonstration done = parse_demonstration(opt.steps, Location{"STEPS", 1, 1});
  const std::vector<Step>& steps = done.steps;
  validate_steps("check", *model, steps);
  CheckReport report = checker.check(steps);
  if (model->has_parameters()) {
    const std::shared_ptr<const ParameterModel> parameters = task.parameters();
    add_argument_check(report,
                       ArgumentCheck{parameters.get(), world_states(opt.world, model->header())},
                       model->header(), steps, done.states);
  }
  emit(opt.format == Format::json ? check_json(report).dump(2) + "\n"
                                  : check_text(report) + names_legend(*model));
}

}  // namespace

void add_check_command(CLI::App& app) {
  auto opt = std::make_shared<CheckOptions>();
  CLI::App* cmd = app.add_subcommand(
      "check",
      "Check a sequence of steps (complete or in progress) against what was learned");
  add_source_option(*cmd, opt->source);
  add_log_options(*cmd, opt->log);
  cmd->add_option("STEPS", opt->steps, "The steps done so far, e.g. \"F(2) Sa(1) E(2)\"");
  cmd->add_option("--file", opt->file,
                  "Check every sequence in this file, one per line; '-' reads stdin");
  add_mode_option(
      *cmd, opt->mode,
      "imitate: against the demonstrated histories (Section 3.4); generalize: "
      "against the learned constraints (precedence, strict sequences, fixed "
      "positions, counts, amounts)");
  add_format_option(*cmd, opt->format, {Format::text, Format::json});
  add_constraint_options(*cmd, opt->constraints);
  cmd->add_option("--world", opt->world,
                  "The scene STEPS were done in, for a task with parameters: the objects "
                  "present and their attributes, \"[t1 t2 box.open=true]\" or a file "
                  "holding it (default: the task's objects; a [state] before STEPS' first "
                  "step wins)");
  cmd->callback([opt, cmd] {
    warn_if_constraint_flags_unused(*cmd, opt->mode);
    run_check(*opt);
  });
}

}  // namespace precon::cli
