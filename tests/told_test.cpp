// Told facts and the teacher's questions (issue 31; docs/constraints.md,
// "Told facts" and "Questions"): answering every question from the
// generating order gives exactly that order; told facts are kept through
// model files, --add and merge; bad told facts are refused with their
// location.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "formats/declare/declare.hpp"
#include "formats/json/json.hpp"
#include "learn/merge.hpp"
#include "precon/exec/policy_factory.hpp"
#include "precon/exec/run.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/learn/questions.hpp"
#include "precon/present/explain.hpp"
#include "precon/task/catalogue.hpp"
#include "tests/parameters_support.hpp"
#include "tests/test_support.hpp"
#include "tools/generate.hpp"

namespace precon {
namespace {

// The generating order's closure over behavior indices: a before b.
std::vector<std::vector<bool>> generating_closure(const TaskGenerator& g) {
  const auto& bs = g.behaviors();
  const std::size_t n = bs.size();
  std::vector<std::vector<bool>> before(n, std::vector<bool>(n, false));
  for (std::size_t b = 0; b < n; ++b) {
    for (std::size_t a : bs[b].after) before[a][b] = true;
    if (bs[b].chained && b > 0) before[b - 1][b] = true;
  }
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        if (before[i][k] && before[k][j]) before[i][j] = true;
  return before;
}

// The teacher who knows the generating order: Y's preconditions are every
// behavior done every time that the order puts before it (that the task
// has; an optional one is before Y only when both are done, which "Y needs
// X" does not say), Y is required when every demonstration has it.
ToldFacts answer(const ToldFacts& told, const Question& q, const TaskGenerator& g,
                 const std::vector<std::vector<bool>>& before,
                 const Catalogue& catalogue) {
  const auto& bs = g.behaviors();
  std::size_t y = 0;
  while (bs[y].id != q.behavior) ++y;
  ToldFacts more;
  if (q.kind == QuestionKind::preconditions) {
    ToldPreconditions p{ToldName{q.behavior, {}}, {}};
    for (std::size_t x = 0; x < bs.size(); ++x) {
      if (before[x][y] && bs[x].presence == 100 && catalogue.find(bs[x].id) != nullptr)
        p.needs.push_back(ToldName{bs[x].id, {}});
    }
    more.preconditions.push_back(std::move(p));
  } else if (q.kind == QuestionKind::alternatives) {
    // The generator makes no choices: its optional behaviors are independent.
    ToldGroup group;
    for (const auto& o : q.options) group.behaviors.push_back(ToldName{o, {}});
    more.not_alternatives.push_back(std::move(group));
  } else {
    (bs[y].presence == 100 ? more.required : more.optional)
        .push_back(ToldName{q.behavior, {}});
  }
  return merge_told(told, more);
}

GenerateOptions random_options() {
  GenerateOptions o;
  o.behaviors = *rc::gen::inRange<std::size_t>(2, 9);
  o.demonstrations = *rc::gen::inRange<std::size_t>(1, 7);
  o.seed = *rc::gen::arbitrary<std::uint64_t>();
  o.chain_percent = *rc::gen::element<std::size_t>(0, 20, 50);
  o.optional_percent = *rc::gen::element<std::size_t>(0, 20, 50);
  o.repeat_percent = *rc::gen::element<std::size_t>(0, 20);
  o.max_predecessors = *rc::gen::inRange<std::size_t>(1, 4);
  return o;
}

std::string demonstrations_of(const TaskGenerator& g) {
  std::string text;
  for (std::size_t d = 0; d < g.options().demonstrations; ++d)
    text += g.demonstration_text(d) + "\n";
  return text;
}

// Learned "a before b" over behaviors: within a unit, by member order;
// else between the units' first occurrences.
bool learned_before(const Model& model, const Constraints& c, const std::string& a,
                    const std::string& b) {
  auto wa = *model.locate(a);
  auto wb = *model.locate(b);
  if (wa.unit == wb.unit) return wa.member < wb.member;
  return c.precedes(*c.instance_of(wa.unit, 1), *c.instance_of(wb.unit, 1));
}

RC_GTEST_PROP(Teacher, AnsweringEveryQuestionFromTheGeneratingOrderGivesExactlyThatOrder,
              ()) {
  TaskGenerator g(random_options());
  const auto before = generating_closure(g);
  Model model = Model::learn(parse_task_text(demonstrations_of(g), "generated.txt"));
  const ConstraintOptions options;
  std::size_t asked = 0;
  for (;;) {
    Constraints c = Constraints::learn(model, options);
    std::vector<Question> qs = questions(model, c);
    // The ranking is a function of the model: the same list twice.
    RC_ASSERT(qs.size() == questions(model, Constraints::learn(model, options)).size());
    if (qs.empty()) break;
    RC_ASSERT(++asked <= 4 * g.behaviors().size());
    model =
        model.with_told(answer(model.told(), qs.front(), g, before, model.catalogue()));
  }
  Constraints c = Constraints::learn(model, options);
  const auto& bs = g.behaviors();
  for (std::size_t a = 0; a < bs.size(); ++a) {
    for (std::size_t b = 0; b < bs.size(); ++b) {
      if (a == b || bs[a].presence != 100 || !model.locate(bs[a].id) ||
          !model.locate(bs[b].id))
        continue;
      RC_ASSERT(learned_before(model, c, bs[a].id, bs[b].id) == before[a][b]);
    }
  }
  // A told order is required, never a habit.
  for (const auto& p : c.habitual()) RC_ASSERT(!p.told);
  for (const auto& [x, y] : c.told_orders()) RC_ASSERT(c.precedes(x, y));
  // The robot, planning alone, never breaks what it was told.
  auto shared = std::make_shared<const Model>(model);
  auto policy = make_policy(Mode::generalize, shared, options);
  SessionState state = execute(shared, policy, *rc::gen::arbitrary<std::uint64_t>());
  std::map<std::string, std::size_t> first;
  for (std::size_t i = 0; i < state.steps.size(); ++i)
    first.emplace(state.steps[i].behavior, i);
  for (const auto& p : model.told().preconditions) {
    auto y = first.find(p.behavior.id);
    if (y == first.end()) continue;
    for (const auto& x : p.needs) {
      if (!model.locate(x.id)) continue;
      auto at = first.find(x.id);
      RC_ASSERT(at != first.end());
      RC_ASSERT(at->second < y->second);
    }
  }
}

RC_GTEST_PROP(Teacher, TheQuestionsAreTheSameForTheSameTask, ()) {
  TaskGenerator g(random_options());
  std::string text = demonstrations_of(g);
  Model a = Model::learn(parse_task_text(text, "a.txt"));
  Model b = Model::learn(parse_task_text(text, "b.txt"));
  auto qa = questions(a, Constraints::learn(a));
  auto qb = questions(b, Constraints::learn(b));
  RC_ASSERT(qa.size() == qb.size());
  for (std::size_t i = 0; i < qa.size(); ++i) {
    RC_ASSERT(qa[i].text() == qb[i].text());
    RC_ASSERT(qa[i].score == qb[i].score);
  }
  for (std::size_t i = 1; i < qa.size(); ++i) RC_ASSERT(qa[i - 1].score >= qa[i].score);
}

const char* kTea = R"(# tea
name: tea
demonstrations:
  - "W Bo T P"
  - "T W Bo P"
  - "W T Bo P"
)";

Task tea_with(const std::string& told) {
  return parse_task_yaml(std::string(kTea) + told, "tea.yaml");
}

TEST(Told, APreconditionIsRequiredAndTheOtherOrdersIntoItAreHabits) {
  Model model = Model::learn(tea_with("preconditions: {P: [Bo]}\n"));
  Constraints c = Constraints::learn(model);
  auto id = [&](const std::string& b) {
    return *c.instance_of(model.locate(b)->unit, 1);
  };
  EXPECT_TRUE(c.precedes(id("Bo"), id("P")));
  EXPECT_TRUE(c.pair(id("Bo"), id("P")).told);
  EXPECT_EQ(c.pair(id("Bo"), id("P")).strength, 1);
  // W before P is implied (W before Bo, learned), T before P is a habit now.
  EXPECT_FALSE(c.precedes(id("T"), id("P")));
  EXPECT_EQ(c.pair(id("T"), id("P")).strength, 0);
  // Without the told fact, T before P is a candidate like the others.
  Model plain = Model::learn(tea_with(""));
  Constraints p = Constraints::learn(plain);
  EXPECT_GT(p.pair(*p.instance_of(plain.locate("T")->unit, 1),
                   *p.instance_of(plain.locate("P")->unit, 1))
                .strength,
            0.5);
}

TEST(Told, ATaskFilesToldFactsSurviveTheModelFileAddAndMerge) {
  Task task =
      tea_with("preconditions:\n  P: [Bo, T]\n  T: []\nrequired: [W]\noptional: [Bo]\n");
  Model model = Model::learn(task);
  Model loaded = load_model(save_model(model), "tea.json");
  EXPECT_EQ(loaded.told(), task.told);
  EXPECT_EQ(nlohmann::json::parse(save_model(model))["version"], kModelFormatVersion);
  // --add keeps them (the task rebuilt from the model, more demonstrations).
  Model added = add_demonstrations(
      loaded, parse_task_text("W T Bo P\n", "more.txt").demonstrations);
  EXPECT_EQ(added.told(), task.told);
  // merge: the union; the same fact twice is kept once.
  Model other = Model::learn(tea_with("preconditions: {Bo: [W]}\nrequired: [W]\n"));
  Model merged = merge_models(loaded, other);
  EXPECT_NE(merged.told().preconditions_of("Bo"), nullptr);
  EXPECT_NE(merged.told().preconditions_of("P"), nullptr);
  EXPECT_EQ(merged.told().required.size(), 1u);
  Task combined = combine_tasks(task, tea_with("preconditions: {Bo: [W]}\n"));
  EXPECT_NE(combined.told.preconditions_of("Bo"), nullptr);
}

TEST(Told, TwoFilesThatDisagreeAreAnErrorNamingBoth) {
  Task a = tea_with("preconditions: {P: [Bo]}\n");
  Task b = parse_task_yaml(std::string(kTea) + "preconditions: {P: [T]}\n", "other.yaml");
  try {
    (void)combine_tasks(a, b);
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    std::string what = e.what();
    EXPECT_NE(what.find("tea.yaml:7"), std::string::npos) << what;
    EXPECT_NE(what.find("other.yaml:7"), std::string::npos) << what;
  }
  Task r = tea_with("required: [P]\n");
  Task o = parse_task_yaml(std::string(kTea) + "optional: [P]\n", "other.yaml");
  EXPECT_THROW((void)merge_models(Model::learn(r), Model::learn(o)), InputError);
}

struct BadTold {
  std::string told;
  int line;
  int column;
  std::string message;
};

TEST(Told, BadToldFactsAreRefusedWithTheirPlace) {
  const std::vector<BadTold> cases = {
      {"preconditions: {P: [X]}\n", 7, 21, "'X', which is not a behavior"},
      {"preconditions: {Z: [W]}\n", 7, 17, "'Z', which is not a behavior"},
      {"preconditions: {P: [T], T: [P]}\n", 7, 29, "close a cycle"},
      {"preconditions: {P: [P]}\n", 7, 21, "cannot need itself"},
      {"preconditions: {P: [T, T]}\n", 7, 24, "listed twice"},
      {"required: [W, W]\n", 7, 15, "told twice"},
      {"required: [W]\noptional: [W]\n", 8, 12, "both required"},
      {"preconditions: [P]\n", 7, 17, "mapping of behavior IDs"},
      {"preconditions: [{behavior: P, need: [Bo]}]\n", 7, 31, "unknown key 'need'"},
      {"preconditions: [{behavior: P, needs: Bo}]\n", 7, 38, "as a list"},
      {"preconditions: [{needs: [Bo]}]\n", 7, 17, "{behavior: P, needs: [Bo, T]}"},
      {"preconditions: [{behavior: P, needs: [X]}]\n", 7, 39,
       "'X', which is not a behavior"},
      {"preconditions: [{behavior: P, needs: []}, {behavior: P, needs: [T]}]\n", 7, 54,
       "told twice"},
      {"required: W\n", 7, 11, "list of behavior IDs"},
      {"preconditions: {P: Bo}\n", 7, 20, "as a list"},
  };
  for (const auto& bad : cases) {
    try {
      (void)tea_with(bad.told);
      ADD_FAILURE() << "accepted: " << bad.told;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().line, bad.line) << bad.told << e.what();
      EXPECT_EQ(e.where().column, bad.column) << bad.told << e.what();
      EXPECT_NE(std::string(e.what()).find(bad.message), std::string::npos)
          << bad.told << e.what();
    }
  }
}

