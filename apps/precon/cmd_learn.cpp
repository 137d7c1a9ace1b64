// precon learn TASK -o MODEL.json: save what was learned as a model file.
#include <iostream>

#include "apps/precon/cli_common.hpp"
#include "precon/model_io.hpp"

namespace precon::cli {

void add_learn_command(CLI::App& app) {
  struct Options {
    std::string source;
    std::string output;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("learn", "Learn a task and save the model file");
  cmd->add_option("TASK", opt->source, "Task file (.yaml or text) or model file (.json)")
      ->required();
  cmd->add_option("-o,--output", opt->output, "Model file to write (JSON)")->required();
  cmd->callback([opt] {
    auto model = load(opt->source);
    write_file_atomically(opt->output, save_model(*model));
    emit("learned " + std::to_string(model->units().size()) + " units from " +
         std::to_string(model->demonstration_count()) +
         " demonstrations: " + opt->output + "\n");
  });
}

}  // namespace precon::cli
