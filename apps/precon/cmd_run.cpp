// precon run TASK|MODEL: execute the learned task, with scripted helper events.
#include "apps/precon/cli_common.hpp"
#include "apps/precon/constraints_cli.hpp"
#include "precon/describe.hpp"
#include "precon/generalize_policy.hpp"
#include "precon/json.hpp"

namespace precon::cli {

void add_run_command(CLI::App& app) {
  struct Options {
    std::string source;
    std::uint64_t seed = 0;
    std::vector<std::string> helpers;
    std::string format;
    std::string mode;
    std::string order_support;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("run", "Execute the learned task step by step");
  add_source_option(*cmd, opt->source);
  add_seed_option(*cmd, opt->seed);
  cmd->add_option("--helper", opt->helpers,
                  "\"K: STEP\": once K steps are done in total, the helper does STEP "
                  "(repeatable)");
  add_format_option(*cmd, opt->format, {"text", "json"});
  add_mode_option(*cmd, opt->mode);
  add_order_support_option(*cmd, opt->order_support);
  cmd->callback([opt] {
    auto model = load(opt->source);
    auto helpers = parse_helpers(opt->helpers);
    ConstraintOptions constraints =
        constraint_options(opt->order_support);  // checked in any mode
    std::shared_ptr<const Policy> policy;
    if (opt->mode == "generalize") {
      policy = std::make_shared<GeneralizePolicy>(model, constraints);
    } else {
      policy = make_policy(opt->mode, model);
    }
    SessionState state = execute(model, policy, opt->seed, helpers);
    if (opt->format == "json") {
      nlohmann::json out = execution_json(state);
      out["seed"] = opt->seed;
      out["mode"] = opt->mode;
      emit(out.dump(2) + "\n");
    } else {
      emit(execution_text(state));
    }
  });
}

}  // namespace precon::cli