TEST(Told, ADemonstrationThatBreaksAToldFactIsNamedNotDropped) {
  Model model =
      Model::learn(parse_task_yaml("demonstrations:\n  - \"W Bo T P\"\n  - \"T W P Bo\"\n"
                                   "behaviors: {W: , Bo: , T: , P: , M: }\n"
                                   "preconditions: {P: [Bo]}\nrequired: [M]\n",
                                   "t.yaml"));
  std::size_t total = 0;
  auto breaks = told_breaks(model, 10, &total);
  ASSERT_EQ(total, 3u);
  EXPECT_EQ(breaks[0].demonstration, 0u);
  EXPECT_EQ(breaks[0].fact, "M is needed every time");
  EXPECT_EQ(breaks[1].line, 3);
  EXPECT_EQ(breaks[1].fact, "P needs Bo");
  EXPECT_EQ(breaks[1].what, "P at step 3 with no Bo before it");
  EXPECT_EQ(model.demonstration_count(), 2u);
  EXPECT_EQ(told_breaks(model, 1, &total).size(), 1u);
  EXPECT_EQ(total, 3u);
}

TEST(Told, TheDeclareExportHasTheToldOrdersAsTold) {
  // T before P in 2 of 3 demonstrations: no candidate, but told.
  Model model = Model::learn(
      parse_task_yaml("demonstrations:\n  - \"W T P\"\n  - \"T W P\"\n  - \"W P T\"\n"
                      "preconditions: {P: [T]}\n",
                      "t.yaml"));
  std::string decl = declare_model(model, Constraints::learn(model));
  // Written though demonstration 3 breaks it: a told fact is never hidden.
  EXPECT_NE(decl.find("# T before P (told by the teacher; in 2 of 3 demonstrations with "
                      "both); demonstration 3 breaks it, and it is written as told\n"
                      "Precedence[T, P] | | |\n"),
            std::string::npos)
      << decl;
  EXPECT_NE(decl.find("Precedence[T, P]"), std::string::npos) << decl;
  Model plain = Model::learn(parse_task_yaml(
      "demonstrations:\n  - \"W T P\"\n  - \"T W P\"\n  - \"W P T\"\n", "t.yaml"));
  EXPECT_EQ(declare_model(plain, Constraints::learn(plain)).find("Precedence[T, P]"),
            std::string::npos);
}

