// The notation of parameters (issue 36; docs/formats.md, "Parameters"):
// steps with arguments, the state notation, the plain-text and YAML forms of
// demonstrations with states, validate()'s located errors, the inference of
// parameters without a catalogue, and the XES and CSV attributes
// precon:arguments and precon:state. A task without any of them reads and
// writes exactly as before.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include "formats/csv/csv_writer.hpp"
#include "formats/event_log/log_export.hpp"
#include "formats/task_file/plain_demonstrations.hpp"
#include "formats/xes/xes_writer.hpp"
#include "precon/formats/event_log.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/event_log.hpp"
#include "precon/task/task.hpp"
#include "precon/util/error.hpp"

namespace precon {
namespace {

// --- random steps and states -------------------------------------------------

std::string random_name(const char* first_letters) {
  const std::string first(first_letters);
  const std::string rest = "abcxyz019_";
  std::string out(1, first[*rc::gen::inRange<std::size_t>(0, first.size())]);
  const auto length = *rc::gen::inRange<std::size_t>(0, 5);
  for (std::size_t i = 0; i < length; ++i)
    out += rest[*rc::gen::inRange<std::size_t>(0, rest.size())];
  return out;
}

std::string random_number() {
  switch (*rc::gen::inRange(0, 3)) {
    case 0:
      return std::to_string(*rc::gen::inRange(0, 200));
    case 1:
      return std::to_string(*rc::gen::inRange(0, 20)) + "." +
             std::to_string(*rc::gen::inRange(1, 10));
    default:
      return std::to_string(*rc::gen::inRange(1, 9)) + "/" +
             std::to_string(*rc::gen::inRange(2, 9));
  }
}

Amount random_amount() {
  return Amount(*rc::gen::inRange<std::int64_t>(1, 12), *rc::gen::inRange<std::int64_t>(1, 5));
}

Step random_step() {
  Step step;
  step.behavior = random_name("BCFPSabc");
  step.amount = random_amount();
  const auto count = *rc::gen::inRange<std::size_t>(0, 4);
  for (std::size_t i = 0; i < count; ++i) {
    Argument argument;
    argument.name = random_name("pqrt") + std::to_string(i);  // distinct names
    argument.value = *rc::gen::arbitrary<bool>() ? random_name("bcot") : random_number();
    step.arguments.push_back(argument);
  }
  return step;
}

std::vector<ObjectState> random_state() {
  std::vector<ObjectState> out;
  const auto count = *rc::gen::inRange<std::size_t>(1, 4);
  for (std::size_t i = 0; i < count; ++i) {
    ObjectState object;
    object.object = random_name("bot") + "_" + std::to_string(i);  // distinct
    const auto attributes = *rc::gen::inRange<std::size_t>(0, 3);
    for (std::size_t a = 0; a < attributes; ++a) {
      const std::string value =
          *rc::gen::arbitrary<bool>() ? random_name("tfbe") : random_number();
      object.attributes[random_name("ecdi")] = value;
    }
    out.push_back(object);
  }
  return out;
}

bool same_states(const std::vector<ObjectState>& a, const std::vector<ObjectState>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].object != b[i].object || a[i].attributes != b[i].attributes) return false;
  }
  return true;
}

bool same_step_states(const std::vector<StepState>& a, const std::vector<StepState>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].step != b[i].step || !same_states(a[i].objects, b[i].objects)) return false;
  }
  return true;
}

// --- the step notation ---------------------------------------------------------

RC_GTEST_PROP(ParametersFormat, StepsReadBackWhatIsWritten, ()) {
  std::vector<Step> steps;
  const auto count = *rc::gen::inRange<std::size_t>(1, 5);
  for (std::size_t i = 0; i < count; ++i) steps.push_back(random_step());
  const std::string text = format_steps(steps);
  RC_ASSERT(parse_steps(text) == steps);
}

RC_GTEST_PROP(ParametersFormat, StepWithoutArgumentsIsWrittenAsBefore, ()) {
  Step step;
  step.behavior = random_name("BCF");
  step.amount = random_amount();
  RC_ASSERT(format_step(step) == format_step(step.behavior, step.amount));
  RC_ASSERT(format_step(step) == step.behavior + "(" + step.amount.to_string() + ")");
}

RC_GTEST_PROP(ParametersFormat, StatesReadBackWhatIsWritten, ()) {
  const std::vector<ObjectState> state = random_state();
  RC_ASSERT(same_states(parse_state(format_state(state)), state));
}

