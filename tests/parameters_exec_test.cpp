// Executing and checking with what was learned of parameters (issue 36,
// exec/parameters.hpp): the next step's arguments, "every toy" in a new
// world, behavior choices by the world, and what check reports. The tasks
// and ParameterModels are built in code, as the learner would give them.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "tests/parameters_support.hpp"
#include "precon/exec/parameters.hpp"

namespace precon::parameters_exec_test {
namespace {

using test::number_parameter;
using test::object_parameter;

using test::behavior;
using test::object;

Argument argument(const std::string& name, const std::string& value) {
  Argument a;
  a.name = name;
  a.value = value;
  a.number = attribute_number(value);
  return a;
}

Step step(const std::string& b,
          std::vector<std::pair<std::string, std::string>> arguments = {}) {
  Step s;
  s.behavior = b;
  for (auto& [name, value] : arguments) s.arguments.push_back(argument(name, value));
  return s;
}

AttributeTest test(const std::string& subject, const std::string& attribute,
                   const std::string& value, bool negated = false) {
  return AttributeTest{subject, attribute, value, negated};
}

// The tidy-up task: Clean a toy that is blue or yellow (the nearest dirty
// one), Put every toy (in the box when it is yellow, else on the shelf),
// Push the chair 10 cm (seen 8–12), Tu or Ha by the bread's state.
Task tidy_header(std::vector<WorldObject> objects) {
  Task t;
  t.name = "tidy";
  t.catalogue.add(behavior("Clean", {object_parameter("toy", {{"kind", "toy"}})}));
  t.catalogue.add(behavior(
      "Put", {object_parameter("toy", {{"kind", "toy"}}), object_parameter("place")}));
  t.catalogue.add(
      behavior("Push", {object_parameter("chair"), number_parameter("distance", "cm")}));
  t.catalogue.add(behavior("Tu", {}));
  t.catalogue.add(behavior("Ha", {}));
  t.catalogue.add(behavior("Wait", {}));
  t.catalogue_given = true;
  t.objects = std::move(objects);
  return t;
}

Category toys() { return Category{{{"kind", "toy"}}, "", {}, {}}; }
Category blue_or_yellow_toys() {
  return Category{{{"kind", "toy"}}, "color", {"blue", "yellow"}, {}};
}

// The same without "Put every toy", for checks of single steps.
ParameterModel tidy_model();
ParameterModel unquantified_model() {
  ParameterModel m = tidy_model();
  m.quantifiers.clear();
  return m;
}

ParameterModel tidy_model() {
  ParameterModel m;
  LearnedParameter clean;
  clean.behavior = "Clean";
  clean.name = "toy";
  clean.category = blue_or_yellow_toys();
  clean.choice = ObjectChoice{{test("", "dirty", "true")}, "distance", false, 4, 4};
  m.parameters.push_back(clean);

  LearnedParameter put_toy;
  put_toy.behavior = "Put";
  put_toy.name = "toy";
  put_toy.category = toys();
  m.parameters.push_back(put_toy);

  LearnedParameter place;
  place.behavior = "Put";
  place.name = "place";
  place.seen = {"box", "shelf"};
  place.rule = DecisionList{
      {DecisionCase{{test("toy", "color", "yellow")}, "box", 3}}, "shelf", 6, 6};
  m.parameters.push_back(place);

  LearnedParameter chair;
  chair.behavior = "Push";
  chair.name = "chair";
  chair.constant = "chair_1";
  m.parameters.push_back(chair);

  LearnedParameter distance;
  distance.behavior = "Push";
  distance.name = "distance";
  distance.kind = ParameterKind::number;
  distance.low = Amount(8);
  distance.high = Amount(12);
  distance.target = Amount(10);
  distance.unit = "cm";
  m.parameters.push_back(distance);

  m.quantifiers.push_back(Quantifier{"Put", "toy", toys(), 3, {2, 3, 4}});
  m.choices.push_back(BehaviorChoice{
      {"Tu", "Ha"},
      DecisionList{
          {DecisionCase{{test("bread", "toasted", "false")}, "Tu", 2}}, "Ha", 4, 4}});
  return m;
}

std::vector<WorldObject> fixed_objects() {
  return {
      object("blue_toy",
             {{"kind", "toy"}, {"color", "blue"}, {"dirty", "true"}, {"distance", "3"}}),
      object("red_toy",
             {{"kind", "toy"}, {"color", "red"}, {"dirty", "true"}, {"distance", "1"}}),
      object(
          "yellow_toy",
          {{"kind", "toy"}, {"color", "yellow"}, {"dirty", "true"}, {"distance", "2"}}),
      object("box", {{"kind", "container"}}),
      object("shelf", {{"kind", "furniture"}}),
      object("chair_1", {{"kind", "chair"}}),
      object("bread", {{"toasted", "false"}})};
}

std::string value_of(const std::vector<Argument>& arguments, const std::string& name) {
  for (const auto& a : arguments) {
    if (a.name == name) return a.value;
  }
  return "";
}

std::vector<ArgumentProblemKind> kinds(const std::vector<ArgumentProblem>& problems) {
  std::vector<ArgumentProblemKind> out;
  for (const auto& p : problems) out.push_back(p.kind);
  return out;
}

// --- the next step's arguments ------------------------------------------------------

TEST(ChooseArguments, AConstantARuleAndANumberTarget) {
  const Task header = tidy_header(fixed_objects());
  const WorldState world = initial_state(header.objects, {});
  const ParameterModel model = tidy_model();
  auto push = choose_arguments(model, header, "Push", world, {});
  ASSERT_EQ(push.size(), 2u);
  EXPECT_EQ(push[0].name, "chair");
  EXPECT_EQ(push[0].value, "chair_1");
  EXPECT_EQ(push[1].name, "distance");
  EXPECT_EQ(push[1].value, "10");
  EXPECT_EQ(push[1].number, Amount(10));
  // place is chosen by the toy's color: after the toy, in declaration order.
  auto put = choose_arguments(model, header, "Put", world, {});
  ASSERT_EQ(put.size(), 2u);
  EXPECT_EQ(put[0].name, "toy");
  EXPECT_EQ(put[0].value, "blue_toy");  // the first by name not done yet
  EXPECT_EQ(put[1].name, "place");
  EXPECT_EQ(put[1].value, "shelf");
  auto put_yellow =
      choose_arguments(model, header, "Put", world,
                       {step("Put", {{"toy", "blue_toy"}, {"place", "shelf"}}),
                        step("Put", {{"toy", "red_toy"}, {"place", "shelf"}})});
  EXPECT_EQ(value_of(put_yellow, "toy"), "yellow_toy");
  EXPECT_EQ(value_of(put_yellow, "place"), "box");
  EXPECT_TRUE(choose_arguments(model, header, "Wait", world, {}).empty());
}

TEST(ChooseArguments, ARuleOnTheWorldWithANegatedTest) {
  Task header = tidy_header(fixed_objects());
  header.objects.push_back(object("bin", {{"kind", "container"}, {"full", "false"}}));
  ParameterModel model = unquantified_model();
  // Put's place: the bin unless it is full, else the shelf.
  model.parameters[2].rule = DecisionList{
      {DecisionCase{{test("bin", "full", "true", true)}, "bin", 2}}, "shelf", 3, 3};
  WorldState world = initial_state(header.objects, {});
  EXPECT_EQ(value_of(choose_arguments(model, header, "Put", world, {}), "place"), "bin");
  world["bin"]["full"] = "true";
  EXPECT_EQ(value_of(choose_arguments(model, header, "Put", world, {}), "place"),
            "shelf");
  world.erase("bin");  // gone: the test on it holds, but the bin is not present
  EXPECT_EQ(value_of(choose_arguments(model, header, "Put", world, {}), "place"),
            "blue_toy");
}

TEST(ChooseArguments, TheLearnedChoiceTakesTheNearestDirtyToyOfItsCategory) {
  Task header = tidy_header(fixed_objects());
  const ParameterModel model = tidy_model();
  WorldState world = initial_state(header.objects, {});
  // red_toy is nearer, but not blue or yellow.
  EXPECT_EQ(value_of(choose_arguments(model, header, "Clean", world, {}), "toy"),
            "yellow_toy");
  world["yellow_toy"]["dirty"] = "false";
  EXPECT_EQ(value_of(choose_arguments(model, header, "Clean", world, {}), "toy"),
            "blue_toy");
  world["blue_toy"]["dirty"] = "false";  // none dirty: the nearest
  EXPECT_EQ(value_of(choose_arguments(model, header, "Clean", world, {}), "toy"),
            "yellow_toy");
}

TEST(ChooseArguments, NoObjectToGiveIsLeftOutAndMissingArgumentsSaysSo) {
  const Task header =
      tidy_header({object("red_toy", {{"kind", "toy"}, {"color", "red"}})});
  const WorldState world = initial_state(header.objects, {});
  const ParameterModel model = tidy_model();
  auto clean = choose_arguments(model, header, "Clean", world, {});
  EXPECT_TRUE(clean.empty());
  EXPECT_EQ(missing_arguments(header, "Clean", clean), std::vector<std::string>{"toy"});
  // A quantified toy done already is not given again.
  auto put = choose_arguments(model, header, "Put", world,
                              {step("Put", {{"toy", "red_toy"}, {"place", "shelf"}})});
  EXPECT_EQ(missing_arguments(header, "Put", put), std::vector<std::string>{"toy"});
  EXPECT_TRUE(missing_arguments(header, "Wait", {}).empty());
  EXPECT_TRUE(missing_arguments(header, "Unknown", {}).empty());
}

TEST(ChooseArguments, WithoutAnythingLearnedTheFirstObjectOfTheCatalogueCategory) {
  const Task header = tidy_header(fixed_objects());
  const WorldState world = initial_state(header.objects, {});
  auto clean = choose_arguments(ParameterModel{}, header, "Clean", world, {});
  EXPECT_EQ(value_of(clean, "toy"), "blue_toy");
  auto again = choose_arguments(ParameterModel{}, header, "Clean", world,
                                {step("Clean", {{"toy", "blue_toy"}})});
  EXPECT_EQ(value_of(again, "toy"), "red_toy");  // the first not used
  // A number with nothing learned has no value to give.
  auto push = choose_arguments(ParameterModel{}, header, "Push", world, {});
  EXPECT_EQ(missing_arguments(header, "Push", push),
            std::vector<std::string>{"distance"});
}

// --- quantifiers in a new world -------------------------------------------------------

TEST(Quantified, CountIsTheObjectsOfItsCategoryPresent) {
  const Task header = tidy_header(fixed_objects());
  const ParameterModel model = tidy_model();
  EXPECT_EQ(quantified_count(model, "Put", initial_state(header.objects, {})), 3u);
  EXPECT_EQ(quantified_count(model, "Put", WorldState{}), 0u);
  EXPECT_EQ(quantified_count(model, "Clean", initial_state(header.objects, {})),
            std::nullopt);
}

std::string behaviors_of(const std::vector<Step>& steps) {
  std::string out;
  for (const auto& s : steps) out += (out.empty() ? "" : " ") + s.behavior;
  return out;
}

TEST(ParameterizePlan, ARunOfAQuantifiedBehaviorIsOneStepPerObject) {
  const Task header = tidy_header(fixed_objects());
  const WorldState world = initial_state(header.objects, {});
  const ParameterModel model = tidy_model();
  auto plan = parameterize_plan(
      model, header, {step("Wait"), step("Put"), step("Put"), step("Wait")}, world);
  EXPECT_EQ(behaviors_of(plan), "Wait Put Put Put Wait");
  EXPECT_EQ(value_of(plan[1].arguments, "toy"), "blue_toy");
  EXPECT_EQ(value_of(plan[1].arguments, "place"), "shelf");
  EXPECT_EQ(value_of(plan[2].arguments, "toy"), "red_toy");
  EXPECT_EQ(value_of(plan[3].arguments, "toy"), "yellow_toy");
  EXPECT_EQ(value_of(plan[3].arguments, "place"), "box");
  // A single Put is done again after itself.
  EXPECT_EQ(
      behaviors_of(parameterize_plan(model, header, {step("Put"), step("Wait")}, world)),
      "Put Put Put Wait");
  // No toy: no Put.
  EXPECT_EQ(behaviors_of(parameterize_plan(model, header,
                                           {step("Wait"), step("Put"), step("Wait")},
                                           WorldState{{"box", {}}})),
            "Wait Wait");
}

TEST(ParameterizePlan, ARepeatedBlockWithTheQuantifiedBehaviorIsRepeatedPerObject) {
  Task header = tidy_header(fixed_objects());
  const WorldState world = initial_state(header.objects, {});
  const ParameterModel model = tidy_model();
  auto plan = parameterize_plan(
      model, header,
      {step("Wait"), step("Put"), step("Tu"), step("Put"), step("Tu"), step("Ha")},
      world);
  EXPECT_EQ(behaviors_of(plan), "Wait Put Tu Put Tu Put Tu Ha");
  WorldState one{{"yellow_toy", {{"kind", "toy"}, {"color", "yellow"}}}, {"box", {}}};
  EXPECT_EQ(behaviors_of(parameterize_plan(
                model, header,
                {step("Put"), step("Tu"), step("Put"), step("Tu"), step("Ha")}, one)),
            "Put Tu Ha");
}

TEST(ParameterizePlan, WithoutParametersThePlanIsUnchanged) {
  Task header = tidy_header({});
  std::vector<Step> plan{step("Wait"), step("Tu"), step("Ha")};
  EXPECT_EQ(parameterize_plan(ParameterModel{}, header, plan, WorldState{}), plan);
}

// --- behavior choices by the world ----------------------------------------------------

TEST(ChooseBehavior, TheDecisionListOverTheWorldChooses) {
  const ParameterModel model = tidy_model();
  WorldState world{{"bread", {{"toasted", "false"}}}};
  EXPECT_EQ(choose_behavior(model, {"Ha", "Tu"}, world), "Tu");
  world["bread"]["toasted"] = "true";
  EXPECT_EQ(choose_behavior(model, {"Ha", "Tu", "Wait"}, world), "Ha");
  EXPECT_EQ(choose_behavior(model, {"Tu", "Wait"}, world),
            std::nullopt);  // not a choice between them
  EXPECT_EQ(choose_behavior(ParameterModel{}, {"Ha", "Tu"}, world), std::nullopt);
  // Without state (no bread): the case does not hold, the list's otherwise.
  EXPECT_EQ(choose_behavior(model, {"Ha", "Tu"}, WorldState{}), "Ha");
}

// --- what check reports ------------------------------------------------------------

TEST(CheckArguments, AValueOutsideTheCategoryInWords) {
  const Task header = tidy_header(fixed_objects());
  auto problems = check_arguments(
      unquantified_model(), header,
      {step("Wait"), step("Wait"), step("Clean", {{"toy", "red_toy"}})}, {});
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].kind, ArgumentProblemKind::outside_category);
  EXPECT_EQ(problems[0].step, 2u);
  EXPECT_EQ(problems[0].behavior, "Clean");
  EXPECT_EQ(problems[0].parameter, "toy");
  EXPECT_EQ(problems[0].value, "red_toy");
  EXPECT_TRUE(problems[0].breaks());
  EXPECT_EQ(format_argument_problem(problems[0]),
            "step 3: Clean's toy red_toy is not a toy that is blue or yellow");
}

