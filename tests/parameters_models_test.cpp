// Models of tasks with parameters (issue 36, item 5): merging two models,
// adding demonstrations to one and the binary model file keep the
// demonstrations' arguments, the objects and the states, so that what is
// learned of the parameters is what learning every demonstration at once
// learns (explain as JSON, byte for byte), and a model loaded from its .bin
// is the model its JSON gives. Random tasks are `precon generate
// --parameters`'s (a category, a number, a quantifier, a rule and a choice
// by the state in each).
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "formats/binary/binary.hpp"
#include "learn/merge.hpp"
#include "precon/exec/learned_task.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/learn/parameters.hpp"
#include "precon/present/explain.hpp"
#include "precon/task/event_log.hpp"
#include "precon/util/error.hpp"
#include "tests/cli_support.hpp"
#include "tools/generate_parameters.hpp"
#include "util/files.hpp"

namespace precon::parameters_models_test {
namespace {

using detail::xxh64;

// What a user reads of what was learned: explain as JSON, with the
// parameters, and as text.
std::string explained(const Model& model) {
  LearnedTask learned(std::make_shared<const Model>(model));
  return explain_json(model, *learned.constraints(), *learned.parameters()).dump() + "\n" +
         explain_text(model, *learned.constraints(), *learned.parameters());
}

// A generated task with its demonstrations [from, to), validated.
Task part(const Task& task, std::size_t from, std::size_t to) {
  Task out = task;
  out.demonstrations.assign(task.demonstrations.begin() + static_cast<std::ptrdiff_t>(from),
                            task.demonstrations.begin() + static_cast<std::ptrdiff_t>(to));
  validate(out);
  return out;
}

ParameterTaskGenerator random_generator() {
  ParameterGenerateOptions options;
  options.objects = *rc::gen::inRange<std::size_t>(8, 16);
  options.attributes = *rc::gen::inRange<std::size_t>(2, 4);
  options.values = *rc::gen::inRange<std::size_t>(2, 4);
  options.demonstrations = *rc::gen::inRange<std::size_t>(2, 7);
  options.seed = *rc::gen::arbitrary<std::uint64_t>();
  return ParameterTaskGenerator(options);
}

Task random_task() { return random_generator().task(); }

Task future_work(const std::string& name) {
  return load_task(test::source_dir() + "/examples/future-work/" + name);
}

// ---- merge and add ------------------------------------------------------------

RC_GTEST_PROP(ParametersModels, AMergedModelIsLearningEveryDemonstrationAtOnce, ()) {
  const Task task = random_task();
  const std::size_t n = task.demonstrations.size();
  const auto split = *rc::gen::inRange<std::size_t>(1, n);
  const Model at_once = Model::learn(part(task, 0, n));
  const Model merged =
      merge_models(Model::learn(part(task, 0, split)), Model::learn(part(task, split, n)));
  RC_ASSERT(merged.parameters().arguments.size() == at_once.parameters().arguments.size());
  RC_ASSERT(learn_parameters(merged.build_task()) == learn_parameters(at_once.build_task()));
  RC_ASSERT(explained(merged) == explained(at_once));
  RC_ASSERT(save_model(merged) == save_model(at_once));
}

RC_GTEST_PROP(ParametersModels, AddingDemonstrationsIsLearningThemAtOnce, ()) {
  const Task task = random_task();
  const std::size_t n = task.demonstrations.size();
  const auto split = *rc::gen::inRange<std::size_t>(1, n);
  const Model at_once = Model::learn(part(task, 0, n));
  const Model added = add_demonstrations(Model::learn(part(task, 0, split)),
                                         part(task, split, n).demonstrations);
  RC_ASSERT(explained(added) == explained(at_once));
}

TEST(ParametersModels, MergingJoinsTheObjectsOfBothParts) {
  // The second part names an object only it declares (red_toy).
  const Task task = future_work("blue-or-yellow-toy.yaml");
  Task first = part(task, 0, 2);
  first.objects.erase(first.objects.begin() + 2);  // red_toy
  validate(first);
  Task second = part(task, 2, 3);
  second.demonstrations.front().steps[0].arguments[0].value = "red_toy";
  second.demonstrations.front().steps[1].arguments[0].value = "red_toy";
  validate(second);
  const Model merged = merge_models(Model::learn(first), Model::learn(second));
  ASSERT_EQ(merged.header().objects.size(), task.objects.size());
  Task whole = part(task, 0, 3);
  whole.demonstrations[2] = second.demonstrations.front();
  validate(whole);
  EXPECT_EQ(learn_parameters(merged.build_task()), learn_parameters(whole));
  EXPECT_EQ(learn_parameters(combine_tasks(first, second)), learn_parameters(whole));
}

TEST(ParametersModels, AnObjectWithOtherAttributesIsAnotherTask) {
  const Task task = future_work("blue-or-yellow-toy.yaml");
  const Task first = part(task, 0, 2);
  Task second = part(task, 2, 3);
  second.objects[0].attributes["color"] = "green";  // blue_toy
  try {
    (void)merge_models(Model::learn(first), Model::learn(second));
    FAIL() << "merged two tasks whose blue_toy differs";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("object 'blue_toy' has other attributes"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW((void)combine_tasks(first, second), InputError);
}

TEST(ParametersModels, ATaskWithoutParametersMergesAsBefore) {
  const Model a = Model::learn(parse_logged_text("a b c\na c b\n", "a.txt"));
  const Model b = Model::learn(parse_logged_text("a b c d\n", "b.txt"));
  const Model merged = merge_models(a, b);
  EXPECT_FALSE(merged.has_parameters());
  EXPECT_EQ(save_model(merged),
            save_model(Model::learn(parse_logged_text("a b c\na c b\na b c d\n", "a.txt"))));
}

// ---- a model's arguments and states ----------------------------------------

// What a model says it holds of `task`'s arguments and states
// (Model::parameters, learn/model.hpp): each step that has arguments, as
// (demonstration, step, arguments written), and each demonstration that
// records states, as (demonstration, states written), in the log's order.
std::vector<std::string> held(const LogParameters& parameters) {
  std::vector<std::string> out;
  for (const auto& given : parameters.arguments) {
    out.push_back(std::to_string(given.demonstration) + ":" + std::to_string(given.step) +
                  " " + format_arguments(given.arguments));
  }
  for (const auto& given : parameters.states) {
    std::string states = std::to_string(given.demonstration) + ":";
    for (const auto& state : given.states)
      states += " @" + std::to_string(state.step) + format_state(state.objects);
    out.push_back(states);
  }
  return out;
}

// The same, read from the task itself: what a model of it must hold.
std::vector<std::string> written(const Task& task) {
  std::vector<std::string> arguments;
  std::vector<std::string> states;
  for (std::size_t d = 0; d < task.demonstrations.size(); ++d) {
    const Demonstration& demo = task.demonstrations[d];
    for (std::size_t i = 0; i < demo.steps.size(); ++i) {
      if (demo.steps[i].arguments.empty()) continue;
      arguments.push_back(std::to_string(d) + ":" + std::to_string(i) + " " +
                          format_arguments(demo.steps[i].arguments));
    }
    if (demo.states.empty()) continue;
    std::string line = std::to_string(d) + ":";
    for (const auto& state : demo.states)
      line += " @" + std::to_string(state.step) + format_state(state.objects);
    states.push_back(line);
  }
  arguments.insert(arguments.end(), states.begin(), states.end());
  return arguments;
}

// Model::learn(Task) reads the arguments and states from the task it keeps
// (on first use): the same as a model of the task's event log, told facts
// or not, and the same whichever is asked first.
RC_GTEST_PROP(ParametersModels, AModelHoldsItsTasksArgumentsAndStates, ()) {
  const Task task = random_task();
  const Model model = Model::learn(task);
  const bool ask_first = *rc::gen::arbitrary<bool>();
  if (ask_first) RC_ASSERT(model.has_parameters());
  RC_ASSERT(held(model.parameters()) == written(task));
  RC_ASSERT(model.has_parameters());
  RC_ASSERT(held(model.with_told(model.told()).parameters()) == written(task));
  const Model logged =
      Model::learn(LoggedTask{header_of(task), event_log_of(task), parameters_of(task)});
  RC_ASSERT(held(logged.parameters()) == written(task));
  RC_ASSERT(explained(logged) == explained(model));
}

// learn_parameters(model) reads a model's event log and parameters without
// a task made of them: what it learns is what learn_parameters learns of
// the task itself, whichever way the model was made (from the task, from
// its event log, its task file read, its model file loaded, told again).
RC_GTEST_PROP(ParametersModels, LearningFromAModelIsLearningFromItsTask, ()) {
  const ParameterTaskGenerator generator = random_generator();
  const Task task = generator.task();
  const ParameterModel expected = learn_parameters(task);
  RC_ASSERT(learn_parameters(Model::learn(task)) == expected);
  const Model logged =
      Model::learn(LoggedTask{header_of(task), event_log_of(task), parameters_of(task)});
  RC_ASSERT(logged.task_learned_from() == nullptr);
  RC_ASSERT(learn_parameters(logged) == expected);
  RC_ASSERT(learn_parameters(logged.with_told(logged.told())) == expected);
  RC_ASSERT(learn_parameters(load_model(save_model(logged), "m.json")) == expected);
  const Model read =
      Model::learn(parse_logged_yaml(parameter_task_yaml(generator), "t.yaml"));
  RC_ASSERT(read.task_learned_from() == nullptr);
  RC_ASSERT(learn_parameters(read) == learn_parameters(read.build_task()));
}

TEST(ParametersModels, AThesisTaskHoldsNoArgumentsAndNoStates) {
  Task task;
  task.name = "thesis";
  task.demonstrations = {parse_demonstration("a b c"), parse_demonstration("a c b")};
  validate(task);
  const Model model = Model::learn(task);
  EXPECT_FALSE(model.has_parameters());
  EXPECT_TRUE(model.parameters().empty());
}

// ---- the binary model file ----------------------------------------------------

RC_GTEST_PROP(ParametersModels, TheBinaryModelFileIsItsJson, ()) {
  const Task task = random_task();
  const Model learned = Model::learn(part(task, 0, task.demonstrations.size()));
  const std::string binary = save_model_binary_file(learned);
  std::uint32_t version = 0;
  std::memcpy(&version, binary.data() + 8, sizeof version);
  RC_ASSERT(version == detail::kBinaryModelVersion);
  const Model loaded = load_model(binary, "m.bin");
  RC_ASSERT(loaded.header().objects.size() == learned.header().objects.size());
  RC_ASSERT(save_model(loaded) == save_model(learned));
  RC_ASSERT(save_model_binary_file(loaded) == binary);
  RC_ASSERT(explained(loaded) == explained(load_model(save_model(learned), "m.json")));
}

TEST(ParametersModels, AModelWithoutParametersIsBinaryVersionOne) {
  const std::string binary =
      save_model_binary_file(Model::learn(parse_logged_text("a b c\na c b\n", "t.txt")));
  std::uint32_t version = 0;
  std::memcpy(&version, binary.data() + 8, sizeof version);
  EXPECT_EQ(version, detail::kBinaryModelPlainVersion);
}

// Whatever byte of a parameterized file is changed, with the checksum made
// to match, loading it is an InputError or the model of a file that is
// whole: never a crash, never a read past what the demonstrations have.
RC_GTEST_PROP(ParametersModels, AChangedParameterizedFileIsStillChecked, ()) {
  const Task task = future_work(*rc::gen::element<std::string>(
      "blue-or-yellow-toy.yaml", "empty-bowl.yaml", "push-chair.yaml",
      "toys-box-shelf.yaml", "sandwich-by-state.yaml"));
  std::string binary = save_model_binary_file(Model::learn(task));
  const auto at = *rc::gen::inRange<std::size_t>(32, binary.size());
  binary[at] = static_cast<char>(binary[at] ^ *rc::gen::inRange(1, 256));
  const std::uint64_t checksum = xxh64(std::string_view(binary).substr(32));
  std::memcpy(binary.data() + 24, &checksum, sizeof checksum);
  try {
    const Model loaded = load_model(binary, "m.bin");
    (void)explained(loaded);
  } catch (const InputError& e) {
    RC_ASSERT(std::string(e.what()).starts_with("m.bin: binary model file is inconsistent ("));
  }
}

// ---- through the commands -----------------------------------------------------

class ParametersModelsCli : public test::CliTest {
 protected:
  [[nodiscard]] static std::string future_work_file(const std::string& name) {
    return test::source_dir() + "/examples/future-work/" + name;
  }
};

TEST_F(ParametersModelsCli, MergeAndAddKeepTheArguments) {
  const std::string task = future_work_file("blue-or-yellow-toy.yaml");
  ASSERT_EQ(run("learn " + task + " -o " + path("a.json")).exit_code, 0);
  write("more.txt", "Find(toy=red_toy) Clean(toy=red_toy) Store\n");
  auto merged = run("merge " + path("a.json") + " " + path("a.json") + " -o " +
                    path("m.json"));
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  const std::string twice = run("explain " + path("m.json")).out;
  EXPECT_NE(twice.find("Clean's toy: a toy that is blue or yellow (2 of 3 toys seen, in 6 "
                       "steps)"),
            std::string::npos)
      << twice;
  auto added = run("learn " + path("a.json") + " --add " + path("more.txt") + " -o " +
                   path("b.bin"));
  ASSERT_EQ(added.exit_code, 0) << added.err;
  EXPECT_NE(run("explain " + path("b.bin")).out.find("Clean's toy: any toy (3 of 3 toys"),
            std::string::npos);
  // A log exported with the arguments adds them back.
  ASSERT_EQ(run("learn " + task + " -o " + path("c.json") + " --export-log " +
                path("l.xes"))
                .exit_code,
            0);
  auto from_log =
      run("learn " + path("a.json") + " --add " + path("l.xes") + " -o " + path("d.json"));
  ASSERT_EQ(from_log.exit_code, 0) << from_log.err;
  EXPECT_EQ(run("explain " + path("d.json") + " --format json").out,
            run("explain " + path("m.json") + " --format json").out);
}

}  // namespace
}  // namespace precon::parameters_models_test
