// Shared helpers for the tests.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "precon/exec/run.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"

namespace precon::test {

[[nodiscard]] std::string source_dir();
[[nodiscard]] std::string example_path(const std::string& id);
// The scenario IDs listed in examples/thesis/scenarios.cmake.
[[nodiscard]] std::vector<std::string> example_ids();
[[nodiscard]] std::string read_text(const std::string& path);

// Learns from plain text, one demonstration per line.
[[nodiscard]] std::shared_ptr<const Model> learn_text(const std::string& demonstrations);
// The same, shared (learn) or as a value (learn_model): the test files'
// common shorthand.
[[nodiscard]] inline std::shared_ptr<const Model> learn(
    const std::string& demonstrations) {
  return learn_text(demonstrations);
}
[[nodiscard]] Model learn_model(const std::string& demonstrations);
[[nodiscard]] std::shared_ptr<const Model> load_example(const std::string& id);

// The execution's steps in step notation.
[[nodiscard]] std::string run_sequence(const std::shared_ptr<const Model>& model,
                                       std::uint64_t seed,
                                       const std::vector<std::string>& helpers = {});
// Unit IDs in order: "c d b a".
[[nodiscard]] std::string units_text(const Model& model,
                                     const std::vector<UnitId>& units);

// Every candidate order required: the thesis's "always before" (1.3.1)
// without weighing its evidence, for tests of the structure built on it.
inline ConstraintOptions always_before(Amount order_support = Amount(1)) {
  ConstraintOptions options;
  options.order_support = order_support;
  options.confidence = Amount(1, 1'000'000'000'000);
  return options;
}

// The constraint model of `model` under `options`, shared, as a policy or a
// checker holds it.
inline std::shared_ptr<const Constraints> constraints_of(
    const Model& model, const ConstraintOptions& options = {}) {
  return std::make_shared<const Constraints>(Constraints::learn(model, options));
}

}  // namespace precon::test
