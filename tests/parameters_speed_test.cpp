// learn_parameters after stop 44 numbered its worlds (arrays of numbers, not
// maps of strings; docs/parameters.md, "Cost") learns exactly what it
// learned before: the learner of main 70c93c9, kept as a reference in
// tests/parameters_reference.cpp, against the numbered one on the thesis's
// examples and on random tasks of `precon generate --parameters`, stirred so
// that every path of the worlds is taken: states recorded between steps
// (several, out of order, past the end), demonstrations recording none,
// objects never declared or not declared at all, arguments left out, and
// behaviors chosen by the state.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <cstddef>
#include <string>
#include <vector>

#include "precon/formats/task_file.hpp"
#include "precon/learn/parameters.hpp"
#include "precon/task/task.hpp"
#include "tests/parameters_reference.hpp"
#include "tests/parameters_support.hpp"
#include "tests/test_support.hpp"
#include "tools/generate_parameters.hpp"

namespace precon {
namespace {

// Both learners on one task: the same model, or the same error.
void expect_same_learning(const Task& task) {
  std::string numbered_error;
  std::string reference_error;
  ParameterModel numbered;
  ParameterModel reference;
  try {
    numbered = learn_parameters(task);
  } catch (const InputError& e) {
    numbered_error = e.what();
  }
  try {
    reference = reference::learn_parameters(task);
  } catch (const InputError& e) {
    reference_error = e.what();
  }
  RC_ASSERT(numbered_error == reference_error);
  RC_ASSERT(numbered == reference);
}

TEST(ParametersSpeed, TheThesisExamplesLearnAsBefore) {
  for (const char* name : {"blue-or-yellow-toy.yaml", "empty-bowl.yaml", "push-chair.yaml",
                           "sandwich-by-state.yaml", "toys-box-shelf.yaml"}) {
    SCOPED_TRACE(name);
    const Task task = load_task(test::source_dir() + "/examples/future-work/" + name);
    const ParameterModel numbered = learn_parameters(task);
    EXPECT_FALSE(numbered.empty());
    EXPECT_EQ(numbered, reference::learn_parameters(task));
  }
}

const std::vector<std::string> kKeys = {"kind", "color", "size", "empty", "distance", "in"};
const std::vector<std::string> kValues = {"cup",   "toy",  "ball", "red", "blue", "yellow",
                                          "true",  "false", "3",   "12",  "1/2",  "box",
                                          "shelf", "item_1"};

std::string draw_object(const Task& task) {
  if (task.objects.empty() || *rc::gen::inRange(0, 8) == 0)
    return "stray_" + std::to_string(*rc::gen::inRange(0, 3));
  return task.objects[*rc::gen::inRange<std::size_t>(0, task.objects.size())].name;
}

ObjectState draw_recorded(const Task& task) {
  ObjectState recorded;
  recorded.object = draw_object(task);
  const auto attributes = *rc::gen::inRange(0, 3);
  for (int a = 0; a < attributes; ++a)
    recorded.attributes[*rc::gen::elementOf(kKeys)] = *rc::gen::elementOf(kValues);
  return recorded;
}

// States between the steps: in order, or (where `loose`) also twice before
// one step, out of order, or past the end, which validate() refuses but
// the learners read alike.
void stir_states(Demonstration& demo, const Task& task, bool loose) {
  const auto count = *rc::gen::inRange(0, 4);
  for (int s = 0; s < count; ++s) {
    StepState state;
    state.step = *rc::gen::inRange<std::size_t>(loose ? 0 : 1, demo.steps.size() + (loose ? 2 : 1));
    const auto objects = *rc::gen::inRange(1, 4);
    for (int o = 0; o < objects; ++o) state.objects.push_back(draw_recorded(task));
    demo.states.push_back(std::move(state));
  }
  if (!loose) {
    std::stable_sort(demo.states.begin(), demo.states.end(),
                     [](const StepState& a, const StepState& b) { return a.step < b.step; });
  }
}

// A choice between two behaviors by the world: each demonstration ends in
// Tu or Ha, after the toast's state (recorded in most).
void add_behavior_choice(Task& task) {
  task.catalogue.add(test::behavior("Tu"));
  task.catalogue.add(test::behavior("Ha"));
  for (auto& demo : task.demonstrations) {
    const bool toasted = *rc::gen::arbitrary<bool>();
    if (*rc::gen::inRange(0, 5) != 0) {
      StepState state;
      state.step = demo.steps.size();
      state.objects.push_back(ObjectState{"bread", {{"toasted", toasted ? "true" : "false"}}, {}});
      demo.states.push_back(std::move(state));
    }
    Step last;
    last.behavior = toasted ? "Ha" : "Tu";
    last.amount = Amount(1);
    demo.steps.push_back(std::move(last));
  }
}

Task stirred_task() {
  ParameterGenerateOptions options;
  options.objects = *rc::gen::inRange<std::size_t>(8, 20);
  options.attributes = *rc::gen::inRange<std::size_t>(2, 5);
  options.values = *rc::gen::inRange<std::size_t>(2, 5);
  options.demonstrations = *rc::gen::inRange<std::size_t>(1, 12);
  options.seed = *rc::gen::inRange<std::uint64_t>(1, 1000000);
  Task task = ParameterTaskGenerator(options).task();
  const bool loose = *rc::gen::inRange(0, 4) == 0;
  for (auto& demo : task.demonstrations) {
    switch (*rc::gen::inRange(0, 4)) {
      case 0: demo.states.clear(); break;  // no state: the one shared world
      case 1: stir_states(demo, task, loose); break;
      default: break;
    }
    if (loose && *rc::gen::inRange(0, 3) == 0) {
      for (auto& step : demo.steps) {
        if (!step.arguments.empty() && *rc::gen::inRange(0, 6) == 0) step.arguments.pop_back();
      }
    }
  }
  if (*rc::gen::inRange(0, 3) == 0) add_behavior_choice(task);
  if (*rc::gen::inRange(0, 5) == 0) task.objects.clear();  // the universe from the states
  return task;
}

RC_GTEST_PROP(ParametersSpeed, GeneratedTasksLearnAsBefore, ()) {
  expect_same_learning(stirred_task());
}

// The tasks of the speed benchmark's generator as they come.
RC_GTEST_PROP(ParametersSpeed, UnstirredGeneratedTasksLearnAsBefore, ()) {
  ParameterGenerateOptions options;
  options.objects = *rc::gen::inRange<std::size_t>(8, 40);
  options.attributes = *rc::gen::inRange<std::size_t>(2, 7);
  options.values = *rc::gen::inRange<std::size_t>(2, 11);
  options.demonstrations = *rc::gen::inRange<std::size_t>(1, 30);
  options.seed = *rc::gen::inRange<std::uint64_t>(1, 1000000);
  Task task = ParameterTaskGenerator(options).task();
  validate(task);
  expect_same_learning(task);
}

}  // namespace
}  // namespace precon