TEST(CheckArguments, AQuantifiedObjectLeftOutOrDoneTwice) {
  Task header = tidy_header(fixed_objects());
  header.objects.push_back(
      object("yellow_toy_3", {{"kind", "toy"}, {"color", "yellow"}}));
  ParameterModel model = tidy_model();
  model.quantifiers[0].category.shared["color"] = "yellow";  // every yellow toy
  auto problems =
      check_arguments(model, header,
                      {step("Put", {{"toy", "yellow_toy"}, {"place", "box"}}),
                       step("Put", {{"toy", "yellow_toy"}, {"place", "box"}})},
                      {});
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0].kind, ArgumentProblemKind::done_twice);
  EXPECT_EQ(problems[0].step, 1u);
  EXPECT_EQ(format_argument_problem(problems[0]),
            "step 2: Put's toy yellow_toy was done already at step 1: Put is done once "
            "for every "
            "yellow toy");
  EXPECT_EQ(problems[1].kind, ArgumentProblemKind::left_out);
  EXPECT_EQ(problems[1].step, 2u);
  EXPECT_EQ(problems[1].value, "yellow_toy_3");
  EXPECT_EQ(format_argument_problem(problems[1]),
            "yellow_toy_3 was left out: Put is done for every yellow toy");
  // "the other toys": not yellow.
  model.quantifiers[0].category =
      Category{{{"kind", "toy"}}, "", {}, {{"color", "yellow"}}};
  problems = check_arguments(
      model, header, {step("Put", {{"toy", "blue_toy"}, {"place", "shelf"}})}, {});
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].message,
            "red_toy was left out: Put is done for every toy that is not yellow");
}

