// precon: learn a task from a handful of demonstrations, then perform it.
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdlib>
#include <iostream>
#include <new>
#include <string_view>

#include "apps/precon/cli_common.hpp"
#include "precon/util/error.hpp"
#include "precon/version.hpp"

namespace {

// PRECON_TEST_FAULT=internal|system|memory makes the program fail that way
// before it does anything, so that the tests can check each kind of
// failure's message and exit code (docs/cli.md); unset, nothing happens.
void inject_test_fault() {
  const char* fault = std::getenv("PRECON_TEST_FAULT");
  if (fault == nullptr) return;
  std::string_view kind(fault);
  if (kind == "internal") throw precon::InternalError("test fault (PRECON_TEST_FAULT)");
  if (kind == "system") throw precon::SystemError("PRECON_TEST_FAULT", "test fault", EIO);
  if (kind == "memory") throw std::bad_alloc();
}

// "FILE:LINE:COL: message" as it is; "precon: message" when no file is known.
void print_error(const precon::Error& e) {
  std::cerr << (e.where().file.empty() ? "precon: " : "") << e.what() << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace precon::cli;
  CLI::App app{
      "precon: learn a task from a few demonstrations (precondition graphs), "
      "then perform it, alone or with a helper"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("precon ") + precon::kVersion);
  add_run_command(app);
  add_serve_command(app);
  add_interactive_command(app);
  add_simulate_command(app);
  add_segment_command(app);
  add_generate_tracks_command(app);
  add_learn_command(app);
  add_merge_command(app);
  add_generate_command(app);
  add_graph_command(app);
  add_explain_command(app);
  add_check_command(app);
  add_compare_command(app);
  add_eval_command(app);
  add_report_command(app);
  add_demo_command(app);
  try {
    inject_test_fault();
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "precon: " << e.what() << " (see 'precon --help')\n";
    return kExitBadInput;
  } catch (const precon::InputError& e) {
    print_error(e);
    return kExitBadInput;
  } catch (const precon::SystemError& e) {
    print_error(e);
    return kExitSystem;
  } catch (const precon::InternalError& e) {
    std::cerr << "precon: " << e.what() << " (a bug: please report it)\n";
    return kExitInternal;
  } catch (const Failure& e) {
    std::cerr << "precon: " << e.what() << "\n";
    return e.code();
  } catch (const std::bad_alloc&) {
    std::cerr << "precon: internal error: out of memory\n";
    return kExitInternal;
  } catch (const std::exception& e) {
    std::cerr << "precon: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
  return kExitOk;
}
