#include "precon/exec/policy_factory.hpp"

#include "exec/generalize_policy.hpp"
#include "precon/util/error.hpp"
#include "util/strings.hpp"

namespace precon {

std::unique_ptr<Policy> make_policy(Mode mode, std::shared_ptr<const Model> model,
                                    const ConstraintOptions& constraints) {
  switch (mode) {
    case Mode::imitate:
      return std::make_unique<ImitatePolicy>(std::move(model));
    case Mode::generalize:
      return std::make_unique<GeneralizePolicy>(std::move(model), constraints);
  }
  throw InternalError("unknown mode");
}

std::unique_ptr<Policy> make_policy(std::string_view mode,
                                    std::shared_ptr<const Model> model) {
  auto parsed = parse_mode(mode);
  if (!parsed) {
    throw InputError("unknown mode '" + std::string(mode) +
                     "' (expected: " + join(mode_names(), ", ") + ")");
  }
  return make_policy(*parsed, std::move(model));
}

}  // namespace precon
