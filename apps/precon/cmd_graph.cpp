// precon graph TASK|MODEL: the precondition graphs, as text or JSON.
#include "apps/precon/cli_common.hpp"
#include "precon/describe.hpp"
#include "precon/json.hpp"

namespace precon::cli {

void add_graph_command(CLI::App& app) {
  struct Options {
    std::string source;
    std::string behavior;
    std::string format;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("graph", "Show the learned precondition graphs");
  cmd->add_option("TASK", opt->source, "Task file (.yaml or text) or model file (.json)")
      ->required();
  cmd->add_option(
      "--behavior", opt->behavior,
      "Only this unit's graph (a behavior ID, or a generalized one like B+E+V)");
  add_format_option(*cmd, opt->format, {"text", "json"});
  cmd->callback([opt] {
    auto model = load(opt->source);
    std::optional<UnitId> only;
    if (!opt->behavior.empty()) only = find_unit(*model, opt->behavior);
    if (opt->format == "json") {
      nlohmann::json out = graph_json(*model);
      if (only) out["units"] = nlohmann::json::array({unit_json(*model, *only)});
      emit(out.dump(2) + "\n");
    } else {
      emit(only ? graph_text(*model, *only) : graphs_text(*model));
    }
  });
}

}  // namespace precon::cli
