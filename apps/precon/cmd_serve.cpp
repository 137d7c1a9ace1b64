// precon serve TASK|MODEL: one session over stdin/stdout, one JSON object per
// line (docs/protocol.md), for robot controllers in any language.
#include <cerrno>
#include <iostream>
#include <string>

#include "apps/precon/cli_common.hpp"
#include "apps/precon/cli_warnings.hpp"
#include "apps/precon/constraints_cli.hpp"
#include "apps/precon/log_options.hpp"
#include "formats/task_file/scene_file.hpp"
#include "precon/exec/learned_task.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/formats/source.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"
#include "serve/protocol.hpp"
#include "serve/serve_sensing.hpp"
#include "task/scene.hpp"
#include "util/files.hpp"

namespace precon::cli {
namespace {

// A YAML task file with a `scene:` block: then `serve` accepts frames.
bool has_scene(const std::string& text, const std::string& path) {
  if (!has_yaml_extension(path)) return false;
  return text.rfind("scene:", 0) == 0 || text.find("\nscene:") != std::string::npos;
}

// A reply that cannot be written ends the session: with SIGPIPE ignored (as
// under systemd), a reader that went away shows only as EPIPE here, and
// carrying on would execute requests whose replies nobody sees.
void check_written(std::ostream& out) {
  if (!out) {
    int error = errno != 0 ? errno : EIO;
    throw SystemError("standard output", "cannot write a reply", error);
  }
}

struct ServeOptions {
  std::string source;
  std::uint64_t seed = 0;
  Mode mode = Mode::imitate;
  ConstraintOptions constraints;
  LogInput log;
};

void serve_requests(ServeSession& serve);

void run_serve(const ServeOptions& opt) {
  // Loading errors end the program before any reply (exit 2, stdout empty).
  // No sync_with_stdio(false): it would replace std::cout's checked buffer
  // (main's install_checked_stdout), and a failed reply would then be an
  // "iostream error" instead of the system's reason. stdin is still read
  // through stdio's own buffer.
  ConstraintOptions constraints = opt.constraints;
  // An event log (XES, CSV, intervals) is read by its own reader, in one pass.
  if (is_event_log_format(resolve_input_format(opt.source, opt.log.options))) {
    ServeSession serve(std::make_shared<LearnedTask>(load(opt.source, opt.log)), opt.mode,
                       opt.seed, constraints);
    serve_requests(serve);
    return;
  }
  // The file is read once: the model and the scene come from the same text,
  // even when it is a FIFO or is replaced meanwhile.
  std::string text = read_file(opt.source);
  auto model = load_source_text(text, opt.source);
  ServeSession serve(std::make_shared<LearnedTask>(model), opt.mode, opt.seed,
                     constraints);
  if (has_scene(text, opt.source))
    enable_frames(serve, parse_scene(text, opt.source, model->catalogue()));
  text = std::string();
  serve_requests(serve);
}

// Answers request lines until the end of standard input.
void serve_requests(ServeSession& serve) {
  std::string line;
  for (LineRead read; (read = read_request_line(std::cin, line)) != LineRead::end;) {
    // One reply line per request line, flushed: the controller waits for it.
    std::string reply =
        read == LineRead::too_long
            ? nlohmann::json{{"ok", false},
                             {"error", "request line longer than 1 MiB; ignored"}}
                  .dump()
            : serve.handle_line(line);
    errno = 0;
    std::cout << reply << '\n' << std::flush;
    check_written(std::cout);
  }
}

}  // namespace

void add_serve_command(CLI::App& app) {
  auto opt = std::make_shared<ServeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "serve", "Drive one session with JSON lines on stdin/stdout (docs/protocol.md)");
  add_source_option(*cmd, opt->source);
  add_seed_option(*cmd, opt->seed);
  add_mode_option(*cmd, opt->mode);
  add_constraint_options(*cmd, opt->constraints);
  add_log_options(*cmd, opt->log);
  cmd->callback([opt, cmd] {
    warn_if_constraint_flags_unused(*cmd, opt->mode);
    run_serve(*opt);
  });
}

}  // namespace precon::cli
