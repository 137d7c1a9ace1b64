// The property every learned model keeps: it accepts the demonstrations it
// learned from (docs/constraints.md, "Done means one thing in check").
#pragma once

#include <rapidcheck.h>

#include <memory>

#include "precon/exec/check.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "tests/test_support.hpp"

namespace precon::test {

// Both modes accept every demonstration of the model as a whole execution,
// at the default confidence and with every candidate required.
inline void assert_accepts_its_demonstrations(const std::shared_ptr<const Model>& model) {
  for (const ConstraintOptions& options : {ConstraintOptions{}, always_before()}) {
    Constraints c = Constraints::learn(*model, options);
    for (const auto& demo : model->build_task().demonstrations) {
      CheckReport g = check_generalize(*model, c, demo.steps);
      RC_ASSERT(g.consistent);
      RC_ASSERT(g.complete);
      CheckReport i = check_imitate(model, demo.steps);
      RC_ASSERT(i.consistent);
      RC_ASSERT(i.complete);
    }
  }
}

}  // namespace precon::test
