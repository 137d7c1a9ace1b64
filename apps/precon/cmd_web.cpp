// precon web TASK|MODEL: the serve protocol over HTTP, with a page for the
// people beside the robot (docs/protocol.md, "Over HTTP: precon web";
// docs/web.md).
#include <pthread.h>
#include <signal.h>

#include <functional>
#include <iostream>
#include <mutex>
#include <optional>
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

// Who takes SIGINT and SIGTERM: a thread of its own (sigwait), not a
// handler, since stopping the server is not async-signal-safe. The
// signals are blocked before any thread starts, so that every thread
// inherits the mask, and they stay blocked to the end of the process: a
// second signal while the server stops is one more request to stop (exit
// 0), not a kill. Before the server is made (a task still loading, a
// --resume log still being read, from a FIFO that no one writes) there is
// nothing to stop: the signal ends the process as it ends any command.
class SignalWaiter {
 public:
  SignalWaiter() {
    sigemptyset(&signals_);
    sigaddset(&signals_, SIGINT);
    sigaddset(&signals_, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &signals_, nullptr);
    thread_ = std::thread([this] { wait(); });
  }
  SignalWaiter(const SignalWaiter&) = delete;
  SignalWaiter& operator=(const SignalWaiter&) = delete;
  ~SignalWaiter() {
    {
      std::lock_guard lock(mutex_);
      done_ = true;
      server_ = nullptr;
    }
    // A signal of its own to end its sigwait (the mask stays as it is).
    pthread_kill(thread_.native_handle(), SIGTERM);
    thread_.join();
  }

  // From now on a signal stops `server` (before, one ends the process).
  void serve(WebServer& server) {
    std::lock_guard lock(mutex_);
    server_ = &server;
  }

 private:
  void wait() {
    for (;;) {
      int signal = 0;
      if (sigwait(&signals_, &signal) != 0) continue;
      std::lock_guard lock(mutex_);
      if (done_) return;
      if (server_ == nullptr) {
        end_process(signal);
        continue;  // it was ignored
      }
      server_->stop();
    }
  }

  // As the program's handlers end it (process.cpp): with the signal,
  // after removing what an interrupted write leaves.
  void end_process(int signal) {
    sigset_t one;
    sigemptyset(&one);
    sigaddset(&one, signal);
    pthread_sigmask(SIG_UNBLOCK, &one, nullptr);
    ::raise(signal);
  }

  sigset_t signals_{};
  std::mutex mutex_;
  WebServer* server_ = nullptr;
  bool done_ = false;
  std::thread thread_;
};

// The process around the server: SIGINT and SIGTERM stop it, a warning on
// stderr when it listens beyond this machine, the URL on stdout
// (`print_url`). Returns normally after a signal.
void serve_until_signal(WebOptions options,
                        const std::function<void(const std::string&)>& print_url) {
  bool loopback =
      options.bind == "127.0.0.1" || options.bind == "localhost" || options.bind == "::1";
  std::optional<WebServer> server;
  SignalWaiter waiter;
  server.emplace(std::move(options));
  // Torn entries of the resumed log, left out: said before serving.
  for (const auto& warning : server->warnings()) warn("web", warning);
  server->listen();
  // After listen(): a stop() before it would be undone by the binding.
  waiter.serve(*server);
  if (!loopback) {
    std::string url = server->url();
    std::cerr
        << "precon web: warning: listening on " << url.substr(7, url.find('/', 7) - 7)
        << ", beyond this machine: anyone there with the URL and its token can drive "
           "the sessions\n";
  }
  print_url(server->url());
  // Returns at once when a signal came before it.
  server->serve();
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
  // The page would show an empty task graph without a word: say why first.
  warn_if_nothing_learned("web", options.task->model());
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