TEST(CheckArguments, ANumberOutsideTheRangeSeen) {
  const Task header = tidy_header(fixed_objects());
  auto problems =
      check_arguments(unquantified_model(), header,
                      {step("Push", {{"chair", "chair_1"}, {"distance", "30"}}),
                       step("Push", {{"chair", "chair_1"}, {"distance", "12"}})},
                      {});
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].kind, ArgumentProblemKind::out_of_range);
  EXPECT_EQ(format_argument_problem(problems[0]),
            "step 1: Push's distance 30 cm is outside the range seen, 8–12 cm");
}

TEST(CheckArguments, AnotherAllowedValueIsANoteAgainstTheRule) {
  const Task header = tidy_header(fixed_objects());
  auto problems =
      check_arguments(tidy_model(), header,
                      {step("Put", {{"toy", "yellow_toy"}, {"place", "shelf"}}),
                       step("Put", {{"toy", "blue_toy"}, {"place", "shelf"}}),
                       step("Put", {{"toy", "red_toy"}, {"place", "shelf"}}),
                       step("Clean", {{"toy", "blue_toy"}})},
                      {});
  ASSERT_EQ(kinds(problems), (std::vector{ArgumentProblemKind::against_rule,
                                          ArgumentProblemKind::against_rule}));
  EXPECT_FALSE(problems[0].breaks());
  EXPECT_EQ(
      problems[0].message,
      "Put's place shelf, not box as the learned rule gives here (allowed: shelf is an "
      "object)");
  EXPECT_EQ(problems[1].step, 3u);
  EXPECT_EQ(
      problems[1].message,
      "Clean's toy blue_toy, not yellow_toy as the learned choice takes here (allowed: "
      "blue_toy is a toy that is blue or yellow)");
}