// --- the index of ToldFacts -------------------------------------------------

// The lookups as docs/constraints.md states them, by a plain scan over the
// facts in the order told: the first entry about a behavior.
const ToldPreconditions* scanned_preconditions_of(const ToldFacts& t,
                                                  std::string_view y) {
  for (const auto& p : t.preconditions.entries()) {
    if (p.behavior.id == y) return &p;
  }
  return nullptr;
}
bool scanned_in(const ToldList<ToldName>& list, std::string_view y) {
  return std::any_of(list.entries().begin(), list.entries().end(),
                     [&](const ToldName& n) { return n.id == y; });
}
// x before y through the told preconditions: the closure, by rounds.
bool scanned_needs(const ToldFacts& t, std::string_view y, std::string_view x) {
  std::set<std::string> reached{std::string(y)};
  for (bool grew = true; grew;) {
    grew = false;
    for (const auto& p : t.preconditions.entries()) {
      if (reached.count(p.behavior.id) == 0 ||
          scanned_preconditions_of(t, p.behavior.id) != &p)
        continue;
      for (const auto& n : p.needs) {
        if (n.id == x) return true;
        grew = reached.insert(n.id).second || grew;
      }
    }
  }
  return false;
}

const std::vector<std::string> kIds = {"a", "b", "c", "d", "e", "f", "g", "h"};

