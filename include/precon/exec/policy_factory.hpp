// The one factory that knows every policy: one per mode (mode.hpp).
#pragma once

#include <memory>
#include <string_view>

#include "precon/exec/mode.hpp"
#include "precon/exec/policy.hpp"
#include "precon/learn/constraints.hpp"

namespace precon {

// The policy of a mode. `constraints` matter to generalize only.
[[nodiscard]] std::unique_ptr<Policy> make_policy(
    Mode mode, std::shared_ptr<const Model> model,
    const ConstraintOptions& constraints = {});
// The same by name; throws InputError naming the modes for an unknown one.
[[nodiscard]] std::unique_ptr<Policy> make_policy(std::string_view mode,
                                                  std::shared_ptr<const Model> model);

}  // namespace precon
