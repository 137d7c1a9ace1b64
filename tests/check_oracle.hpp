// The check before it streamed (issue 16): the oracle of precon::Checker.
#pragma once

#include <memory>
#include <vector>

#include "precon/exec/check.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"

namespace precon::test {

// What check(model, c, steps, mode) gave before Checker: the same report.
[[nodiscard]] CheckReport oracle_check(const std::shared_ptr<const Model>& model,
                                       const Constraints& c,
                                       const std::vector<Step>& steps, Mode mode);

}  // namespace precon::test