ToldName random_name() { return ToldName{*rc::gen::elementOf(kIds), {}}; }

ToldPreconditions random_preconditions() {
  ToldPreconditions p{random_name(), {}};
  for (std::size_t n = *rc::gen::inRange<std::size_t>(0, 4); n > 0; --n)
    p.needs.push_back(random_name());
  return p;
}

// Facts made by every way of changing them (duplicates and cycles too: the
// lookups are defined on any facts, valid or not).
void change_randomly(ToldFacts& t) {
  switch (*rc::gen::inRange(0, 8)) {
    case 0:
      t.preconditions.push_back(random_preconditions());
      break;
    case 1:
      // Braces: clang 14 has no parenthesized aggregate initialization (P0960).
      t.preconditions.emplace_back(
          ToldPreconditions{random_name(), std::vector<ToldName>{random_name()}});
      break;
    case 2:
      t.required.push_back(random_name());
      break;
    case 3:
      t.optional.emplace_back(random_name());
      break;
    case 4: {
      std::vector<ToldName> names;
      for (std::size_t n = *rc::gen::inRange<std::size_t>(0, 5); n > 0; --n)
        names.push_back(random_name());
      (*rc::gen::arbitrary<bool>() ? t.required : t.optional) = names;
      break;
    }
    case 5: {
      std::vector<ToldPreconditions> all;
      for (std::size_t n = *rc::gen::inRange<std::size_t>(0, 5); n > 0; --n)
        all.push_back(random_preconditions());
      t.preconditions = std::move(all);
      break;
    }
    case 6:
      t.required.clear();
      break;
    default: {
      ToldFacts copy = t;  // through a copy and a move, then the original dies
      t = ToldFacts{};
      t = std::move(copy);
      break;
    }
  }
}

