// precon web TASK|MODEL: the serve protocol over HTTP, with a page for the
// people beside the robot (docs/protocol.md, "Over HTTP: precon web";
// docs/web.md).
#include <pthread.h>
#include <signal.h>

#include <functional>
#include <iostream>
#include <string>
#include <thread>

#include "apps/precon/cli_common.hpp"
#include "apps/precon/cli_warnings.hpp"
#include "apps/precon/constraints_cli.hpp"
#include "apps/precon/log_options.hpp"
#include "precon/util/error.hpp"
#include "serve/web.hpp"

namespace precon::cli {
namespace {

// The process around the server: SIGINT and SIGTERM stop it, a warning on
// stderr when it listens beyond this machine, the URL on stdout
// (`print_url`). Returns normally after a signal.
void serve_until_signal(WebOptions options,
                        const std::function<void(const std::string&)>& print_url) {
  bool loopback =
      options.bind == "127.0.0.1" || options.bind == "localhost" || options.bind == "::1";
  // SIGINT and SIGTERM are taken by a thread of their own (sigwait), not by
  // a handler: stopping the server is not async-signal-safe. Blocked before
  // any thread starts, so that every thread inherits the mask.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  sigset_t previous;
  pthread_sigmask(SIG_BLOCK, &signals, &previous);
  struct Unblock {
    sigset_t* previous;
    ~Unblock() { pthread_sigmask(SIG_SETMASK, previous, nullptr); }
  } unblock{&previous};
  WebServer server(std::move(options));
  // Torn entries of the resumed log, left out: said before serving.
  for (const auto& warning : server.warnings()) warn("web", warning);
  server.listen();
  if (!loopback) {
    std::cerr
        << "precon web: warning: listening on "
        << server.url().substr(7, server.url().find('/', 7) - 7)
        << ", beyond this machine: anyone there with the URL and its token can drive "
           "the sessions\n";
  }
  print_url(server.url());
  std::thread waiter([&] {
    int signal = 0;
    sigwait(&signals, &signal);
    server.stop();
  });
  server.serve();
  // When serve() ended without a signal (it failed), the waiter still waits.
  pthread_kill(waiter.native_handle(), SIGTERM);
  waiter.join();
}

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
  serve_until_signal(std::move(options), [](const std::string& url) {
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
                  "Replay this session log, then go on appending to it (an entry torn "
                  "by a crash or a full disk is left out, with a warning)");
  cmd->add_option("--log", opt->log,
                  "Append every accepted change to this session log (JSON lines): a new "
                  "or empty file; continue one with --resume");
  add_constraint_options(*cmd, opt->constraints);
  add_log_options(*cmd, opt->input);
  cmd->callback([opt, cmd] {
    warn_if_constraint_flags_unused(*cmd, opt->mode);
    run_web_command(*opt);
  });
}

}  // namespace precon::cli