TEST(CheckArguments, TheWorldOfEachStepIsItsRecordedState) {
  const Task header = tidy_header(fixed_objects());
  // yellow_toy is clean before step 1: blue_toy is then the choice.
  StepState before_1;
  before_1.step = 1;
  ObjectState clean;
  clean.object = "yellow_toy";
  clean.attributes = {{"dirty", "false"}};
  before_1.objects = {clean};
  auto problems = check_arguments(
      unquantified_model(), header,
      {step("Clean", {{"toy", "yellow_toy"}}), step("Clean", {{"toy", "blue_toy"}})},
      {before_1});
  EXPECT_TRUE(problems.empty());
  // A scene without the other toys: Put is done for the one present.
  StepState scene;
  scene.step = 0;
  ObjectState toy;
  toy.object = "red_toy";
  scene.objects = {toy, ObjectState{"shelf", {}, {}}};
  EXPECT_TRUE(check_arguments(tidy_model(), header,
                              {step("Put", {{"toy", "red_toy"}, {"place", "shelf"}})},
                              {scene})
                  .empty());
}

TEST(CheckArguments, AnEmptyModelFindsNothing) {
  const Task header = tidy_header(fixed_objects());
  EXPECT_TRUE(check_arguments(ParameterModel{}, header,
                              {step("Clean", {{"toy", "blue_toy"}}), step("Wait")}, {})
                  .empty());
}

