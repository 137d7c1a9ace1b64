// The `scene:` block of a YAML task file (docs/sensing.md), read into a
// Scene (task/scene.hpp).
#pragma once

#include <string>
#include <string_view>

#include "precon/task/catalogue.hpp"
#include "task/scene.hpp"

namespace precon {

// Reads the `scene:` block of a YAML task file and checks it against the
// catalogue (each behavior declared, each amount allowed). Throws Error with
// the 1-based line and column of the offending value.
[[nodiscard]] Scene parse_scene(std::string_view yaml_text, const std::string& file,
                                const Catalogue& catalogue);

// The scene of a YAML task file, checked against its task's catalogue.
[[nodiscard]] Scene load_scene(const std::string& task_path, const Catalogue& catalogue);

}  // namespace precon