// A state's items in any order, apart by any blanks (docs/formats.md, "The
// state notation"): each object once, in the order it is first named, with
// every attribute any of its items gives. The reader reserves room by the
// spaces and looks at the last object first: neither may change what it
// reads when an object's items are not side by side or not one space apart.
RC_GTEST_PROP(ParametersFormat, StateItemsInAnyOrderAndSpacingReadAsTheirObjects, ()) {
  const std::vector<ObjectState> objects = random_state();
  std::vector<std::string> items;
  for (const auto& object : objects) {
    if (object.attributes.empty() || *rc::gen::arbitrary<bool>())
      items.push_back(object.object);  // named bare, as well as by its attributes
    for (const auto& [key, value] : object.attributes)
      items.push_back(object.object + "." + key + "=" + value);
  }
  const auto order = *rc::gen::container<std::vector<std::size_t>>(
      items.size(), rc::gen::arbitrary<std::size_t>());
  for (std::size_t i = items.size(); i > 1; --i)
    std::swap(items[i - 1], items[order[i - 1] % i]);
  std::string text;
  for (const auto& item : items) {
    text += *rc::gen::element<std::string>(" ", "  ", "\t", " \t ", "\n");
    text += item;
  }
  // The oracle: the items read one by one, from the notation's definition.
  std::vector<ObjectState> expected;
  for (const auto& item : items) {
    const std::size_t dot = item.find('.');
    const std::string name = item.substr(0, dot);
    auto it = std::find_if(expected.begin(), expected.end(),
                           [&](const ObjectState& o) { return o.object == name; });
    if (it == expected.end()) it = expected.insert(expected.end(), ObjectState{name});
    if (dot == std::string::npos) continue;
    const std::size_t equals = item.find('=', dot);
    it->attributes[item.substr(dot + 1, equals - dot - 1)] = item.substr(equals + 1);
  }
  RC_ASSERT(same_states(parse_state(text), expected));
}

// A state told on its own (serve's observe, Python's observe): with its
// brackets or without them, the same objects (docs/formats.md).
RC_GTEST_PROP(ParametersFormat, ToldStatesReadTheSameWithOrWithoutBrackets, ()) {
  const std::vector<ObjectState> state = random_state();
  const std::string text = format_state(state);
  const std::string pad(*rc::gen::inRange<std::size_t>(0, 3), ' ');
  RC_ASSERT(same_states(parse_told_state(text), state));
  RC_ASSERT(same_states(parse_told_state(pad + "[" + text + "]" + pad), state));
}

RC_GTEST_PROP(ParametersFormat, DemonstrationsWithStatesReadBack, ()) {
  Demonstration demo;
  const auto count = *rc::gen::inRange<std::size_t>(1, 5);
  for (std::size_t i = 0; i < count; ++i) {
    if (*rc::gen::arbitrary<bool>())
      demo.states.push_back(StepState{i, random_state(), {}});
    demo.steps.push_back(random_step());
  }
  const Demonstration back = parse_demonstration(format_demonstration(demo));
  RC_ASSERT(back.steps == demo.steps);
  RC_ASSERT(same_step_states(back.states, demo.states));
}

TEST(ParametersFormat, ArgumentsAsTheDesignWritesThem) {
  const std::vector<Step> steps =
      parse_steps("B B(2) B(toy=blue_toy) B(2, toy=blue_toy, distance=10) C( 1/2 ,x = y )");
  ASSERT_EQ(steps.size(), 5u);
  EXPECT_TRUE(steps[0].arguments.empty());
  EXPECT_EQ(steps[1].amount, Amount(2));
  ASSERT_EQ(steps[2].arguments.size(), 1u);
  EXPECT_EQ(steps[2].amount, Amount(1));
  EXPECT_EQ(steps[2].arguments[0].name, "toy");
  EXPECT_EQ(steps[2].arguments[0].value, "blue_toy");
  ASSERT_EQ(steps[3].arguments.size(), 2u);
  EXPECT_EQ(steps[3].arguments[1].name, "distance");
  EXPECT_EQ(steps[3].arguments[1].value, "10");
  EXPECT_EQ(steps[4].amount, Amount(1, 2));
  EXPECT_EQ(format_steps(steps),
            "B(1) B(2) B(1, toy=blue_toy) B(2, toy=blue_toy, distance=10) C(0.5, x=y)");
  EXPECT_EQ(format_arguments(steps[3].arguments), "toy=blue_toy, distance=10");
  EXPECT_EQ(parse_arguments(" toy=blue_toy ,distance=10"), steps[3].arguments);
  EXPECT_TRUE(parse_arguments("  ").empty());
}

TEST(ParametersFormat, ArgumentsAreLocated) {
  const Location start{"t.txt", 3, 1};
  const std::vector<Step> steps = parse_steps("A Put(1, toy=t1,  place=box)", start);
  EXPECT_EQ(steps[1].arguments[0].where.column, 10);
  EXPECT_EQ(steps[1].arguments[1].where.column, 19);
}

// The error of `text` as a step list: "LINE:COLUMN: message".
std::string step_error(const std::string& text) {
  try {
    (void)parse_steps(text, Location{"", 1, 1});
  } catch (const InputError& e) {
    return std::to_string(e.where().line) + ":" + std::to_string(e.where().column) + ": " +
           e.message();
  }
  return "no error";
}