// --- properties: 100 random new worlds -------------------------------------------------

const std::vector<std::string> kColors{"blue", "red", "yellow"};

// Uniform in [low, high) whatever the test's size (RapidCheck's inRange
// starts near `low` while the size is small: worlds without toys).
template <typename T>
T uniform(T low, T high) {
  return *rc::gen::resize(100, rc::gen::inRange<T>(low, high));
}

// A world nobody demonstrated: 0..8 toys of random colors, dirt and
// distance, a box, a shelf, the chair and the bread.
std::vector<WorldObject> random_objects() {
  std::vector<WorldObject> objects;
  const auto toy_count = uniform<std::size_t>(0, 9);
  for (std::size_t i = 0; i < toy_count; ++i) {
    const auto color = kColors[uniform<std::size_t>(0, kColors.size())];
    objects.push_back(object("toy_" + std::to_string(i),
                             {{"kind", "toy"},
                              {"color", color},
                              {"dirty", *rc::gen::arbitrary<bool>() ? "true" : "false"},
                              {"distance", std::to_string(uniform(0, 5))}}));
  }
  for (const auto& extra : fixed_objects()) {
    if (extra.attributes.count("kind") == 0 || extra.attributes.at("kind") != "toy") {
      objects.push_back(extra);
    }
  }
  objects.back().attributes["toasted"] = *rc::gen::arbitrary<bool>() ? "true" : "false";
  return objects;
}

