// The oracle of precon check (and of Checker), written from the
// specification (docs/constraints.md, "precon check"; the thesis, Section
// 3.4), not from src/exec/check.cpp: each learned constraint is tested by
// scanning the whole normalized sequence, and an imitate check is the
// longest prefix some demonstration's units start with.
//
// It gives what a check finds, in its own plain structs; findings_of() reads
// the same out of a CheckReport (the one place that knows the report's
// shape). The wording of messages and notes is not part of the findings,
// but for the habit a note says is broken (its documented form, "step 1:
// breaks Sa before E, a habit, not a mistake: ...").
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "precon/exec/check.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"

namespace precon::test {

struct OracleBroken {
  ConstraintKind kind = ConstraintKind::precedence;
  std::string constraint;  // "Sa before E", "B always 5th", "B → E → V"
  std::size_t step = 0;
  double strength = 0;
  friend bool operator==(const OracleBroken&, const OracleBroken&) = default;
};

struct OracleAmount {
  std::string instance;
  std::string behavior;
  Amount target;
  Amount actual;
  std::size_t step = 0;
  bool pending = false;
  friend bool operator==(const OracleAmount&, const OracleAmount&) = default;
};

// What a check finds. Lists whose order the specification leaves open are
// sorted (normalize()).
struct CheckFindings {
  Mode mode = Mode::imitate;
  std::size_t steps = 0;
  bool consistent = true;
  bool complete = false;
  std::optional<std::size_t> first_error;
  // generalize
  std::vector<OracleBroken> broken;
  std::vector<std::string> missing;
  std::vector<std::pair<std::string, std::size_t>> extra;
  std::vector<OracleAmount> amounts;
  // The habits broken ("Sa before E", at its step): notes, not mistakes.
  std::vector<std::pair<std::string, std::size_t>> habits;
  // imitate
  std::size_t followed = 0;
  std::size_t demonstrations = 0;
  std::vector<std::size_t> first_demonstrations;
  bool leaves = false;  // it leaves the demonstrations somewhere

  void normalize();
  friend bool operator==(const CheckFindings&, const CheckFindings&) = default;
};

// What check(model, c, steps, mode) should find.
[[nodiscard]] CheckFindings oracle_check(const std::shared_ptr<const Model>& model,
                                         const Constraints& c,
                                         const std::vector<Step>& steps, Mode mode);

// The adapter: the findings a CheckReport states.
[[nodiscard]] CheckFindings findings_of(const CheckReport& report);

// For a failing comparison's message.
[[nodiscard]] std::string describe(const CheckFindings& findings);

}  // namespace precon::test
