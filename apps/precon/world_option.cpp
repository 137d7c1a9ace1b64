#include "apps/precon/world_option.hpp"

#include "util/files.hpp"
#include "util/strings.hpp"

namespace precon::cli {
namespace {

bool looks_inline(const std::string& option) {
  return !option.empty() && (option.front() == '[' || option.find('=') != std::string::npos ||
                             option.find(' ') != std::string::npos);
}

// The text without '#' comment lines and without one pair of brackets.
std::string state_text(std::string text) {
  std::string kept;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] != '#') kept += line + " ";
    start = end + 1;
  }
  std::size_t open = kept.find_first_not_of(" \t\r");
  std::size_t close = kept.find_last_not_of(" \t\r");
  if (open != std::string::npos && kept[open] == '[' && kept[close] == ']')
    kept = kept.substr(open + 1, close - open - 1);
  return kept;
}

}  // namespace

std::vector<StepState> world_states(const std::string& option, const Task& header) {
  if (option.empty()) return {};
  const bool inline_text = looks_inline(option);
  const std::string file = inline_text ? "--world" : option;
  StepState scene;
  scene.step = 0;
  scene.where = Location{file, 1, 1};
  scene.objects = parse_state(state_text(inline_text ? option : read_file(option)),
                              Location{file, 1, 1});
  if (scene.objects.empty())
    throw InputError("--world names no object: give the objects present, e.g. \"[t1 t2 box]\"",
                     scene.where);
  if (!header.objects.empty()) {
    for (const auto& object : scene.objects) {
      bool declared = false;
      for (const auto& known : header.objects) declared = declared || known.name == object.object;
      if (!declared) {
        std::vector<std::string> names;
        for (const auto& known : header.objects) names.push_back(known.name);
        throw InputError("unknown object '" + object.object + "' in the world (the task's objects: " +
                             join(names, ", ") + ")",
                         object.where.line > 0 ? object.where : scene.where);
      }
    }
  }
  return {scene};
}

}  // namespace precon::cli
