#include "apps/precon/cli_warnings.hpp"

#include <iostream>
#include <string>

#include "precon/learn/model.hpp"

namespace precon::cli {

void warn(std::string_view command, std::string_view text) {
  // A warning that cannot be written is not worth failing the command for:
  // its output (and the failure to write it, if any) is on stdout.
  std::cerr << "precon " << command << ": warning: " << text << "\n" << std::flush;
}

void warn_if_constraint_flags_unused(const CLI::App& command, Mode mode) {
  if (mode != Mode::imitate) return;
  for (const char* flag : {"--order-support", "--confidence"}) {
    if (command.count(flag) > 0) {
      warn(command.get_name(), std::string(flag) +
                                   " has no effect in imitate mode (it sets the "
                                   "constraint model of --mode generalize)");
    }
  }
}

void warn_if_nothing_learned(std::string_view command, const Model& model) {
  if (!model.units().empty() || model.demonstration_count() == 0) return;
  warn(command, "every behavior was dropped as irrelevant (threshold " +
                    model.threshold().to_string() +
                    "): the model has nothing to do; lower the task's threshold to "
                    "keep the behaviors that some demonstrations leave out");
}

}  // namespace precon::cli