void assert_lookups_are_the_scans(const ToldFacts& t) {
  std::vector<std::string> ids = kIds;
  ids.push_back("none of them");
  for (const auto& y : ids) {
    RC_ASSERT(t.preconditions_of(y) == scanned_preconditions_of(t, y));
    RC_ASSERT(t.is_required(y) == scanned_in(t.required, y));
    RC_ASSERT(t.is_optional(y) == scanned_in(t.optional, y));
    for (const auto& x : ids) RC_ASSERT(t.needs(y, x) == scanned_needs(t, y, x));
  }
}

RC_GTEST_PROP(Told, TheIndexedLookupsAreThePlainScans, ()) {
  ToldFacts t;
  for (std::size_t n = *rc::gen::inRange<std::size_t>(0, 30); n > 0; --n) {
    change_randomly(t);
    assert_lookups_are_the_scans(t);
  }
  // A copy is a value: its own entries, equal, and its lookups point into it,
  // whatever happens to the original afterwards.
  ToldFacts copy = t;
  RC_ASSERT(copy == t);
  for (const auto& y : kIds) {
    const ToldPreconditions* p = copy.preconditions_of(y);
    RC_ASSERT(p == nullptr ||
              (p >= copy.preconditions.entries().data() &&
               p < copy.preconditions.entries().data() + copy.preconditions.size()));
  }
  const ToldFacts before = copy;
  change_randomly(t);
  t.preconditions.push_back(random_preconditions());
  t = ToldFacts{};
  RC_ASSERT(copy == before);
  assert_lookups_are_the_scans(copy);
}

// Thousands of facts: validating, merging and looking them all up stay
// linear (a scan per lookup made this quadratic); a count of steps, not a
// clock: every lookup is answered and the facts are those told.
TEST(Told, ThousandsOfFactsAreValidatedAndLookedUpByTheIndex) {
  constexpr std::size_t kBehaviors = 5000;
  Catalogue catalogue;
  ToldFacts told;
  for (std::size_t i = 0; i < kBehaviors; ++i) {
    std::string id = "b" + std::to_string(i);
    catalogue.add(BehaviorSpec{id, {}, {Amount(1)}, {}});
    ToldPreconditions p{ToldName{id, {}}, {}};
    if (i > 0) p.needs.push_back(ToldName{"b" + std::to_string(i - 1), {}});
    told.preconditions.push_back(std::move(p));
    (i % 2 == 0 ? told.required : told.optional).push_back(ToldName{id, {}});
  }
  validate_told(told, catalogue);
  ToldFacts merged = merge_told(told, told);
  EXPECT_EQ(merged, told);
  for (std::size_t i = 0; i < kBehaviors; ++i) {
    std::string id = "b" + std::to_string(i);
    ASSERT_NE(merged.preconditions_of(id), nullptr);
    EXPECT_EQ(merged.preconditions_of(id)->behavior.id, id);
    EXPECT_EQ(merged.is_required(id), i % 2 == 0);
    EXPECT_EQ(merged.is_optional(id), i % 2 == 1);
  }
  EXPECT_TRUE(merged.needs("b" + std::to_string(kBehaviors - 1), "b0"));
  EXPECT_FALSE(merged.needs("b0", "b1"));
}