std::vector<Step> random_plan() {
  std::vector<Step> plan;
  const auto puts = uniform(1, 4);
  plan.push_back(step("Wait"));
  for (int i = 0; i < puts; ++i) plan.push_back(step("Put"));
  plan.push_back(step("Clean"));
  plan.push_back(step("Push"));
  return plan;
}

std::string expected_clean(const WorldState& world) {
  std::vector<std::string> names;
  for (const auto& [name, attributes] : world) {
    if (attributes.count("kind") && attributes.at("kind") == "toy" &&
        attributes.at("color") != "red") {
      names.push_back(name);
    }
  }
  std::vector<std::string> dirty;
  std::copy_if(names.begin(), names.end(), std::back_inserter(dirty),
               [&](const std::string& n) { return world.at(n).at("dirty") == "true"; });
  if (!dirty.empty()) names = dirty;
  if (names.empty()) return "";
  return *std::min_element(names.begin(), names.end(),
                           [&](const std::string& a, const std::string& b) {
                             const auto da = world.at(a).at("distance");
                             const auto db = world.at(b).at("distance");
                             return da != db ? da < db : a < b;
                           });
}

struct Scene {
  Task header;
  WorldState world;
  ParameterModel model;
  std::vector<Step> plan;  // parameterized
};

Scene random_scene() {
  Scene s{tidy_header(random_objects()), {}, tidy_model(), {}};
  s.world = initial_state(s.header.objects, {});
  s.plan = parameterize_plan(s.model, s.header, random_plan(), s.world);
  return s;
}

std::vector<Step> steps_of(const std::vector<Step>& plan, const std::string& b) {
  std::vector<Step> out;
  std::copy_if(plan.begin(), plan.end(), std::back_inserter(out),
               [&](const Step& s) { return s.behavior == b; });
  return out;
}