TEST(ParametersFormat, BadArgumentsAreLocatedErrors) {
  EXPECT_EQ(step_error("F(toy=)"), "1:7: expected a value after 'toy=', found ')'");
  EXPECT_EQ(step_error("F(1, toy)"),
            "1:6: expected an argument NAME=VALUE such as toy=blue_toy, found 'toy'");
  EXPECT_EQ(step_error("F(1,)"), "1:5: expected an argument such as toy=blue_toy, found ')'");
  EXPECT_EQ(step_error("F(2toy=a)"),
            "1:3: invalid parameter name '2toy': expected a letter, then letters, digits or '_'");
  EXPECT_EQ(step_error("F(toy=a.b)"),
            "1:7: invalid value 'a.b' for 'toy': expected an object's name (a letter, then "
            "letters, digits or '_') or a number (10, 0.5, 1/2)");
  EXPECT_EQ(step_error("F(toy=a b)"), "1:9: expected ',' or ')' after the argument, found 'b'");
  EXPECT_EQ(step_error("F(toy=a"), "1:8: expected ',' or ')' after the argument, found the end of the line");
}

TEST(ParametersFormat, TodaysNotationAndErrorsAreUnchanged) {
  EXPECT_EQ(format_steps(parse_steps("F(2) Sa(1) St St (1/4)")), "F(2) Sa(1) St(1) St(0.25)");
  EXPECT_EQ(step_error("F()"), "1:3: expected an amount between the parentheses");
  EXPECT_EQ(step_error("F(2"), "1:4: expected ')' to close the amount, found the end of the line");
  EXPECT_EQ(step_error("F(2 3)"), "1:5: expected ')' to close the amount, found '3'");
  EXPECT_EQ(step_error("F(x)"),
            "1:3: invalid amount 'x': expected a decimal (0.5) or a fraction (1/4)");
  EXPECT_EQ(step_error("F(0)"), "1:3: amount must be greater than 0, got '0'");
}

// --- the state notation ----------------------------------------------------------

TEST(ParametersFormat, StateNotation) {
  const auto state = parse_state("t1 t2 box.open=true bowl_2.empty=false box.in=shelf");
  ASSERT_EQ(state.size(), 4u);
  EXPECT_EQ(state[0].object, "t1");
  EXPECT_TRUE(state[0].attributes.empty());
  EXPECT_EQ(state[2].object, "box");
  EXPECT_EQ(state[2].attributes, (Attributes{{"in", "shelf"}, {"open", "true"}}));
  EXPECT_EQ(format_state(state), "t1 t2 box.in=shelf box.open=true bowl_2.empty=false");
}

std::string state_error(const std::string& text) {
  try {
    (void)parse_state(text, Location{"", 1, 1});
  } catch (const InputError& e) {
    return std::to_string(e.where().column) + ": " + e.message();
  }
  return "no error";
}

std::string told_error(const std::string& text) {
  try {
    (void)parse_told_state(text, Location{"", 1, 1});
  } catch (const InputError& e) {
    return std::to_string(e.where().column) + ": " + e.message();
  }
  return "no error";
}

TEST(ParametersFormat, ToldStatesAreLocatedInTheirText) {
  // An item's column counts the '[' before it (and the spaces before that).
  EXPECT_EQ(told_error("  [t1 2x]"), state_error("   t1 2x"));
  EXPECT_EQ(told_error("[t1 2x]"), "5: expected an object's name (a letter, then letters, "
                                   "digits or '_') in the state, found '2'");
  EXPECT_EQ(told_error("[t1 box.open=true"), "0: expected the state to end with ']'");
  EXPECT_EQ(told_error("[t1] t2"), "0: expected the state to end with ']'");
  EXPECT_EQ(told_error("t1 box.open=true"), "no error");
}

TEST(ParametersFormat, BadStatesAreLocatedErrors) {
  EXPECT_EQ(state_error("t1 2x"),
            "4: expected an object's name (a letter, then letters, digits or '_') in the "
            "state, found '2'");
  EXPECT_EQ(state_error("box.open"), "9: expected '=' and a value after 'box.open'");
  EXPECT_EQ(state_error("box.=1"), "5: expected an attribute's name after 'box.'");
  EXPECT_EQ(state_error("box:open"),
            "4: expected '.' and an attribute (box.ATTR=VALUE) or a space after the object's "
            "name, found ':'");
  EXPECT_EQ(state_error("box.open=a=b"),
            "10: invalid value 'a=b' for box.open: expected letters, digits or '_ . / + -' "
            "(true, blue, 0.4, box)");
  EXPECT_EQ(state_error("box.open=1 box.open=2"), "12: box.open is given twice in one state");
}

// --- the plain-text form -----------------------------------------------------------

TEST(ParametersFormat, PlainTextWithStates) {
  const Task task = parse_task_text(
      "[t1 t2 box shelf] Put(toy=t1, place=box) [box.full=true] Put(toy=t2, place=shelf)\n"
      "Put(toy=t2, place=box)\n",
      "t.txt");
  ASSERT_EQ(task.demonstrations.size(), 2u);
  const Demonstration& demo = task.demonstrations[0];
  ASSERT_EQ(demo.states.size(), 2u);
  EXPECT_EQ(demo.states[0].step, 0u);
  EXPECT_EQ(demo.states[0].objects.size(), 4u);
  EXPECT_EQ(demo.states[1].step, 1u);
  EXPECT_EQ(demo.states[1].where.column, 42);
  EXPECT_EQ(demo.states[1].objects[0].attributes.at("full"), "true");
  EXPECT_EQ(demo.steps[1].arguments[1].value, "shelf");
  // Without a catalogue, the parameters are inferred: objects here.
  const BehaviorSpec* put = task.catalogue.find("Put");
  ASSERT_NE(put, nullptr);
  ASSERT_EQ(put->parameters.size(), 2u);
  EXPECT_EQ(put->parameters[0].name, "toy");
  EXPECT_EQ(put->parameters[0].kind, ParameterKind::object);
  EXPECT_EQ(put->parameters[1].name, "place");
}

