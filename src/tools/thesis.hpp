// The thesis's experiments as data: the `thesis:` block of the task files in
// examples/thesis/, read by `precon demo` and by the scenario tests.
//
// Tools layer (precon_tools): for the precon program and the tests, not part
// of precon::precon or precon/precon.hpp; no promise of a stable interface.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace precon {

struct ThesisScenario {
  std::string id;       // "sim-4"
  std::string section;  // "4.1.4"
  std::string shows;    // what the scenario demonstrates
  std::string output;   // the execution the thesis printed (may be empty)
  std::vector<std::string> valid_outputs;  // every sequence the algorithm may produce
  std::vector<std::string> helper;         // helper events "K: STEP"
  std::string helper_output;       // the thesis's sequence with the helper (may be empty)
  std::string helper_robot_steps;  // the robot's own steps with the helper (may be empty)
  std::vector<std::vector<std::string>> generalized_behaviors;
  std::vector<std::string> removed_behaviors;
  std::string note;
};

// Reads the `thesis:` block of a task file; throws Error if it is malformed
// or missing.
[[nodiscard]] ThesisScenario parse_thesis_scenario(std::string_view yaml_text,
                                                   const std::string& file);

}  // namespace precon