// --- the JSON of told facts -------------------------------------------------

// One writer (formats/json: told_json), the model file's layout, for the
// model file, explain and serve; read back as a --told file it is the facts.
TEST(Told, TheModelFileExplainAndATaskFileReadTheOneJsonLayout) {
  Task task =
      tea_with("preconditions:\n  P: [Bo, T]\n  T: []\nrequired: [W]\noptional: [Bo]\n");
  Model model = Model::learn(task);
  const nlohmann::json expected = {
      {"preconditions",
       nlohmann::json::array({{{"behavior", "P"}, {"needs", {"Bo", "T"}}},
                              {{"behavior", "T"}, {"needs", nlohmann::json::array()}}})},
      {"required", {"W"}},
      {"optional", {"Bo"}}};
  EXPECT_EQ(told_json(model.told()), expected);
  EXPECT_EQ(nlohmann::json::parse(save_model(model))["told"], expected);
  EXPECT_EQ(explain_json(model, Constraints::learn(model))["told"], expected);
  EXPECT_EQ(parse_told_yaml(expected.dump(), "told.json"), task.told);
  EXPECT_EQ(parse_told_yaml(expected.dump(2), "told.json"), task.told);
}

RC_GTEST_PROP(Told, ToldJsonReadsBackAsAToldFile, ()) {
  ToldFacts t;
  for (std::size_t n = *rc::gen::inRange<std::size_t>(0, 12); n > 0; --n)
    change_randomly(t);
  RC_ASSERT(parse_told_yaml(told_json(t).dump(), "told.json") == t);
}

TEST(Told, ATaskFilesToldFactsInTheJsonLayoutAreTheSameFacts) {
  Task listed = tea_with(
      "preconditions:\n  - {behavior: P, needs: [Bo, T]}\n  - behavior: T\n    needs: "
      "[]\n");
  Task mapped = tea_with("preconditions:\n  P: [Bo, T]\n  T: []\n");
  EXPECT_EQ(listed.told, mapped.told);
  EXPECT_EQ(listed.told.preconditions[1].behavior.where.line, 9);
}

// Version 6 for every model (its checksum is XXH64); a model without told
// facts has no "told" key, as before.
TEST(Told, ATaskFileWithoutToldFactsWritesNoToldKey) {
  Model model = Model::learn(tea_with(""));
  EXPECT_EQ(nlohmann::json::parse(save_model(model))["version"], kModelFormatVersion);
  EXPECT_FALSE(nlohmann::json::parse(save_model(model)).contains("told"));
}

// Issue 36: told objects of a parameter's category.
constexpr const char* kToys = test::kToysOfAnUndeterminedCategory;

Task toys_with(const std::string& told, const std::string& file = "toys.yaml") {
  return parse_task_yaml(std::string(kToys) + told, file);
}

