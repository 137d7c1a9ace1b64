// precon generate: a seeded synthetic task (a random partial order and N
// random runs of it), for benchmarks and for trying precon at scale.
#include <iostream>
#include <limits>

#include "apps/precon/cli_common.hpp"
#include "apps/precon/progress_bar.hpp"
#include "tools/generate.hpp"
#include "util/files.hpp"

namespace precon::cli {
namespace {

struct GenerateCommandOptions {
  GenerateOptions generate;
  Format format = Format::text;
  std::string output;
  bool quiet = false;
};

void write_generated(const TaskGenerator& generator, Format format, std::ostream& out,
                     const ProgressCallback& progress) {
  if (format == Format::yaml) {
    write_generated_yaml(generator, out, progress);
  } else {
    write_generated_text(generator, out, progress);
  }
}

void run_generate(const GenerateCommandOptions& opt) {
  TaskGenerator generator(opt.generate);
  // Streamed into the file (or stdout, "-"): a million demonstrations never
  // sit in memory, and the first failed write ends the run at once.
  std::string output = opt.output.empty() ? "-" : opt.output;
  {
    ProgressBar bar("generate", "demonstrations", opt.generate.demonstrations, opt.quiet);
    write_file_atomically(
        output,
        [&](std::ostream& out) {
          write_generated(generator, opt.format, out, bar.callback());
        },
        &std::cout);
  }
  if (output == "-") return;
  report_written(opt.output, "generated " + std::to_string(opt.generate.demonstrations) +
                                 " demonstrations of " +
                                 std::to_string(opt.generate.behaviors) +
                                 " behaviors: " + opt.output + "\n");
}

}  // namespace

void add_generate_command(CLI::App& app) {
  auto opt = std::make_shared<GenerateCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "generate",
      "Write a seeded synthetic task: N random runs of a random partial order");
  cmd->add_option("-a,--behaviors", opt->generate.behaviors, "Number of behaviors (A)")
      ->check(whole_number(1, 100000))
      ->capture_default_str();
  cmd->add_option("-n,--demonstrations", opt->generate.demonstrations,
                  "Number of demonstrations (N)")
      ->check(whole_number(1, 1000000000))
      ->capture_default_str();
  cmd->add_option(
         "--seed", opt->generate.seed,
         "Seed of the order and the runs (default 1, the seed of the benchmarks' "
         "tasks; docs/cli.md, \"Seeds\")")
      ->check(whole_number(0, std::numeric_limits<std::uint64_t>::max()))
      ->capture_default_str();
  cmd->add_option("--chains", opt->generate.chain_percent,
                  "Percent of behaviors always done right after the previous one")
      ->check(whole_number(0, 100))
      ->capture_default_str();
  cmd->add_option("--optional", opt->generate.optional_percent,
                  "Percent of behaviors left out of some demonstrations")
      ->check(whole_number(0, 100))
      ->capture_default_str();
  cmd->add_option("--repeats", opt->generate.repeat_percent,
                  "Percent of behaviors done in several steps with amounts")
      ->check(whole_number(0, 100))
      ->capture_default_str();
  cmd->add_option("--predecessors", opt->generate.max_predecessors,
                  "At most this many behaviors each behavior must follow")
      ->check(whole_number(0, 100000))
      ->capture_default_str();
  add_format_option(*cmd, opt->format, {Format::text, Format::yaml});
  add_quiet_option(*cmd, opt->quiet);
  cmd->add_option("-o,--output", opt->output, "File to write (default: stdout)");
  cmd->callback([opt] { run_generate(*opt); });
}

}  // namespace precon::cli