std::string text_error(const std::string& text) {
  try {
    (void)parse_task_text(text, "t.txt");
  } catch (const InputError& e) {
    return e.where().to_string() + ": " + e.message();
  }
  return "no error";
}

TEST(ParametersFormat, BadStatesInTextAreLocated) {
  EXPECT_EQ(text_error("A [t1] [t2] B\n"),
            "t.txt:1:8: two states before one step: write them as one [...]");
  EXPECT_EQ(text_error("A [t1 B\n"), "t.txt:1:3: expected ']' to close the state opened here");
  EXPECT_EQ(text_error("A [t1]B\n"), "t.txt:1:7: expected a space after the state's ']', found 'B'");
  EXPECT_EQ(text_error("A\n[t1]\n"), "t.txt:2:1: a demonstration with states and no step");
  // A state after the last step is the one after it.
  const Task task = parse_task_text("A [t1.done=true]\n", "t.txt");
  EXPECT_EQ(task.demonstrations[0].states[0].step, 1u);
  EXPECT_EQ(format_demonstration(task.demonstrations[0]), "A(1) [t1.done=true]");
}

TEST(ParametersFormat, InferredNumbersAndObjects) {
  const Task task =
      parse_task_text("Push(chair=c1, distance=10)\nPush(chair=c2, distance=1/2)\n", "t.txt");
  const BehaviorSpec* push = task.catalogue.find("Push");
  ASSERT_EQ(push->parameters.size(), 2u);
  EXPECT_EQ(push->parameters[0].kind, ParameterKind::object);
  EXPECT_EQ(push->parameters[1].kind, ParameterKind::number);
  EXPECT_EQ(task.demonstrations[1].steps[0].arguments[1].number, Amount(1, 2));
  EXPECT_FALSE(task.demonstrations[1].steps[0].arguments[0].number.has_value());
  // A parameter given a name once and a number once is an object's, and the
  // number is then the wrong kind.
  try {
    (void)parse_task_text("Push(chair=c1)\nPush(chair=3)\n", "t.txt");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().to_string(), "t.txt:2:6");
    EXPECT_EQ(e.message(), "Push's chair is an object, got the number '3'");
  }
}

TEST(ParametersFormat, LoggedTextKeepsArgumentsAndStates) {
  const std::string text =
      "# a comment\n[t1 box] Put(toy=t1, place=box) F(2)\nF(2) Put(toy=t1, place=box)\n";
  const LoggedTask logged = parse_logged_text(text, "t.txt");
  const Task task = task_of(logged);
  const Task full = parse_task_text(text, "t.txt");
  ASSERT_EQ(task.demonstrations.size(), full.demonstrations.size());
  for (std::size_t d = 0; d < full.demonstrations.size(); ++d) {
    EXPECT_EQ(task.demonstrations[d].steps, full.demonstrations[d].steps);
    EXPECT_TRUE(same_step_states(task.demonstrations[d].states, full.demonstrations[d].states));
  }
  EXPECT_EQ(logged.parameters.arguments.size(), 2u);
  EXPECT_EQ(logged.parameters.arguments[1].demonstration, 1u);
  EXPECT_EQ(logged.parameters.arguments[1].step, 1u);
  EXPECT_EQ(logged.header.catalogue.find("Put")->parameters.size(), 2u);
}

TEST(ParametersFormat, ATaskWithoutParametersReadsAsBefore) {
  const std::string text = "F(2) Sa(1) St St (1/4)\nF Sa\n";
  const LoggedTask logged = parse_logged_text(text, "t.txt");
  EXPECT_TRUE(logged.parameters.empty());
  const Task task = parse_task_text(text, "t.txt");
  for (const auto& demo : task.demonstrations) {
    EXPECT_TRUE(demo.states.empty());
    for (const auto& step : demo.steps) EXPECT_TRUE(step.arguments.empty());
  }
  for (const auto& spec : task.catalogue.behaviors()) EXPECT_TRUE(spec.parameters.empty());
  EXPECT_TRUE(task.objects.empty());
  EXPECT_EQ(format_steps(task.demonstrations[0].steps), "F(2) Sa(1) St(1) St(0.25)");
  EXPECT_EQ(format_demonstration(task.demonstrations[0]), "F(2) Sa(1) St(1) St(0.25)");
  const Task yaml = parse_task_yaml(
      "behaviors:\n  F: {amounts: [1, 2]}\n  S:\ndemonstrations:\n  - F(2) S\n  - S F\n",
      "t.yaml");
  EXPECT_TRUE(yaml.objects.empty());
  EXPECT_TRUE(yaml.catalogue.find("F")->parameters.empty());
  EXPECT_TRUE(parse_logged_yaml("demonstrations:\n  - F(2) S\n", "t.yaml").parameters.empty());
}

