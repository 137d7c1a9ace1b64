// precon report TASK|MODEL -o report.html: the whole learning run on one
// self-contained HTML page (docs/visualization.md).
#include <iostream>

#include "apps/precon/cli_common.hpp"
#include "apps/precon/cli_warnings.hpp"
#include "apps/precon/log_options.hpp"
#include "apps/precon/process.hpp"
#include "precon/formats/model_file.hpp"
#include "present/report.hpp"
#include "util/files.hpp"

namespace precon::cli {
namespace {

struct ReportCommandOptions {
  LogInput log;
  std::string source;
  std::string output;
  std::uint64_t seed = 0;
  Mode mode = Mode::imitate;
  std::vector<std::string> helpers;
};

void run_report(const ReportCommandOptions& opt) {
  FileLock lock(opt.output);  // a second writer fails before the work
  auto model = load(opt.source, opt.log);
  ReportOptions options;
  options.source = opt.source;
  options.seed = opt.seed;
  options.mode = opt.mode;
  options.helpers = parse_helpers(opt.helpers);
  for (const HelperEvent& event : options.helpers)
    validate_steps("report", *model, {event.step});
  options.rendering = dot_rendering();
  write_file_atomically(opt.output, report_html(model, options), &std::cout);
  report_written(opt.output, "report: " + opt.output + "\n");
}

}  // namespace

void add_report_command(CLI::App& app) {
  auto opt = std::make_shared<ReportCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "report", "Write one self-contained HTML page: demonstrations, graphs, executions");
  add_source_option(*cmd, opt->source);
  add_log_options(*cmd, opt->log);
  cmd->add_option("-o,--output", opt->output, "HTML file to write")->required();
  add_seed_option(*cmd, opt->seed);
  add_mode_option(*cmd, opt->mode,
                  "The policy of the runs under Execution (alone and with the helper): "
                  "imitate (follow a demonstrated history) or generalize (obey the "
                  "learned constraints); the rest of the page is the same");
  cmd->add_option(
      "--helper", opt->helpers,
      "\"K: STEP\": the helper event of the run with the helper (repeatable)");
  cmd->callback([opt] { run_report(*opt); });
}

}  // namespace precon::cli
