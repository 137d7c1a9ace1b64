// The world of a new scene, which `run --world` and `check --world` read
// (docs/cli.md, docs/parameters.md): the objects present and their
// attributes, as a YAML mapping
//   blue_toy: {color: blue}
//   box:                 # present, with its declared attributes
// or as a text in the state notation, in brackets (docs/formats.md):
//   [blue_toy box box.open=true]
// Each object present has its declared attributes (the task's `objects:`)
// under the ones given here.
// Private to precon (src/): not installed, not part of the public API.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "precon/task/task.hpp"

namespace precon {

// The scene `text` describes: the state before step 0 (step 0), whose
// objects are those present. InputError at file:line:column for a text that
// is neither form, an object the task does not declare (when it declares
// objects), or an attribute without a value.
[[nodiscard]] StepState parse_world(std::string_view text, const std::string& file,
                                    const Task& header);
[[nodiscard]] StepState load_world(const std::string& path, const Task& header);

// The world of `scene` over `header`'s objects; without one (no --world),
// every object of the task present, with its declared attributes.
[[nodiscard]] WorldState world_of(const Task& header,
                                  const std::optional<StepState>& scene);

}  // namespace precon