// --- YAML ---------------------------------------------------------------------------

const char* const kYaml = R"yaml(behaviors:
  Clean: {name: Clean up, parameters: {toy: object}}
  Put:   {parameters: {toy: {object: {kind: toy}}, place: object}}
  Push:  {parameters: {chair: object, distance: {number: cm}}}
  Take:  {parameters: {bowl: object}}
  Fill:  {parameters: {bowl: object}}
objects:
  blue_toy: {kind: toy, color: blue}
  t1: {kind: toy}
  t2: {kind: toy}
  box: {kind: container}
  shelf:
  chair_1: {kind: chair}
  bowl_1: {kind: bowl}
  bowl_2: {kind: bowl}
demonstrations:
  - Clean(toy=blue_toy) Push(chair=chair_1, distance=10)
  - "[t1 t2 box shelf] Put(toy=t1, place=box) Put(toy=t2, place=shelf)"
  - steps: Take(bowl=bowl_2) Fill(bowl=bowl_2)
    state: {bowl_1: {empty: false}, bowl_2: {empty: true}}
  - steps:
      - Take(bowl=bowl_1)
      - {step: Fill(bowl=bowl_1), state: {bowl_1: {empty: true}}}
  - steps: [Take(bowl=bowl_2)]
    state: "bowl_1 bowl_2.empty=true"
)yaml";

TEST(ParametersFormat, YamlForms) {
  const Task task = parse_task_yaml(kYaml, "t.yaml");
  ASSERT_EQ(task.objects.size(), 8u);
  EXPECT_EQ(task.objects[0].name, "blue_toy");
  EXPECT_EQ(task.objects[0].attributes.at("color"), "blue");
  EXPECT_TRUE(task.objects[4].attributes.empty());
  const BehaviorSpec* put = task.catalogue.find("Put");
  ASSERT_EQ(put->parameters.size(), 2u);
  EXPECT_EQ(put->parameters[0].category, (Attributes{{"kind", "toy"}}));
  const BehaviorSpec* push = task.catalogue.find("Push");
  EXPECT_EQ(push->parameters[1].kind, ParameterKind::number);
  EXPECT_EQ(push->parameters[1].unit, "cm");
  EXPECT_EQ(task.catalogue.find("Clean")->name, "Clean up");
  const auto& demos = task.demonstrations;
  ASSERT_EQ(demos.size(), 5u);
  EXPECT_EQ(demos[0].steps[1].arguments[1].number, Amount(10));
  EXPECT_EQ(demos[1].states.size(), 1u);
  EXPECT_EQ(demos[1].states[0].objects.size(), 4u);
  ASSERT_EQ(demos[2].states.size(), 1u);
  EXPECT_EQ(demos[2].states[0].step, 0u);
  EXPECT_EQ(demos[2].states[0].objects[1].attributes.at("empty"), "true");
  EXPECT_EQ(demos[2].states[0].where.line, 20);
  ASSERT_EQ(demos[3].states.size(), 1u);
  EXPECT_EQ(demos[3].states[0].step, 1u);
  EXPECT_EQ(demos[3].steps[1].arguments[0].value, "bowl_1");
  EXPECT_EQ(demos[3].steps[1].where.line, 23);
  EXPECT_EQ(demos[4].states[0].objects.size(), 2u);
  // The event-log form of the same file keeps them.
  const Task logged = task_of(parse_logged_yaml(kYaml, "t.yaml"));
  ASSERT_EQ(logged.demonstrations.size(), demos.size());
  for (std::size_t d = 0; d < demos.size(); ++d) {
    EXPECT_EQ(logged.demonstrations[d].steps, demos[d].steps);
    EXPECT_TRUE(same_step_states(logged.demonstrations[d].states, demos[d].states));
  }
}

// The error of the YAML task kYaml with `from` replaced by `to`.
std::string yaml_error(const std::string& from, const std::string& to) {
  std::string text = kYaml;
  const std::size_t at = text.find(from);
  if (at == std::string::npos) return "no such text: " + from;
  text.replace(at, from.size(), to);
  try {
    (void)parse_task_yaml(text, "t.yaml");
  } catch (const InputError& e) {
    return e.where().to_string() + ": " + e.message();
  }
  return "no error";
}