TEST(ToldObjects, ReadWrittenAndKeptByTheModelFilesAndMerge) {
  Task task = toys_with("fits: {Clean.toy: [red_small]}\ndoes_not_fit: {Clean.toy: [blue_medium]}\n");
  ASSERT_EQ(task.told.fits.size(), 1u);
  EXPECT_EQ(task.told.fits[0].parameter.id, "Clean.toy");
  EXPECT_EQ(task.told.fits[0].parameter.where.line, 11);
  EXPECT_EQ(task.told.does_not_fit[0].objects[0].id, "blue_medium");
  Model model = Model::learn(task);
  const std::string saved = save_model(model);
  EXPECT_EQ(nlohmann::json::parse(saved)["version"], kModelFormatVersion);
  EXPECT_EQ(load_model(saved, "toys.json").told(), task.told);
  EXPECT_EQ(load_model(save_model_binary_file(model), "toys.bin").told(), task.told);
  // The JSON layout reads back as a told file; the task file's text too.
  EXPECT_EQ(parse_told_yaml(told_json(task.told).dump(), "told.json"), task.told);
  EXPECT_EQ(parse_told_yaml(with_told_facts("", task.told, "told.yaml"), "told.yaml"),
            task.told);
  // Merge: the objects of one parameter joined, each once.
  Model other = Model::learn(toys_with("fits: {Clean.toy: [red_small, blue_medium]}\n"));
  EXPECT_THROW((void)merge_models(model, other), InputError);  // blue_medium both ways
  Model more = Model::learn(toys_with("fits: {Clean.toy: [blue_small]}\n"));
  Model merged = merge_models(model, more);
  ASSERT_EQ(merged.told().fits.size(), 1u);
  EXPECT_EQ(merged.told().fits[0].objects.size(), 2u);
  // Tasks without them: the same version (every model is written as 6).
  EXPECT_EQ(nlohmann::json::parse(save_model(Model::learn(toys_with(""))))["version"],
            kModelFormatVersion);
}

TEST(ToldObjects, BadOnesAreRefusedWithTheirPlace) {
  const std::vector<BadTold> cases = {
      {"fits: {Wash.toy: [red_small]}\n", 11, 8, "'Wash', which is not a behavior"},
      {"fits: {Clean.cup: [red_small]}\n", 11, 8, "has no parameter 'cup'"},
      {"fits: {Clean: [red_small]}\n", 11, 8, "BEHAVIOR.PARAMETER"},
      {"fits: {Clean.toy: [car]}\n", 11, 20, "unknown object 'car'"},
      {"fits: {Clean.toy: [red_small, red_small]}\n", 11, 31, "listed twice"},
      {"fits: {Clean.toy: [red_small]}\ndoes_not_fit: {Clean.toy: [red_small]}\n", 12, 28,
       "told to fit"},
      {"fits: [red_small]\n", 11, 8, "BEHAVIOR.PARAMETER to lists"},
      {"does_not_fit: {Clean.toy: red_small}\n", 11, 27, "lists of objects"},
  };
  for (const auto& bad : cases) {
    try {
      (void)toys_with(bad.told);
      ADD_FAILURE() << "accepted: " << bad.told;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().line, bad.line) << bad.told << e.what();
      EXPECT_EQ(e.where().column, bad.column) << bad.told << e.what();
      EXPECT_NE(std::string(e.what()).find(bad.message), std::string::npos)
          << bad.told << e.what();
    }
  }
}

TEST(ToldObjects, TheQuestionIsAskedAndItsAnswerDecides) {
  Model model = Model::learn(toys_with(""));
  std::vector<Question> asked = questions(model, Constraints::learn(model));
  auto category = std::find_if(asked.begin(), asked.end(), [](const Question& q) {
    return q.kind == QuestionKind::category;
  });
  ASSERT_NE(category, asked.end());
  EXPECT_EQ(category->text(), "Would blue_medium do as Clean's toy?");
  EXPECT_EQ(category->score, doubt(category->probability));
  // Told not to fit: the narrowing on size or color that leaves it out is
  // what is left; a told fit is never asked again.
  Model told = model.with_told(category_answer(*category, false, Location{}));
  for (const Question& q : questions(told, Constraints::learn(told)))
    EXPECT_FALSE(q.kind == QuestionKind::category && q.object == "blue_medium");
  EXPECT_EQ(told.told().does_not_fit.size(), 1u);
}

TEST(ToldObjects, AStepGivenAnObjectToldNotToFitIsAToldBreak) {
  Model model = Model::learn(toys_with("does_not_fit: {Clean.toy: [yellow_big]}\n"));
  std::size_t total = 0;
  auto breaks = told_breaks(model, 10, &total);
  ASSERT_EQ(total, 1u);
  EXPECT_EQ(breaks[0].demonstration, 1u);
  EXPECT_EQ(breaks[0].fact, "yellow_big would not do as Clean's toy");
  EXPECT_EQ(breaks[0].what, "Clean(toy=yellow_big) at step 1");
  EXPECT_EQ(model.demonstration_count(), 2u);
}

}  // namespace
}  // namespace precon
