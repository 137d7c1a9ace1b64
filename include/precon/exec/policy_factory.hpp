// The one factory that knows every policy: one per mode (mode.hpp).
//
// Private: include "precon/exec/learned_task.hpp", which includes this
// (docs/development.md, "The public API").
#pragma once
// IWYU pragma: private, include "precon/exec/learned_task.hpp"

#include <memory>
#include <string_view>

#include "precon/exec/mode.hpp"
#include "precon/exec/policy.hpp"
#include "precon/learn/constraints.hpp"

namespace precon {

// The policy of a mode, for one-off use. `constraints` matter to generalize
// only. A front end that makes several policies or checkers of one model
// asks one LearnedTask (learned_task.hpp) for them, so that the constraint
// model is learned once.
[[nodiscard]] std::shared_ptr<const Policy> make_policy(
    Mode mode, std::shared_ptr<const Model> model,
    const ConstraintOptions& constraints = {});
// The same by name (mode_from_name: an unknown one is its InputError).
[[nodiscard]] std::shared_ptr<const Policy> make_policy(
    std::string_view mode, std::shared_ptr<const Model> model);

}  // namespace precon