TEST(ParametersFormat, ValidationErrorsAreLocated) {
  // An argument the behavior does not declare.
  EXPECT_EQ(yaml_error("Clean(toy=blue_toy)", "Clean(toy=blue_toy, colour=blue)"),
            "t.yaml:17:25: behavior 'Clean' has no parameter 'colour' (its parameters: toy)");
  // A declared parameter left out.
  EXPECT_EQ(yaml_error("Push(chair=chair_1, distance=10)", "Push(chair=chair_1)"),
            "t.yaml:17:25: Push leaves out its parameter 'distance' (every step of Push "
            "gives chair, distance)");
  // A name given twice.
  EXPECT_EQ(yaml_error("Clean(toy=blue_toy)", "Clean(toy=blue_toy, toy=t1)"),
            "t.yaml:17:25: argument 'toy' is given twice");
  // An object that is not declared.
  EXPECT_EQ(yaml_error("Clean(toy=blue_toy)", "Clean(toy=blue_tay)"),
            "t.yaml:17:11: unknown object 'blue_tay' (the task's objects: blue_toy, t1, t2, "
            "box, shelf, chair_1, bowl_1, bowl_2)");
  // The wrong kind, both ways.
  EXPECT_EQ(yaml_error("distance=10", "distance=chair_1"),
            "t.yaml:17:45: Push's distance is a number (cm), got 'chair_1'");
  EXPECT_EQ(yaml_error("Clean(toy=blue_toy)", "Clean(toy=2)"),
            "t.yaml:17:11: Clean's toy is an object, got the number '2'");
  // An object outside the parameter's category.
  EXPECT_EQ(yaml_error("Put(toy=t1, place=box)", "Put(toy=box, place=box)"),
            "t.yaml:18:28: box is not kind: toy (Put's toy is an object with kind: toy)");
  // A state naming an undeclared object: in brackets, in a mapping, in text.
  EXPECT_EQ(yaml_error("[t1 t2 box shelf]", "[t1 t2 bax shelf]"),
            "t.yaml:18:13: unknown object 'bax' in the state (the task's objects: blue_toy, t1, "
            "t2, box, shelf, chair_1, bowl_1, bowl_2)");
  EXPECT_EQ(yaml_error("state: {bowl_1: {empty: true}}", "state: {bowl_3: {empty: true}}"),
            "t.yaml:23:43: unknown object 'bowl_3' in the state (the task's objects: blue_toy, "
            "t1, t2, box, shelf, chair_1, bowl_1, bowl_2)");
  // A bad attribute value, in a state and in an object.
  EXPECT_EQ(yaml_error("{empty: false}", "{empty: \"not sure\"}"),
            "t.yaml:20:29: invalid value 'not sure' for 'empty': expected letters, digits or "
            "'_ . / + -' (true, blue, 0.4, box)");
  EXPECT_EQ(yaml_error("color: blue", "color: [blue]"),
            "t.yaml:8:32: expected the value of 'color' as a single value");
  // Bad declarations.
  EXPECT_EQ(yaml_error("place: object", "place: thing"),
            "t.yaml:3:59: expected Put's parameter 'place' as object, {object: {kind: toy}}, "
            "number or {number: cm}");
  EXPECT_EQ(yaml_error("steps: [Take(bowl=bowl_2)]", "stepz: [Take(bowl=bowl_2)]"),
            "t.yaml:24:5: unknown key 'stepz' in a demonstration (expected steps and state)");
  EXPECT_EQ(yaml_error("  - steps:\n      - Take(bowl=bowl_1)",
                       "  - state: {bowl_1: {empty: true}}\n    steps:\n"
                       "      - {step: Take(bowl=bowl_1), state: bowl_1}"),
            "t.yaml:21:12: two states before step 1: the demonstration's state and the first "
            "step's");
  EXPECT_EQ(yaml_error("state: \"bowl_1 bowl_2.empty=true\"", "state: \"bowl_1 bowl_2.empty\""),
            "t.yaml:25:32: expected '=' and a value after 'bowl_2.empty'");
}

