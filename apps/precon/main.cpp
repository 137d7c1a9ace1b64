// precon: learn a task from a handful of demonstrations, then perform it.
#include <CLI/CLI.hpp>
#include <iostream>

#include "apps/precon/cli_common.hpp"
#include "apps/precon/constraints_cli.hpp"
#include "precon/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "precon: learn a task from a few demonstrations (precondition graphs), "
      "then perform it, alone or with a helper"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "precon 0.1.0");
  precon::cli::add_run_command(app);
  precon::cli::add_serve_command(app);
  precon::cli::add_interactive_command(app);
  precon::cli::add_simulate_command(app);
  precon::cli::add_segment_command(app);
  precon::cli::add_generate_tracks_command(app);
  precon::cli::add_learn_command(app);
  precon::cli::add_merge_command(app);
  precon::cli::add_generate_command(app);
  precon::cli::add_graph_command(app);
  precon::cli::add_explain_command(app);
  precon::cli::add_check_command(app);
  precon::cli::add_compare_command(app);
  precon::cli::add_report_command(app);
  precon::cli::add_demo_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "precon: " << e.what() << " (see 'precon --help')\n";
    return precon::cli::kExitBadInput;
  } catch (const precon::Error& e) {
    std::string what = e.what();
    std::cerr << (e.where().file.empty() ? "precon: " : "") << what << "\n";
    return precon::cli::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "precon: internal error: " << e.what() << "\n";
    return precon::cli::kExitInternal;
  }
  return precon::cli::kExitOk;
}
