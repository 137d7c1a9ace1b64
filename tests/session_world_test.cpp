// Sessions with a world and arguments (issue 36, item 4; docs/parameters.md,
// "Sessions with a world"): a Session made with what was learned of
// parameters proposes each step with its arguments in the world it was told
// (observe), does a quantified behavior once per object present and not done
// yet, makes a learned behavior choice by the world as it plans, takes a
// helper's other allowed value silently and warns of one outside what was
// learned; checkpoint, restore and replay keep the world and the arguments.
// Over the thesis's sentences (examples/future-work/) and RapidCheck over the
// generator of tasks with hidden rules (tools/generate_parameters.hpp).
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
#include "precon/exec/session.hpp"
#include "precon/formats/task_file.hpp"
#include "learn/unit_log.hpp"
#include "precon/learn/model.hpp"
#include "tests/test_support.hpp"
#include "tools/generate_parameters.hpp"

namespace precon::session_world_test {
namespace {

// A task learned once, with its policy and parameters from one LearnedTask.
struct Learned {
  std::shared_ptr<const Model> model;
  std::shared_ptr<LearnedTask> task;
  std::shared_ptr<const Policy> policy;

  [[nodiscard]] Session session(std::uint64_t seed = 0) const {
    return Session(model, policy, seed, task->parameters());
  }
};

Learned learned(const Task& task, Mode mode) {
  Learned out;
  out.model = std::make_shared<const Model>(Model::learn(task));
  out.task = std::make_shared<LearnedTask>(out.model);
  out.policy = out.task->policy(mode);
  return out;
}

Task example(const std::string& name) {
  return load_task(test::source_dir() + "/examples/future-work/" + name);
}

const std::string* argument(const std::vector<Argument>& arguments, const std::string& name) {
  for (const auto& a : arguments) {
    if (a.name == name) return &a.value;
  }
  return nullptr;
}

Step step_with(const std::string& behavior,
               std::vector<std::pair<std::string, std::string>> arguments) {
  Step step;
  step.behavior = behavior;
  for (auto& [name, value] : arguments) {
    Argument a;
    a.name = name;
    a.value = value;
    a.number = attribute_number(value);
    step.arguments.push_back(std::move(a));
  }
  return step;
}

// The robot does next() until nothing is left.
void run_robot(Session& session) {
  while (auto proposal = session.next()) session.record(proposal->step, Actor::robot);
}

// The objects `behavior` was done for, in order.
std::vector<std::string> objects_of(const SessionState& state, const std::string& behavior,
                                    const std::string& parameter) {
  std::vector<std::string> out;
  for (const auto& s : state.steps) {
    if (s.behavior != behavior) continue;
    if (const std::string* v = argument(s.arguments, parameter)) out.push_back(*v);
  }
  return out;
}

WorldState world_of(const Task& task, const std::vector<std::string>& present) {
  WorldState world;
  for (const auto& o : task.objects) {
    if (std::find(present.begin(), present.end(), o.name) != present.end())
      world[o.name] = o.attributes;
  }
  return world;
}

// All a session's state says, for comparing two sessions.
std::string fingerprint(const Session& session) {
  const SessionState& s = session.state();
  std::string out = std::string(to_string(s.outcome)) + "\n";
  for (const auto& step : s.steps) {
    Step given;
    given.behavior = step.behavior;
    given.amount = step.amount;
    given.arguments = step.arguments;
    out += std::string(to_string(step.actor)) + " " + format_step(given) +
           (step.ignored ? " ignored" : "") + "\n";
  }
  for (const auto& w : s.warnings) out += "warning: " + w + "\n";
  for (UnitId u : s.history) out += "unit " + std::to_string(u) + "\n";
  for (const auto& o : s.observations) out += "observed at " + std::to_string(o.step) + "\n";
  for (const auto& [name, attributes] : session.world()) {
    out += "world " + name;
    for (const auto& [key, value] : attributes) out += " " + key + "=" + value;
    out += "\n";
  }
  auto next = session.next();
  out += "next " + (next ? format_step(next->step) : std::string("-")) + "\n";
  return out;
}

// --- the thesis's sentences ---------------------------------------------------------

TEST(SessionWorld, TheWorldStartsAsTheTasksObjectsAndObserveReplacesIt) {
  Task task = example("toys-box-shelf.yaml");
  Learned l = learned(task, Mode::imitate);
  Session session = l.session();
  EXPECT_EQ(session.world(), initial_state(l.model->header().objects, {}));
  WorldState scene = world_of(task, {"duck", "car", "box", "shelf"});
  session.observe(scene);
  EXPECT_EQ(session.world(), scene);
  ASSERT_EQ(session.state().observations.size(), 1u);
  EXPECT_EQ(session.state().observations[0].step, 0u);
}

TEST(SessionWorld, EveryToyPresentIsPutOnceWhereItsColorSays) {
  Task task = example("toys-box-shelf.yaml");
  for (Mode mode : {Mode::imitate, Mode::generalize}) {
    Learned l = learned(task, mode);
    Session session = l.session();
    session.observe(world_of(task, {"banana", "frog", "ball", "star", "car", "box", "shelf"}));
    auto first = session.next();
    ASSERT_TRUE(first);
    EXPECT_EQ(first->step.behavior, "Open");
    EXPECT_TRUE(first->step.arguments.empty());
    run_robot(session);
    EXPECT_EQ(session.outcome(), Outcome::done);
    auto toys = objects_of(session.state(), "Put", "toy");
    EXPECT_EQ(std::set<std::string>(toys.begin(), toys.end()),
              (std::set<std::string>{"banana", "ball", "car", "frog", "star"}));
    EXPECT_EQ(toys.size(), 5u);  // once each
    for (const auto& s : session.state().steps) {
      if (s.behavior != "Put") continue;
      const std::string* toy = argument(s.arguments, "toy");
      const std::string* place = argument(s.arguments, "place");
      ASSERT_TRUE(toy && place);
      const bool yellow = *toy == "banana" || *toy == "star";
      EXPECT_EQ(*place, yellow ? "box" : "shelf") << *toy;
    }
    EXPECT_EQ(session.state().steps.back().behavior, "Close");
  }
}

TEST(SessionWorld, NoToyNoPut) {
  Task task = example("toys-box-shelf.yaml");
  Learned l = learned(task, Mode::imitate);
  Session session = l.session();
  session.observe(world_of(task, {"box", "shelf"}));
  run_robot(session);
  EXPECT_EQ(session.outcome(), Outcome::done);
  EXPECT_EQ(format_execution(session.state().steps, false), "Open(1) Close(1)");
}

TEST(SessionWorld, AToySeenMidwayIsPutToo) {
  Task task = example("toys-box-shelf.yaml");
  Learned l = learned(task, Mode::generalize);
  Session session = l.session();
  WorldState scene = world_of(task, {"duck", "car", "box", "shelf"});
  session.observe(scene);
  session.record(session.next()->step, Actor::robot);  // Open
  session.record(session.next()->step, Actor::robot);  // the first Put
  scene["frog"] = {{"kind", "toy"}, {"color", "green"}};
  session.observe(scene);
  run_robot(session);
  auto toys = objects_of(session.state(), "Put", "toy");
  EXPECT_EQ(std::set<std::string>(toys.begin(), toys.end()),
            (std::set<std::string>{"car", "duck", "frog"}));
  EXPECT_EQ(toys.size(), 3u);
  EXPECT_EQ(session.outcome(), Outcome::done);
}

TEST(SessionWorld, AHelpersOtherAllowedValueIsAcceptedAndNotRedone) {
  Task task = example("toys-box-shelf.yaml");
  for (Mode mode : {Mode::imitate, Mode::generalize}) {
    Learned l = learned(task, mode);
    Session session = l.session();
    session.observe(world_of(task, {"duck", "car", "frog", "box", "shelf"}));
    session.record(session.next()->step, Actor::robot);  // Open
    const std::size_t warnings = session.state().warnings.size();
    // The robot would take car first; the helper puts the frog in the box
    // (the rule says shelf): allowed, no warning.
    session.record(step_with("Put", {{"toy", "frog"}, {"place", "box"}}), Actor::helper);
    EXPECT_EQ(session.state().warnings.size(), warnings);
    run_robot(session);
    auto toys = objects_of(session.state(), "Put", "toy");
    EXPECT_EQ(std::count(toys.begin(), toys.end(), "frog"), 1);
    EXPECT_EQ(std::set<std::string>(toys.begin(), toys.end()),
              (std::set<std::string>{"car", "duck", "frog"}));
    EXPECT_EQ(session.outcome(), Outcome::done);
  }
}

TEST(SessionWorld, AHelpersValueOutsideTheCategoryIsAWarningAndTheSessionGoesOn) {
  Task task = example("toys-box-shelf.yaml");
  Learned l = learned(task, Mode::generalize);
  Session session = l.session();
  session.observe(world_of(task, {"duck", "car", "box", "shelf"}));
  session.record(session.next()->step, Actor::robot);  // Open
  session.record(step_with("Put", {{"toy", "shelf"}, {"place", "box"}}), Actor::helper);
  ASSERT_FALSE(session.state().warnings.empty());
  EXPECT_EQ(session.state().warnings.back(),
            "helper step 2: Put's toy shelf is not a toy");
  EXPECT_EQ(session.outcome(), Outcome::in_progress);
  run_robot(session);
  auto toys = objects_of(session.state(), "Put", "toy");
  EXPECT_EQ(std::count(toys.begin(), toys.end(), "duck"), 1);
  EXPECT_EQ(std::count(toys.begin(), toys.end(), "car"), 1);
}

TEST(SessionWorld, ThePoliciesChoiceIsMadeByTheWorld) {
  Task task = example("sandwich-by-state.yaml");
  for (Mode mode : {Mode::imitate, Mode::generalize}) {
    for (const char* ham : {"true", "false"}) {
      Learned l = learned(task, mode);
      Session session = l.session();
      session.observe(WorldState{{"fridge", {{"kind", "fridge"}, {"ham", ham}}}});
      run_robot(session);
      EXPECT_EQ(format_execution(session.state().steps, false),
                std::string(ham) == "true" ? "Bread(1) Ham(1) Close(1)"
                                           : "Bread(1) Tuna(1) Close(1)")
          << to_string(mode);
      EXPECT_EQ(session.outcome(), Outcome::done);
    }
  }
}

TEST(SessionWorld, AStateToldBeforeTheChoiceDecidesIt) {
  Task task = example("sandwich-by-state.yaml");
  Learned l = learned(task, Mode::generalize);
  Session session = l.session();
  session.observe(WorldState{{"fridge", {{"kind", "fridge"}, {"ham", "true"}}}});
  session.record(session.next()->step, Actor::robot);  // Bread
  EXPECT_EQ(session.next()->step.behavior, "Ham");
  session.observe(WorldState{{"fridge", {{"kind", "fridge"}, {"ham", "false"}}}});
  EXPECT_EQ(session.next()->step.behavior, "Tuna");
}

TEST(SessionWorld, WithoutParametersTheSessionIsAsBefore) {
  Task task = example("toys-box-shelf.yaml");
  Learned l = learned(task, Mode::imitate);
  Session plain(l.model, l.policy, 0);
  Session empty(l.model, l.policy, 0, std::make_shared<const ParameterModel>());
  run_robot(plain);
  run_robot(empty);
  EXPECT_EQ(fingerprint(plain), fingerprint(empty));
  EXPECT_EQ(plain.parameters(), nullptr);
  for (const auto& s : plain.state().steps) EXPECT_TRUE(s.arguments.empty());
}

TEST(SessionWorld, CheckpointRestoreAndReplayKeepTheWorldAndTheArguments) {
  Task task = example("toys-box-shelf.yaml");
  Learned l = learned(task, Mode::generalize);
  Session session = l.session();
  session.observe(world_of(task, {"duck", "car", "box", "shelf"}));
  session.record(session.next()->step, Actor::robot);
  const std::string before = fingerprint(session);
  auto checkpoint = session.checkpoint();
  session.observe(world_of(task, {"duck", "car", "frog", "box", "shelf"}));
  session.record(step_with("Put", {{"toy", "frog"}, {"place", "shelf"}}), Actor::helper);
  session.record(session.next()->step, Actor::robot);
  const std::string after = fingerprint(session);
  const std::size_t steps = session.state().steps.size();
  session.restore(std::move(checkpoint));
  EXPECT_EQ(fingerprint(session), before);
  // Replayed: the steps and the worlds observed, in order.
  Session again = l.session();
  again.observe(world_of(task, {"duck", "car", "box", "shelf"}));
  again.record(again.next()->step, Actor::robot);
  again.observe(world_of(task, {"duck", "car", "frog", "box", "shelf"}));
  again.record(step_with("Put", {{"toy", "frog"}, {"place", "shelf"}}), Actor::helper);
  again.record(again.next()->step, Actor::robot);
  EXPECT_EQ(fingerprint(again), after);
  EXPECT_EQ(fingerprint(again.replayed(steps)), after);
  EXPECT_EQ(fingerprint(again.replayed(1)), fingerprint([&] {
              Session s = l.session();
              s.observe(world_of(task, {"duck", "car", "box", "shelf"}));
              s.record(s.next()->step, Actor::robot);
              s.observe(world_of(task, {"duck", "car", "frog", "box", "shelf"}));
              return s;
            }()));
}

TEST(SessionWorld, ExecuteTellsAHelpersStateBeforeItsStep) {
  Task task = example("toys-box-shelf.yaml");
  Learned l = learned(task, Mode::generalize);
  Session session = l.session();
  session.observe(world_of(task, {"duck", "box", "shelf"}));
  HelperEvent event = parse_helper_event("1: [frog] Put(1, toy=frog, place=shelf)");
  ASSERT_EQ(event.state.size(), 1u);
  EXPECT_EQ(format_helper_event(event), "1: [frog] Put(1, toy=frog, place=shelf)");
  SessionState state = execute(std::move(session), {event});
  auto toys = objects_of(state, "Put", "toy");
  EXPECT_EQ(std::set<std::string>(toys.begin(), toys.end()),
            (std::set<std::string>{"duck", "frog"}));
  EXPECT_EQ(toys.size(), 2u);
  EXPECT_TRUE(state.warnings.empty()) << state.warnings.front();
}

// --- random tasks with hidden rules -------------------------------------------------

// A generated task learned from six demonstrations, and a random scene of its
// items (each present with even odds, the places always).
struct Generated {
  Task task;
  Learned l;
  WorldState world;
};

Generated generated(std::uint64_t seed, const std::vector<bool>& present, Mode mode) {
  ParameterGenerateOptions options;
  options.demonstrations = 6;
  options.seed = seed;
  ParameterTaskGenerator generator(options);
  Generated g{generator.task(), {}, {}};
  g.l = learned(g.task, mode);
  for (std::size_t i = 0; i < g.task.objects.size(); ++i) {
    const WorldObject& o = g.task.objects[i];
    if (i >= present.size() || present[i] || o.name == "box" || o.name == "shelf")
      g.world[o.name] = o.attributes;
  }
  return g;
}

// The objects of the learned quantifier's category in `world`.
std::set<std::string> quantified_in(const ParameterModel& parameters, const Quantifier& q,
                                    const WorldState& world) {
  std::set<std::string> out;
  for (const auto& [name, attributes] : world) {
    WorldState one{{name, attributes}};
    if (quantified_count(parameters, q.behavior, one) == 1u) out.insert(name);
  }
  return out;
}

// What check says of the session's own steps in its world, breaking only.
std::vector<std::string> breaking_problems(const Generated& g, const SessionState& state) {
  std::vector<Step> steps;
  for (const auto& s : state.steps) {
    Step given;
    given.behavior = s.behavior;
    given.amount = s.amount;
    given.arguments = s.arguments;
    steps.push_back(std::move(given));
  }
  StepState scene;
  for (const auto& [name, attributes] : g.world)
    scene.objects.push_back(ObjectState{name, attributes, {}});
  std::vector<std::string> out;
  for (const auto& p : check_arguments(*g.l.task->parameters(), g.l.model->header(), steps,
                                       {scene})) {
    if (p.breaks()) out.push_back(format_argument_problem(p));
  }
  return out;
}

RC_GTEST_PROP(SessionWorldProperty, ArgumentsStayInsideWhatWasLearned, ()) {
  const auto seed = *rc::gen::inRange<std::uint64_t>(1, 100000);
  const auto present = *rc::gen::container<std::vector<bool>>(12, rc::gen::arbitrary<bool>());
  const Mode mode = *rc::gen::element(Mode::imitate, Mode::generalize);
  Generated g = generated(seed, present, mode);
  Session session = g.l.session(seed);
  session.observe(g.world);
  run_robot(session);
  const SessionState& state = session.state();
  RC_ASSERT(state.outcome == Outcome::done);
  // Every argument inside its learned category or range; a quantified
  // behavior done once per object, none left out.
  const auto problems = breaking_problems(g, state);
  RC_ASSERT(problems.empty());
  const ParameterModel& parameters = *g.l.task->parameters();
  for (const auto& q : parameters.quantifiers) {
    auto done = objects_of(state, q.behavior, q.parameter);
    RC_ASSERT(std::set<std::string>(done.begin(), done.end()) ==
              quantified_in(parameters, q, g.world));
    RC_ASSERT(std::set<std::string>(done.begin(), done.end()).size() == done.size());
  }
}

RC_GTEST_PROP(SessionWorldProperty, AHelpersOtherAllowedObjectIsAcceptedAndNotRedone, ()) {
  const auto seed = *rc::gen::inRange<std::uint64_t>(1, 100000);
  const auto present = *rc::gen::container<std::vector<bool>>(12, rc::gen::arbitrary<bool>());
  Generated g = generated(seed, present, Mode::generalize);
  const ParameterModel& parameters = *g.l.task->parameters();
  RC_PRE(!parameters.quantifiers.empty());
  const Quantifier& q = parameters.quantifiers.front();
  const auto objects = quantified_in(parameters, q, g.world);
  RC_PRE(objects.size() >= 2u);
  Session session = g.l.session(seed);
  session.observe(g.world);
  // The robot until its first step of the quantified behavior; the helper
  // does that step with the last object instead of the robot's.
  std::optional<Proposal> proposal;
  while ((proposal = session.next()) && proposal->step.behavior != q.behavior)
    session.record(proposal->step, Actor::robot);
  RC_ASSERT(proposal.has_value());
  const std::string other = *objects.rbegin();
  RC_PRE(*argument(proposal->step.arguments, q.parameter) != other);
  Step helper = proposal->step;
  for (auto& a : helper.arguments) {
    if (a.name == q.parameter) a.value = other;
  }
  const std::size_t warnings = session.state().warnings.size();
  session.record(helper, Actor::helper);
  RC_ASSERT(session.state().warnings.size() == warnings);
  run_robot(session);
  auto done = objects_of(session.state(), q.behavior, q.parameter);
  RC_ASSERT(std::count(done.begin(), done.end(), other) == 1);
  RC_ASSERT(std::set<std::string>(done.begin(), done.end()) == objects);
  RC_ASSERT(done.size() == objects.size());
}

RC_GTEST_PROP(SessionWorldProperty, CheckpointRestoreAndReplayAreEqual, ()) {
  const auto seed = *rc::gen::inRange<std::uint64_t>(1, 100000);
  const auto present = *rc::gen::container<std::vector<bool>>(12, rc::gen::arbitrary<bool>());
  const auto later = *rc::gen::container<std::vector<bool>>(12, rc::gen::arbitrary<bool>());
  Generated g = generated(seed, present, Mode::generalize);
  Generated h = generated(seed, later, Mode::generalize);
  const auto cut = *rc::gen::inRange<std::size_t>(0, 6);
  Session session = g.l.session(seed);
  session.observe(g.world);
  for (std::size_t k = 0; k < cut; ++k) {
    auto p = session.next();
    if (!p) break;
    session.record(p->step, Actor::robot);
  }
  const std::string before = fingerprint(session);
  auto checkpoint = session.checkpoint();
  session.observe(h.world);
  run_robot(session);
  const std::string after = fingerprint(session);
  RC_ASSERT(fingerprint(session.replayed(session.state().steps.size())) == after);
  session.restore(std::move(checkpoint));
  RC_ASSERT(fingerprint(session) == before);
}

// --- random tasks with a behavior choice by the world -------------------------------

// A task whose teacher, after a prefix of `prefix` steps (A0 A1 ...), did one
// of `options` behaviors (O0 O1 ...) by the color of `thing` (color c_i:
// option i mod options), then Z; each demonstration records the state
// before its first step or right before the choice. The first demonstrations
// show every option once.
struct ChoiceTask {
  Task task;
  std::vector<std::string> options;
  std::size_t prefix = 0;
  std::size_t colors = 0;
};

ChoiceTask choice_task() {
  ChoiceTask out;
  const auto options = *rc::gen::inRange<std::size_t>(2, 4);
  out.prefix = *rc::gen::inRange<std::size_t>(1, 3);
  out.colors = options;
  const auto count = *rc::gen::inRange<std::size_t>(2 * options, 9);
  std::string yaml = "name: choice by the world\nbehaviors:\n";
  for (std::size_t i = 0; i < out.prefix; ++i)
    yaml += "  A" + std::to_string(i) + ": {name: a}\n";
  for (std::size_t i = 0; i < options; ++i) {
    out.options.push_back("O" + std::to_string(i));
    yaml += "  O" + std::to_string(i) + ": {name: o}\n";
  }
  yaml += "  Z: {name: z}\nobjects:\n  thing: {kind: thing}\ndemonstrations:\n";
  for (std::size_t d = 0; d < count; ++d) {
    const std::size_t color =
        d < options ? d : *rc::gen::inRange<std::size_t>(0, out.colors);
    const std::string state = "[thing.color=c" + std::to_string(color) + "] ";
    const bool early = *rc::gen::arbitrary<bool>();
    std::string steps = early ? state : "";
    for (std::size_t i = 0; i < out.prefix; ++i) steps += "A" + std::to_string(i) + " ";
    steps += (early ? "" : state) + out.options[color % options] + " Z";
    yaml += "  - \"" + steps + "\"\n";
  }
  out.task = parse_task_yaml(yaml, "choice.yaml");
  return out;
}

WorldState colored(std::size_t color) {
  return WorldState{
      {"thing", {{"kind", "thing"}, {"color", "c" + std::to_string(color)}}}};
}

// The learned rule's answer in `world`, read as docs/parameters.md says: the
// first case whose tests all hold (an attribute the world lacks makes a test
// false, a negated one true), else its otherwise.
std::string rule_answer(const DecisionList& rule, const WorldState& world) {
  auto holds = [&](const AttributeTest& t) {
    auto object = world.find(t.subject);
    bool equal = false;
    if (object != world.end()) {
      auto value = object->second.find(t.attribute);
      equal = value != object->second.end() && value->second == t.value;
    }
    return equal != t.negated;
  };
  for (const auto& c : rule.cases) {
    if (std::all_of(c.when.begin(), c.when.end(), holds)) return c.then;
  }
  return rule.otherwise;
}

// The session at the choice: the prefix done by the robot, the world
// observed at the start and, when `later` is set, again before a random
// prefix step (after planning started).
struct AtTheChoice {
  Learned l;
  Session session;
  WorldState world;  // the one observed last
};

AtTheChoice at_the_choice(const ChoiceTask& c, Mode mode, std::uint64_t seed) {
  Learned l = learned(c.task, mode);
  Session session = l.session(seed);
  WorldState world = colored(*rc::gen::inRange<std::size_t>(0, c.colors));
  session.observe(world);
  const bool later = *rc::gen::arbitrary<bool>();
  const auto when = *rc::gen::inRange<std::size_t>(0, c.prefix + 1);
  for (std::size_t k = 0; k <= c.prefix; ++k) {
    if (later && k == when) {
      world = colored(*rc::gen::inRange<std::size_t>(0, c.colors));
      session.observe(world);
    }
    if (k == c.prefix) break;
    auto p = session.next();
    RC_ASSERT(p.has_value());
    session.record(p->step, Actor::robot);
  }
  return AtTheChoice{std::move(l), std::move(session), std::move(world)};
}

RC_GTEST_PROP(SessionWorldProperty, TheChoiceIsTheLearnedRulesAnswerInTheWorldBeforeIt,
              ()) {
  const ChoiceTask c = choice_task();
  const Mode mode = *rc::gen::element(Mode::imitate, Mode::generalize);
  const auto seed = *rc::gen::inRange<std::uint64_t>(0, 1000);
  AtTheChoice at = at_the_choice(c, mode, seed);
  const ParameterModel& parameters = *at.l.task->parameters();
  RC_ASSERT(parameters.choices.size() == 1u);
  const BehaviorChoice& choice = parameters.choices.front();
  RC_ASSERT(std::set<std::string>(choice.options.begin(), choice.options.end()) ==
            std::set<std::string>(c.options.begin(), c.options.end()));
  // The plan keeps the choice open: every option of it may start now.
  std::set<std::string> offered;
  for (const Option& o : cursor_after(*at.l.policy, at.session.state().history).options())
    offered.insert(at.l.model->unit(o.unit).members.front());
  for (const auto& o : c.options) RC_ASSERT(offered.count(o) == 1u);
  auto proposal = at.session.next();
  RC_ASSERT(proposal.has_value());
  RC_ASSERT(proposal->step.behavior == rule_answer(choice.rule, at.world));
  run_robot(at.session);
  RC_ASSERT(at.session.outcome() == Outcome::done);
}

RC_GTEST_PROP(SessionWorldProperty, AHelperDoingAnotherOptionOfTheChoiceIsAccepted, ()) {
  const ChoiceTask c = choice_task();
  const auto seed = *rc::gen::inRange<std::uint64_t>(0, 1000);
  AtTheChoice at = at_the_choice(c, Mode::generalize, seed);
  auto proposal = at.session.next();
  RC_ASSERT(proposal.has_value());
  std::vector<std::string> others;
  for (const auto& o : c.options) {
    if (o != proposal->step.behavior) others.push_back(o);
  }
  const std::string other = *rc::gen::elementOf(others);
  const std::size_t warnings = at.session.state().warnings.size();
  RC_ASSERT(at.session.record(step_with(other, {}), Actor::helper) ==
            Outcome::in_progress);
  RC_ASSERT(at.session.state().warnings.size() == warnings);
  run_robot(at.session);
  RC_ASSERT(at.session.outcome() == Outcome::done);
  RC_ASSERT(
      format_execution(at.session.state().steps, false).ends_with(other + "(1) Z(1)"));
}

}  // namespace
}  // namespace precon::session_world_test
