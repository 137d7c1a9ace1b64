// The exports with parameters (issue 36, item 4; docs/interop.md): a
// BehaviorTree.CPP tree whose steps of a behavior with parameters are an
// action with a port per parameter (and "every toy" a LoopString over a
// queue), and a Declare model whose activities are bound to their
// parameters with MP-Declare data conditions. The tasks and ParameterModels
// are built in code, as the learner would give them; a task without
// parameters exports byte for byte as before.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "tests/parameters_support.hpp"
#include "formats/btcpp/btcpp.hpp"
#include "formats/declare/declare.hpp"
#include "formats/event_log/log_export.hpp"
#include "precon/exec/policy_factory.hpp"
#include "precon/exec/run.hpp"
#include "precon/formats/event_log.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/learn/parameters.hpp"
#include "tests/export_support.hpp"

namespace precon::parameters_export_test {
namespace {

using test::BtNode;
using test::read_xml;

using test::number_parameter;
using test::object_parameter;

using test::behavior;
using test::object;

Demonstration demonstration(const std::vector<std::string>& behaviors) {
  Demonstration d;
  for (const std::string& b : behaviors) {
    Step s;
    s.behavior = b;
    d.steps.push_back(s);
  }
  return d;
}

// Clean up one toy, push the chair, put every toy away, close the box; the
// thesis's Chapter 5 sentences in one task.
Task toy_task() {
  Task task;
  task.name = "tidy up";
  task.catalogue_given = true;
  task.catalogue.add(behavior("Clean", {object_parameter("toy", {{"kind", "toy"}})}));
  task.catalogue.add(behavior("Push", {object_parameter("chair", {{"kind", "chair"}}),
                                       number_parameter("distance", "cm")}));
  task.catalogue.add(
      behavior("Put", {object_parameter("toy", {{"kind", "toy"}}),
                       object_parameter("place", {{"kind", "container"}})}));
  task.catalogue.add(behavior("Close"));
  task.objects = {object("blue_toy", {{"kind", "toy"}, {"color", "blue"}}),
                  object("yellow_toy", {{"kind", "toy"}, {"color", "yellow"}}),
                  object("red_toy", {{"kind", "toy"}, {"color", "red"}}),
                  object("chair_1", {{"kind", "chair"}}),
                  object("box", {{"kind", "container"}}),
                  object("shelf", {{"kind", "container"}})};
  task.demonstrations = {demonstration({"Clean", "Push", "Put", "Put", "Close"}),
                         demonstration({"Clean", "Push", "Put", "Put", "Close"})};
  return task;
}

LearnedParameter learned(const std::string& behavior, const std::string& name,
                         ParameterKind kind, std::vector<std::string> seen) {
  LearnedParameter p;
  p.behavior = behavior;
  p.name = name;
  p.kind = kind;
  p.uses = 2;
  p.seen = std::move(seen);
  return p;
}

// What the learner says of toy_task's demonstrations (with their arguments):
// Clean's toy a toy that is blue or yellow; Push's chair always chair_1, its
// distance 10 cm (seen 8-12); Put every toy, its place by the toy's color.
ParameterModel toy_parameters() {
  ParameterModel model;
  LearnedParameter clean =
      learned("Clean", "toy", ParameterKind::object, {"blue_toy", "yellow_toy"});
  clean.category = Category{{{"kind", "toy"}}, "color", {"blue", "yellow"}, {}};
  clean.available = 2;
  clean.any = true;
  LearnedParameter chair = learned("Push", "chair", ParameterKind::object, {"chair_1"});
  chair.constant = "chair_1";
  chair.category = Category{{{"kind", "chair"}}, "", {}, {}};
  LearnedParameter distance =
      learned("Push", "distance", ParameterKind::number, {"8", "12"});
  distance.low = Amount(8);
  distance.high = Amount(12);
  distance.target = Amount(10);
  distance.unit = "cm";
  LearnedParameter toy =
      learned("Put", "toy", ParameterKind::object, {"blue_toy", "yellow_toy"});
  toy.category = Category{{{"kind", "toy"}}, "", {}, {}};
  toy.available = 3;
  toy.uses = 4;
  LearnedParameter place =
      learned("Put", "place", ParameterKind::object, {"box", "shelf"});
  place.category = Category{{{"kind", "container"}}, "", {}, {}};
  place.available = 2;
  place.any = true;
  place.uses = 4;
  DecisionList rule;
  rule.cases.push_back(
      DecisionCase{{AttributeTest{"toy", "color", "yellow", false}}, "box", 2});
  rule.otherwise = "shelf";
  rule.correct = 4;
  rule.decisions = 4;
  place.rule = rule;
  model.parameters = {clean, chair, distance, toy, place};
  model.quantifiers.push_back(
      Quantifier{"Put", "toy", Category{{{"kind", "toy"}}, "", {}, {}}, 2, {2, 2}});
  return model;
}

struct Learned {
  std::shared_ptr<const Model> model;
  std::shared_ptr<const Constraints> constraints;
  SessionState plan;
};

Learned learn_task(const Task& task) {
  Learned out;
  out.model = std::make_shared<const Model>(Model::learn(task));
  out.constraints = std::make_shared<const Constraints>(Constraints::learn(*out.model));
  out.plan = execute(out.model, make_policy(Mode::generalize, out.model), 0);
  return out;
}

const BtNode* find_node(const BtNode& node, const std::string& kind) {
  if (node.kind == kind) return &node;
  for (const BtNode& child : node.children)
    if (const BtNode* found = find_node(child, kind)) return found;
  return nullptr;
}

void collect(const BtNode& node, const std::string& kind,
             std::vector<const BtNode*>& out) {
  if (node.kind == kind) out.push_back(&node);
  for (const BtNode& child : node.children) collect(child, kind, out);
}

// The tree ticked as BehaviorTree.CPP 4 does where it matters here: a
// Sequence's or Parallel's children in order (every Step succeeds at
// once), a LoopString popping the shared queue on the blackboard into its
// `value` entry until it is empty; each Step as "B(port=value, ...)", its
// "{key}" ports read from the blackboard.
struct Ticker {
  std::map<std::string, std::string> blackboard;
  std::map<std::string, std::deque<std::string>> queues;
  std::vector<std::string> done;