TEST(ParametersFormat, PlainYamlListWithArgumentsIsReadFastAndTheSame) {
  const std::string text =
      "objects:\n  t1: {kind: toy}\n  t2: {kind: toy}\n  box:\n  shelf:\n"
      "demonstrations:\n"
      "  - Put(toy=t1, place=box) [box.full=true] Put(toy=t2, place=shelf)\n"
      "  - Put(2, toy=t2, place=box)\n";
  ASSERT_TRUE(detail::split_plain_demonstrations(text).has_value());
  const Task fast = parse_task_yaml(text, "t.yaml");
  const Task tree = detail::parse_task_yaml_tree(text, "t.yaml");
  const Task logged = task_of(parse_logged_yaml(text, "t.yaml"));
  ASSERT_EQ(fast.demonstrations.size(), 2u);
  for (const Task* other : {&tree, &logged}) {
    ASSERT_EQ(other->demonstrations.size(), fast.demonstrations.size());
    for (std::size_t d = 0; d < fast.demonstrations.size(); ++d) {
      EXPECT_EQ(other->demonstrations[d].steps, fast.demonstrations[d].steps);
      EXPECT_TRUE(same_step_states(other->demonstrations[d].states,
                                   fast.demonstrations[d].states));
    }
  }
  EXPECT_EQ(fast.demonstrations[0].states[0].step, 1u);
  EXPECT_EQ(fast.demonstrations[1].steps[0].arguments[1].where.to_string(), "t.yaml:8:20");
  // An undeclared object in the fast path: the same located error.
  std::string bad = text;
  bad.replace(bad.find("place=shelf"), 11, "place=shelve");
  try {
    (void)parse_logged_yaml(bad, "t.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().to_string(), "t.yaml:7:56");
    EXPECT_EQ(e.message(), "unknown object 'shelve' (the task's objects: t1, t2, box, shelf)");
  }
}

TEST(ParametersFormat, ValidateStepChecksArguments) {
  const Task task = parse_task_yaml(kYaml, "t.yaml");
  EXPECT_FALSE(validate_step(task, parse_step("Clean(toy=t1)")).has_value());
  // A step given later may leave a parameter out: execution chooses it.
  EXPECT_FALSE(validate_step(task, parse_step("Clean")).has_value());
  EXPECT_THROW((void)validate_step(task, parse_step("Clean(toy=t1, colour=blue)")),
               InputError);
  EXPECT_THROW((void)validate_step(task, parse_step("Clean(toy=nothing)")), InputError);
  EXPECT_THROW((void)validate_step(task, parse_step("Put(toy=box, place=box)")), InputError);
  const Task inferred = parse_task_text("Push(chair=c1, distance=10)\n", "t.txt");
  EXPECT_THROW((void)validate_step(inferred, parse_step("Push(chair=3, distance=10)")),
               InputError);
  EXPECT_FALSE(validate_step(inferred, parse_step("Push(chair=c2)")).has_value());
}

TEST(ParametersFormat, ToldWriterKeepsTheParametersKeys) {
  ToldFacts told;
  told.required.push_back(ToldName{"Clean", {}});
  const std::string written = with_told_facts(kYaml, told, "t.yaml");
  EXPECT_EQ(written.substr(0, std::string(kYaml).size()), kYaml);
  const Task before = parse_task_yaml(kYaml, "t.yaml");
  const Task after = parse_task_yaml(written, "t.yaml");
  EXPECT_EQ(after.told.required.size(), 1u);
  ASSERT_EQ(after.objects.size(), before.objects.size());
  ASSERT_EQ(after.demonstrations.size(), before.demonstrations.size());
  for (std::size_t d = 0; d < before.demonstrations.size(); ++d) {
    EXPECT_EQ(after.demonstrations[d].steps, before.demonstrations[d].steps);
    EXPECT_TRUE(same_step_states(after.demonstrations[d].states,
                                 before.demonstrations[d].states));
  }
  EXPECT_EQ(after.catalogue.find("Put")->parameters[0].category,
            before.catalogue.find("Put")->parameters[0].category);
}

// --- XES and CSV ----------------------------------------------------------------------

const char* const kLoggedText =
    "[t1 box.open=true] Put(toy=t1, place=box) F(2) Push(chair=c1, distance=1/2)\n"
    "F(2) [box.open=false] Put(toy=t2, place=shelf)\n"
    "F F(2)\n";

Task exported_and_read(LogFormat format) {
  const LoggedTask logged = parse_logged_text(kLoggedText, "t.txt");
  const Model model = Model::learn(logged);
  std::ostringstream out;
  write_demonstrations_log(model, format, out, logged.parameters);
  LogReadOptions options;
  options.amount_key = "amount";
  options.amount_column = "amount";
  const bool xes = format == LogFormat::xes;
  const LoggedTask back = parse_event_log(out.str(), xes ? "t.xes" : "t.csv",
                                          xes ? InputFormat::xes : InputFormat::csv, options);
  return task_of(back);
}

void expect_same_demonstrations(const Task& read, const Task& original) {
  ASSERT_EQ(read.demonstrations.size(), original.demonstrations.size());
  for (std::size_t d = 0; d < original.demonstrations.size(); ++d) {
    EXPECT_EQ(read.demonstrations[d].steps, original.demonstrations[d].steps) << d;
    EXPECT_TRUE(same_step_states(read.demonstrations[d].states,
                                 original.demonstrations[d].states))
        << d;
  }
}

TEST(ParametersFormat, XesKeepsArgumentsAndStates) {
  const Task original = parse_task_text(kLoggedText, "t.txt");
  const Task read = exported_and_read(LogFormat::xes);
  expect_same_demonstrations(read, original);
  EXPECT_EQ(read.catalogue.find("Push")->parameters[1].kind, ParameterKind::number);
  EXPECT_EQ(read.demonstrations[0].steps[2].arguments[1].number, Amount(1, 2));
}

TEST(ParametersFormat, CsvKeepsArgumentsAndStates) {
  const Task original = parse_task_text(kLoggedText, "t.txt");
  expect_same_demonstrations(exported_and_read(LogFormat::csv), original);
}

// A random task text whose arguments validate without a catalogue: `toy`
// and `place` are always objects, `n` always a number.
std::string random_logged_text() {
  std::string text;
  const auto demonstrations = *rc::gen::inRange(1, 4);
  for (int d = 0; d < demonstrations; ++d) {
    Demonstration demo;
    const auto steps = *rc::gen::inRange<std::size_t>(1, 5);
    for (std::size_t i = 0; i < steps; ++i) {
      if (*rc::gen::arbitrary<bool>()) demo.states.push_back(StepState{i, random_state(), {}});
      Step step;
      step.behavior = *rc::gen::element<std::string>("A", "Bb", "C");
      step.amount = random_amount();
      for (const char* name : {"toy", "n", "place"}) {
        if (*rc::gen::arbitrary<bool>()) continue;
        const bool number = std::string(name) == "n";
        step.arguments.push_back(
            Argument{name, number ? random_number() : random_name("bcot"), std::nullopt, {}});
      }
      demo.steps.push_back(step);
    }
    text += format_demonstration(demo) + "\n";
  }
  return text;
}

RC_GTEST_PROP(ParametersFormat, LogsReadBackTheirArgumentsAndStates, ()) {
  const std::string text = random_logged_text();
  const Task original = parse_task_text(text, "t.txt");
  const LoggedTask logged = parse_logged_text(text, "t.txt");
  const Model model = Model::learn(logged);
  for (LogFormat format : {LogFormat::xes, LogFormat::csv}) {
    std::ostringstream out;
    write_demonstrations_log(model, format, out, logged.parameters);
    LogReadOptions options;
    options.amount_key = "amount";
    options.amount_column = "amount";
    const bool xes = format == LogFormat::xes;
    const Task back = task_of(parse_event_log(out.str(), xes ? "t.xes" : "t.csv",
                                              xes ? InputFormat::xes : InputFormat::csv,
                                              options));
    RC_ASSERT(back.demonstrations.size() == original.demonstrations.size());
    for (std::size_t d = 0; d < original.demonstrations.size(); ++d) {
      RC_ASSERT(back.demonstrations[d].steps == original.demonstrations[d].steps);
      RC_ASSERT(same_step_states(back.demonstrations[d].states,
                                 original.demonstrations[d].states));
    }
  }
}

TEST(ParametersFormat, LogAttributesAreWrittenOnlyWhenThereAreSome) {
  const LoggedTask plain = parse_logged_text("F(2) S\nS F\n", "t.txt");
  const Model model = Model::learn(plain);
  for (LogFormat format : {LogFormat::xes, LogFormat::csv}) {
    std::ostringstream with, without;
    write_demonstrations_log(model, format, with, plain.parameters);
    write_demonstrations_log(model, format, without);
    EXPECT_EQ(with.str(), without.str());
    EXPECT_EQ(with.str(), demonstrations_log(model, format));
    EXPECT_EQ(with.str().find("precon:arguments"), std::string::npos);
    EXPECT_EQ(with.str().find("precon:state"), std::string::npos);
  }
  detail::LogEvent event{"Put", Amount(1), "", false, "Put", false,
                         "toy=t1, place=box", "t1 box.open=true"};
  const std::string xes = detail::xes_event(event);
  EXPECT_NE(xes.find("<string key=\"precon:arguments\" value=\"toy=t1, place=box\"/>"),
            std::string::npos);
  EXPECT_NE(xes.find("<string key=\"precon:state\" value=\"t1 box.open=true\"/>"),
            std::string::npos);
  detail::LogColumns columns;
  columns.arguments = columns.state = true;
  EXPECT_EQ(detail::csv_header(columns),
            "case:concept:name,concept:name,amount,precon:arguments,precon:state\n");
  EXPECT_EQ(detail::csv_row(event, columns), ",Put,1,\"toy=t1, place=box\",t1 box.open=true\n");
}

TEST(ParametersFormat, CsvRowsOutOfOrderKeepTheirArgumentsAndStates) {
  // Case b before case a, and rows out of time order: the rows are kept and
  // sorted, each with its own arguments and state.
  const std::string csv =
      "case:concept:name,concept:name,time:timestamp,precon:arguments,precon:state\n"
      "b,Put,2024-01-01T10:02:00Z,\"toy=t2, place=box\",\n"
      "a,Put,2024-01-01T10:01:00Z,toy=t1,t1 box.open=true\n"
      "b,Take,2024-01-01T10:01:00Z,,t2\n"
      "a,Take,2024-01-01T10:00:00Z,,\n";
  const Task task = task_of(parse_event_log(csv, "t.csv", InputFormat::csv, LogReadOptions{}));
  ASSERT_EQ(task.demonstrations.size(), 2u);
  EXPECT_EQ(format_demonstration(task.demonstrations[0]),
            "Take(1) [t1 box.open=true] Put(1, toy=t1)");
  EXPECT_EQ(format_demonstration(task.demonstrations[1]),
            "[t2] Take(1) Put(1, toy=t2, place=box)");
}

TEST(ParametersFormat, BadLogAttributesAreLocated) {
  const std::string csv =
      "case:concept:name,concept:name,precon:arguments\n1,Put,toy=\n1,Put,toy=t1\n";
  try {
    (void)parse_event_log(csv, "t.csv", InputFormat::csv, LogReadOptions{});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().to_string(), "t.csv:2:11");
    EXPECT_EQ(e.message(), "expected a value after 'toy=', found the end of the line");
  }
  const std::string xes =
      "<log><trace><event><string key=\"concept:name\" value=\"Put\"/>"
      "<string key=\"precon:state\" value=\"box.open\"/></event></trace></log>";
  try {
    (void)parse_event_log(xes, "t.xes", InputFormat::xes, LogReadOptions{});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 1);
    EXPECT_EQ(e.message(), "precon:state: expected '=' and a value after 'box.open'");
  }
}

}  // namespace
}  // namespace precon
