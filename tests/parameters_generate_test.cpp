// `precon generate --parameters` (issue 36): the demonstrations obey their
// hidden rules, checked by an oracle that reads the rules as docs/
// parameters.md defines them (a category, a choice, a number's range, a
// quantifier, a decision list), not from how the generator makes them; the
// same options give the same bytes; bad flags exit 2; and every output of
// `precon generate` without --parameters is what it was.
#include "tools/generate_parameters.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "precon/util/error.hpp"
#include "precon/util/hash.hpp"
#include "tests/cli_support.hpp"
#include "tests/parameters_support.hpp"

namespace precon {
namespace {

// ----- The oracle: the rules' definitions, over a world built from the task.

// The world of a demonstration's scene: the objects it names, each with its
// declared attributes under what the scene records.
using World = std::map<std::string, Attributes>;

World scene_world(const Task& task, const Demonstration& demo) {
  World world;
  if (demo.states.empty() || demo.states.front().step != 0) {
    for (const auto& object : task.objects) world[object.name] = object.attributes;
    return world;
  }
  for (const auto& recorded : demo.states.front().objects) {
    Attributes attributes;
    for (const auto& object : task.objects) {
      if (object.name == recorded.object) attributes = object.attributes;
    }
    for (const auto& [key, value] : recorded.attributes) attributes[key] = value;
    world[recorded.object] = attributes;
  }
  return world;
}

bool has(const Attributes& attributes, const std::string& key, const std::string& value) {
  auto it = attributes.find(key);
  return it != attributes.end() && it->second == value;
}

// Category: every shared pair, the varying attribute one of the values, no
// excluded pair.
bool belongs(const Attributes& attributes, const Category& category) {
  for (const auto& [key, value] : category.shared) {
    if (!has(attributes, key, value)) return false;
  }
  if (!category.varying.empty()) {
    auto it = attributes.find(category.varying);
    if (it == attributes.end()) return false;
    const auto& values = category.values;
    if (std::find(values.begin(), values.end(), it->second) == values.end()) return false;
  }
  for (const auto& [key, value] : category.excluded) {
    if (has(attributes, key, value)) return false;
  }
  return true;
}

bool holds(const AttributeTest& test, const Attributes& attributes) {
  return has(attributes, test.attribute, test.value) != test.negated;
}

const std::string* argument(const Step& step, const std::string& name) {
  for (const auto& a : step.arguments) {
    if (a.name == name) return &a.value;
  }
  return nullptr;
}

// ObjectChoice: among the present objects of the category, those meeting
// every `prefer` test, the one with the least `order_by` (the most when
// descending); nullopt when there is no single one.
std::optional<std::string> chosen(const World& world, const LearnedParameter& p) {
  std::optional<std::string> best;
  Amount best_value{0};
  bool tie = false;
  for (const auto& [name, attributes] : world) {
    if (!belongs(attributes, p.category)) continue;
    bool preferred = true;
    for (const auto& test : p.choice->prefer) preferred = preferred && holds(test, attributes);
    if (!preferred) continue;
    auto it = attributes.find(p.choice->order_by);
    if (it == attributes.end()) return std::nullopt;
    std::optional<Amount> value = attribute_number(it->second);
    if (!value) return std::nullopt;
    bool better = p.choice->descending ? best_value < *value : *value < best_value;
    if (!best || better) {
      best = name;
      best_value = *value;
      tie = false;
    } else if (*value == best_value) {
      tie = true;
    }
  }
  if (tie) return std::nullopt;
  return best;
}

// DecisionList: the first case whose tests all hold, else `otherwise`; a
// test's subject names an argument of the same step, whose object it reads.
std::string decided(const DecisionList& list, const Step& step, const World& world) {
  for (const auto& c : list.cases) {
    bool all = true;
    for (const auto& test : c.when) {
      const std::string* subject = argument(step, test.subject);
      all = all && subject != nullptr && world.count(*subject) != 0 &&
            holds(test, world.at(*subject));
    }
    if (all) return c.then;
  }
  return list.otherwise;
}

const LearnedParameter* rule_of(const ParameterModel& hidden, const std::string& behavior,
                                const std::string& name) {
  for (const auto& p : hidden.parameters) {
    if (p.behavior == behavior && p.name == name) return &p;
  }
  return nullptr;
}

// What breaks a rule, a line each ("demonstration 2: Put: ..."); none when
// every demonstration of `generator` obeys every hidden rule.
class Violations {
 public:
  explicit Violations(std::size_t demo) : demo_(demo) {}
  void operator()(bool ok, const std::string& what) {
    if (!ok) out_.push_back("demonstration " + std::to_string(demo_) + ": " + what);
  }
  std::vector<std::string> take() { return std::move(out_); }