RC_GTEST_PROP(ParametersExec, AQuantifiedBehaviorDoesEachObjectOfItsCategoryOnce, ()) {
  const Scene s = random_scene();
  std::multiset<std::string> done;
  for (const auto& put : steps_of(s.plan, "Put"))
    done.insert(value_of(put.arguments, "toy"));
  std::multiset<std::string> toys_present;
  for (const auto& [name, attributes] : s.world) {
    if (attributes.count("kind") && attributes.at("kind") == "toy")
      toys_present.insert(name);
  }
  RC_ASSERT(done == toys_present);
  RC_ASSERT(quantified_count(s.model, "Put", s.world) == toys_present.size());
}

RC_GTEST_PROP(ParametersExec, ArgumentsObeyTheRuleTheChoiceAndTheCategory, ()) {
  const Scene s = random_scene();
  for (const auto& put : steps_of(s.plan, "Put")) {
    const auto toy = value_of(put.arguments, "toy");
    RC_ASSERT(value_of(put.arguments, "place") ==
              (s.world.at(toy).at("color") == "yellow" ? "box" : "shelf"));
  }
  const auto clean = steps_of(s.plan, "Clean");
  RC_ASSERT(clean.size() == 1u);
  RC_ASSERT(value_of(clean[0].arguments, "toy") == expected_clean(s.world));
  const auto push = steps_of(s.plan, "Push");
  RC_ASSERT(value_of(push[0].arguments, "chair") == "chair_1");
  RC_ASSERT(value_of(push[0].arguments, "distance") == "10");
}

RC_GTEST_PROP(ParametersExec, ThePlansOwnOutputHasNoProblem, ()) {
  const Scene s = random_scene();
  // A step left without an argument (Clean in a world of red toys only) is
  // the caller's to report; the arguments given are all right.
  RC_ASSERT(check_arguments(s.model, s.header, s.plan, {}).empty());
}

RC_GTEST_PROP(ParametersExec, AHelpersOtherAllowedValueIsOnlyAgainstTheRule, ()) {
  Scene s = random_scene();
  std::vector<std::size_t> puts;
  for (std::size_t i = 0; i < s.plan.size(); ++i) {
    if (s.plan[i].behavior == "Put") puts.push_back(i);
  }
  RC_PRE(!puts.empty());
  const std::size_t at = *rc::gen::elementOf(puts);
  for (auto& a : s.plan[at].arguments) {
    if (a.name == "place") a.value = a.value == "box" ? "shelf" : "box";
  }
  const auto problems = check_arguments(s.model, s.header, s.plan, {});
  RC_ASSERT(kinds(problems) == std::vector{ArgumentProblemKind::against_rule});
  RC_ASSERT(problems[0].step == at);
  RC_ASSERT(problems[0].parameter == "place");
  RC_ASSERT(!problems[0].breaks());
}

RC_GTEST_PROP(ParametersExec, AnotherToyOfTheCategoryForCleanIsOnlyAgainstTheChoice, ()) {
  Scene s = random_scene();
  const std::string chosen = expected_clean(s.world);
  std::vector<std::string> others;
  for (const auto& [name, attributes] : s.world) {
    if (name != chosen && attributes.count("color") && attributes.at("color") != "red") {
      others.push_back(name);
    }
  }
  RC_PRE(!chosen.empty() && !others.empty());
  const std::string other = *rc::gen::elementOf(others);
  for (auto& st : s.plan) {
    if (st.behavior == "Clean") st.arguments[0].value = other;
  }
  const auto problems = check_arguments(s.model, s.header, s.plan, {});
  RC_ASSERT(kinds(problems) == std::vector{ArgumentProblemKind::against_rule});
  RC_ASSERT(problems[0].value == other);
}

