// precon serve TASK|MODEL: one session over stdin/stdout, one JSON object per
// line (docs/protocol.md), for robot controllers in any language.
#include <iostream>
#include <string>

#include "apps/precon/cli_common.hpp"
#include "precon/protocol.hpp"

namespace precon::cli {

void add_serve_command(CLI::App& app) {
  struct Options {
    std::string source;
    std::uint64_t seed = 0;
    std::string mode;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "serve", "Drive one session with JSON lines on stdin/stdout (docs/protocol.md)");
  cmd->add_option("TASK", opt->source, "Task file (.yaml or text) or model file (.json)")
      ->required();
  add_seed_option(*cmd, opt->seed);
  add_mode_option(*cmd, opt->mode);
  cmd->callback([opt] {
    // Loading errors end the program before any reply (exit 2, stdout empty).
    ServeSession serve(load(opt->source), opt->mode, opt->seed);
    for (std::string line; std::getline(std::cin, line);) {
      // One reply line per request line, flushed: the controller waits for it.
      std::cout << serve.handle_line(line) << '\n' << std::flush;
    }
  });
}

}  // namespace precon::cli
