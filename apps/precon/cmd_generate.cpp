// precon generate: a seeded synthetic task (a random partial order and N
// random runs of it), for benchmarks and for trying precon at scale; with
// --parameters, a task whose arguments follow hidden rules (issue 36).
#include <iostream>
#include <limits>

#include "apps/precon/cli_common.hpp"
#include "apps/precon/progress_bar.hpp"
#include "tools/generate.hpp"
#include "tools/generate_parameters.hpp"
#include "util/files.hpp"

namespace precon::cli {
namespace {

struct GenerateCommandOptions {
  GenerateOptions generate;
  Format format = Format::text;
  std::string output;
  bool quiet = false;
  // --parameters and what only it reads.
  bool parameters = false;
  ParameterGenerateOptions world;
  std::string rules;
  const CLI::Option* format_flag = nullptr;  // given or not
};

void write_generated(const TaskGenerator& generator, Format format, std::ostream& out,
                     const ProgressCallback& progress) {
  if (format == Format::yaml) {
    write_generated_yaml(generator, out, progress);
  } else {
    write_generated_text(generator, out, progress);
  }
}

// A task with parameters is a YAML task file (its objects and scenes have
// no plain-text form), and the hidden rules, with --rules, a JSON file.
void run_generate_parameters(const GenerateCommandOptions& opt) {
  if (opt.format_flag->count() != 0 && opt.format != Format::yaml) {
    throw InputError("generate --parameters writes a YAML task file: --format " +
                     std::string(format_name(opt.format)) + " is not one");
  }
  ParameterGenerateOptions options = opt.world;
  options.demonstrations = opt.generate.demonstrations;
  options.seed = opt.generate.seed;
  ParameterTaskGenerator generator(options);
  std::string output = opt.output.empty() ? "-" : opt.output;
  {
    ProgressBar bar("generate", "demonstrations", options.demonstrations, opt.quiet);
    write_file_atomically(
        output,
        [&](std::ostream& out) { write_parameter_task_yaml(generator, out, bar.callback()); },
        &std::cout);
  }
  if (!opt.rules.empty()) {
    write_file_atomically(opt.rules,
                          [&](std::ostream& out) { out << hidden_rules_json(generator); });
  }
  if (output == "-") return;
  report_written(opt.output, "generated " + std::to_string(options.demonstrations) +
                                 " demonstrations with parameters over " +
                                 std::to_string(options.objects) + " objects: " +
                                 opt.output + "\n");
}

void run_generate(const GenerateCommandOptions& opt) {
  if (opt.parameters) {
    run_generate_parameters(opt);
    return;
  }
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

// --parameters and its own flags, which need it; the partial order's flags
// do not apply with it (its four behaviors are fixed).
void add_parameters_options(CLI::App& cmd, GenerateCommandOptions& opt,
                            const std::vector<CLI::Option*>& order_flags) {
  CLI::Option* parameters = cmd.add_flag(
      "--parameters", opt.parameters,
      "A task whose arguments follow hidden rules (YAML; docs/cli.md, \"precon generate\")");
  for (CLI::Option* flag : order_flags) parameters->excludes(flag);
  cmd.add_option("--objects", opt.world.objects, "With --parameters: number of items")
      ->check(whole_number(kMinGeneratedObjects, kMaxGeneratedObjects))
      ->capture_default_str()
      ->needs(parameters);
  cmd.add_option("--attributes", opt.world.attributes,
                 "With --parameters: attributes of each item (kind, color, size, ...)")
      ->check(whole_number(kMinGeneratedAttributes, kMaxGeneratedAttributes))
      ->capture_default_str()
      ->needs(parameters);
  cmd.add_option("--values", opt.world.values,
                 "With --parameters: values each attribute takes")
      ->check(whole_number(kMinGeneratedValues, kMaxGeneratedValues))
      ->capture_default_str()
      ->needs(parameters);
  cmd.add_option("--rules", opt.rules,
                 "With --parameters: also write the hidden rules to this JSON file")
      ->needs(parameters);
}

}  // namespace

void add_generate_command(CLI::App& app) {
  auto opt = std::make_shared<GenerateCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "generate",
      "Write a seeded synthetic task: N random runs of a random partial order, or "
      "with --parameters a task whose arguments follow hidden rules");
  CLI::Option* behaviors =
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
  CLI::Option* chains = cmd->add_option("--chains", opt->generate.chain_percent,
                  "Percent of behaviors always done right after the previous one")
      ->check(whole_number(0, 100))
      ->capture_default_str();
  CLI::Option* optional = cmd->add_option("--optional", opt->generate.optional_percent,
                  "Percent of behaviors left out of some demonstrations")
      ->check(whole_number(0, 100))
      ->capture_default_str();
  CLI::Option* repeats = cmd->add_option("--repeats", opt->generate.repeat_percent,
                  "Percent of behaviors done in several steps with amounts")
      ->check(whole_number(0, 100))
      ->capture_default_str();
  CLI::Option* predecessors = cmd->add_option("--predecessors", opt->generate.max_predecessors,
                  "At most this many behaviors each behavior must follow")
      ->check(whole_number(0, 100000))
      ->capture_default_str();
  opt->format_flag = add_format_option(*cmd, opt->format, {Format::text, Format::yaml});
  add_parameters_options(*cmd, *opt, {behaviors, chains, optional, repeats, predecessors});
  add_quiet_option(*cmd, opt->quiet);
  cmd->add_option("-o,--output", opt->output, "File to write (default: stdout)");
  cmd->callback([opt] { run_generate(*opt); });
}

}  // namespace precon::cli
