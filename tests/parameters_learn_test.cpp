// Learning parameters, choices by the world's state and "all of them"
// (issue 36; learn/parameters.hpp, docs/parameters.md): the thesis's
// Chapter 5 sentences as small tasks, and random tasks with a hidden rule
// whose demonstrations obey it: where they determine the rule (the
// condition each property states), the rule learned is the hidden one.
//
// Tasks are built in code: the step notation's arguments are read by
// another part of issue 36.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "tests/parameters_support.hpp"
#include "precon/learn/parameters.hpp"
#include "precon/task/task.hpp"

namespace precon {
namespace {

Step step(const std::string& behavior,
          std::vector<std::pair<std::string, std::string>> args = {}) {
  Step s;
  s.behavior = behavior;
  for (auto& [name, value] : args) s.arguments.push_back(Argument{name, value, {}, {}});
  return s;
}

using test::number_parameter;
using test::object_parameter;

using test::behavior;

// The scene (the state before step 0): exactly these objects present, with
// these attributes over their declared ones.
StepState scene(std::vector<std::pair<std::string, Attributes>> objects) {
  StepState state;
  state.step = 0;
  for (auto& [name, attributes] : objects)
    state.objects.push_back(ObjectState{name, attributes, {}});
  return state;
}

Demonstration demonstration(std::vector<Step> steps, std::vector<StepState> states = {}) {
  Demonstration d;
  d.steps = std::move(steps);
  d.states = std::move(states);
  return d;
}

Task make_task(std::vector<BehaviorSpec> behaviors, std::vector<WorldObject> objects,
               std::vector<Demonstration> demonstrations) {
  Task task;
  task.name = "test";
  for (auto& b : behaviors) task.catalogue.add(std::move(b));
  task.catalogue_given = true;
  task.objects = std::move(objects);
  task.demonstrations = std::move(demonstrations);
  return task;
}

using test::object;

std::vector<std::string> lines_of(const Task& task) {
  return describe_parameters(learn_parameters(task), task);
}

// --- The thesis's Chapter 5 sentences --------------------------------------

std::vector<WorldObject> toys() {
  return {object("blue_toy", {{"kind", "toy"}, {"color", "blue"}}),
          object("yellow_toy", {{"kind", "toy"}, {"color", "yellow"}}),
          object("red_toy", {{"kind", "toy"}, {"color", "red"}}),
          object("box", {{"kind", "container"}})};
}

TEST(ParametersLearn, CleanUpTheBlueOrYellowToy) {
  const Task task = make_task({behavior("Clean", {object_parameter("toy")})}, toys(),
                              {demonstration({step("Clean", {{"toy", "blue_toy"}})}),
                               demonstration({step("Clean", {{"toy", "yellow_toy"}})}),
                               demonstration({step("Clean", {{"toy", "blue_toy"}})})});
  const ParameterModel model = learn_parameters(task);
  const LearnedParameter* toy = model.find("Clean", "toy");
  ASSERT_NE(toy, nullptr);
  EXPECT_EQ(toy->category.shared, (Attributes{{"kind", "toy"}}));
  EXPECT_EQ(toy->category.varying, "color");
  EXPECT_EQ(toy->category.values, (std::vector<std::string>{"blue", "yellow"}));
  EXPECT_FALSE(toy->any);
  EXPECT_FALSE(toy->rule);
  EXPECT_FALSE(toy->choice);
  EXPECT_EQ(
      describe_parameters(model, task),
      (std::vector<std::string>{
          "Clean's toy: a toy that is blue or yellow (2 of 3 toys seen, in 3 steps)"}));
}

TEST(ParametersLearn, AnyToyWhenEveryToyWasSeen) {
  const Task task = make_task({behavior("Clean", {object_parameter("toy")})}, toys(),
                              {demonstration({step("Clean", {{"toy", "blue_toy"}})}),
                               demonstration({step("Clean", {{"toy", "yellow_toy"}})}),
                               demonstration({step("Clean", {{"toy", "red_toy"}})})});
  EXPECT_EQ(
      lines_of(task),
      (std::vector<std::string>{"Clean's toy: any toy (3 of 3 toys seen, in 3 steps)"}));
}

TEST(ParametersLearn, PushThisChairTenCentimetresAway) {
  const Task task = make_task(
      {behavior("Push", {object_parameter("chair"), number_parameter("distance", "cm")})},
      {object("chair_1", {{"kind", "chair"}})},
      {demonstration({step("Push", {{"chair", "chair_1"}, {"distance", "8"}})}),
       demonstration({step("Push", {{"chair", "chair_1"}, {"distance", "10"}})}),
       demonstration({step("Push", {{"chair", "chair_1"}, {"distance", "12"}})})});
  const ParameterModel model = learn_parameters(task);
  const LearnedParameter* distance = model.find("Push", "distance");
  ASSERT_NE(distance, nullptr);
  EXPECT_EQ(distance->low, Amount(8));
  EXPECT_EQ(distance->high, Amount(12));
  EXPECT_EQ(distance->target, Amount(10));
  EXPECT_EQ(describe_parameters(model, task),
            (std::vector<std::string>{
                "Push's chair: always chair_1 (in 3 steps)",
                "Push's distance: 10 cm (seen 8\u201312 cm, in 3 steps)"}));
}

TEST(ParametersLearn, TheTargetIsTheExactMean) {
  const Task task =
      make_task({behavior("Push", {number_parameter("distance", "cm")})}, {},
                {demonstration({step("Push", {{"distance", "10"}})}),
                 demonstration({step("Push", {{"distance", "10"}})}),
                 demonstration({step("Push", {{"distance", "11"}})})});
  const ParameterModel model = learn_parameters(task);
  const LearnedParameter* distance = model.find("Push", "distance");
  ASSERT_NE(distance, nullptr);
  EXPECT_EQ(distance->target, Amount(31, 3));
  EXPECT_FALSE(distance->constant);
  // In words, to the hundredth; the model keeps it exact.
  EXPECT_EQ(describe_parameters(model, task),
            (std::vector<std::string>{
                "Push's distance: about 10.33 cm (seen 10\u201311 cm, in 3 steps)"}));
}

// One wording of a category for every saying of parameters: an adjective
// before the noun ("yellow", "empty" for empty = true), a clause for a
// value that is not a word about the object (false, a number, the name of
// another object: a relation), the declaration's attributes read as shared.
TEST(ParametersLearn, OneWordingOfACategory) {
  const Task header = make_task({}, {object("box", {{"kind", "place"}})}, {});
  const Attributes toy{{"kind", "toy"}};
  EXPECT_EQ(describe_category(
                header, Category{{{"kind", "toy"}, {"color", "yellow"}}, "", {}, {}}),
            "yellow toy");
  EXPECT_EQ(describe_category(
                header, Category{{{"kind", "bowl"}, {"empty", "true"}}, "", {}, {}}),
            "empty bowl");
  EXPECT_EQ(describe_category(
                header, Category{{{"kind", "bowl"}, {"empty", "false"}}, "", {}, {}}),
            "bowl that is not empty");
  EXPECT_EQ(describe_category(header, Category{toy, "color", {"blue", "yellow"}, {}}),
            "toy that is blue or yellow");
  EXPECT_EQ(describe_category(header, Category{toy, "", {}, {{"color", "yellow"}}}),
            "toy that is not yellow");
  EXPECT_EQ(describe_category(header,
                              Category{{{"kind", "toy"}, {"place", "box"}}, "", {}, {}}),
            "toy whose place is box");
  EXPECT_EQ(describe_category(header, Category{toy, "size", {"1", "2"}, {}}),
            "toy whose size is 1 or 2");
  EXPECT_EQ(describe_category(header, Category{}, toy), "toy");
  EXPECT_EQ(describe_category(header, Category{}), "object");
}

// "Put all the yellow toys in the box and put all the other toys on the shelf."
TEST(ParametersLearn, AllTheYellowToysInTheBoxAndTheOthersOnTheShelf) {
  const std::vector<WorldObject> objects{
      object("t1", {{"kind", "toy"}, {"color", "yellow"}}),
      object("t2", {{"kind", "toy"}, {"color", "blue"}}),
      object("t3", {{"kind", "toy"}, {"color", "yellow"}}),
      object("t4", {{"kind", "toy"}, {"color", "red"}}),
      object("t5", {{"kind", "toy"}, {"color", "green"}}),
      object("box", {{"kind", "place"}}),
      object("shelf", {{"kind", "place"}})};
  auto put = [](const std::string& toy, const std::string& place) {
    return step("Put", {{"toy", toy}, {"place", place}});
  };
  const Task task = make_task(
      {behavior("Put", {object_parameter("toy"), object_parameter("place")})}, objects,
      {demonstration({put("t2", "shelf"), put("t1", "box")},
                     {scene({{"t1", {}}, {"t2", {}}, {"box", {}}, {"shelf", {}}})}),
       demonstration(
           {put("t3", "box"), put("t4", "shelf"), put("t1", "box")},
           {scene({{"t1", {}}, {"t3", {}}, {"t4", {}}, {"box", {}}, {"shelf", {}}})}),
       demonstration(
           {put("t5", "shelf"), put("t3", "box"), put("t2", "shelf"), put("t4", "shelf")},
           {scene({{"t2", {}},
                   {"t3", {}},
                   {"t4", {}},
                   {"t5", {}},
                   {"box", {}},
                   {"shelf", {}}})})});
  const ParameterModel model = learn_parameters(task);
  const Quantifier* every = model.quantifier("Put");
  ASSERT_NE(every, nullptr);
  EXPECT_EQ(every->parameter, "toy");
  EXPECT_EQ(every->category, (Category{{{"kind", "toy"}}, "", {}, {}}));
  EXPECT_EQ(every->counts, (std::vector<std::size_t>{2, 3, 4}));
  const LearnedParameter* place = model.find("Put", "place");
  ASSERT_NE(place, nullptr);
  ASSERT_TRUE(place->rule);
  EXPECT_EQ(place->rule->cases,
            (std::vector<DecisionCase>{{{{"toy", "color", "yellow", false}}, "box", 4}}));
  EXPECT_EQ(place->rule->otherwise, "shelf");
  EXPECT_EQ(
      describe_parameters(model, task),
      (std::vector<std::string>{
          "Put's toy: any toy (5 of 5 toys seen, in 9 steps)",
          "Put's place: any place (2 of 2 places seen, in 9 steps)",
          "Put's place: box when the toy's color is yellow, else shelf (9 of 9 choices)",
          "Put: every toy (in 3 of 3 demonstrations: 2, 3 and 4 toys)"}));
}

// Two behaviors, each for its share of the toys: "the other toys" are the
// ones that are not yellow.
TEST(ParametersLearn, TheOtherToysAreTheOnesNotYellow) {
  const std::vector<WorldObject> objects{
      object("t1", {{"kind", "toy"}, {"color", "yellow"}}),
      object("t2", {{"kind", "toy"}, {"color", "blue"}}),
      object("t3", {{"kind", "toy"}, {"color", "yellow"}}),
      object("t4", {{"kind", "toy"}, {"color", "red"}})};
  const Task task = make_task(
      {behavior("Box", {object_parameter("toy")}),
       behavior("Shelve", {object_parameter("toy")})},
      objects,
      {demonstration({step("Box", {{"toy", "t1"}}), step("Shelve", {{"toy", "t2"}})},
                     {scene({{"t1", {}}, {"t2", {}}})}),
       demonstration({step("Shelve", {{"toy", "t4"}}), step("Box", {{"toy", "t3"}}),
                      step("Shelve", {{"toy", "t2"}})},
                     {scene({{"t2", {}}, {"t3", {}}, {"t4", {}}})})});
  const ParameterModel model = learn_parameters(task);
  ASSERT_NE(model.quantifier("Box"), nullptr);
  EXPECT_EQ(model.quantifier("Box")->category,
            (Category{{{"color", "yellow"}, {"kind", "toy"}}, "", {}, {}}));
  ASSERT_NE(model.quantifier("Shelve"), nullptr);
  EXPECT_EQ(model.quantifier("Shelve")->category,
            (Category{{{"kind", "toy"}}, "", {}, {{"color", "yellow"}}}));
  const auto lines = describe_parameters(model, task);
  EXPECT_NE(std::find(lines.begin(), lines.end(),
                      "Box: every yellow toy (in 2 of 2 demonstrations: 1 toy)"),
            lines.end());
  EXPECT_NE(std::find(lines.begin(), lines.end(),
                      "Shelve: every toy that is not yellow (in 2 of 2 demonstrations: 1 "
                      "and 2 toys)"),
            lines.end());
}

// "The empty bowl": the state before the step says which bowls are empty and
// how far they are.
TEST(ParametersLearn, TheNearestEmptyBowl) {
  const std::vector<WorldObject> bowls{object("bowl_1", {{"kind", "bowl"}}),
                                       object("bowl_2", {{"kind", "bowl"}}),
                                       object("bowl_3", {{"kind", "bowl"}})};
  auto world = [](std::vector<std::pair<std::string, std::string>> empty_distance) {
    std::vector<std::pair<std::string, Attributes>> objects;
    for (std::size_t i = 0; i < empty_distance.size(); ++i) {
      objects.emplace_back("bowl_" + std::to_string(i + 1),
                           Attributes{{"empty", empty_distance[i].first},
                                      {"distance", empty_distance[i].second}});
    }
    return scene(objects);
  };
  const Task task = make_task(
      {behavior("Take", {object_parameter("bowl")})}, bowls,
      {demonstration({step("Take", {{"bowl", "bowl_2"}})},
                     {world({{"false", "1"}, {"true", "2"}, {"true", "3"}})}),
       demonstration({step("Take", {{"bowl", "bowl_3"}})},
                     {world({{"true", "3"}, {"false", "1"}, {"true", "2"}})}),
       demonstration({step("Take", {{"bowl", "bowl_1"}})},
                     {world({{"true", "1"}, {"true", "2"}, {"false", "0.5"}})})});
  const ParameterModel model = learn_parameters(task);
  const LearnedParameter* bowl = model.find("Take", "bowl");
  ASSERT_NE(bowl, nullptr);
  ASSERT_TRUE(bowl->choice);
  EXPECT_EQ(*bowl->choice,
            (ObjectChoice{{{"", "empty", "true", false}}, "distance", false, 3, 3}));
  EXPECT_EQ(describe_parameters(model, task),
            (std::vector<std::string>{
                "Take's bowl: any bowl (3 of 3 bowls seen, in 3 steps)",
                "Take's bowl: the empty bowl with the least distance (3 of 3 choices)"}));
}

// The thesis's other use of the state: "to choose a behavior in the case
// where two or more behaviors qualify".
TEST(ParametersLearn, ABehaviorChosenByTheState) {
  auto bread = [](const std::string& toasted) {
    return scene({{"bread", {{"toasted", toasted}}}});
  };
  const Task task = make_task({behavior("E"), behavior("Tu"), behavior("Ha")},
                              {object("bread", {{"kind", "bread"}})},
                              {demonstration({step("E"), step("Tu")}, {bread("false")}),
                               demonstration({step("E"), step("Ha")}, {bread("true")}),
                               demonstration({step("E"), step("Tu")}, {bread("false")}),
                               demonstration({step("E"), step("Ha")}, {bread("true")})});
  const ParameterModel model = learn_parameters(task);
  EXPECT_TRUE(model.parameters.empty());
  ASSERT_EQ(model.choices.size(), 1U);
  EXPECT_EQ(model.choices[0].options, (std::vector<std::string>{"Tu", "Ha"}));
  EXPECT_EQ(describe_parameters(model, task),
            (std::vector<std::string>{
                "Tu when bread's toasted is false, else Ha (4 of 4 choices)"}));
}

TEST(ParametersLearn, WithoutStateNoBehaviorChoice) {
  const Task task = make_task(
      {behavior("E"), behavior("Tu"), behavior("Ha")}, {},
      {demonstration({step("E"), step("Tu")}), demonstration({step("E"), step("Ha")}),
       demonstration({step("E"), step("Tu")})});
  EXPECT_TRUE(learn_parameters(task).empty());
}

// Nothing in the step says which drink, no test on the drinks picks one:
// the world's state does.
TEST(ParametersLearn, AValueChosenByTheWorld) {
  auto world = [](const std::string& hot) {
    return scene({{"tea", {}}, {"juice", {}}, {"kettle", {{"hot", hot}}}});
  };
  const Task task =
      make_task({behavior("Serve", {object_parameter("drink")})},
                {object("tea", {{"kind", "drink"}}), object("juice", {{"kind", "drink"}}),
                 object("kettle", {{"kind", "kettle"}})},
                {demonstration({step("Serve", {{"drink", "tea"}})}, {world("true")}),
                 demonstration({step("Serve", {{"drink", "juice"}})}, {world("false")}),
                 demonstration({step("Serve", {{"drink", "tea"}})}, {world("true")}),
                 demonstration({step("Serve", {{"drink", "juice"}})}, {world("false")})});
  EXPECT_EQ(
      lines_of(task),
      (std::vector<std::string>{
          "Serve's drink: any drink (2 of 2 drinks seen, in 4 steps)",
          "Serve's drink: juice when kettle's hot is false, else tea (4 of 4 choices)"}));
}

TEST(ParametersLearn, NoRuleFromTooFewChoices) {
  // Two choices, two values: a rule would be as long as listing them.
  const Task task = make_task(
      {behavior("Put", {object_parameter("toy"), object_parameter("place")})}, toys(),
      {demonstration({step("Put", {{"toy", "yellow_toy"}, {"place", "box"}})}),
       demonstration({step("Put", {{"toy", "blue_toy"}, {"place", "shelf"}})})});
  const ParameterModel model = learn_parameters(task);
  const LearnedParameter* place = model.find("Put", "place");
  ASSERT_NE(place, nullptr);
  EXPECT_FALSE(place->rule);
}

TEST(ParametersLearn, ATaskWithoutParametersHasAnEmptyModel) {
  const Task task = make_task(
      {behavior("F"), behavior("S")}, {},
      {demonstration({step("F"), step("S")}), demonstration({step("S"), step("F")})});
  EXPECT_TRUE(learn_parameters(task).empty());
  EXPECT_TRUE(lines_of(task).empty());
}

TEST(ParametersLearn, InCategory) {
  const Category category{{{"kind", "toy"}}, "color", {"blue", "yellow"}, {}};
  EXPECT_TRUE(in_category({{"kind", "toy"}, {"color", "blue"}}, category));
  EXPECT_FALSE(in_category({{"kind", "toy"}, {"color", "red"}}, category));
  EXPECT_FALSE(in_category({{"kind", "toy"}}, category));
  EXPECT_FALSE(in_category({{"kind", "ball"}, {"color", "blue"}}, category));
  const Category others{{{"kind", "toy"}}, "", {}, {{"color", "yellow"}}};
  EXPECT_TRUE(in_category({{"kind", "toy"}, {"color", "red"}}, others));
  EXPECT_TRUE(in_category({{"kind", "toy"}}, others));
  EXPECT_FALSE(in_category({{"kind", "toy"}, {"color", "yellow"}}, others));
}

// --- Random tasks with a hidden rule ---------------------------------------

const std::vector<std::string> kColors{"blue", "green", "red", "white", "yellow"};
const std::vector<std::string> kSizes{"big", "small"};

// A random order (RapidCheck's seed drives it).
template <typename T>
std::vector<T> shuffled(std::vector<T> items) {
  std::mt19937 random(*rc::gen::arbitrary<std::uint32_t>());
  std::shuffle(items.begin(), items.end(), random);
  return items;
}

std::string toy_name(std::size_t i) { return "toy_" + std::to_string(i); }

// Toys of every color (at least one each), with a size.
std::vector<WorldObject> random_toys(std::size_t colors) {
  const auto n = *rc::gen::inRange<std::size_t>(colors, colors + 6);
  std::vector<WorldObject> objects;
  for (std::size_t i = 0; i < n; ++i) {
    const std::string color =
        i < colors ? kColors[i] : kColors[*rc::gen::inRange<std::size_t>(0, colors)];
    objects.push_back(object(
        toy_name(i),
        {{"kind", "toy"}, {"color", color}, {"size", *rc::gen::elementOf(kSizes)}}));
  }
  return objects;
}

// Hidden: Clean's toy is a toy whose color is one of `hidden`. Determined
// when every hidden color was seen, the toys seen have two sizes or more,
// and every toy not seen has a size seen (so that size leaves none out).
RC_GTEST_PROP(ParametersLearn, TheHiddenCategoryIsLearned, ()) {
  const auto colors = *rc::gen::inRange<std::size_t>(3, kColors.size() + 1);
  const std::vector<WorldObject> objects = random_toys(colors);
  std::vector<std::string> palette(kColors.begin(),
                                   kColors.begin() + static_cast<long>(colors));
  const auto hidden_count = *rc::gen::inRange<std::size_t>(2, colors);
  std::vector<std::string> hidden = *rc::gen::unique<std::vector<std::string>>(
      hidden_count, rc::gen::elementOf(palette));
  std::sort(hidden.begin(), hidden.end());
  std::vector<std::string> allowed;
  for (const auto& o : objects) {
    if (std::binary_search(hidden.begin(), hidden.end(), o.attributes.at("color"))) {
      allowed.push_back(o.name);
    }
  }
  const auto n = *rc::gen::inRange<std::size_t>(1, 7);
  std::vector<Demonstration> demonstrations;
  std::set<std::string> seen;
  for (std::size_t d = 0; d < n; ++d) {
    const std::string toy = *rc::gen::elementOf(allowed);
    seen.insert(toy);
    demonstrations.push_back(demonstration({step("Clean", {{"toy", toy}})}));
  }
  const Task task =
      make_task({behavior("Clean", {object_parameter("toy")})}, objects, demonstrations);
  const ParameterModel model = learn_parameters(task);
  const LearnedParameter* learned = model.find("Clean", "toy");
  RC_ASSERT(learned != nullptr);
  for (const auto& name : seen) {
    const auto it = std::find_if(objects.begin(), objects.end(),
                                 [&](const WorldObject& o) { return o.name == name; });
    RC_ASSERT(in_category(it->attributes, learned->category));
  }
  std::set<std::string> colors_seen;
  std::set<std::string> sizes_seen;
  for (const auto& o : objects) {
    if (seen.contains(o.name)) {
      colors_seen.insert(o.attributes.at("color"));
      sizes_seen.insert(o.attributes.at("size"));
    }
  }
  const bool sizes_cover =
      std::all_of(objects.begin(), objects.end(), [&](const WorldObject& o) {
        return seen.contains(o.name) || sizes_seen.contains(o.attributes.at("size"));
      });
  const bool determined =
      colors_seen.size() == hidden.size() && sizes_seen.size() >= 2 && sizes_cover;
  RC_TAG(determined);
  if (determined) {
    RC_ASSERT(learned->category == (Category{{{"kind", "toy"}}, "color", hidden, {}}));
    RC_ASSERT(learned->available == objects.size());  // every toy
  }
}

// Hidden: a number between lo and hi. Learned: the range seen and its exact
// mean; determined (the hidden range) when both ends were seen.
RC_GTEST_PROP(ParametersLearn, TheHiddenRangeIsLearned, ()) {
  const auto lo = *rc::gen::inRange<std::int64_t>(0, 50);
  const auto hi = lo + *rc::gen::inRange<std::int64_t>(0, 20);
  const auto n = *rc::gen::inRange<std::size_t>(1, 7);
  std::vector<Demonstration> demonstrations;
  std::vector<std::int64_t> values;
  for (std::size_t d = 0; d < n; ++d) {
    // Halves too: the target stays exact.
    const auto twice = *rc::gen::inRange<std::int64_t>(2 * lo, 2 * hi + 1);
    values.push_back(twice);
    demonstrations.push_back(
        demonstration({step("Push", {{"distance", Amount(twice, 2).to_string()}})}));
  }
  const Task task = make_task({behavior("Push", {number_parameter("distance", "cm")})},
                              {}, demonstrations);
  const ParameterModel model = learn_parameters(task);
  const LearnedParameter* learned = model.find("Push", "distance");
  RC_ASSERT(learned != nullptr);
  const auto [low, high] = std::minmax_element(values.begin(), values.end());
  RC_ASSERT(learned->low == Amount(*low, 2));
  RC_ASSERT(learned->high == Amount(*high, 2));
  const std::int64_t sum = std::accumulate(values.begin(), values.end(), std::int64_t{0});
  RC_ASSERT(learned->target == Amount(sum, 2 * static_cast<std::int64_t>(n)));
  RC_ASSERT(learned->constant.has_value() == (*low == *high));
  RC_ASSERT(learned->unit == "cm");
  if (*low == 2 * lo && *high == 2 * hi) {
    RC_ASSERT(learned->low == Amount(lo) && learned->high == Amount(hi));
  }
}

// Hidden: Put every toy whose color is `x`, in random scenes of 1..6 such
// toys among others. Determined when two demonstrations or more were given
// and two such toys or more were done (else it is one object: a constant).
RC_GTEST_PROP(ParametersLearn, TheHiddenQuantifierIsLearned, ()) {
  const std::string x = *rc::gen::elementOf(kColors);
  const auto per_color = *rc::gen::inRange<std::size_t>(6, 9);
  std::vector<WorldObject> objects;
  for (std::size_t c = 0; c < kColors.size(); ++c) {
    for (std::size_t i = 0; i < per_color; ++i) {
      objects.push_back(object(kColors[c] + "_" + std::to_string(i),
                               {{"kind", "toy"}, {"color", kColors[c]}}));
    }
  }
  objects.push_back(object("box", {{"kind", "place"}}));
  const auto n = *rc::gen::inRange<std::size_t>(1, 7);
  std::vector<Demonstration> demonstrations;
  std::vector<std::size_t> counts;
  std::set<std::string> done;
  for (std::size_t d = 0; d < n; ++d) {
    const auto k = *rc::gen::inRange<std::size_t>(1, 7);
    std::vector<std::size_t> mine(per_color);
    std::iota(mine.begin(), mine.end(), 0);
    mine = shuffled(mine);
    mine.resize(k);
    std::vector<std::pair<std::string, Attributes>> present{{"box", {}}};
    std::vector<Step> steps;
    for (std::size_t i : mine) {
      const std::string toy = x + "_" + std::to_string(i);
      present.emplace_back(toy, Attributes{});
      steps.push_back(step("Put", {{"toy", toy}, {"place", "box"}}));
      done.insert(toy);
    }
    for (const auto& other : kColors) {
      if (other == x) continue;
      for (std::size_t i = 0; i < per_color; ++i) {
        if (*rc::gen::inRange(0, 3) == 0)
          present.emplace_back(other + "_" + std::to_string(i), Attributes{});
      }
    }
    counts.push_back(k);
    demonstrations.push_back(demonstration(steps, {scene(present)}));
  }
  const Task task =
      make_task({behavior("Put", {object_parameter("toy"), object_parameter("place")})},
                objects, demonstrations);
  const ParameterModel model = learn_parameters(task);
  const bool determined = n >= 2 && done.size() >= 2;
  RC_TAG(determined);
  if (determined) {
    const Quantifier* q = model.quantifier("Put");
    RC_ASSERT(q != nullptr);
    RC_ASSERT(q->parameter == "toy");
    RC_ASSERT(q->category == (Category{{{"color", x}, {"kind", "toy"}}, "", {}, {}}));
    RC_ASSERT(q->counts == counts);
  } else {
    RC_ASSERT(model.quantifier("Put") == nullptr);
  }
}

// Hidden: Take the empty bowl with the least distance, among 2..5 bowls with
// distinct distances, one empty or more. Determined when in some
// demonstration the nearest bowl was not empty (the state matters) and in
// some the first empty bowl by name was not the nearest empty one (the
// distance matters), and two bowls or more were taken (else "always that
// bowl" says the same, and is simpler).
RC_GTEST_PROP(ParametersLearn, TheHiddenStateChoiceIsLearned, ()) {
  std::vector<WorldObject> objects;
  for (std::size_t i = 0; i < 5; ++i) {
    objects.push_back(object("bowl_" + std::to_string(i), {{"kind", "bowl"}}));
  }
  const auto n = *rc::gen::inRange<std::size_t>(1, 7);
  std::vector<Demonstration> demonstrations;
  bool state_matters = false;
  bool distance_matters = false;
  std::set<std::size_t> taken;
  for (std::size_t d = 0; d < n; ++d) {
    const auto count = *rc::gen::inRange<std::size_t>(2, 6);
    std::vector<std::int64_t> distances(count);
    std::iota(distances.begin(), distances.end(), 1);
    distances = shuffled(distances);
    std::vector<bool> empty(count);
    for (std::size_t i = 0; i < count; ++i) empty[i] = *rc::gen::arbitrary<bool>();
    empty[*rc::gen::inRange<std::size_t>(0, count)] = true;
    std::vector<std::pair<std::string, Attributes>> present;
    std::size_t nearest = 0;
    std::optional<std::size_t> chosen;
    std::optional<std::size_t> first_empty;
    for (std::size_t i = 0; i < count; ++i) {
      present.emplace_back(
          "bowl_" + std::to_string(i),
          Attributes{{"empty", empty[i] ? "true" : "false"},
                     {"distance", Amount(distances[i], 10).to_string()}});
      if (distances[i] < distances[nearest]) nearest = i;
      if (empty[i] && (!chosen || distances[i] < distances[*chosen])) chosen = i;
      if (empty[i] && !first_empty) first_empty = i;
    }
    state_matters = state_matters || !empty[nearest];
    distance_matters = distance_matters || *first_empty != *chosen;
    taken.insert(*chosen);
    demonstrations.push_back(demonstration(
        {step("Take", {{"bowl", "bowl_" + std::to_string(*chosen)}})}, {scene(present)}));
  }
  const Task task =
      make_task({behavior("Take", {object_parameter("bowl")})}, objects, demonstrations);
  const ParameterModel model = learn_parameters(task);
  const LearnedParameter* learned = model.find("Take", "bowl");
  RC_ASSERT(learned != nullptr);
  if (learned->choice) RC_ASSERT(learned->choice->correct == learned->choice->decisions);
  const bool determined = state_matters && distance_matters && taken.size() >= 2;
  RC_TAG(determined);
  if (determined) {
    RC_ASSERT(learned->choice ==
              (ObjectChoice{{{"", "empty", "true", false}}, "distance", false, n, n}));
  }
}

// Hidden: Put's place is box when the toy's color is `x`, else shelf, in 1..4
// steps a demonstration. Determined when three choices or more were made,
// `x` was among them, and two other colors or more (else "shelf when the
// toy is blue" says the same).
RC_GTEST_PROP(ParametersLearn, TheHiddenArgumentRuleIsLearned, ()) {
  const auto colors = *rc::gen::inRange<std::size_t>(3, kColors.size() + 1);
  std::vector<WorldObject> objects = random_toys(colors);
  objects.push_back(object("box", {{"kind", "place"}}));
  objects.push_back(object("shelf", {{"kind", "place"}}));
  const std::string x = kColors[*rc::gen::inRange<std::size_t>(0, colors)];
  const auto n = *rc::gen::inRange<std::size_t>(1, 7);
  std::vector<Demonstration> demonstrations;
  std::size_t choices = 0;
  std::size_t boxed = 0;
  std::set<std::string> others;
  for (std::size_t d = 0; d < n; ++d) {
    const auto k = *rc::gen::inRange<std::size_t>(1, 5);
    std::vector<Step> steps;
    for (std::size_t i = 0; i < k; ++i) {
      const auto t = *rc::gen::inRange<std::size_t>(0, objects.size() - 2);
      const std::string& color = objects[t].attributes.at("color");
      const bool box = color == x;
      steps.push_back(
          step("Put", {{"toy", objects[t].name}, {"place", box ? "box" : "shelf"}}));
      ++choices;
      if (box) {
        ++boxed;
      } else {
        others.insert(color);
      }
    }
    demonstrations.push_back(demonstration(steps));
  }
  const Task task =
      make_task({behavior("Put", {object_parameter("toy"), object_parameter("place")})},
                objects, demonstrations);
  const ParameterModel model = learn_parameters(task);
  const LearnedParameter* place = model.find("Put", "place");
  RC_ASSERT(place != nullptr);
  if (place->rule) RC_ASSERT(place->rule->correct == place->rule->decisions);
  const bool determined = choices >= 3 && boxed > 0 && others.size() >= 2;
  RC_TAG(determined);
  if (determined) {
    const DecisionList hidden{
        {DecisionCase{{AttributeTest{"toy", "color", x, false}}, "box", boxed}},
        "shelf",
        choices,
        choices};
    RC_ASSERT(place->rule == hidden);
  }
}

// Hidden: after E, Tu when the bread is not toasted, else Ha; a cup's state
// varies at random beside it. Determined when three demonstrations or more
// were given and both behaviors were done.
RC_GTEST_PROP(ParametersLearn, TheHiddenBehaviorChoiceIsLearned, ()) {
  const auto n = *rc::gen::inRange<std::size_t>(1, 7);
  std::vector<Demonstration> demonstrations;
  std::size_t toasted = 0;
  for (std::size_t d = 0; d < n; ++d) {
    const bool is_toasted = *rc::gen::arbitrary<bool>();
    toasted += is_toasted ? 1 : 0;
    demonstrations.push_back(demonstration(
        {step("E"), step(is_toasted ? "Ha" : "Tu")},
        {scene({{"bread", {{"toasted", is_toasted ? "true" : "false"}}},
                {"cup", {{"full", *rc::gen::arbitrary<bool>() ? "true" : "false"}}}})}));
  }
  const Task task =
      make_task({behavior("E"), behavior("Tu"), behavior("Ha")},
                {object("bread", {{"kind", "bread"}}), object("cup", {{"kind", "cup"}})},
                demonstrations);
  const ParameterModel model = learn_parameters(task);
  const bool determined = n >= 3 && toasted > 0 && toasted < n;
  RC_TAG(determined);
  if (determined) {
    RC_ASSERT(model.choices.size() == 1U);
    const auto& choice = model.choices.front();
    RC_ASSERT(choice.options == (std::vector<std::string>{"Tu", "Ha"}));
    const DecisionList hidden{
        {DecisionCase{
            {AttributeTest{"bread", "toasted", "false", false}}, "Tu", n - toasted}},
        "Ha",
        n,
        n};
    RC_ASSERT(choice.rule == hidden);
  }
}

// Learning is deterministic: the same task gives the same model, and so does
// the task with its objects declared in another order.
RC_GTEST_PROP(ParametersLearn, LearningIsDeterministic, ()) {
  const auto colors = *rc::gen::inRange<std::size_t>(3, kColors.size() + 1);
  std::vector<WorldObject> objects = random_toys(colors);
  objects.push_back(object("box", {{"kind", "place"}}));
  objects.push_back(object("shelf", {{"kind", "place"}}));
  const auto n = *rc::gen::inRange<std::size_t>(1, 7);
  std::vector<Demonstration> demonstrations;
  for (std::size_t d = 0; d < n; ++d) {
    const auto k = *rc::gen::inRange<std::size_t>(1, 5);
    std::vector<Step> steps;
    std::vector<std::pair<std::string, Attributes>> present{{"box", {}}, {"shelf", {}}};
    for (std::size_t i = 0; i < k; ++i) {
      const auto t = *rc::gen::inRange<std::size_t>(0, objects.size() - 2);
      present.emplace_back(objects[t].name,
                           Attributes{{"near", *rc::gen::elementOf(kSizes)}});
      steps.push_back(
          step("Put", {{"toy", objects[t].name},
                       {"place", *rc::gen::arbitrary<bool>() ? "box" : "shelf"}}));
    }
    demonstrations.push_back(demonstration(steps, {scene(present)}));
  }
  const Task task =
      make_task({behavior("Put", {object_parameter("toy"), object_parameter("place")})},
                objects, demonstrations);
  const ParameterModel model = learn_parameters(task);
  RC_ASSERT(learn_parameters(task) == model);
  Task reordered = task;
  reordered.objects = shuffled(task.objects);
  RC_ASSERT(learn_parameters(reordered) == model);
  RC_ASSERT(describe_parameters(learn_parameters(reordered), reordered) ==
            describe_parameters(model, task));
}

// A task of the thesis (no parameter, no state) has an empty model.
RC_GTEST_PROP(ParametersLearn, WithoutParametersTheModelIsEmpty, ()) {
  const auto behaviors = *rc::gen::inRange<std::size_t>(1, 6);
  std::vector<BehaviorSpec> specs;
  for (std::size_t b = 0; b < behaviors; ++b)
    specs.push_back(behavior("B" + std::to_string(b)));
  const auto n = *rc::gen::inRange<std::size_t>(1, 6);
  std::vector<Demonstration> demonstrations;
  for (std::size_t d = 0; d < n; ++d) {
    std::vector<Step> steps;
    const auto k = *rc::gen::inRange<std::size_t>(1, 8);
    for (std::size_t i = 0; i < k; ++i) {
      steps.push_back(
          step("B" + std::to_string(*rc::gen::inRange<std::size_t>(0, behaviors))));
    }
    demonstrations.push_back(demonstration(steps));
  }
  const Task task = make_task(specs, {}, demonstrations);
  RC_ASSERT(learn_parameters(task).empty());
}

}  // namespace
}  // namespace precon
