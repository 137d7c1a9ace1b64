// Random tasks with parameters and hidden rules (`precon generate
// --parameters`, issue 36): a world of N items with K attributes of V values
// each (kind, color, size, ...) and two places (box, shelf), four behaviors
// whose arguments follow rules the generator picked, and demonstrations that
// obey them in random scenes. The rules are kept beside the task (the
// benchmark compares what is learned with them; docs/learning.md):
//
//   Take(item=X)          a choice by the state: among the items of one kind
//                         present, the one with empty = true and the least
//                         distance (recorded in the scene before step 0);
//   Push(item=X, distance=D)
//                         a category ("a toy that is red or blue") and a
//                         number (D in {t - 2, t, t + 2} cm);
//   Put(item=X)           a quantifier: once for every item of one kind and
//                         color present, and for no other;
//   Sort(item=X, place=P) an argument rule: P = box when X's color is c,
//                         else shelf (X: one or two items present).
//
// Seeded like TaskGenerator (precon::mix64, the same bytes on every machine),
// and demonstration i depends only on the options and i.
//
// Tools layer (precon_tools): for the precon program, the tests and the
// benchmarks; no promise of a stable interface.
#pragma once

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "precon/learn/parameters.hpp"
#include "precon/task/task.hpp"
#include "tools/generate_stream.hpp"
#include "util/progress.hpp"

namespace precon {

struct ParameterGenerateOptions {
  std::size_t objects = 10;      // N items (the two places come on top)
  std::size_t attributes = 2;    // K: kind, color, then size, shape, material, pattern
  std::size_t values = 3;        // V values each attribute takes
  std::size_t demonstrations = 10;
  std::uint64_t seed = 1;
};

// The bounds the options are checked against (InputError outside them):
// eight items at least, so that every rule has the objects that show it.
inline constexpr std::size_t kMinGeneratedObjects = 8;
inline constexpr std::size_t kMaxGeneratedObjects = 1000;
inline constexpr std::size_t kMinGeneratedAttributes = 2;
inline constexpr std::size_t kMaxGeneratedAttributes = 6;
inline constexpr std::size_t kMinGeneratedValues = 2;
inline constexpr std::size_t kMaxGeneratedValues = 10;

// The world, the hidden rules and the demonstrations of one seed.
class ParameterTaskGenerator {
 public:
  // Throws InputError for options out of the bounds above (or no
  // demonstration).
  explicit ParameterTaskGenerator(ParameterGenerateOptions options);

  [[nodiscard]] const ParameterGenerateOptions& options() const { return options_; }
  // The task without its demonstrations: name, catalogue (every parameter
  // declared as any object or a number in cm: the rules stay hidden),
  // objects (the items, then box and shelf).
  [[nodiscard]] const Task& header() const { return header_; }
  // The hidden rules as a learner would write them, without evidence
  // (uses, seen, counts, correct and decisions are zero or empty):
  // parameters Take.item (category and choice), Push.item (category),
  // Push.distance (low, high, target, unit), Put.item (category), Sort.place
  // (category and rule); the quantifier of Put.
  [[nodiscard]] const ParameterModel& hidden() const { return hidden_; }

  // The i-th demonstration (0-based): its steps with their arguments and
  // the scene before step 0 (the objects present; the Take candidates with
  // empty and distance).
  [[nodiscard]] Demonstration demonstration(std::size_t index) const;
  // header() with every demonstration.
  [[nodiscard]] Task task() const;

 private:
  struct Rules {
    std::string take_kind;
    std::string push_kind;
    std::vector<std::string> push_colors;  // one or two
    std::string put_kind;
    std::string put_color;
    std::string sort_color;
    std::size_t distance_target = 10;
    // The items (indices) of Take's, Push's and Put's categories.
    std::vector<std::size_t> take_items;
    std::vector<std::size_t> push_items;
    std::vector<std::size_t> put_items;
  };
  void build_world();
  void build_hidden();
  // Which items are in one scene: each with even odds, then as many of
  // Put's as a uniform count, two of Take's and one of Push's at least.
  [[nodiscard]] std::vector<bool> draw_present(detail::GenerateStream& rng) const;

  ParameterGenerateOptions options_;
  Rules rules_;
  Task header_;
  ParameterModel hidden_;
};

// The values attribute `attribute` (0-based, below kMaxGeneratedAttributes)
// takes, the first `values` of its vocabulary: kind's are cup, toy, ball, ...
[[nodiscard]] std::vector<std::string> generated_attribute_values(std::size_t attribute,
                                                                  std::size_t values);
// "kind", "color", "size", "shape", "material", "pattern".
[[nodiscard]] const std::string& generated_attribute_name(std::size_t attribute);

// A step in the notation of docs/formats.md: "Take(item=item_3)",
// "Push(item=item_1, distance=10)" (the amount, always 1, left out).
[[nodiscard]] std::string format_generated_step(const Step& step);
// A scene in the state notation: "[item_1 item_3.distance=12
// item_3.empty=true box shelf]".
[[nodiscard]] std::string format_generated_scene(const StepState& scene);

// The YAML task file: a '#' comment naming the options, the catalogue, the
// objects, then each demonstration as "[scene] steps". `progress`, when
// given, hears the demonstrations written so far, about once per MiB.
void write_parameter_task_yaml(const ParameterTaskGenerator& generator, std::ostream& out,
                               const ProgressCallback& progress = {});
[[nodiscard]] std::string parameter_task_yaml(const ParameterTaskGenerator& generator);

// The hidden rules as JSON (`--rules FILE`, docs/cli.md): the options, and
// each rule with its behavior, parameter, definition and a sentence.
[[nodiscard]] std::string hidden_rules_json(const ParameterTaskGenerator& generator);

// The sentence of each hidden rule, in the order of the JSON ("Take's item:
// the empty cup with the least distance").
[[nodiscard]] std::vector<std::string> describe_hidden_rules(
    const ParameterTaskGenerator& generator);

}  // namespace precon
