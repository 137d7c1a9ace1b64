// Synthetic tasks for benchmarks and tests (`precon generate`): a seeded
// random partial order over A behaviors, and N demonstrations, each a random
// linear extension of it. The same options always give the same bytes.
//
// Tools layer (precon_tools): for the precon program and the tests, not part
// of precon::precon or precon/precon.hpp; no promise of a stable interface.
#pragma once

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "precon/task/amount.hpp"
#include "precon/task/task.hpp"
#include "util/progress.hpp"

namespace precon {

struct GenerateOptions {
  std::size_t behaviors = 10;       // A
  std::size_t demonstrations = 10;  // N
  std::uint64_t seed = 1;
  // Percentages of the behaviors that are...
  std::size_t chain_percent = 20;  // ...glued to the previous one (always right after it)
  std::size_t optional_percent = 20;  // ...left out of some demonstrations
  std::size_t repeat_percent = 20;    // ...done in several steps with amounts
  // How many earlier behaviors each behavior must come after, at most.
  std::size_t max_predecessors = 2;
};

// One behavior of the generated partial order.
struct GeneratedBehavior {
  std::string id;                  // "b0", "b1", ...
  std::vector<std::size_t> after;  // behaviors that must come before it
  bool chained = false;            // always immediately after behavior index-1
  std::size_t presence = 100;      // percent of demonstrations that contain it
  std::vector<Amount> amounts;     // allowed in one step ({1} unless repeated)
  bool repeated = false;           // done as several steps adding up to a total
};

// The partial order and its demonstrations; demonstration(i) depends only on
// the options and i, so shards of a large log can be generated independently.
class TaskGenerator {
 public:
  // Throws Error for options out of range (no behaviors, percent > 100).
  explicit TaskGenerator(GenerateOptions options);

  [[nodiscard]] const GenerateOptions& options() const { return options_; }
  [[nodiscard]] const std::vector<GeneratedBehavior>& behaviors() const {
    return behaviors_;
  }
  // The i-th demonstration (0-based) in step notation: "b0 b2(0.5) b2(1) b1".
  [[nodiscard]] std::string demonstration_text(std::size_t index) const;
  // Appends it to `out` (no allocation beyond `out`'s growth).
  void append_demonstration(std::size_t index, std::string& out) const;

  // The catalogue the demonstrations use.
  [[nodiscard]] Catalogue catalogue() const;

 private:
  // Blocks: a behavior and the chained ones glued after it, scheduled as one.
  struct Block {
    std::vector<std::size_t> members;
    std::vector<std::size_t> after;  // blocks that must come before
  };
  void build_order();

  GenerateOptions options_;
  std::vector<GeneratedBehavior> behaviors_;
  std::vector<Block> blocks_;
};

// Plain text: one demonstration per line, after a '#' comment naming the options.
// `progress`, when given, hears the demonstrations written so far, about
// once per MiB of output.
void write_generated_text(const TaskGenerator& generator, std::ostream& out,
                          const ProgressCallback& progress = {});
// A YAML task file with the catalogue (behaviors and their amounts).
void write_generated_yaml(const TaskGenerator& generator, std::ostream& out,
                          const ProgressCallback& progress = {});
// The plain text as a string (for benchmarks and tests).
[[nodiscard]] std::string generated_text(const TaskGenerator& generator);

}  // namespace precon