RC_GTEST_PROP(ParametersExec, LeavingOneOutIsLeftOut, ()) {
  Scene s = random_scene();
  std::vector<std::size_t> puts;
  for (std::size_t i = 0; i < s.plan.size(); ++i) {
    if (s.plan[i].behavior == "Put") puts.push_back(i);
  }
  RC_PRE(!puts.empty());
  const std::size_t at = *rc::gen::elementOf(puts);
  const std::string toy = value_of(s.plan[at].arguments, "toy");
  s.plan.erase(s.plan.begin() + static_cast<std::ptrdiff_t>(at));
  const auto problems = check_arguments(s.model, s.header, s.plan, {});
  RC_ASSERT(kinds(problems) == std::vector{ArgumentProblemKind::left_out});
  RC_ASSERT(problems[0].value == toy);
  RC_ASSERT(problems[0].step == s.plan.size());
  RC_ASSERT(problems[0].breaks());
}

RC_GTEST_PROP(ParametersExec, AValueOutsideTheCategoryIsOutsideCategory, ()) {
  Scene s = random_scene();
  // Clean a red toy, or something that is no toy.
  std::vector<std::string> outside{"box", "shelf", "chair_1"};
  for (const auto& [name, attributes] : s.world) {
    if (attributes.count("color") && attributes.at("color") == "red")
      outside.push_back(name);
  }
  const std::string value = *rc::gen::elementOf(outside);
  for (auto& st : s.plan) {
    if (st.behavior == "Clean") st.arguments = {argument("toy", value)};
  }
  const auto problems = check_arguments(s.model, s.header, s.plan, {});
  RC_ASSERT(kinds(problems) == std::vector{ArgumentProblemKind::outside_category});
  RC_ASSERT(problems[0].value == value);
  RC_ASSERT(problems[0].breaks());
}

RC_GTEST_PROP(ParametersExec, ANumberOutsideTheRangeIsOutOfRange, ()) {
  Scene s = random_scene();
  const bool below = *rc::gen::arbitrary<bool>();
  const int distance = below ? uniform(0, 8) : uniform(13, 1000);
  const int inside = uniform(8, 13);
  for (auto& st : s.plan) {
    if (st.behavior != "Push") continue;
    st.arguments[1] = argument("distance", std::to_string(distance));
  }
  auto problems = check_arguments(s.model, s.header, s.plan, {});
  RC_ASSERT(kinds(problems) == std::vector{ArgumentProblemKind::out_of_range});
  RC_ASSERT(problems[0].parameter == "distance");
  for (auto& st : s.plan) {
    if (st.behavior == "Push")
      st.arguments[1] = argument("distance", std::to_string(inside));
  }
  RC_ASSERT(check_arguments(s.model, s.header, s.plan, {}).empty());
}

RC_GTEST_PROP(ParametersExec, ChooseBehaviorFollowsTheDecisionList, ()) {
  // Wait when the bread is gone, else Tu when it is not toasted, else Ha,
  // over random candidate sets.
  ParameterModel model = tidy_model();
  model.choices[0].options.push_back("Wait");
  auto& cases = model.choices[0].rule.cases;
  cases.insert(cases.begin(),
               DecisionCase{{test("bread", "present", "false")}, "Wait", 1});
  WorldState world;
  const int bread = uniform(0, 3);  // 0: absent, 1: not toasted, 2: toasted
  world["bread"] = {{"present", bread == 0 ? "false" : "true"},
                    {"toasted", bread == 2 ? "true" : "false"}};
  std::vector<std::string> candidates;
  for (const char* b : {"Tu", "Ha", "Wait", "Clean"}) {
    if (*rc::gen::arbitrary<bool>()) candidates.emplace_back(b);
  }
  const std::string expected = bread == 0 ? "Wait" : bread == 1 ? "Tu" : "Ha";
  auto allowed = [&](const std::string& b) {
    return std::find(candidates.begin(), candidates.end(), b) != candidates.end();
  };
  const auto options = std::count_if(model.choices[0].options.begin(),
                                     model.choices[0].options.end(), allowed);
  const auto chosen = choose_behavior(model, candidates, world);
  if (options < 2 || !allowed(expected)) {
    RC_ASSERT(!chosen.has_value());
  } else {
    RC_ASSERT(chosen == expected);
  }
}

}  // namespace
}  // namespace precon::parameters_exec_test
