// precon merge A.json B.json -o C.json: one model from models learned from
// disjoint sets of demonstrations of the same task, exactly as if learned at
// once from A's demonstrations followed by B's.
#include <iostream>

#include "apps/precon/cli_common.hpp"
#include "apps/precon/log_options.hpp"
#include "learn/merge.hpp"
#include "learn/unit_log.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/learn/model.hpp"
#include "util/files.hpp"

namespace precon::cli {
namespace {

struct MergeOptions {
  LogInput log;
  std::vector<std::string> sources;
  std::string output;
};

void run_merge(const MergeOptions& opt) {
  // Before anything is read: `merge A B -o A` is a read-modify-write of A.
  FileLock lock(opt.output);
  // Left to right from what each learned (merge_models: exact, and without
  // learning the union again when the statistics add up).
  Model model = *load(opt.sources.front(), opt.log);
  for (std::size_t i = 1; i < opt.sources.size(); ++i)
    model = merge_models(model, *load(opt.sources[i], opt.log));
  write_file_atomically(opt.output, save_model_as(model, opt.output), &std::cout);
  report_written(opt.output, "merged " + std::to_string(opt.sources.size()) +
                                 " models: " + std::to_string(model.units().size()) +
                                 " units from " +
                                 std::to_string(model.demonstration_count()) +
                                 " demonstrations: " + opt.output + "\n");
}

}  // namespace

void add_merge_command(CLI::App& app) {
  auto opt = std::make_shared<MergeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "merge", "Merge models (or tasks) of the same task into one model file");
  cmd->add_option("MODELS", opt->sources,
                  "Two or more model files (.json) or task files, merged in this order")
      ->required()
      ->expected(2, -1);
  cmd->add_option("-o,--output", opt->output, "Model file to write (JSON)")->required();
  add_log_options(*cmd, opt->log);
  cmd->callback([opt] { run_merge(*opt); });
}

}  // namespace precon::cli
