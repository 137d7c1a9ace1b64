#include "apps/precon/cli_warnings.hpp"

#include <iostream>
#include <string>

#include "precon/learn/model.hpp"
#include "precon/learn/questions.hpp"
#include "precon/task/task.hpp"
#include "present/describe.hpp"

namespace precon::cli {

void warn(std::string_view command, std::string_view text) {
  // A warning that cannot be written is not worth failing the command for:
  // its output (and the failure to write it, if any) is on stdout.
  std::cerr << "precon " << command << ": warning: " << text << "\n" << std::flush;
}

void note(std::string_view command, std::string_view text) {
  std::cerr << "precon " << command << ": note: " << text << "\n" << std::flush;
}

void validate_steps(std::string_view command, const Model& model,
                    const std::vector<Step>& steps) {
  for (const Step& step : steps) {
    if (auto said = validate_step(model.header(), step))
      note(command, step.where.to_string() + ": " + *said);
  }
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
  if (model.demonstration_count() == 0) return;
  // The same words as explain's and graph's output (present/describe.hpp).
  if (std::string why = nothing_learned_text(model); !why.empty()) warn(command, why);
}

void warn_about_told_breaks(std::string_view command, const Model& model) {
  constexpr std::size_t kShown = 10;
  std::size_t total = 0;
  std::vector<ToldBreak> breaks = told_breaks(model, kShown, &total);
  const std::string& file = model.header().source;
  for (const auto& b : breaks) {
    std::string where = Location{file, b.line, 0}.to_string();
    // A log's demonstration is named by its case ID too (issue 33).
    std::string_view case_id = model.event_log().case_id(b.demonstration);
    warn(command, (where.empty() ? "" : where + ": ") + "demonstration " +
                      std::to_string(b.demonstration + 1) +
                      (case_id.empty() ? "" : " (case '" + std::string(case_id) + "')") +
                      " breaks what the teacher said (" + b.fact + "): " + b.what);
  }
  if (total > breaks.size())
    warn(command, std::to_string(total - breaks.size()) + " more breaks of told facts");
}

}  // namespace precon::cli
