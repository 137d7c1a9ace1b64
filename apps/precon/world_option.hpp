// --world: the scene a run or a check happens in (docs/parameters.md).
#pragma once

#include <string>
#include <vector>

#include "precon/learn/model.hpp"
#include "precon/task/task.hpp"

namespace precon::cli {

// Whether --world's value is the state itself rather than a file's name.
[[nodiscard]] bool looks_inline(const std::string& option);

// The world given as `option`: the state notation with or without its
// brackets ("[t1 t2 box.open=true]"), or a file holding it or a YAML
// mapping of the objects present to their attributes (formats/world/). The
// objects named are the ones present; with the task's `objects:` declared,
// each must be one of them (InputError naming it). Empty option: no world
// given (the task's objects all present).
[[nodiscard]] std::vector<StepState> world_states(const std::string& option,
                                                  const Task& header);

// Refuses --world for a task without parameters or objects, before any
// work: there is no world for it to be about.
void check_world_option(const std::string& option, const Model& model);

}  // namespace precon::cli