  static std::string key(const std::string& entry) {
    return entry.size() >= 2 && entry.front() == '{' ? entry.substr(1, entry.size() - 2)
                                                     : "";
  }

  void tick(const BtNode& node) {
    if (node.kind == "LoopString") {
      std::deque<std::string>& queue = queues[key(node.attributes.at("queue"))];
      while (!queue.empty()) {
        blackboard[key(node.attributes.at("value"))] = queue.front();
        queue.pop_front();
        for (const BtNode& child : node.children) tick(child);
      }
      return;
    }
    if (node.kind == "Step" || node.kind.rfind("Step_", 0) == 0) {
      std::string ports;
      for (const auto& [name, value] : node.attributes) {
        if (name == "behavior" || name == "amount" || name == "name") continue;
        std::string k = key(value);
        std::string v =
            k.empty() ? value : (blackboard.count(k) != 0 ? blackboard.at(k) : "?");
        ports += (ports.empty() ? "" : ", ") + name + "=" + v;
      }
      done.push_back(node.attributes.at("behavior") +
                     (ports.empty() ? "" : "(" + ports + ")"));
      return;
    }
    for (const BtNode& child : node.children) tick(child);
  }
};

const BtNode& main_tree(const BtNode& document) {
  const BtNode* tree = find_node(document, "BehaviorTree");
  EXPECT_NE(tree, nullptr);
  return *tree;
}

std::string scratch(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("precon_parameters_export_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

// ---- BehaviorTree.CPP ---------------------------------------------------------

TEST(ParametersBtcpp, ATaskWithoutParametersIsTheTreeOfBefore) {
  for (const std::string& id : test::example_ids()) {
    std::shared_ptr<const Model> model = test::load_example(id);
    Constraints c = Constraints::learn(*model);
    SessionState plan = execute(model, make_policy(Mode::generalize, model), 0);
    const Task& header = model->header();
    // Even with something learned: only a catalogue's parameters change a step.
    ParameterModel parameters = toy_parameters();
    EXPECT_EQ(btcpp_task_tree(*model, c, plan.history, parameters, header),
              btcpp_task_tree(*model, c, plan.history))
        << id;
    SessionState run = execute(model, make_policy(Mode::generalize, model), 1);
    EXPECT_EQ(btcpp_execution_tree(*model, run, parameters, header, {}),
              btcpp_execution_tree(*model, run))
        << id;
  }
}

TEST(ParametersBtcpp, EachParameterIsAPortWithItsLiteralOrItsBlackboardEntry) {
  Task task = toy_task();
  Learned l = learn_task(task);
  std::string xml =
      btcpp_task_tree(*l.model, *l.constraints, l.plan.history, toy_parameters(), task);
  BtNode document = read_xml(xml);
  const BtNode* clean = find_node(document, "Step_Clean");
  ASSERT_NE(clean, nullptr) << xml;
  EXPECT_EQ(clean->attributes.at("behavior"), "Clean");
  EXPECT_EQ(clean->attributes.at("amount"), "1");
  EXPECT_EQ(clean->attributes.at("toy"), "{Clean_toy}");  // chosen by the controller
  const BtNode* push = find_node(document, "Step_Push");
  ASSERT_NE(push, nullptr) << xml;
  EXPECT_EQ(push->attributes.at("chair"), "chair_1");  // a constant
  EXPECT_EQ(push->attributes.at("distance"), "10");    // the target
  const BtNode* close = find_node(document, "Step");
  ASSERT_NE(close, nullptr) << xml;
  EXPECT_EQ(close->attributes.at("behavior"), "Close");  // no parameters: a Step
  EXPECT_EQ(close->attributes.size(), 2U);

  // Declared in the nodes model, in catalogue order, Step first.
  const BtNode* models = find_node(document, "TreeNodesModel");
  ASSERT_NE(models, nullptr);
  std::vector<std::string> ids;
  std::map<std::string, std::vector<std::string>> ports;
  for (const BtNode& action : models->children) {
    ids.push_back(action.attributes.at("ID"));
    for (const BtNode& port : action.children)
      if (port.kind == "input_port") {
        EXPECT_EQ(port.attributes.at("type"), "std::string");
        ports[action.attributes.at("ID")].push_back(port.attributes.at("name"));
      }
  }
  EXPECT_EQ(ids,
            (std::vector<std::string>{"Step", "Step_Clean", "Step_Push", "Step_Put"}));
  EXPECT_EQ(ports["Step_Push"],
            (std::vector<std::string>{"behavior", "amount", "chair", "distance"}));
  EXPECT_EQ(ports["Step_Put"],
            (std::vector<std::string>{"behavior", "amount", "toy", "place"}));
  EXPECT_TRUE(test::btcpp_load_errors(xml).empty());
}

TEST(ParametersBtcpp, EveryToyRunsOncePerObjectTheControllerPutsInTheQueue) {
  Task task = toy_task();
  Learned l = learn_task(task);
  std::string xml =
      btcpp_task_tree(*l.model, *l.constraints, l.plan.history, toy_parameters(), task);
  BtNode document = read_xml(xml);
  std::vector<const BtNode*> loops;
  collect(document, "LoopString", loops);
  ASSERT_FALSE(loops.empty()) << xml;
  for (const BtNode* loop : loops) {
    EXPECT_EQ(loop->attributes.at("queue"), "{Put_toy_queue}");
    EXPECT_EQ(loop->attributes.at("value"), "{Put_toy}");
    EXPECT_EQ(loop->attributes.at("if_empty"), "SUCCESS");
    ASSERT_EQ(loop->children.size(), 1U);
    EXPECT_EQ(loop->children.front().kind, "Step_Put");
    EXPECT_EQ(loop->children.front().attributes.at("toy"), "{Put_toy}");
    EXPECT_EQ(loop->children.front().attributes.at("place"), "{Put_place}");
  }
  // The demonstrations put two toys away; a new scene has three, then one.
  for (const std::vector<std::string>& toys :
       {std::vector<std::string>{"t1", "t2", "t3"}, std::vector<std::string>{"t1"},
        std::vector<std::string>{}}) {
    Ticker ticker;
    ticker.blackboard = {{"Clean_toy", "blue_toy"}, {"Put_place", "box"}};
    ticker.queues["Put_toy_queue"] = {toys.begin(), toys.end()};
    ticker.tick(main_tree(document));
    std::vector<std::string> expected{"Clean(toy=blue_toy)",
                                      "Push(chair=chair_1, distance=10)"};
    for (const std::string& toy : toys)
      expected.push_back("Put(place=box, toy=" + toy + ")");
    expected.emplace_back("Close");
    EXPECT_EQ(ticker.done, expected) << xml;
  }
}

TEST(ParametersBtcpp, TheTreeValidatesAgainstTheSchemaOfAFactoryWithTheActions) {
  if (!test::have_xmllint()) GTEST_SKIP() << "xmllint (libxml2-utils) is not installed";
  Task task = toy_task();
  Learned l = learn_task(task);
  std::string schema = test::btcpp_schema_with_actions(
      {{"Step_Clean", {"amount", "behavior", "toy"}},
       {"Step_Push", {"amount", "behavior", "chair", "distance"}},
       {"Step_Put", {"amount", "behavior", "place", "toy"}}},
      scratch("schema.xsd"));
  ParameterModel parameters = toy_parameters();
  std::string tree =
      btcpp_task_tree(*l.model, *l.constraints, l.plan.history, parameters, task);
  EXPECT_EQ(test::schema_errors(tree, schema, scratch("tree")), "") << tree;
  std::vector<std::vector<Argument>> arguments(l.plan.steps.size());
  std::string run = btcpp_execution_tree(*l.model, l.plan, parameters, task, arguments);
  EXPECT_EQ(test::schema_errors(run, schema, scratch("run")), "") << run;
  // The schema of today's factory (Step only) refuses the actions: the
  // check above is not vacuous.
  EXPECT_NE(
      test::schema_errors(tree, test::shared_schema("behaviortree-cpp-4.10-step.xsd"),
                          scratch("plain")),
      "");
}

TEST(ParametersBtcpp, AnExecutionGivesEachStepItsOwnArguments) {
  Task task = toy_task();
  Learned l = learn_task(task);
  ASSERT_EQ(l.plan.steps.size(), 5U);
  auto arg = [](const std::string& name, const std::string& value) {
    Argument a;
    a.name = name;
    a.value = value;
    return a;
  };
  std::vector<std::vector<Argument>> arguments = {
      {arg("toy", "yellow_toy")},
      {},
      {arg("toy", "red_toy"), arg("place", "shelf")},
      {arg("toy", "yellow_toy"), arg("place", "box")}};  // the last step: none given
  std::string xml =
      btcpp_execution_tree(*l.model, l.plan, toy_parameters(), task, arguments);
  Ticker ticker;
  ticker.tick(main_tree(read_xml(xml)));
  EXPECT_EQ(ticker.done, (std::vector<std::string>{
                             "Clean(toy=yellow_toy)", "Push(chair=chair_1, distance=10)",
                             "Put(place=shelf, toy=red_toy)",
                             "Put(place=box, toy=yellow_toy)", "Close"}))
      << xml;
  EXPECT_EQ(find_node(read_xml(xml), "LoopString"), nullptr);  // steps done, not a plan
}

TEST(ParametersBtcpp, AParameterNamedAsANodesOwnAttributeGetsAPortOfItsOwn) {
  Task task;
  task.catalogue_given = true;
  task.catalogue.add(behavior("Label", {object_parameter("name"), object_parameter("_x"),
                                        number_parameter("amount", "")}));
  task.demonstrations = {demonstration({"Label"}), demonstration({"Label"})};
  Learned l = learn_task(task);
  std::string xml =
      btcpp_task_tree(*l.model, *l.constraints, l.plan.history, ParameterModel{}, task);
  const BtNode document = read_xml(xml);  // find_node points into it
  const BtNode* label = find_node(document, "Step_Label");
  ASSERT_NE(label, nullptr) << xml;
  EXPECT_EQ(label->attributes.at("arg_name"), "{Label_name}");
  EXPECT_EQ(label->attributes.at("arg__x"), "{Label__x}");
  EXPECT_EQ(label->attributes.at("arg_amount"), "{Label_amount}");
  EXPECT_EQ(label->attributes.at("amount"), "1");
  EXPECT_EQ(label->attributes.count("name"), 0U);
}

// ---- Declare ------------------------------------------------------------------

TEST(ParametersDeclare, ATaskWithoutParametersIsTheModelOfBefore) {
  for (const std::string& id : test::example_ids()) {
    std::shared_ptr<const Model> model = test::load_example(id);
    Constraints c = Constraints::learn(*model);
    const Task& header = model->header();
    EXPECT_EQ(declare_model(*model, c, toy_parameters(), header),
              declare_model(*model, c))
        << id;
  }
}

std::vector<std::string> decl_lines(const std::string& decl) {
  std::vector<std::string> out;
  std::istringstream in(decl);
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line.front() != '#') out.push_back(line);
  return out;
}

TEST(ParametersDeclare, ActivitiesAreBoundToTheirParametersWithTheirDomains) {
  Task task = toy_task();
  Learned l = learn_task(task);
  std::string decl = declare_model(*l.model, *l.constraints, toy_parameters(), task);
  std::vector<std::string> lines = decl_lines(decl);
  auto has = [&](const std::string& line) {
    return std::find(lines.begin(), lines.end(), line) != lines.end();
  };
  EXPECT_TRUE(has("bind Clean: toy")) << decl;
  EXPECT_TRUE(has("bind Push: chair, distance")) << decl;
  EXPECT_TRUE(has("bind Put: toy, place")) << decl;
  EXPECT_FALSE(decl.find("bind Close") != std::string::npos) << decl;
  // One domain per attribute (Declare4Py's are global): Clean's and Put's toy.
  EXPECT_TRUE(has("toy: blue_toy, yellow_toy, red_toy")) << decl;
  EXPECT_TRUE(has("chair: chair_1")) << decl;
  EXPECT_TRUE(has("distance: integer between 8 and 12")) << decl;
  EXPECT_TRUE(has("place: box, shelf")) << decl;
  EXPECT_TRUE(has("Absence1[Clean] | A.toy not in (blue_toy, yellow_toy) |")) << decl;
  EXPECT_TRUE(has("Absence1[Push] | A.chair is not chair_1 |")) << decl;
  EXPECT_TRUE(has("Absence1[Push] | A.distance < 8 or A.distance > 12 |")) << decl;
  EXPECT_TRUE(has("Absence1[Put] | A.toy not in (blue_toy, yellow_toy, red_toy) |"))
      << decl;
  EXPECT_TRUE(has("Absence1[Put] | A.place not in (box, shelf) |")) << decl;
  // What Declare cannot say: the rule and "every".
  EXPECT_NE(decl.find("#   a rule: Put's place chosen by"), std::string::npos) << decl;
  EXPECT_NE(decl.find("#   every: Put once per toy"), std::string::npos) << decl;
  // The constraints without data conditions are today's.
  std::string plain = declare_model(*l.model, *l.constraints);
  for (const std::string& line : decl_lines(plain)) EXPECT_TRUE(has(line)) << line;
}

// The lines of Declare4Py's .decl format (its DeclareModel.parse, as its
// documentation and source describe it): an activity line, `bind A: x, y`
// after A's activity line, `x, y: values` (an enumeration, "integer between
// L and H", "float between L and H"), or a constraint
// `Template[A, B] |activation |correlation |time` of a known template with
// at most three conditions, each an activation condition in its grammar.
std::vector<std::string> declare4py_grammar_problems(const std::string& decl) {
  static const std::regex kActivity(R"(^\w+ [\w ]+$)");
  static const std::regex kBind(R"(^bind (.+?): (.+)$)");
  static const std::regex kValues(
      R"(^(?!bind)([a-zA-Z_,0-9.?:\- ]+) *(: *[\w,.? \-]+)$)");
  static const std::regex kConstraint(R"(^(.*)\[(.*)\]\s*(.*)$)");
  static const std::regex kTemplate(
      R"(^(Existence|Absence|Exactly|Init|Precedence|Response|Chain Response|Chain Precedence)\d*$)");
  // The condition forms precon writes, by Declare4Py's condition grammar:
  // A.attr, then "is not" a word, "not in (a, b, ...)", or a comparison
  // with a number, joined by "or".
  static const std::regex kCondition(
      R"(^A\.\w+ (is not \w+|not in \(\w+(, \w+)+\)|(<|>|!=) [0-9./]+)( or A\.\w+ (<|>) [0-9./]+)?$)");
  std::vector<std::string> problems;
  std::vector<std::string> activities;
  for (const std::string& line : decl_lines(decl)) {
    std::smatch m;
    if (line.find('[') == std::string::npos && std::regex_match(line, kActivity)) {
      activities.push_back(line.substr(line.find(' ') + 1));
    } else if (std::regex_match(line, m, kBind)) {
      std::string activity = m[1].str().substr(0);
      if (std::find(activities.begin(), activities.end(), activity) == activities.end())
        problems.push_back("bound before its activity line: " + line);
    } else if (std::regex_match(line, kValues)) {
      continue;
    } else if (std::regex_match(line, m, kConstraint)) {
      std::string name = m[1].str();
      if (!std::regex_match(name, kTemplate)) problems.push_back("template: " + line);
      std::string rest = m[3].str();
      if (rest.empty() || rest.front() != '|') {
        problems.push_back("conditions: " + line);
        continue;
      }
      std::vector<std::string> conditions;
      std::string current;
      for (char ch : rest.substr(1)) {
        if (ch == '|') {
          conditions.push_back(current);
          current.clear();
        } else {
          current += ch;
        }
      }
      conditions.push_back(current);
      if (conditions.size() > 3) problems.push_back("more than 3 conditions: " + line);
      std::string activation = conditions.front();
      activation.erase(0, activation.find_first_not_of(' '));
      activation.erase(activation.find_last_not_of(' ') + 1);
      if (!activation.empty() && !std::regex_match(activation, kCondition))
        problems.push_back("activation condition: " + line);
    } else {
      problems.push_back("not a .decl line: " + line);
    }
  }
  return problems;
}

// An activation condition as Declare4Py's checker evaluates it on one
// event's attributes (an attribute absent: false); numbers compared as
// numbers.
bool activates(const std::string& condition,
               const std::map<std::string, std::string>& event) {
  static const std::regex kIsNot(R"(^A\.(\w+) is not (\w+)$)");
  static const std::regex kNotIn(R"(^A\.(\w+) not in \((.*)\)$)");
  static const std::regex kCompare(R"(^A\.(\w+) (<|>|!=) ([0-9./]+)$)");
  auto value = [&](const std::string& name) -> const std::string* {
    auto it = event.find(name);
    return it == event.end() ? nullptr : &it->second;
  };
  if (std::size_t at = condition.find(" or "); at != std::string::npos)
    return activates(condition.substr(0, at), event) ||
           activates(condition.substr(at + 4), event);
  std::smatch m;
  if (std::regex_match(condition, m, kIsNot)) {
    const std::string* v = value(m[1]);
    return v != nullptr && *v != m[2].str();
  }
  if (std::regex_match(condition, m, kNotIn)) {
    const std::string* v = value(m[1]);
    if (v == nullptr) return false;
    std::string items = m[2].str() + ", ";
    return items.find(*v + ", ") != 0 &&
           items.find(", " + *v + ", ") == std::string::npos;
  }
  if (std::regex_match(condition, m, kCompare)) {
    const std::string* v = value(m[1]);
    if (v == nullptr) return false;
    std::optional<Amount> a = attribute_number(*v);
    std::optional<Amount> b = attribute_number(m[3].str());
    EXPECT_TRUE(a && b) << condition;
    if (!a || !b) return false;
    return m[2] == "<" ? *a < *b : m[2] == ">" ? *b < *a : !(*a == *b);
  }
  ADD_FAILURE() << "not a condition precon writes: " << condition;
  return false;
}

// The Absence1 data constraints: activity -> conditions.
std::multimap<std::string, std::string> data_constraints(const std::string& decl) {
  static const std::regex kAbsence(R"(^Absence1\[(.+)\] \| (.+) \|$)");
  std::multimap<std::string, std::string> out;
  for (const std::string& line : decl_lines(decl)) {
    std::smatch m;
    if (std::regex_match(line, m, kAbsence)) out.emplace(m[1], m[2]);
  }
  return out;
}

// Whether an event of `activity` with these attributes breaks the model's
// Absence1 data constraints (one it activates).
bool breaks(const std::multimap<std::string, std::string>& constraints,
            const std::string& activity,
            const std::map<std::string, std::string>& event) {
  auto [from, to] = constraints.equal_range(activity);
  for (auto it = from; it != to; ++it)
    if (activates(it->second, event)) return true;
  return false;
}

TEST(ParametersDeclare,
     TheModelReadsByDeclare4PysGrammarAndItsConditionsHoldOnTheDemonstrations) {
  Task task = toy_task();
  Learned l = learn_task(task);
  std::string decl = declare_model(*l.model, *l.constraints, toy_parameters(), task);
  EXPECT_EQ(declare4py_grammar_problems(decl), std::vector<std::string>{}) << decl;
  auto constraints = data_constraints(decl);
  ASSERT_EQ(constraints.size(), 5U) << decl;
  // The demonstrations' own events (their arguments as event attributes).
  EXPECT_FALSE(breaks(constraints, "Clean", {{"toy", "blue_toy"}}));
  EXPECT_FALSE(breaks(constraints, "Clean", {{"toy", "yellow_toy"}}));
  EXPECT_FALSE(breaks(constraints, "Push", {{"chair", "chair_1"}, {"distance", "8"}}));
  EXPECT_FALSE(breaks(constraints, "Push", {{"chair", "chair_1"}, {"distance", "12"}}));
  EXPECT_FALSE(breaks(constraints, "Put", {{"toy", "red_toy"}, {"place", "shelf"}}));
  // Outside what was learned.
  EXPECT_TRUE(breaks(constraints, "Clean", {{"toy", "red_toy"}}));
  EXPECT_TRUE(breaks(constraints, "Push", {{"chair", "chair_2"}, {"distance", "10"}}));
  EXPECT_TRUE(breaks(constraints, "Push", {{"chair", "chair_1"}, {"distance", "12.5"}}));
  EXPECT_TRUE(breaks(constraints, "Push", {{"chair", "chair_1"}, {"distance", "15/2"}}));
  EXPECT_TRUE(breaks(constraints, "Put", {{"toy", "blue_toy"}, {"place", "floor"}}));
  // An event without the attribute is not activated (Declare4Py: "toy" in A).
  EXPECT_FALSE(breaks(constraints, "Clean", {}));
}

TEST(ParametersDeclare, AConditionADemonstrationBreaksIsNotWritten) {
  Task task = toy_task();
  // The demonstrations as given, with their arguments: the first cleans the
  // red toy, which the (wrong) model below leaves out of Clean's toy.
  auto give = [](Step& s, const std::string& name, const std::string& value) {
    Argument a;
    a.name = name;
    a.value = value;
    a.number = attribute_number(value);
    s.arguments.push_back(a);
  };
  give(task.demonstrations[0].steps[0], "toy", "red_toy");
  give(task.demonstrations[1].steps[0], "toy", "blue_toy");
  for (Demonstration& d : task.demonstrations) {
    give(d.steps[1], "chair", "chair_1");
    give(d.steps[1], "distance", "12");
  }
  Task plain = toy_task();
  Learned l = learn_task(plain);
  std::string decl = declare_model(*l.model, *l.constraints, toy_parameters(), task);
  std::vector<std::string> lines = decl_lines(decl);
  EXPECT_EQ(std::count(lines.begin(), lines.end(),
                       "Absence1[Clean] | A.toy not in (blue_toy, yellow_toy) |"),
            0)
      << decl;
  EXPECT_NE(decl.find("#   Absence1[Clean] | A.toy not in (blue_toy, yellow_toy) | "
                      "(demonstration 1)"),
            std::string::npos)
      << decl;
  // The others hold on the demonstrations' arguments, and are written.
  EXPECT_EQ(std::count(lines.begin(), lines.end(),
                       "Absence1[Push] | A.distance < 8 or A.distance > 12 |"),
            1)
      << decl;
  EXPECT_EQ(data_constraints(decl).size(), 4U) << decl;
}

TEST(ParametersDeclare, OneValueIsAnIsNotAndAValueStartingWithOrIsAList) {
  Task task;
  task.catalogue_given = true;
  task.catalogue.add(
      behavior("Paint", {object_parameter("color"), number_parameter("coats", "")}));
  task.demonstrations = {demonstration({"Paint"}), demonstration({"Paint"})};
  ParameterModel parameters;
  LearnedParameter color = learned("Paint", "color", ParameterKind::object, {"orange"});
  color.constant = "orange";
  LearnedParameter coats = learned("Paint", "coats", ParameterKind::number, {"1/2"});
  coats.constant = "1/2";
  coats.low = coats.high = coats.target = Amount(1, 2);
  parameters.parameters = {color, coats};
  Learned l = learn_task(task);
  std::string decl = declare_model(*l.model, *l.constraints, parameters, task);
  std::vector<std::string> lines = decl_lines(decl);
  auto has = [&](const std::string& line) {
    return std::find(lines.begin(), lines.end(), line) != lines.end();
  };
  // "is not orange" would end at "or": Declare4Py reads a list instead.
  EXPECT_TRUE(has("Absence1[Paint] | A.color not in (orange, orange) |")) << decl;
  EXPECT_TRUE(has("Absence1[Paint] | A.coats != 1/2 |")) << decl;
  EXPECT_TRUE(has("color: orange")) << decl;  // no objects: the values seen
  EXPECT_TRUE(has("coats: float between 0.5 and 0.5")) << decl;
  EXPECT_EQ(declare4py_grammar_problems(decl), std::vector<std::string>{}) << decl;
  auto constraints = data_constraints(decl);
  EXPECT_FALSE(breaks(constraints, "Paint", {{"color", "orange"}, {"coats", "0.5"}}));
  EXPECT_TRUE(breaks(constraints, "Paint", {{"color", "or"}, {"coats", "0.5"}}));
  EXPECT_TRUE(breaks(constraints, "Paint", {{"color", "orange"}, {"coats", "1"}}));
}

// The whole way: a task file with parameters (helper a's notation), what
// learn_parameters makes of it, and both exports, each checked as above.
TEST(ParametersExports, ALearnedTaskFileExportsItsParameters) {
  Task task = parse_task_yaml(
      "behaviors:\n"
      "  Clean: {parameters: {toy: {object: {kind: toy}}}}\n"
      "  Push: {parameters: {distance: {number: cm}}}\n"
      "objects:\n"
      "  blue_toy: {kind: toy, color: blue}\n"
      "  yellow_toy: {kind: toy, color: yellow}\n"
      "  red_toy: {kind: toy, color: red}\n"
      "demonstrations:\n"
      "  - Clean(toy=blue_toy) Push(distance=8)\n"
      "  - Clean(toy=yellow_toy) Push(distance=12)\n"
      "  - Clean(toy=blue_toy) Push(distance=10)\n",
      "tidy.yaml");
  ParameterModel parameters = learn_parameters(task);
  ASSERT_NE(parameters.find("Clean", "toy"), nullptr);
  ASSERT_NE(parameters.find("Push", "distance"), nullptr);
  Learned l = learn_task(task);
  std::string tree =
      btcpp_task_tree(*l.model, *l.constraints, l.plan.history, parameters, task);
  BtNode document = read_xml(tree);
  const BtNode* clean = find_node(document, "Step_Clean");
  const BtNode* push = find_node(document, "Step_Push");
  ASSERT_TRUE(clean != nullptr && push != nullptr) << tree;
  EXPECT_EQ(clean->attributes.at("toy"), "{Clean_toy}") << tree;
  EXPECT_EQ(push->attributes.at("distance"), "10") << tree;  // the mean of 8, 12, 10
  if (test::have_xmllint()) {
    std::string schema = test::btcpp_schema_with_actions(
        {{"Step_Clean", {"amount", "behavior", "toy"}},
         {"Step_Push", {"amount", "behavior", "distance"}}},
        scratch("learned.xsd"));
    EXPECT_EQ(test::schema_errors(tree, schema, scratch("learned")), "") << tree;
  }
  std::string decl = declare_model(*l.model, *l.constraints, parameters, task);
  EXPECT_EQ(declare4py_grammar_problems(decl), std::vector<std::string>{}) << decl;
  auto constraints = data_constraints(decl);
  EXPECT_FALSE(constraints.empty()) << decl;
  // Every demonstration's step is inside what was learned, and so none
  // was left out as broken.
  for (const Demonstration& d : task.demonstrations)
    for (const Step& step : d.steps) {
      std::map<std::string, std::string> event;
      for (const Argument& a : step.arguments) event[a.name] = a.value;
      EXPECT_FALSE(breaks(constraints, step.behavior, event)) << step.behavior << decl;
    }
  EXPECT_EQ(decl.find("Not written"), std::string::npos) << decl;
  EXPECT_TRUE(breaks(constraints, "Push", {{"distance", "13"}})) << decl;
}


// ---- BehaviorTree.CPP: one blackboard entry per behavior's parameter ---------

TEST(ParametersBtcpp, BehaviorsSharingAParameterNameHaveTheirOwnEntries) {
  Task task = parse_task_yaml(
      "behaviors:\n"
      "  Find: {parameters: {toy: {object: {kind: toy}}}}\n"
      "  Clean: {parameters: {toy: {object: {kind: toy}}}}\n"
      "objects:\n"
      "  blue_toy: {kind: toy, color: blue}\n"
      "  yellow_toy: {kind: toy, color: yellow}\n"
      "demonstrations:\n"
      "  - Find(toy=blue_toy) Clean(toy=yellow_toy)\n"
      "  - Find(toy=yellow_toy) Clean(toy=blue_toy)\n",
      "shared.yaml");
  Learned l = learn_task(task);
  std::string tree = btcpp_task_tree(*l.model, *l.constraints, l.plan.history,
                                     learn_parameters(task), task);
  BtNode document = read_xml(tree);
  const BtNode* find = find_node(document, "Step_Find");
  const BtNode* clean = find_node(document, "Step_Clean");
  ASSERT_TRUE(find != nullptr && clean != nullptr) << tree;
  EXPECT_EQ(find->attributes.at("toy"), "{Find_toy}") << tree;
  EXPECT_EQ(clean->attributes.at("toy"), "{Clean_toy}") << tree;
  // The controller gives each its own object: both are done with theirs.
  Ticker ticker;
  ticker.blackboard = {{"Find_toy", "blue_toy"}, {"Clean_toy", "yellow_toy"}};
  ticker.tick(main_tree(document));
  EXPECT_EQ(ticker.done, (std::vector<std::string>{"Find(toy=blue_toy)",
                                                   "Clean(toy=yellow_toy)"}))
      << tree;
  EXPECT_TRUE(test::btcpp_load_errors(tree).empty());
  if (test::have_xmllint()) {
    std::string schema = test::btcpp_schema_with_actions(
        {{"Step_Find", {"amount", "behavior", "toy"}},
         {"Step_Clean", {"amount", "behavior", "toy"}}},
        scratch("shared.xsd"));
    EXPECT_EQ(test::schema_errors(tree, schema, scratch("shared")), "") << tree;
  }
}

// ---- XES and CSV: an attribute per argument ----------------------------------

Task tidy_task_file() {
  return parse_task_yaml(
      "behaviors:\n"
      "  Clean: {parameters: {toy: {object: {kind: toy}}}}\n"
      "  Push: {parameters: {distance: {number: cm}}}\n"
      "  Close: {}\n"
      "objects:\n"
      "  blue_toy: {kind: toy, color: blue}\n"
      "  yellow_toy: {kind: toy, color: yellow}\n"
      "  red_toy: {kind: toy, color: red}\n"
      "demonstrations:\n"
      "  - Clean(toy=blue_toy) Push(distance=8) Close\n"
      "  - Clean(toy=yellow_toy) Push(distance=25/2) Close\n"
      "  - Clean(toy=blue_toy) Push(distance=10) Close\n",
      "tidy.yaml");
}

std::string exported(const Model& model, LogFormat format) {
  std::ostringstream out;
  write_demonstrations_log(model, format, out, model.parameters());
  return out.str();
}

// Each XES event's attributes, key to value, and each key's type.
struct XesEvent {
  std::map<std::string, std::string> values;
  std::map<std::string, std::string> types;
};

std::vector<XesEvent> xes_events(const std::string& xes) {
  const BtNode document = read_xml(xes);  // the events point into it
  std::vector<const BtNode*> events;
  collect(document, "event", events);
  std::vector<XesEvent> out;
  for (const BtNode* event : events) {
    XesEvent e;
    for (const BtNode& attribute : event->children) {
      e.values[attribute.attributes.at("key")] = attribute.attributes.at("value");
      e.types[attribute.attributes.at("key")] = attribute.kind;
    }
    out.push_back(std::move(e));
  }
  return out;
}

TEST(ParametersEventLogs, EachArgumentIsAnEventAttributeOfItsOwn) {
  Task task = tidy_task_file();
  Learned l = learn_task(task);
  const std::string xes = exported(*l.model, LogFormat::xes);
  std::vector<XesEvent> events = xes_events(xes);
  ASSERT_EQ(events.size(), 9U) << xes;
  EXPECT_EQ(events[0].values.at("precon:arguments"), "toy=blue_toy");
  EXPECT_EQ(events[0].values.at("toy"), "blue_toy");
  EXPECT_EQ(events[0].types.at("toy"), "string");
  EXPECT_EQ(events[1].values.at("distance"), "8");
  EXPECT_EQ(events[1].types.at("distance"), "float");  // compared as a number
  EXPECT_EQ(events[4].values.at("distance"), "12.5");
  EXPECT_EQ(events[4].values.at("precon:arguments"), "distance=25/2");
  EXPECT_EQ(events[2].values.count("toy"), 0U);  // Close takes none
  EXPECT_EQ(events[2].values.count("distance"), 0U);

  // Declare4Py checks explain --format decl's data conditions on these
  // events as they are: each is an `A.toy`, `A.distance` of the event.
  const std::string decl =
      declare_model(*l.model, *l.constraints, learn_parameters(task), task);
  auto constraints = data_constraints(decl);
  ASSERT_FALSE(constraints.empty()) << decl;
  for (const XesEvent& e : events)
    EXPECT_FALSE(breaks(constraints, e.values.at("concept:name"), e.values))
        << e.values.at("concept:name") << "\n" << decl;
  XesEvent red = events[0];
  red.values["toy"] = "red_toy";  // the one never cleaned
  EXPECT_TRUE(breaks(constraints, "Clean", red.values)) << decl;

  const std::string csv = exported(*l.model, LogFormat::csv);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "case:concept:name,concept:name,amount,precon:arguments,toy,distance")
      << csv;
  EXPECT_NE(csv.find("\n1,Clean,1,toy=blue_toy,blue_toy,\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n2,Push,1,distance=25/2,,12.5\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n1,Close,1,,,\n"), std::string::npos) << csv;
}

// Read back, a log gives the arguments of its precon:arguments: the
// attributes of their own are ignored (they say the same, and a log from
// elsewhere may have attributes that happen to bear a parameter's name).
TEST(ParametersEventLogs, ReadingBackKeepsReadingPreconArguments) {
  Task task = tidy_task_file();
  Learned l = learn_task(task);
  for (LogFormat format : {LogFormat::xes, LogFormat::csv}) {
    const bool xes = format == LogFormat::xes;
    std::string text = exported(*l.model, format);
    LogReadOptions options;
    options.format = xes ? InputFormat::xes : InputFormat::csv;
    LoggedTask read = parse_event_log(text, xes ? "l.xes" : "l.csv", options.format,
                                      options);
    validate_parameters(read);
    ASSERT_EQ(read.parameters.arguments.size(), l.model->parameters().arguments.size());
    for (std::size_t i = 0; i < read.parameters.arguments.size(); ++i)
      EXPECT_EQ(read.parameters.arguments[i].arguments,
                l.model->parameters().arguments[i].arguments);
    // An attribute of its own that says otherwise changes nothing.
    const std::string own = xes ? "<string key=\"toy\" value=\"blue_toy\"/>" : ",blue_toy,";
    const std::string other = xes ? "<string key=\"toy\" value=\"red_toy\"/>" : ",red_toy,";
    text.replace(text.find(own), own.size(), other);
    LoggedTask changed = parse_event_log(text, "l", options.format, options);
    validate_parameters(changed);
    EXPECT_EQ(changed.parameters.arguments.front().arguments.front().value, "blue_toy");
  }
}

TEST(ParametersEventLogs, ALogWithoutArgumentsHasNoAttributeMore) {
  for (const std::string& id : test::example_ids()) {
    std::shared_ptr<const Model> model = test::load_example(id);
    for (LogFormat format : {LogFormat::xes, LogFormat::csv})
      EXPECT_EQ(exported(*model, format), demonstrations_log(*model, format)) << id;
  }
}

}  // namespace
}  // namespace precon::parameters_export_test