 private:
  std::size_t demo_;
  std::vector<std::string> out_;
};

void check_arguments(const Task& task, const ParameterModel& hidden, const World& world,
                     const Step& step, Violations& expect) {
  const BehaviorSpec* spec = task.catalogue.find(step.behavior);
  expect(spec != nullptr, step.behavior + " is not in the catalogue");
  if (spec == nullptr) return;
  expect(step.amount == Amount(1), step.behavior + "'s amount is not 1");
  // Every declared parameter given, in declaration order, and nothing else.
  expect(step.arguments.size() == spec->parameters.size(),
         step.behavior + " does not give each parameter once");
  if (step.arguments.size() != spec->parameters.size()) return;
  for (std::size_t i = 0; i < spec->parameters.size(); ++i) {
    const ParameterSpec& declared = spec->parameters[i];
    const Argument& a = step.arguments[i];
    const std::string what = step.behavior + "'s " + a.name + " = " + a.value;
    expect(a.name == declared.name, what + ": not " + declared.name);
    if (declared.kind == ParameterKind::object) {
      expect(world.count(a.value) == 1, what + ": not in the scene");
      if (world.count(a.value) != 1) continue;
    } else {
      expect(a.number.has_value() && attribute_number(a.value) == a.number,
             what + ": not its number");
      if (!a.number) continue;
    }
    const LearnedParameter* p = rule_of(hidden, step.behavior, a.name);
    if (p == nullptr) continue;
    if (p->kind == ParameterKind::object) {
      expect(belongs(world.at(a.value), p->category), what + ": outside its category");
    } else {
      expect(*p->low <= *a.number && *a.number <= *p->high, what + ": outside its range");
    }
    if (p->choice) {
      std::optional<std::string> best = chosen(world, *p);
      expect(best.has_value(), what + ": no single object qualifies");
      expect(best == a.value, what + ": not the one the choice takes");
    }
    if (p->rule) expect(a.value == decided(*p->rule, step, world), what + ": against the rule");
  }
}

std::vector<std::string> violations(const Task& task, const ParameterModel& hidden) {
  std::vector<std::string> out;
  for (std::size_t d = 0; d < task.demonstrations.size(); ++d) {
    Violations expect(d);
    const Demonstration& demo = task.demonstrations[d];
    const World world = scene_world(task, demo);
    std::map<std::string, std::multiset<std::string>> done;  // behavior -> its first argument
    for (const Step& step : demo.steps) {
      check_arguments(task, hidden, world, step, expect);
      if (!step.arguments.empty()) done[step.behavior].insert(step.arguments.front().value);
    }
    // Take and Push once each, Sort once or twice; Put once per object of
    // its category present, and for no other.
    expect(done["Take"].size() == 1, "Take not done once");
    expect(done["Push"].size() == 1, "Push not done once");
    expect(!done["Sort"].empty() && done["Sort"].size() <= 2, "Sort not done once or twice");
    for (const Quantifier& q : hidden.quantifiers) {
      std::multiset<std::string> every;
      for (const auto& [name, attributes] : world) {
        if (belongs(attributes, q.category)) every.insert(name);
      }
      expect(!every.empty(), q.behavior + ": none of its category in the scene");
      expect(done[q.behavior] == every, q.behavior + ": not once for every one of its category");
    }
    for (auto& v : expect.take()) out.push_back(std::move(v));
  }
  return out;
}

std::vector<std::string> hidden_rule_violations(const ParameterTaskGenerator& generator) {
  const Task task = generator.task();
  std::vector<std::string> out = violations(task, generator.hidden());
  if (task.demonstrations.size() != generator.options().demonstrations)
    out.push_back("not as many demonstrations as asked");
  return out;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& line : lines) out += line + "\n";
  return out;
}

ParameterGenerateOptions options(std::size_t objects, std::size_t attributes,
                                 std::size_t values, std::size_t n, std::uint64_t seed) {
  ParameterGenerateOptions o;
  o.objects = objects;
  o.attributes = attributes;
  o.values = values;
  o.demonstrations = n;
  o.seed = seed;
  return o;
}

const LearnedParameter& hidden_parameter(const ParameterTaskGenerator& g,
                                         const std::string& behavior,
                                         const std::string& name) {
  for (const auto& p : g.hidden().parameters) {
    if (p.behavior == behavior && p.name == name) return p;
  }
  throw std::runtime_error("no hidden rule for " + behavior + "'s " + name);
}

TEST(ParametersGenerate, DefaultTaskObeysItsHiddenRules) {
  auto found = hidden_rule_violations(ParameterTaskGenerator(ParameterGenerateOptions{}));
  EXPECT_TRUE(found.empty()) << joined(found);
}

// The oracle sees a broken rule: Put left out for one object, Take of
// another candidate, a distance out of range, Sort to the other place.
TEST(ParametersGenerate, TheOracleSeesABrokenRule) {
  ParameterTaskGenerator g(options(10, 2, 3, 8, 4));
  const Task task = g.task();
  ASSERT_TRUE(violations(task, g.hidden()).empty());
  auto find = [](Demonstration& demo, const std::string& behavior) {
    return std::find_if(demo.steps.begin(), demo.steps.end(),
                        [&](const Step& s) { return s.behavior == behavior; });
  };
  Task put = task;
  put.demonstrations[0].steps.erase(find(put.demonstrations[0], "Put"));
  EXPECT_FALSE(violations(put, g.hidden()).empty());

  Task take = task;
  Demonstration& demo = take.demonstrations[0];
  std::string other;
  for (const auto& o : demo.states[0].objects) {
    if (o.attributes.count("empty") != 0 && o.object != find(demo, "Take")->arguments[0].value)
      other = o.object;
  }
  ASSERT_FALSE(other.empty());
  find(demo, "Take")->arguments[0].value = other;
  EXPECT_FALSE(violations(take, g.hidden()).empty());

  Task push = task;
  Argument& distance = find(push.demonstrations[0], "Push")->arguments[1];
  distance.number = *distance.number + Amount(5);
  distance.value = distance.number->to_string();
  EXPECT_FALSE(violations(push, g.hidden()).empty());

  Task sort = task;
  Argument& place = find(sort.demonstrations[0], "Sort")->arguments[1];
  place.value = place.value == "box" ? "shelf" : "box";
  EXPECT_FALSE(violations(sort, g.hidden()).empty());
}

RC_GTEST_PROP(ParametersGenerate, RandomTasksObeyTheirHiddenRules, ()) {
  const auto objects = *rc::gen::inRange<std::size_t>(8, 41);
  const auto attributes = *rc::gen::inRange<std::size_t>(2, 7);
  const auto values = *rc::gen::inRange<std::size_t>(2, 11);
  const auto n = *rc::gen::inRange<std::size_t>(1, 13);
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  ParameterTaskGenerator generator(options(objects, attributes, values, n, seed));
  auto found = hidden_rule_violations(generator);
  RC_LOG() << joined(found);
  RC_ASSERT(found.empty());
}

// The world shows every rule: two Take candidates, two items Put must do,
// an item of Push's kind outside its colors, Sort's both answers possible.
RC_GTEST_PROP(ParametersGenerate, TheWorldShowsEveryRule, ()) {
  const auto attributes = *rc::gen::inRange<std::size_t>(2, 7);
  const auto values = *rc::gen::inRange<std::size_t>(2, 11);
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  ParameterTaskGenerator g(options(8, attributes, values, 1, seed));
  auto count = [&](const Category& c) {
    return std::count_if(g.header().objects.begin(), g.header().objects.end(),
                         [&](const WorldObject& o) { return belongs(o.attributes, c); });
  };
  const LearnedParameter& take = hidden_parameter(g, "Take", "item");
  RC_ASSERT(count(take.category) >= 2);
  RC_ASSERT(count(g.hidden().quantifiers.at(0).category) >= 2);
  const LearnedParameter& push = hidden_parameter(g, "Push", "item");
  Category push_kind{{{"kind", push.category.shared.at("kind")}}};
  RC_ASSERT(count(push.category) >= 1);
  RC_ASSERT(count(push_kind) > count(push.category));
  RC_ASSERT(push.category.values.size() == (values >= 3 ? 2U : 0U));
  const DecisionCase& sort = hidden_parameter(g, "Sort", "place").rule->cases.at(0);
  Category sort_color{{{"color", sort.when.at(0).value}}};
  const auto items = static_cast<long>(g.options().objects);
  RC_ASSERT(count(sort_color) >= 1);
  RC_ASSERT(count(sort_color) < items);
  // What the members of each category share is what it says, no more.
  auto shared = [&](const Category& c) {
    std::optional<Attributes> common;
    for (const auto& o : g.header().objects) {
      if (!belongs(o.attributes, c)) continue;
      if (!common) {
        common = o.attributes;
        continue;
      }
      for (auto it = common->begin(); it != common->end();)
        it = has(o.attributes, it->first, it->second) ? std::next(it) : common->erase(it);
    }
    return common.value_or(Attributes{});
  };
  RC_ASSERT(shared(take.category) == take.category.shared);
  RC_ASSERT(shared(push.category) == push.category.shared);
  RC_ASSERT(shared(g.hidden().quantifiers.at(0).category) ==
            g.hidden().quantifiers.at(0).category.shared);
  // Push's kind has an item outside its colors that only its color tells
  // apart from one inside them.
  if (values >= 3) {
    bool twin = false;
    for (const auto& outside : g.header().objects) {
      if (!belongs(outside.attributes, push_kind) || belongs(outside.attributes, push.category))
        continue;
      for (const auto& inside : g.header().objects) {
        if (!belongs(inside.attributes, push.category)) continue;
        Attributes a = outside.attributes;
        Attributes b = inside.attributes;
        a.erase("color");
        b.erase("color");
        twin = twin || a == b;
      }
    }
    RC_ASSERT(twin);
  }
  // Take's, Push's and Put's kinds differ where there are three kinds.
  const std::string& put_kind = g.hidden().quantifiers.at(0).category.shared.at("kind");
  RC_ASSERT(take.category.shared.at("kind") != push_kind.shared.at("kind"));
  if (values >= 3) RC_ASSERT(put_kind != take.category.shared.at("kind"));
}

TEST(ParametersGenerate, SameOptionsGiveTheSameBytes) {
  const auto o = options(12, 3, 4, 20, 7);
  EXPECT_EQ(parameter_task_yaml(ParameterTaskGenerator(o)),
            parameter_task_yaml(ParameterTaskGenerator(o)));
  EXPECT_EQ(hidden_rules_json(ParameterTaskGenerator(o)),
            hidden_rules_json(ParameterTaskGenerator(o)));
  auto other = o;
  other.seed = 8;
  EXPECT_NE(parameter_task_yaml(ParameterTaskGenerator(o)),
            parameter_task_yaml(ParameterTaskGenerator(other)));
}

TEST(ParametersGenerate, DemonstrationsDoNotDependOnHowManyAreWritten) {
  ParameterTaskGenerator few(options(10, 2, 3, 3, 5));
  ParameterTaskGenerator many(options(10, 2, 3, 30, 5));
  for (std::size_t d = 0; d < 3; ++d) {
    EXPECT_EQ(few.demonstration(d).steps, many.demonstration(d).steps);
    EXPECT_EQ(format_generated_scene(few.demonstration(d).states.at(0)),
              format_generated_scene(many.demonstration(d).states.at(0)));
  }
  EXPECT_EQ(few.hidden(), many.hidden());
}

// The file is the task: its catalogue, its objects with their attributes,
// and each demonstration as "[scene] steps" in the notation of formats.md.
TEST(ParametersGenerate, TheYamlFileWritesTheTask) {
  ParameterTaskGenerator g(options(9, 3, 3, 6, 11));
  const Task task = g.task();
  YAML::Node root = YAML::Load(parameter_task_yaml(g));
  EXPECT_EQ(root["name"].as<std::string>(), task.name);
  EXPECT_EQ(root["behaviors"]["Take"]["parameters"]["item"].as<std::string>(), "object");
  EXPECT_EQ(root["behaviors"]["Push"]["parameters"]["distance"]["number"].as<std::string>(),
            "cm");
  EXPECT_EQ(root["behaviors"]["Sort"]["parameters"]["place"].as<std::string>(), "object");
  ASSERT_EQ(root["objects"].size(), task.objects.size());
  for (const auto& object : task.objects) {
    for (const auto& [key, value] : object.attributes)
      EXPECT_EQ(root["objects"][object.name][key].as<std::string>(), value);
  }
  ASSERT_EQ(root["demonstrations"].size(), task.demonstrations.size());
  const Demonstration& first = task.demonstrations.front();
  std::string line = root["demonstrations"][0].as<std::string>();
  EXPECT_EQ(line.rfind(format_generated_scene(first.states.at(0)) + " Take(item=", 0), 0U)
      << line;
  EXPECT_NE(line.find(" Push(item="), std::string::npos);
  EXPECT_NE(line.find(", distance="), std::string::npos);
  EXPECT_NE(line.find(", place="), std::string::npos);
}

TEST(ParametersGenerate, StepsAndScenesInTheNotation) {
  Step step;
  step.behavior = "Push";
  step.arguments = {Argument{"item", "item_1"}, Argument{"distance", "10"}};
  EXPECT_EQ(format_generated_step(step), "Push(item=item_1, distance=10)");
  step.arguments.clear();
  EXPECT_EQ(format_generated_step(step), "Push");
  StepState scene;
  scene.objects = {ObjectState{"item_1"}, ObjectState{"item_3", {{"empty", "true"}, {"distance", "12"}}},
                   ObjectState{"box"}};
  EXPECT_EQ(format_generated_scene(scene), "[item_1 item_3.distance=12 item_3.empty=true box]");
}

TEST(ParametersGenerate, RulesInWordsAndJson) {
  ParameterTaskGenerator g(options(10, 2, 3, 4, 1));
  const auto words = describe_hidden_rules(g);
  ASSERT_EQ(words.size(), 6U);
  const auto rules = nlohmann::json::parse(hidden_rules_json(g));
  ASSERT_EQ(rules["rules"].size(), 6U);
  EXPECT_EQ(rules["options"]["seed"], 1);
  std::vector<std::string> kinds;
  for (std::size_t i = 0; i < words.size(); ++i) {
    EXPECT_EQ(rules["rules"][i]["text"], words[i]);
    kinds.push_back(rules["rules"][i]["rule"]);
  }
  EXPECT_EQ(kinds, (std::vector<std::string>{"choice", "category", "number", "category",
                                             "argument", "quantifier"}));
  const std::string take_kind = hidden_parameter(g, "Take", "item").category.shared.at("kind");
  EXPECT_EQ(words[0], "Take's item: the empty " + take_kind + " with the least distance");
  const LearnedParameter& distance = hidden_parameter(g, "Push", "distance");
  EXPECT_EQ(words[2], "Push's distance: " + distance.target->to_string() + " cm (" +
                          distance.low->to_string() + "\u2013" + distance.high->to_string() +
                          " cm)");
  const Category& put = g.hidden().quantifiers.at(0).category;
  EXPECT_EQ(words[5], "Put: every " + put.shared.at("kind") + " whose color is " +
                          put.shared.at("color"));
  EXPECT_EQ(rules["rules"][0]["prefer"][0]["attribute"], "empty");
  EXPECT_EQ(rules["rules"][5]["category"]["shared"]["kind"],
            g.hidden().quantifiers.at(0).category.shared.at("kind"));
}

TEST(ParametersGenerate, OptionsOutOfRangeAreInputErrors) {
  EXPECT_THROW(ParameterTaskGenerator(options(7, 2, 3, 1, 1)), InputError);
  EXPECT_THROW(ParameterTaskGenerator(options(1001, 2, 3, 1, 1)), InputError);
  EXPECT_THROW(ParameterTaskGenerator(options(8, 1, 3, 1, 1)), InputError);
  EXPECT_THROW(ParameterTaskGenerator(options(8, 7, 3, 1, 1)), InputError);
  EXPECT_THROW(ParameterTaskGenerator(options(8, 2, 1, 1, 1)), InputError);
  EXPECT_THROW(ParameterTaskGenerator(options(8, 2, 11, 1, 1)), InputError);
  EXPECT_THROW(ParameterTaskGenerator(options(8, 2, 3, 0, 1)), InputError);
  EXPECT_NO_THROW(ParameterTaskGenerator(options(8, 6, 10, 1, 1)));
}

// ----- The command line.

class ParametersGenerateCli : public test::CliTest {};

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

TEST_F(ParametersGenerateCli, WritesTheTaskAndItsRules) {
  auto r = run("generate --parameters --objects 12 --attributes 3 --values 4 -n 5 --seed 3 -o " +
               path("t.yaml") + " --rules " + path("r.json") + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ParameterTaskGenerator g(options(12, 3, 4, 5, 3));
  EXPECT_EQ(read(path("t.yaml")), parameter_task_yaml(g));
  EXPECT_EQ(read(path("r.json")), hidden_rules_json(g));
  // To stdout, with --format yaml (the only format it writes), the same.
  auto out = run("generate --parameters --objects 12 --attributes 3 --values 4 -n 5 "
                 "--seed 3 --format yaml");
  ASSERT_EQ(out.exit_code, 0) << out.err;
  EXPECT_EQ(out.out, parameter_task_yaml(g));
}

TEST_F(ParametersGenerateCli, BadFlagsExitTwo) {
  for (const char* args : {
           "generate --parameters --objects 7",       // too few items
           "generate --parameters --objects 1001",
           "generate --parameters --attributes 7",
           "generate --parameters --values 1",
           "generate --parameters -n 0",
           "generate --objects 9",                    // needs --parameters
           "generate --rules r.json",
           "generate --parameters --chains 10",       // the order's flags do not apply
           "generate --parameters -a 5",
           "generate --parameters --format text",     // a YAML task file only
       }) {
    auto r = run(std::string(args) + " -o " + path("x.yaml"));
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_FALSE(r.err.empty()) << args;
    EXPECT_FALSE(std::filesystem::exists(path("x.yaml"))) << args;
  }
  auto r = run("generate --parameters --format text");
  EXPECT_NE(r.err.find("YAML"), std::string::npos) << r.err;
}

// ----- Asking about a generated task (docs/learning.md, "Parameters: asking
// the teacher"; docs/parameters.md, "Asking the teacher").

using test::widened_by_one_step;

// The teacher's answer about Push's item, into the task's told facts.
void tell_push(Task& task, const std::string& object, bool fits) {
  auto& lists = fits ? task.told.fits : task.told.does_not_fit;
  std::vector<ToldObjects> entries = lists.entries();
  if (entries.empty()) entries.push_back(ToldObjects{ToldName{"Push.item", {}}, {}});
  entries.front().objects.push_back(ToldName{object, {}});
  lists = entries;
}

// A generated task whose Push category the demonstrations leave open: a
// teacher answers every question about Push's item from the hidden rule,
// learning again after each answer (as precon ask does). Always: the
// category learned takes in every told fit and no told "does not fit", and
// no object is asked about twice (so it ends). At the end the category has
// the hidden one's members among the task's objects, or the answers say
// why not: every widening by one step that would take in a member left out
// takes in an object known outside (told, or for "every" present and not
// done), or the choices are a preference's (no widened hypothesis is
// weighed there). Tagged: whether the values seen first shared an
// attribute by chance (a member of the hidden category without it).
RC_GTEST_PROP(ParametersGenerate, AnsweringPushsQuestionsReachesItsCategoryOrSaysWhyNot,
              ()) {
  const auto objects = *rc::gen::inRange<std::size_t>(8, 33);
  const auto attributes = *rc::gen::inRange<std::size_t>(2, 5);
  const auto n = *rc::gen::inRange<std::size_t>(2, 9);
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  const ParameterTaskGenerator generator(options(objects, attributes, 3, n, seed));
  Task task = generator.task();
  const Category& hidden = hidden_parameter(generator, "Push", "item").category;
  auto attributes_of = [&](const std::string& name) -> const Attributes& {
    for (const auto& o : task.objects)
      if (o.name == name) return o.attributes;
    throw std::runtime_error("no object " + name);
  };
  std::set<std::string> told;
  std::vector<std::string> fits;
  std::vector<std::string> out;
  ParameterModel model = learn_parameters(task);
  const LearnedParameter* push = model.find("Push", "item");
  const bool asked_about = push != nullptr && !push->constant;  // a constant never is
  RC_PRE(asked_about);
  bool by_chance = false;
  for (const auto& o : task.objects) {
    if (!belongs(o.attributes, hidden)) continue;
    for (const auto& [key, value] : push->category.shared)
      by_chance = by_chance || !has(o.attributes, key, value);
  }
  RC_TAG(by_chance ? "shared by chance" : "nothing shared by chance");
  while (push->ask) {
    const std::string object = push->ask->object;
    RC_ASSERT(told.insert(object).second);  // never asked twice, so it ends
    const bool yes = belongs(attributes_of(object), hidden);
    (yes ? fits : out).push_back(object);
    tell_push(task, object, yes);
    model = learn_parameters(task);
    push = model.find("Push", "item");
    const bool learned = push != nullptr;
    RC_ASSERT(learned);
    for (const auto& fit : fits) RC_ASSERT(belongs(attributes_of(fit), push->category));
    for (const auto& no : out) RC_ASSERT(!belongs(attributes_of(no), push->category));
  }
  std::vector<std::string> left_out;
  for (const auto& o : task.objects) {
    if (belongs(o.attributes, hidden) && !belongs(o.attributes, push->category))
      left_out.push_back(o.name);
  }
  RC_TAG(left_out.empty() ? "reached" : push->choice ? "a preference's" : "why not said");
  if (left_out.empty() || push->choice) return;
  // Known outside: told, and for "every" present in a scene and not done.
  std::set<std::string> outside(out.begin(), out.end());
  if (model.quantifier("Push") != nullptr) {
    for (const auto& demo : task.demonstrations) {
      std::set<std::string> done;
      for (const auto& step : demo.steps) {
        if (step.behavior == "Push" && argument(step, "item") != nullptr)
          done.insert(*argument(step, "item"));
      }
      for (const auto& entry : scene_world(task, demo))
        if (done.count(entry.first) == 0) outside.insert(entry.first);
    }
  }
  for (const auto& name : left_out) {
    for (const Category& widened :
         widened_by_one_step(push->category, attributes_of(name))) {
      if (!belongs(attributes_of(name), widened)) continue;
      RC_LOG() << name
               << " is left out; a widening that takes it in takes in nothing outside";
      RC_ASSERT(std::any_of(outside.begin(), outside.end(), [&](const std::string& o) {
        return belongs(attributes_of(o), widened);
      }));
    }
  }
}

// What `precon generate` wrote before --parameters existed (main at
// f5faf2f), byte for byte, by FNV-1a of its output.
TEST_F(ParametersGenerateCli, EveryOutputWithoutParametersIsUnchanged) {
  const std::map<std::string, std::string> before = {
      {"", "fnv1a64:6ec76e852a492d72"},
      {"--format yaml", "fnv1a64:96373071e71f2c7f"},
      {"-a 30 -n 200 --seed 7 --chains 40 --optional 30 --repeats 50 --predecessors 3",
       "fnv1a64:de743f41d121919a"},
      {"-a 30 -n 200 --seed 7 --format yaml --repeats 60", "fnv1a64:ed132fbccebb9a9e"},
      {"-a 1 -n 3 --seed 0", "fnv1a64:af4c5e336065c42a"},
  };
  for (const auto& [args, hash] : before) {
    auto r = run("generate --quiet " + args);
    ASSERT_EQ(r.exit_code, 0) << args << "\n" << r.err;
    Fnv1a fnv;
    fnv += r.out;
    EXPECT_EQ(fnv.hex(), hash) << args;
  }
}

}  // namespace
}  // namespace precon
