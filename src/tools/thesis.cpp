#include "tools/thesis.hpp"

#include <yaml-cpp/yaml.h>

#include "precon/util/error.hpp"

namespace precon {
namespace {

std::string text_of(const YAML::Node& node, const char* key) {
  return node[key] ? node[key].as<std::string>() : std::string();
}

std::vector<std::string> list_of(const YAML::Node& node, const char* key) {
  std::vector<std::string> out;
  if (node[key]) {
    for (const auto& item : node[key]) out.push_back(item.as<std::string>());
  }
  return out;
}

}  // namespace

ThesisScenario parse_thesis_scenario(std::string_view yaml_text,
                                     const std::string& file) {
  try {
    YAML::Node root = YAML::Load(std::string(yaml_text));
    YAML::Node thesis = root["thesis"];
    if (!thesis || !thesis.IsMap())
      throw InputError("no 'thesis' block", Location{file, 0, 0});
    ThesisScenario s;
    s.id = text_of(thesis, "id");
    s.section = text_of(thesis, "section");
    s.shows = text_of(thesis, "shows");
    s.output = text_of(thesis, "output");
    s.valid_outputs = list_of(thesis, "valid_outputs");
    s.helper = list_of(thesis, "helper");
    s.helper_output = text_of(thesis, "helper_output");
    s.helper_robot_steps = text_of(thesis, "helper_robot_steps");
    s.removed_behaviors = list_of(thesis, "removed_behaviors");
    s.note = text_of(thesis, "note");
    if (thesis["generalized_behaviors"]) {
      for (const auto& group : thesis["generalized_behaviors"]) {
        s.generalized_behaviors.push_back(group.as<std::vector<std::string>>());
      }
    }
    return s;
  } catch (const YAML::Exception& e) {
    throw InputError("invalid thesis block: " + e.msg,
                     Location{file, e.mark.line + 1, e.mark.column + 1});
  }
}

}  // namespace precon
