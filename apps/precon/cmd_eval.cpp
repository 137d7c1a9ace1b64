// precon eval TASK|MODEL: leave-one-demonstration-out on the user's own
// data, and a learning curve: has the user shown enough? (docs/cli.md)
#include <malloc.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "apps/precon/cli_common.hpp"
#include "apps/precon/cli_warnings.hpp"
#include "apps/precon/constraints_cli.hpp"
#include "apps/precon/log_options.hpp"
#include "exec/evaluate.hpp"
#include "exec/evaluate_parameters.hpp"
#include "precon/exec/learned_task.hpp"
#include "precon/learn/model.hpp"
#include "present/eval_output.hpp"

namespace precon::cli {
namespace {

struct EvalOptions {
  LogInput log;
  std::string source;
  Format format = Format::text;
  ConstraintOptions constraints;
};

// "eval: 12/71 models learned" on one line of stderr, overwritten, and
// cleared when done (or on an error), so that stdout and the error message
// are left as they would be without it. Only on a terminal: a log or a pipe
// gets nothing.
class Progress {
 public:
  Progress() : on_terminal_(::isatty(STDERR_FILENO) == 1) {}
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  ~Progress() { clear(); }

  void show(std::size_t done, std::size_t total) {
    if (!on_terminal_) return;
    std::fprintf(stderr, "\r\033[Keval: %zu/%zu models learned", done, total);
    std::fflush(stderr);
    shown_ = true;
  }

  void clear() {
    if (!shown_) return;
    std::fputs("\r\033[K", stderr);
    std::fflush(stderr);
    shown_ = false;
  }

 private:
  bool on_terminal_;
  bool shown_ = false;
};

// eval makes its folds one after another, each a few buffers of the log's
// size, freed before the next: glibc returns the top of its heap to the
// system at every free past a small threshold, so that every fold faulted
// its buffers in again (a page at a time: 158,000 faults for 70 folds of
// 100,000 demonstrations, a third of eval's time). A heap grown with room
// to spare keeps the folds on pages already there. A setting of the whole
// process, so the process (this command) makes it, not the library: an
// embedder's allocator is its own (mallopt(3)).
void pad_heap_for_folds() {
#if defined(__GLIBC__)
  mallopt(M_TOP_PAD, 64 << 20);
#endif
}

void run_eval(const EvalOptions& opt) {
  pad_heap_for_folds();
  auto model = load(opt.source, opt.log);
  warn_about_told_breaks("eval", *model);
  EvaluateOptions options;
  options.constraints = opt.constraints;
  Progress progress;
  options.progress = [&progress](std::size_t done, std::size_t total) {
    progress.show(done, total);
  };
  LearnedTask task(model);
  EvaluationReport report = evaluate(task, options);
  // What was learned of parameters, judged on the same held-out
  // demonstrations (nothing for a task without them: the output is as it was).
  ParameterEvaluation parameters;
  if (model->has_parameters()) {
    std::vector<std::size_t> held;
    for (const HeldOut& h : report.held_out) held.push_back(h.demonstration);
    parameters = evaluate_parameters(model->build_task(), *task.parameters(), held);
  }
  progress.clear();
  if (opt.format == Format::json) {
    nlohmann::json out = eval_json(report);
    if (!parameters.empty()) out["parameters"] = eval_parameters_json(parameters);
    emit(with_names(std::move(out), *model).dump(2) + "\n");
  } else {
    emit(eval_text(report) + eval_parameters_text(parameters) + names_legend(*model));
  }
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto opt = std::make_shared<EvalOptions>();
  CLI::App* cmd = app.add_subcommand(
      "eval",
      "Leave one demonstration out: does a model learned from the others accept it "
      "(per mode), what rejected it, and a learning curve: have you shown enough?");
  add_source_option(*cmd, opt->source);
  add_log_options(*cmd, opt->log);
  add_format_option(*cmd, opt->format, {Format::text, Format::json});
  add_constraint_options(*cmd, opt->constraints);
  cmd->callback([opt] { run_eval(*opt); });
}

}  // namespace precon::cli
