// precon ask TASK: the questions whose answers decide the most of what the
// demonstrations leave open (docs/constraints.md, "Questions"). With
// --format json (or --list) they are listed; otherwise they are asked one
// at a time in the terminal and the answers written into the task file
// (ask_terminal.cpp).
#include <filesystem>
#include <system_error>

#include "apps/precon/ask_terminal.hpp"
#include "apps/precon/cli_common.hpp"
#include "apps/precon/constraints_cli.hpp"
#include "apps/precon/log_options.hpp"
#include "precon/exec/learned_task.hpp"
#include "precon/learn/model.hpp"
#include "precon/learn/questions.hpp"
#include "present/questions.hpp"

namespace precon::cli {
namespace {

void run_ask(const AskOptions& opt) {
  const bool listing = opt.format == Format::json || opt.list;
  // Asking, a --told FILE not there yet is where the first answer creates it.
  LogInput log = opt.log;
  std::error_code error;
  if (!listing && !log.told.empty() && !std::filesystem::exists(log.told, error))
    log.told.clear();
  auto model = load(opt.source, log);
  if (listing) {
    LearnedTask task(model);
    auto asked = task.questions(opt.constraints);
    if (opt.format == Format::json) {
      emit(questions_json(asked, opt.max).dump(2) + "\n");
    } else {
      emit(questions_text(asked, opt.max));
    }
    return;
  }
  ask_in_terminal(opt, model);
}

}  // namespace

void add_ask_command(CLI::App& app) {
  auto opt = std::make_shared<AskOptions>();
  CLI::App* cmd = app.add_subcommand(
      "ask",
      "Ask the teacher what the demonstrations cannot tell (\"What must be done before "
      "Y?\"), best question first, and write the answers into the task file");
  add_source_option(*cmd, opt->source);
  add_log_options(*cmd, opt->log);
  add_format_option(*cmd, opt->format, {Format::text, Format::json});
  cmd->add_option("--max", opt->max, "Ask (or list) at most N questions (0: all)")
      ->capture_default_str();
  cmd->add_flag("--list", opt->list, "List the questions with their evidence; ask none");
  add_constraint_options(*cmd, opt->constraints);
  cmd->callback([opt] { run_ask(*opt); });
}

}  // namespace precon::cli
