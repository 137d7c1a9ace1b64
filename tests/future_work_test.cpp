// The thesis's Chapter 5 sentences as tasks (examples/future-work/, issue
// 36): each learned as its sentence says from at most 4 demonstrations, and
// executed correctly in 100 random new scenes nobody demonstrated. The
// oracles are the sentences themselves ("every yellow toy in the box, every
// other toy on the shelf"), written here from them, not from the learner.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "precon/exec/learned_task.hpp"
#include "precon/exec/parameters.hpp"
#include "precon/exec/run.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "precon/learn/parameters.hpp"
#include "tests/test_support.hpp"

namespace precon::future_work_test {
namespace {

Task example(const std::string& name) {
  return load_task(test::source_dir() + "/examples/future-work/" + name);
}

// What is learned, in words.
std::vector<std::string> words_of(const Task& task) {
  return describe_parameters(learn_parameters(task), header_of(task));
}

bool has_line_with(const std::vector<std::string>& lines, const std::string& part) {
  return std::any_of(lines.begin(), lines.end(),
                     [&](const std::string& line) { return line.find(part) != std::string::npos; });
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& line : lines) out += line + "\n";
  return out;
}

// The robot alone, in `world`: a session of the constraint model's policy
// that knows the world, its steps with their arguments.
std::vector<Step> executed_in(const Task& task, const WorldState& world) {
  auto model = std::make_shared<const Model>(Model::learn(task));
  LearnedTask learned(model);
  Session session(model, learned.policy(Mode::generalize), 0, learned.parameters());
  session.observe(world);
  std::vector<Step> out;
  for (const auto& step : execute(std::move(session)).steps)
    out.push_back(Step{step.behavior, step.amount, {}, step.arguments});
  return out;
}

const std::string* argument(const Step& step, const std::string& name) {
  for (const auto& a : step.arguments) {
    if (a.name == name) return &a.value;
  }
  return nullptr;
}

std::vector<const Step*> steps_of(const std::vector<Step>& steps, const std::string& behavior) {
  std::vector<const Step*> out;
  for (const auto& s : steps) {
    if (s.behavior == behavior) out.push_back(&s);
  }
  return out;
}

// A random scene of the task's objects: each present or not, attributes as
// generated; `always` are present in every scene.
WorldState random_world(const Task& task, const std::set<std::string>& always,
                        const std::map<std::string, std::vector<std::string>>& dynamic = {}) {
  WorldState world;
  for (const auto& object : task.objects) {
    if (!always.count(object.name) && !*rc::gen::arbitrary<bool>()) continue;
    Attributes attributes = object.attributes;
    for (const auto& [key, values] : dynamic) {
      attributes[key] = *rc::gen::elementOf(values);
    }
    world.emplace(object.name, attributes);
  }
  return world;
}

TEST(FutureWork, BlueOrYellowToyIsLearnedAsTheSentenceSays) {
  Task task = example("blue-or-yellow-toy.yaml");
  ASSERT_LE(task.demonstrations.size(), 4u);
  auto lines = words_of(task);
  EXPECT_TRUE(has_line_with(lines, "blue or yellow")) << joined(lines);
  EXPECT_FALSE(has_line_with(lines, "any toy")) << joined(lines);
}

RC_GTEST_PROP(FutureWork, BlueOrYellowToyIsCleanedInNewScenes, ()) {
  static const Task task = example("blue-or-yellow-toy.yaml");
  WorldState world = random_world(task, {"blue_toy"});
  if (*rc::gen::arbitrary<bool>()) world.erase("blue_toy");
  bool any_blue_or_yellow = world.count("blue_toy") || world.count("yellow_toy");
  RC_PRE(any_blue_or_yellow);
  auto steps = executed_in(task, world);
  auto cleaned = steps_of(steps, "Clean");
  RC_ASSERT(cleaned.size() == 1u);
  const std::string* toy = argument(*cleaned.front(), "toy");
  RC_ASSERT(toy != nullptr);
  // The sentence: the blue or the yellow toy, one that is in this scene.
  RC_ASSERT((*toy == "blue_toy" || *toy == "yellow_toy"));
  RC_ASSERT(world.count(*toy) == 1u);
}

TEST(FutureWork, PushTheChairTenCentimetres) {
  Task task = example("push-chair.yaml");
  ASSERT_LE(task.demonstrations.size(), 4u);
  auto lines = words_of(task);
  EXPECT_TRUE(has_line_with(lines, "10 cm")) << joined(lines);
  WorldState world{{"chair_1", {{"kind", "chair"}}}};
  auto steps = executed_in(task, world);
  auto pushes = steps_of(steps, "Push");
  ASSERT_EQ(pushes.size(), 1u);
  const std::string* distance = argument(*pushes.front(), "distance");
  ASSERT_NE(distance, nullptr);
  EXPECT_EQ(*distance, "10");
}

TEST(FutureWork, AllTheYellowToysInTheBoxIsAQuantifierNotACount) {
  Task task = example("toys-box-shelf.yaml");
  ASSERT_LE(task.demonstrations.size(), 4u);
  auto model = learn_parameters(task);
  const Quantifier* every = model.quantifier("Put");
  ASSERT_NE(every, nullptr) << joined(words_of(task));
  EXPECT_EQ(every->parameter, "toy");
  auto lines = words_of(task);
  EXPECT_TRUE(has_line_with(lines, "every toy")) << joined(lines);
  EXPECT_TRUE(has_line_with(lines, "yellow")) << joined(lines);
}

RC_GTEST_PROP(FutureWork, AllTheYellowToysGoInTheBoxInNewScenes, ()) {
  static const Task task = example("toys-box-shelf.yaml");
  WorldState world = random_world(task, {"box", "shelf"});
  auto steps = executed_in(task, world);
  // The sentence: every toy of this scene put away once; the yellow ones in
  // the box, all the others on the shelf.
  std::map<std::string, int> put;
  for (const Step* step : steps_of(steps, "Put")) {
    const std::string* toy = argument(*step, "toy");
    const std::string* place = argument(*step, "place");
    RC_ASSERT(toy != nullptr);
    RC_ASSERT(place != nullptr);
    ++put[*toy];
    RC_ASSERT(world.count(*toy) == 1u);
    bool yellow = world.at(*toy).at("color") == "yellow";
    RC_ASSERT(*place == std::string(yellow ? "box" : "shelf"));
  }
  for (const auto& [name, attributes] : world) {
    if (attributes.at("kind") != "toy") continue;
    RC_ASSERT(put[name] == 1);
  }
  RC_ASSERT(put.size() == static_cast<std::size_t>(std::count_if(
                              world.begin(), world.end(),
                              [](const auto& o) { return o.second.at("kind") == "toy"; })));
}

TEST(FutureWork, TheNearestEmptyBowlIsLearnedFromTheStates) {
  Task task = example("empty-bowl.yaml");
  ASSERT_LE(task.demonstrations.size(), 4u);
  auto lines = words_of(task);
  EXPECT_TRUE(has_line_with(lines, "empty")) << joined(lines);
  EXPECT_TRUE(has_line_with(lines, "distance")) << joined(lines);
}

RC_GTEST_PROP(FutureWork, TheNearestEmptyBowlIsTakenInNewScenes, ()) {
  static const Task task = example("empty-bowl.yaml");
  // Distances distinct, so that "the nearest" is one bowl.
  std::vector<std::string> distances{"0.1", "0.2", "0.3", "0.4", "0.5", "0.6", "0.7"};
  WorldState world;
  for (const auto& object : task.objects) {
    Attributes attributes = object.attributes;
    attributes["empty"] = *rc::gen::arbitrary<bool>() ? "true" : "false";
    auto at = *rc::gen::inRange<std::size_t>(0, distances.size());
    attributes["distance"] = distances[at];
    distances.erase(distances.begin() + static_cast<std::ptrdiff_t>(at));
    world.emplace(object.name, attributes);
  }
  std::string nearest_empty;
  for (const auto& [name, attributes] : world) {
    if (attributes.at("empty") != "true") continue;
    if (nearest_empty.empty() ||
        *attribute_number(attributes.at("distance")) <
            *attribute_number(world.at(nearest_empty).at("distance"))) {
      nearest_empty = name;
    }
  }
  RC_PRE(!nearest_empty.empty());
  auto steps = executed_in(task, world);
  auto taken = steps_of(steps, "Take");
  RC_ASSERT(taken.size() == 1u);
  const std::string* bowl = argument(*taken.front(), "bowl");
  RC_ASSERT(bowl != nullptr);
  RC_ASSERT(*bowl == nearest_empty);
  // And it pours into the bowl it took.
  auto poured = steps_of(steps, "Pour");
  RC_ASSERT(poured.size() == 1u);
  RC_ASSERT(argument(*poured.front(), "bowl") != nullptr);
  RC_ASSERT(*argument(*poured.front(), "bowl") == nearest_empty);
}

RC_GTEST_PROP(FutureWork, TheSandwichIsWhatTheFridgeHas, ()) {
  static const Task task = example("sandwich-by-state.yaml");
  bool ham = *rc::gen::arbitrary<bool>();
  WorldState world{{"fridge", {{"kind", "fridge"}, {"ham", ham ? "true" : "false"}}}};
  auto steps = executed_in(task, world);
  RC_ASSERT(steps_of(steps, "Ham").size() == (ham ? 1u : 0u));
  RC_ASSERT(steps_of(steps, "Tuna").size() == (ham ? 0u : 1u));
}

}  // namespace
}  // namespace precon::future_work_test
