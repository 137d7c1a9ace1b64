#include "precon/exec/policy_factory.hpp"

#include <stdexcept>

#include "precon/exec/learned_task.hpp"
#include "precon/util/error.hpp"

namespace precon {

std::shared_ptr<const Policy> make_policy(Mode mode, std::shared_ptr<const Model> model,
                                          const ConstraintOptions& constraints) {
  if (!model) throw std::invalid_argument("make_policy: no model");
  // A task learned for this one policy: what it learns lives as long as the
  // policy does.
  return LearnedTask(std::move(model)).policy(mode, constraints);
}

std::shared_ptr<const Policy> make_policy(std::string_view mode,
                                          std::shared_ptr<const Model> model) {
  return make_policy(mode_from_name(mode), std::move(model));
}

}  // namespace precon
