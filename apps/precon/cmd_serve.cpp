// precon serve TASK|MODEL: one session over stdin/stdout, one JSON object per
// line (docs/protocol.md), for robot controllers in any language.
#include <iostream>
#include <string>

#include "apps/precon/cli_common.hpp"
#include "apps/precon/constraints_cli.hpp"
#include "precon/io/protocol.hpp"
#include "precon/io/serve_sensing.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/scene.hpp"
#include "precon/task/task_io.hpp"
#include "precon/util/files.hpp"

namespace precon::cli {
namespace {

// A YAML task file with a `scene:` block: then `serve` accepts frames.
bool has_scene(const std::string& path) {
  if (!has_yaml_extension(path)) return false;
  std::string text = read_file(path);
  return text.rfind("scene:", 0) == 0 || text.find("\nscene:") != std::string::npos;
}

struct ServeOptions {
  std::string source;
  std::uint64_t seed = 0;
  std::string mode;
  std::string order_support;
  std::string confidence;
};

void run_serve(const ServeOptions& opt) {
  // Loading errors end the program before any reply (exit 2, stdout empty).
  std::ios::sync_with_stdio(false);  // buffered stdin: requests arrive in bursts
  ConstraintOptions constraints = constraint_options(opt.order_support, opt.confidence);
  auto model = load(opt.source);
  ServeSession serve(model, mode_of(opt.mode), opt.seed, constraints);
  if (has_scene(opt.source))
    enable_frames(serve, load_scene(opt.source, model->catalogue()));
  std::string line;
  for (LineRead read; (read = read_request_line(std::cin, line)) != LineRead::end;) {
    // One reply line per request line, flushed: the controller waits for it.
    if (read == LineRead::too_long) {
      std::cout << nlohmann::json{{"ok", false},
                                  {"error", "request line longer than 1 MiB; ignored"}}
                       .dump();
    } else {
      std::cout << serve.handle_line(line);
    }
    std::cout << '\n' << std::flush;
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
  add_order_support_option(*cmd, opt->order_support);
  add_confidence_option(*cmd, opt->confidence);
  cmd->callback([opt] { run_serve(*opt); });
}

}  // namespace precon::cli
