#include "apps/precon/world_option.hpp"

#include "formats/world/world_file.hpp"

namespace precon::cli {

// Inline when it cannot be a file's name: a state in brackets, or items
// with '=' or spaces.
bool looks_inline(const std::string& option) {
  return !option.empty() && (option.front() == '[' || option.find('=') != std::string::npos ||
                             option.find(' ') != std::string::npos);
}

std::vector<StepState> world_states(const std::string& option, const Task& header) {
  if (option.empty()) return {};
  if (!looks_inline(option)) return {load_world(option, header)};
  std::string text = option;
  if (text.front() != '[') text = "[" + text + "]";
  return {parse_world(text, "--world", header)};
}

void check_world_option(const std::string& option, const Model& model) {
  if (!option.empty() && !model.has_parameters())
    throw InputError("--world: the task has no parameters or objects (docs/parameters.md)");
}

}  // namespace precon::cli
