// A RapidCheck assertion that two sessions ended in the same state (header
// only: for the property tests, which link RapidCheck).
#pragma once

#include <rapidcheck.h>

#include "precon/exec/session.hpp"

namespace precon::test {

// Same history, outcome, warnings, steps (who did them, which were ignored)
// and divergence.
inline void assert_same_state(const SessionState& a, const SessionState& b) {
  RC_ASSERT(a.history == b.history);
  RC_ASSERT(a.outcome == b.outcome);
  RC_ASSERT(a.warnings == b.warnings);
  RC_ASSERT(a.steps.size() == b.steps.size());
  for (std::size_t i = 0; i < a.steps.size(); ++i) {
    RC_ASSERT(a.steps[i].behavior == b.steps[i].behavior);
    RC_ASSERT(a.steps[i].amount == b.steps[i].amount);
    RC_ASSERT(a.steps[i].actor == b.steps[i].actor);
    RC_ASSERT(a.steps[i].ignored == b.steps[i].ignored);
  }
  RC_ASSERT(a.divergence.has_value() == b.divergence.has_value());
  if (a.divergence) RC_ASSERT(a.divergence->message == b.divergence->message);
}

}  // namespace precon::test
