// Issue 36, check and eval with parameters: check --file and logs checked
// report a sequence's arguments and states as `check "STEPS"` does; the
// generalize check leaves a quantified behavior's count to the quantifier;
// eval says how often the rules learned from the others predict a held-out
// demonstration's choices (docs/parameters.md, "What check reports" and
// "How eval judges the rules").
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "exec/evaluate.hpp"
#include "exec/evaluate_parameters.hpp"
#include "precon/exec/check.hpp"
#include "precon/exec/learned_task.hpp"
#include "precon/exec/parameters.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/event_log.hpp"
#include "present/check_output.hpp"
#include "present/eval_output.hpp"
#include "tests/cli_support.hpp"
#include "tools/generate_parameters.hpp"

namespace precon::parameters_check_eval_test {
namespace {

using nlohmann::json;

std::string future_work(const std::string& name) {
  return test::source_dir() + "/examples/future-work/" + name;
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

// `check "STEPS"`'s report of one demonstration, as cmd_check makes it.
json steps_json(Checker& checker, const ParameterModel& parameters, const Task& header,
                const Demonstration& demo) {
  CheckReport report = checker.check(demo.steps);
  add_argument_check(report, ArgumentCheck{&parameters, {}}, header, demo.steps,
                     demo.states);
  return check_json(report);
}

json without_place(json report) {
  report.erase("line");
  report.erase("case");
  report.erase("trace");
  return report;
}

// A demonstration changed as a helper might get it wrong: one object
// argument given another object of the world, or one step left out.
Demonstration mutated(Demonstration demo, const Task& header, std::size_t step,
                      std::size_t object, bool drop) {
  if (demo.steps.empty()) return demo;
  step %= demo.steps.size();
  if (drop) {
    demo.steps.erase(demo.steps.begin() + static_cast<std::ptrdiff_t>(step));
    for (auto& s : demo.states) {
      if (s.step > step) --s.step;
    }
    return demo;
  }
  for (auto& a : demo.steps[step].arguments) {
    if (a.number) continue;
    a.value = header.objects[object % header.objects.size()].name;
    break;
  }
  return demo;
}

struct Generated {
  Task task;
  std::shared_ptr<const Model> model;
  std::vector<Demonstration> log;  // never learned from, some changed
};

Generated generate(std::uint64_t seed, std::size_t objects, std::size_t n) {
  ParameterTaskGenerator g(options(objects, 2, 3, n, seed));
  Generated out;
  out.task = g.task();
  out.model = std::make_shared<const Model>(Model::learn(out.task));
  for (std::size_t i = 0; i < 4; ++i) {
    Demonstration demo = g.demonstration(n + i);
    out.log.push_back(demo);
    out.log.push_back(mutated(demo, out.task, seed + i, seed / 7 + i, i % 2 == 1));
  }
  return out;
}

// check --file of these demonstrations in the notation, one a line.
json file_json(Checker& checker, const ArgumentCheck& arguments,
               const std::vector<Demonstration>& log, const std::string& path) {
  {
    std::ofstream file(path);
    for (const auto& demo : log) file << format_demonstration(demo) << "\n";
  }
  std::string out;
  check_sequences(
      checker, path, CheckFormat::json, std::uint64_t{1} << 30,
      [&](std::string_view text) { out += text; }, {}, arguments);
  return json::parse(out);
}

class CheckFile : public test::TempDirTest {};

// The property: check --file and a log checked say of each sequence what
// check "STEPS" says of it, arguments, states and all.
RC_GTEST_PROP(CheckFileProperty, ALogWithArgumentsReportsAsSteps, ()) {
  const auto seed = *rc::gen::inRange<std::uint64_t>(1, 1u << 30);
  const auto objects = *rc::gen::inRange<std::size_t>(8, 13);
  const auto n = *rc::gen::inRange<std::size_t>(3, 8);
  const bool generalize = *rc::gen::arbitrary<bool>();
  const std::string path = ::testing::TempDir() + "precon_parameters_check_eval_" +
                           std::to_string(::getpid()) + ".txt";
  Generated g = generate(seed, objects, n);
  LearnedTask learned(g.model);
  Checker checker = learned.checker(generalize ? Mode::generalize : Mode::imitate);
  const auto parameters = learned.parameters();
  const Task& header = g.model->header();
  const ArgumentCheck arguments{parameters.get(), {}};

  const json lines = file_json(checker, arguments, g.log, path);
  std::remove(path.c_str());
  RC_ASSERT(lines.size() == g.log.size());
  Task log = header_of(g.task);
  log.demonstrations = g.log;
  LoggedTask logged{header_of(g.task), event_log_of(log), parameters_of(log)};
  std::string text;
  check_log(
      checker, logged, CheckFormat::json, [&](std::string_view t) { text += t; }, {},
      arguments);
  const json logs = json::parse(text);
  RC_ASSERT(logs.size() == g.log.size());
  bool broken = false;  // some sequence has an argument outside what was learned
  for (std::size_t i = 0; i < g.log.size(); ++i) {
    const json expected = steps_json(checker, *parameters, header, g.log[i]);
    broken = broken || expected.contains("parameters");
    RC_LOG() << format_demonstration(g.log[i]) << "\n" << expected.dump(2);
    RC_ASSERT(lines[i]["line"] == i + 1);
    RC_ASSERT(without_place(lines[i]) == expected);
    RC_ASSERT(without_place(logs[i]) == expected);
  }
  RC_CLASSIFY(broken, "with a broken argument");
}

TEST_F(CheckFile, ALineReportsAnObjectLeftOut) {
  Task task = load_task(future_work("toys-box-shelf.yaml"));
  auto model = std::make_shared<const Model>(Model::learn(task));
  LearnedTask learned(model);
  Checker checker = learned.checker(Mode::generalize);
  const auto parameters = learned.parameters();
  const std::string path =
      write("log.txt",
            "# a sequence a line, states in brackets\n"
            "[duck car box shelf] Open Put(toy=duck, place=box) "
            "Put(toy=car, place=shelf) Close\n"
            "\n"
            "[duck car box shelf] Open Put(toy=duck, place=box) Close\n");
  std::string out;
  check_sequences(
      checker, path, CheckFormat::text, std::uint64_t{1} << 20,
      [&](std::string_view text) { out += text; }, {},
      ArgumentCheck{parameters.get(), {}});
  EXPECT_NE(out.find("line 2: generalize check of 4 steps: consistent and complete"),
            std::string::npos)
      << out;
  // A prefix: the car may still be put away.
  EXPECT_NE(
      out.find("line 4: generalize check of 3 steps: consistent so far (a prefix: "
               "not complete)\nstill to do: car was left out: Put is done for every "
               "toy\n"),
      std::string::npos)
      << out;
}

TEST_F(CheckFile, WithoutArgumentsAStateIsStillNotAStep) {
  // A task without parameters reads lines as it always did.
  const std::string task = write("t.txt", "A B C\nA C B\n");
  auto model = std::make_shared<const Model>(Model::learn(load_task(task)));
  Checker checker(model);
  const std::string path = write("log.txt", "[a b] A B C\n");
  EXPECT_THROW(check_sequences(checker, path, CheckFormat::text, 1u << 20,
                               [](std::string_view) {}),
               InputError);
}

// The generalize check of a quantified behavior: the number of its steps is
// the number of objects present, judged by check_arguments, not an amount
// compared with the demonstrations' (it said "Put is 1, target 2" beside the
// quantifier's "missing:").
class QuantifiedCount : public ::testing::Test {
 protected:
  void SetUp() override {
    task_ = load_task(future_work("toys-box-shelf.yaml"));
    model_ = std::make_shared<const Model>(Model::learn(task_));
    learned_ = std::make_unique<LearnedTask>(model_);
  }

  CheckReport check(const std::string& text) {
    Demonstration demo = parse_demonstration(text);
    Checker checker = learned_->checker(Mode::generalize);
    CheckReport report = checker.check(demo.steps);
    add_argument_check(report, ArgumentCheck{learned_->parameters().get(), {}},
                       model_->header(), demo.steps, demo.states);
    return report;
  }

  Task task_;
  std::shared_ptr<const Model> model_;
  std::unique_ptr<LearnedTask> learned_;
};

TEST_F(QuantifiedCount, OneToyLeftOutIsMissingAndNoAmount) {
  CheckReport r = check("[duck car box shelf] Open Put(toy=duck, place=box) Close");
  EXPECT_TRUE(r.generalize().amounts.empty()) << check_text(r);
  EXPECT_EQ(check_text(r).find("amount:"), std::string::npos) << check_text(r);
  ASSERT_EQ(r.generalize().missing.size(), 1U) << check_text(r);
  EXPECT_EQ(r.generalize().missing[0], "car was left out: Put is done for every toy");
  EXPECT_TRUE(r.consistent) << check_text(r);
  EXPECT_FALSE(r.complete);
}

TEST_F(QuantifiedCount, MoreToysThanAnyDemonstrationHadAreAllAccepted) {
  // Five toys: the demonstrations did 2, 3 and 4.
  CheckReport r = check(
      "[duck banana star car frog box shelf] Open Put(toy=duck, place=box) "
      "Put(toy=banana, place=box) Put(toy=star, place=box) Put(toy=car, place=shelf) "
      "Put(toy=frog, place=shelf) Close");
  EXPECT_TRUE(r.consistent) << check_text(r);
  EXPECT_TRUE(r.complete) << check_text(r);
  EXPECT_TRUE(r.notes.empty()) << check_text(r);
}

// Pick and Put every toy, a generalized behavior done once per toy: its
// second and later occurrences are the world's, neither required nor fixed
// at a place (it said "Pick+Put#2 always 4th" of a world of one toy, and
// "extra: Pick+Put#4" of one of four).
TEST(QuantifiedUnit, ItsOccurrencesAreAsManyAsTheToys) {
  const Task task = parse_task(
      "name: pick and put every toy\n"
      "behaviors:\n"
      "  Open: {}\n"
      "  Pick: {parameters: {toy: {object: {kind: toy}}}}\n"
      "  Put:  {parameters: {toy: {object: {kind: toy}}}}\n"
      "  Close: {}\n"
      "objects: {a: {kind: toy}, b: {kind: toy}, c: {kind: toy}, d: {kind: toy}, "
      "e: {kind: toy}, box: {kind: place}}\n"
      "demonstrations:\n"
      "  - \"[a b box] Open Pick(toy=a) Put(toy=a) Pick(toy=b) Put(toy=b) Close\"\n"
      "  - \"[a c d box] Open Pick(toy=c) Put(toy=c) Pick(toy=a) Put(toy=a) Pick(toy=d) "
      "Put(toy=d) Close\"\n"
      "  - \"[b e box] Open Pick(toy=e) Put(toy=e) Pick(toy=b) Put(toy=b) Close\"\n",
      "pick.yaml");
  auto model = std::make_shared<const Model>(Model::learn(task));
  LearnedTask learned(model);
  auto check = [&](const std::string& text) {
    Demonstration demo = parse_demonstration(text);
    Checker checker = learned.checker(Mode::generalize);
    CheckReport report = checker.check(demo.steps);
    add_argument_check(report, ArgumentCheck{learned.parameters().get(), {}},
                       model->header(), demo.steps, demo.states);
    return report;
  };
  for (const char* text :
       {"[a box] Open Pick(toy=a) Put(toy=a) Close",
        "[a b c d e box] Open Pick(toy=a) Put(toy=a) Pick(toy=b) Put(toy=b) Pick(toy=c) "
        "Put(toy=c) Pick(toy=d) Put(toy=d) Pick(toy=e) Put(toy=e) Close"}) {
    const CheckReport r = check(text);
    EXPECT_TRUE(r.consistent && r.complete) << text << "\n" << check_text(r);
  }
  const CheckReport left_out = check("[a b box] Open Pick(toy=a) Put(toy=a) Close");
  EXPECT_TRUE(left_out.consistent) << check_text(left_out);
  EXPECT_NE(
      check_text(left_out).find("still to do: b was left out: Pick is done for every "
                                "toy; b was left out: Put is done for every toy\n"),
      std::string::npos)
      << check_text(left_out);
}

TEST_F(QuantifiedCount, ATaskWithoutAQuantifierStillComparesAmounts) {
  const Task task = parse_task_text("A(1) B(2)\nA(1) B(2)\n", "t.txt");
  auto model = std::make_shared<const Model>(Model::learn(task));
  LearnedTask learned(model);
  Checker checker = learned.checker(Mode::generalize);
  CheckReport r = checker.check(parse_steps("A(1) B(5)"));
  EXPECT_FALSE(r.generalize().amounts.empty()) << check_text(r);
}

// eval: the rules learned from the others, in each held-out demonstration's
// world.
TEST(EvalParameters, TheSentencesOfTheThesisArePredicted) {
  Task task = load_task(future_work("toys-box-shelf.yaml"));
  const ParameterModel whole = learn_parameters(task);
  const ParameterEvaluation e = evaluate_parameters(task, whole, {0, 1, 2});
  ASSERT_FALSE(e.empty());
  const PredictionCount* quantifier = nullptr;
  const PredictionCount* place = nullptr;
  for (const auto& c : e.counts) {
    if (c.kind == PredictionKind::quantifier) quantifier = &c;
    if (c.subject() == "Put's place") place = &c;
  }
  ASSERT_NE(quantifier, nullptr);
  // 2, 3 and 4 toys, each count once: the most frequent count of the others
  // is never right. "Every toy" from any two: a toy never present in their
  // scenes is no evidence of a narrower category (the category search), so
  // every scene's toys are all predicted, the last one's four too.
  EXPECT_EQ(quantifier->of, 3U);
  EXPECT_EQ(quantifier->predicted, 3U);
  EXPECT_EQ(quantifier->baseline, 0U);
  ASSERT_NE(place, nullptr);
  EXPECT_EQ(place->kind, PredictionKind::rule);
  EXPECT_EQ(place->of, 9U);
  EXPECT_EQ(place->predicted, 9U);
  EXPECT_EQ(place->baseline, 3U);
}

TEST(EvalParameters, ABehaviorChoiceByTheWorld) {
  Task task = load_task(future_work("sandwich-by-state.yaml"));
  const ParameterModel whole = learn_parameters(task);
  ASSERT_FALSE(whole.choices.empty());
  std::vector<std::size_t> all;
  for (std::size_t d = 0; d < task.demonstrations.size(); ++d) all.push_back(d);
  const ParameterEvaluation e = evaluate_parameters(task, whole, all);
  const PredictionCount* choice = nullptr;
  for (const auto& c : e.counts) {
    if (c.kind == PredictionKind::behavior) choice = &c;
  }
  ASSERT_NE(choice, nullptr);
  EXPECT_EQ(choice->of, task.demonstrations.size());
  EXPECT_LE(choice->predicted, choice->of);
  EXPECT_NE(eval_parameters_text(e).find(choice->subject() + " (behavior): predicted "),
            std::string::npos)
      << eval_parameters_text(e);
}

TEST(EvalParameters, NothingForATaskWithoutParameters) {
  const Task task = parse_task_text("A B\nB A\n", "t.txt");
  const ParameterEvaluation e = evaluate_parameters(task, learn_parameters(task), {0, 1});
  EXPECT_TRUE(e.empty());
  EXPECT_EQ(eval_parameters_text(e), "");
}

// The count of held-out choices per kind, from the demonstrations
// themselves: every argument of a declared parameter but the quantified one.
std::size_t argument_choices(const Task& task, const ParameterModel& whole,
                             const std::vector<std::size_t>& held) {
  std::size_t n = 0;
  for (std::size_t d : held) {
    for (const Step& s : task.demonstrations[d].steps) {
      const Quantifier* q = whole.quantifier(s.behavior);
      for (const Argument& a : s.arguments) {
        if (q == nullptr || q->parameter != a.name) ++n;
      }
    }
  }
  return n;
}

// Against an oracle of the generator's hidden rules: a fold that learns
// exactly the hidden rules predicts every choice they make (the
// demonstrations obey them): the quantifier's counts, Take's choice and
// Sort's place; Push's item and distance are drawn at random, so only
// their counts are known.
RC_GTEST_PROP(EvalParameters, TheHiddenRulesPredictEveryChoiceTheyMake, ()) {
  const auto seed = *rc::gen::inRange<std::uint64_t>(1, 1u << 30);
  const auto objects = *rc::gen::inRange<std::size_t>(8, 13);
  const auto n = *rc::gen::inRange<std::size_t>(2, 7);
  ParameterTaskGenerator g(options(objects, 2, 3, n, seed));
  const Task task = g.task();
  std::vector<std::size_t> held;
  for (std::size_t d = 0; d < n; ++d) held.push_back(d);
  const ParameterModel& hidden = g.hidden();
  const ParameterEvaluation oracle =
      evaluate_parameters(task, hidden, held, [&](const Task&) { return hidden; });
  std::size_t arguments = 0;
  for (const auto& c : oracle.counts) {
    RC_ASSERT(c.predicted <= c.of);
    RC_ASSERT(c.baseline <= c.of);
    if (c.kind == PredictionKind::quantifier) RC_ASSERT(c.of == n);
    if (c.kind == PredictionKind::quantifier || c.kind == PredictionKind::rule ||
        c.kind == PredictionKind::choice) {
      RC_LOG() << c.subject() << ": " << c.predicted << " of " << c.of;
      RC_ASSERT(c.predicted == c.of);
    }
    if (c.kind != PredictionKind::quantifier && c.kind != PredictionKind::behavior)
      arguments += c.of;
  }
  RC_ASSERT(arguments == argument_choices(task, hidden, held));
  // The learned rules: the same choices counted, by kind as the whole model
  // has them, and their sums by kind.
  const ParameterModel whole = learn_parameters(task);
  const ParameterEvaluation learned = evaluate_parameters(task, whole, held);
  std::size_t of = 0;
  for (const auto& c : learned.counts) {
    RC_ASSERT(c.predicted <= c.of);
    if (c.kind != PredictionKind::quantifier && c.kind != PredictionKind::behavior)
      of += c.of;
  }
  RC_ASSERT(of == argument_choices(task, whole, held));
  std::size_t summed = 0;
  std::size_t by_kind = 0;
  for (const auto& c : learned.counts) summed += c.of;
  for (const auto& c : learned.by_kind) by_kind += c.of;
  RC_ASSERT(summed == by_kind);
}

// eval's leave-one-out acceptance of a task with a quantifier (issue 36):
// a fold judges a quantified behavior's count by what its own
// demonstrations teach ("every yellow toy"), in the held-out
// demonstration's scene, not by the others' totals.
// Whether `r` is about how many times `behavior` is done: an amount
// ("Put total 2", "Take+Put: Put total 2", docs/cli.md's eval) or the
// quantifier's ("Put for every toy", "Put once for every toy").
bool names_count_of(const Rejection& r, const std::string& behavior) {
  if (r.kind == RejectionKind::amount) {
    std::string named = r.constraint.substr(0, r.constraint.find(" total "));
    if (auto colon = named.rfind(": "); colon != std::string::npos)
      named = named.substr(colon + 2);
    return named == behavior || named.starts_with(behavior + "#");
  }
  return (r.kind == RejectionKind::missing || r.kind == RejectionKind::extra) &&
         r.constraint.starts_with(behavior + " ");
}

TEST(EvalQuantified, EveryToyIsAcceptedWhateverTheirNumber) {
  // 2, 3 and 4 toys: each total differs from the others', and each
  // demonstration puts every toy away.
  const Task task = load_task(future_work("toys-box-shelf.yaml"));
  const EvaluationReport r = evaluate(task);
  ASSERT_EQ(r.held_out.size(), 3U);
  for (const HeldOut& h : r.held_out) {
    EXPECT_TRUE(h.verdicts.generalize.accepted)
        << "demonstration " << h.demonstration << ": "
        << (h.verdicts.generalize.reasons.empty()
                ? std::string()
                : h.verdicts.generalize.reasons.front().constraint);
  }
  EXPECT_EQ(r.modes.generalize.accepted, 3U);
}

TEST(EvalQuantified, AToyLeftOutIsRejectedForIt) {
  Task task = load_task(future_work("toys-box-shelf.yaml"));
  // The third scene has four toys; its last Put (the frog) is dropped.
  std::vector<Step>& steps = task.demonstrations.at(2).steps;
  auto frog = std::find_if(steps.begin(), steps.end(), [](const Step& s) {
    return !s.arguments.empty() && s.arguments.front().value == "frog";
  });
  ASSERT_NE(frog, steps.end());
  steps.erase(frog);
  const EvaluationReport r = evaluate(task);
  const Verdict& third = r.held_out.at(2).verdicts.generalize;
  EXPECT_FALSE(third.accepted);
  ASSERT_EQ(third.reasons.size(), 1U);
  EXPECT_EQ(third.reasons.front().kind, RejectionKind::missing);
  EXPECT_EQ(third.reasons.front().constraint, "Put for every toy");
  EXPECT_EQ(third.reasons.front().did, "leaves frog out");
}

TEST(EvalQuantified, ATaskWithoutParametersIsJudgedByItsAmounts) {
  const Task task = parse_task_text("A B B C\nA B C\nA B B B C\n", "t.txt");
  const EvaluationReport r = evaluate(task);
  EXPECT_LT(r.modes.generalize.accepted, 3U);
}

// Over generated tasks (Put once for every item of a kind and color in the
// scene, from one to all of the items): a held-out demonstration, which
// does every such item, is never rejected for Put's count when the fold
// learned Put's quantifier; with one of its Puts left out it is rejected.
RC_GTEST_PROP(EvalQuantified, AHeldOutDemonstrationDoingEveryObjectIsAccepted, ()) {
  const auto seed = *rc::gen::inRange<std::uint64_t>(1, 1u << 30);
  const auto objects = *rc::gen::inRange<std::size_t>(8, 13);
  const auto n = *rc::gen::inRange<std::size_t>(3, 7);
  ParameterTaskGenerator g(options(objects, 2, 3, n, seed));
  Task task = g.task();
  const EvaluationReport whole = evaluate(task);
  std::size_t quantified = 0;
  for (const HeldOut& h : whole.held_out) {
    std::vector<std::size_t> others;
    for (std::size_t d = 0; d < n; ++d) {
      if (d != h.demonstration) others.push_back(d);
    }
    if (learn_parameters(task_with(task, others)).quantifier("Put") == nullptr) continue;
    ++quantified;
    for (const Rejection& reason : h.verdicts.generalize.reasons) {
      RC_LOG() << h.demonstration << ": " << to_string(reason.kind) << " "
               << reason.constraint;
      RC_ASSERT(!names_count_of(reason, "Put"));
    }
  }
  RC_TAG(quantified > 0 ? "a fold learned the quantifier" : "none did");
  // One Put left out of the first demonstration that has one.
  for (std::size_t d = 0; d < n; ++d) {
    std::vector<Step>& steps = task.demonstrations[d].steps;
    auto put = std::find_if(steps.begin(), steps.end(),
                            [](const Step& s) { return s.behavior == "Put"; });
    if (put == steps.end()) continue;
    const std::string item = put->arguments.front().value;
    const auto at = static_cast<std::size_t>(put - steps.begin());
    steps.erase(put);
    for (auto& state : task.demonstrations[d].states) {
      if (state.step > at) --state.step;
    }
    std::vector<std::size_t> others;
    for (std::size_t o = 0; o < n; ++o) {
      if (o != d) others.push_back(o);
    }
    const ParameterModel fold = learn_parameters(task_with(task, others));
    const EvaluationReport left = evaluate(task);
    RC_LOG() << "left " << item << " out of " << d;
    if (fold.quantifier("Put") != nullptr) {
      RC_ASSERT(!left.held_out.at(d).verdicts.generalize.accepted);
    }
    break;
  }
}

// Through the commands.
class CheckEvalCli : public test::CliTest {};

TEST_F(CheckEvalCli, CheckFileReportsAsSteps) {
  const std::string task = future_work("toys-box-shelf.yaml");
  const std::string sequence =
      "[duck car box shelf] Open Put(toy=duck, place=shelf) Close";
  const std::string file = write("seq.txt", sequence + "\n");
  for (const std::string mode : {"imitate", "generalize"}) {
    auto steps = run("check " + task + " \"" + sequence + "\" --mode " + mode);
    auto lines = run("check " + task + " --file " + file + " --mode " + mode);
    ASSERT_EQ(steps.exit_code, 0) << steps.err;
    ASSERT_EQ(lines.exit_code, 0) << lines.err;
    EXPECT_EQ(lines.out, "line 1: " + steps.out) << lines.out;
    EXPECT_NE(lines.out.find("car was left out"), std::string::npos) << lines.out;
    auto steps_j =
        run("check " + task + " \"" + sequence + "\" --mode " + mode + " --format json");
    auto lines_j =
        run("check " + task + " --file " + file + " --mode " + mode + " --format json");
    json expected = json::parse(steps_j.out);
    json got = json::parse(lines_j.out);
    ASSERT_EQ(got.size(), 1U);
    got[0].erase("line");
    EXPECT_EQ(got[0], expected);
  }
}

TEST_F(CheckEvalCli, ABadLineIsAnErrorAtItsPlaceBeforeAnyOutput) {
  const std::string file =
      write("seq.txt",
            "[duck car box shelf] Open Put(toy=duck, place=box) Close\n"
            "[duck box shelf] Open Put(toy=duck, place=car) Close\n");
  auto r = run("check " + future_work("toys-box-shelf.yaml") + " --file " + file);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("seq.txt:2:37: car is not kind: place"), std::string::npos)
      << r.err;
  const std::string unread = write("bad.txt", "[duck box Open\n");
  auto u = run("check " + future_work("toys-box-shelf.yaml") + " --file " + unread);
  EXPECT_EQ(u.exit_code, 2);
  EXPECT_EQ(u.out, "");
  EXPECT_NE(u.err.find("bad.txt:1:"), std::string::npos) << u.err;
}

TEST_F(CheckEvalCli, CheckFileTakesTheWorld) {
  const std::string task = future_work("toys-box-shelf.yaml");
  const std::string file = write("seq.txt", "Open Put(toy=duck, place=box) Close\n");
  auto r = run("check " + task + " --file " + file +
               " --mode generalize --world \"[duck car box shelf]\"");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("still to do: car was left out"), std::string::npos) << r.out;
}

TEST_F(CheckEvalCli, AnExportedLogIsCheckedWithItsArguments) {
  const std::string task = future_work("toys-box-shelf.yaml");
  for (const std::string ext : {"xes", "csv"}) {
    const std::string log = path("log." + ext);
    auto learn = run("learn " + task + " -o " + path("m.json") + " --export-log " + log);
    ASSERT_EQ(learn.exit_code, 0) << learn.err;
    auto r = run("check " + task + " --file " + log + " --mode generalize --format json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    json out = json::parse(r.out);
    ASSERT_EQ(out.size(), 3U) << r.out;
    for (const auto& report : out) {
      EXPECT_TRUE(report["consistent"].get<bool>()) << report.dump(2);
      EXPECT_TRUE(report["complete"].get<bool>()) << report.dump(2);
    }
  }
}

TEST_F(CheckEvalCli, ALogWithAWrongArgumentIsBroken) {
  const std::string task = future_work("blue-or-yellow-toy.yaml");
  const std::string file =
      write("seq.txt", "Find(toy=red_toy) Clean(toy=red_toy) Store\n");
  auto r = run("check " + task + " --file " + file);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("broken: step 1: Find's toy red_toy is not a toy that is blue or "
                       "yellow"),
            std::string::npos)
      << r.out;
}

TEST_F(CheckEvalCli, EvalReportsPredictionsForParametersOnly) {
  auto r = run("eval " + future_work("toys-box-shelf.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("parameters, predicted in each held-out demonstration's world"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("  Put (quantifier): predicted the count in 3 of 3 held-out "
                       "demonstrations (most frequent count: 0)"),
            std::string::npos)
      << r.out;
  auto j = run("eval " + future_work("toys-box-shelf.yaml") + " --format json");
  ASSERT_EQ(j.exit_code, 0) << j.err;
  json out = json::parse(j.out);
  ASSERT_TRUE(out.contains("parameters"));
  EXPECT_EQ(out["parameters"]["held_out"], json({1, 2, 3}));
  EXPECT_EQ(out["parameters"]["by_kind"]["quantifier"],
            json({{"of", 3}, {"predicted", 3}, {"most_frequent", 0}}));
  // A task without parameters: as before, no parameters anywhere.
  const std::string plain = write("t.txt", "A B C\nA C B\nA B C\n");
  auto p = run("eval " + plain);
  ASSERT_EQ(p.exit_code, 0) << p.err;
  EXPECT_EQ(p.out.find("parameters"), std::string::npos) << p.out;
  auto pj = run("eval " + plain + " --format json");
  EXPECT_FALSE(json::parse(pj.out).contains("parameters"));
}

}  // namespace
}  // namespace precon::parameters_check_eval_test
