// precon web TASK|MODEL: the serve protocol over HTTP, with a page for the
// people beside the robot (docs/protocol.md, "Over HTTP: precon web";
// docs/web.md).
#include <iostream>
#include <string>

#include "apps/precon/cli_common.hpp"
#include "apps/precon/cli_warnings.hpp"
#include "apps/precon/constraints_cli.hpp"
#include "apps/precon/log_options.hpp"
#include "precon/util/error.hpp"
#include "serve/web.hpp"

namespace precon::cli {
namespace {

struct WebCommandOptions {
  std::string source;
  int port = 8080;
  std::string bind = "127.0.0.1";
  std::uint64_t seed = 0;
  Mode mode = Mode::imitate;
  std::string resume;
  std::string log;
  ConstraintOptions constraints;
  LogInput input;
};

void run_web_command(const WebCommandOptions& opt) {
  WebOptions options;
  options.constraints = opt.constraints;
  options.task = std::make_shared<LearnedTask>(load(opt.source, opt.input));
  options.mode = opt.mode;
  options.seed = opt.seed;
  options.bind = opt.bind;
  options.port = opt.port;
  options.log = opt.log;
  options.resume = opt.resume;
  // The one line on stdout: tests and scripts read the URL from it.
  run_web(std::move(options), [](const std::string& url) {
    std::cout << "precon web: " << url << "\n" << std::flush;
    if (!std::cout)
      throw SystemError("<stdout>", "cannot write", errno != 0 ? errno : EIO);
  });
}

}  // namespace

void add_web_command(CLI::App& app) {
  auto opt = std::make_shared<WebCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "web", "Serve the sessions and the learned task to a browser (docs/web.md)");
  add_source_option(*cmd, opt->source);
  cmd->add_option("--port", opt->port, "The port to listen on; 0 takes a free one")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  cmd->add_option("--bind", opt->bind,
                  "The address to listen on; other than 127.0.0.1 opens it to a network "
                  "(with a warning)")
      ->capture_default_str();
  add_seed_option(*cmd, opt->seed);
  add_mode_option(*cmd, opt->mode);
  cmd->add_option("--resume", opt->resume,
                  "Replay this session log, then go on appending to it");
  cmd->add_option("--log", opt->log,
                  "Append every accepted change to this session log (JSON lines)");
  add_constraint_options(*cmd, opt->constraints);
  add_log_options(*cmd, opt->input);
  cmd->callback([opt, cmd] {
    warn_if_constraint_flags_unused(*cmd, opt->mode);
    run_web_command(*opt);
  });
}

}  // namespace precon::cli
