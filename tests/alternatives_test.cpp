// "Are L and M alternatives?" (issue 31; docs/constraints.md, "Questions"
// and "Told facts"): the question, its posterior, the told alternatives and
// not_alternatives read, checked, kept (model file, pickles, --add, merge),
// used as choices, and reported when a demonstration breaks them; answering
// every alternatives question truthfully yields the generating choice.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "formats/binary/binary.hpp"
#include "formats/json/json.hpp"
#include "learn/merge.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/learn/questions.hpp"
#include "precon/present/explain.hpp"
#include "precon/task/event_log.hpp"
#include "precon/task/told.hpp"
#include "tests/test_support.hpp"
#include "util/files.hpp"

namespace precon::alternatives_test {
namespace {

std::string sandwich_text() { return read_file(test::source_dir() + "/tests/data/sandwich.yaml"); }

Task sandwich_with(const std::string& told, const std::string& file = "sandwich.yaml") {
  return parse_task_yaml(sandwich_text() + told, file);
}

std::vector<std::string> ids_of(const Constraints& c, const Choice& choice) {
  std::vector<std::string> out;
  for (InstanceId o : choice.options) out.push_back(c.instance(o).id);
  return out;
}

const Question* alternatives_question(const std::vector<Question>& qs) {
  for (const auto& q : qs)
    if (q.kind == QuestionKind::alternatives) return &q;
  return nullptr;
}

// --- the posterior ----------------------------------------------------------

TEST(Alternatives, ThePosteriorIsExclusiveAgainstIndependentOptions) {
  // Ham in 4 of 6 and tuna in the other 2: never together is unlikely by
  // chance (independent rates would put both in one about half the time).
  EXPECT_NEAR(alternatives_probability({4, 2}, 6), 0.9633, 1e-4);
  // One each of 6: apart by chance is likely; the question is open.
  EXPECT_NEAR(alternatives_probability({1, 1}, 6), 0.6774, 1e-4);
  // More demonstrations that never do both make it surer.
  EXPECT_GT(alternatives_probability({8, 4}, 12), alternatives_probability({4, 2}, 6));
  // Two in one demonstration: not exclusive.
  EXPECT_EQ(alternatives_probability({4, 3}, 6), 0);
  EXPECT_EQ(doubt(alternatives_probability({3, 3}, 6)),
            doubt(alternatives_probability({3, 3}, 6)));
}

// --- the question -----------------------------------------------------------

TEST(Alternatives, TheSandwichsFillingIsAskedWithItsEvidence) {
  Model model = Model::learn(sandwich_with(""));
  Constraints c = Constraints::learn(model);
  auto qs = questions(model, c);
  const Question* q = alternatives_question(qs);
  ASSERT_NE(q, nullptr);
  EXPECT_EQ(q->text(), "Are Ha and Tu alternatives?");
  EXPECT_EQ(q->options, (std::vector<std::string>{"Ha", "Tu"}));
  EXPECT_TRUE(q->learned_choice);
  EXPECT_EQ(q->decides, 1u);
  EXPECT_DOUBLE_EQ(q->score, doubt(q->probability));
  EXPECT_EQ(q->evidence(),
            (std::vector<std::string>{
                "Ha in 4 and Tu in 2 of 6 demonstrations, never two of them in one, in "
                "the same place",
                "the demonstrations make them a choice (Ha or Tu)",
                "alternatives with probability 0.96, independent with 0.04"}));
}

TEST(Alternatives, AToldAnswerIsNotAskedAgain) {
  for (const char* told : {"alternatives: [[Ha, Tu]]\n", "not_alternatives: [[Tu, Ha]]\n"}) {
    Model model = Model::learn(sandwich_with(told));
    EXPECT_EQ(alternatives_question(questions(model, Constraints::learn(model))), nullptr)
        << told;
  }
}

// --- the told facts in the constraint model ----------------------------------

TEST(Alternatives, ToldAlternativesAreAToldChoiceAndNotAlternativesNone) {
  Model yes = Model::learn(sandwich_with("alternatives: [[Ha, Tu]]\n"));
  Constraints c = Constraints::learn(yes);
  ASSERT_EQ(c.choices().size(), 1u);
  EXPECT_TRUE(c.choices()[0].told);
  EXPECT_TRUE(c.choices()[0].required);  // every sandwich has a filling
  EXPECT_EQ(ids_of(c, c.choices()[0]), (std::vector<std::string>{"Ha", "Tu"}));
  const std::string text = explain_text(yes, c);
  EXPECT_NE(text.find("Ha or Tu (told): one of them, never two"), std::string::npos) << text;
  EXPECT_EQ(explain_json(yes, c)["choices"][0]["told"], true);

  Model no = Model::learn(sandwich_with("not_alternatives: [[Ha, Tu]]\n"));
  EXPECT_TRUE(Constraints::learn(no).choices().empty());
  EXPECT_NE(explain_text(no, Constraints::learn(no))
                .find("Ha and Tu are not alternatives (told)"),
            std::string::npos);
}

// Relevance judges a told choice's options together, as a found one's
// (issue 34, item 1): X and Y, one-offs (1 of 3 each), are noise to the
// demonstrations alone and removed at threshold 1/2; told alternatives, the
// choice is made in 2 of 3 and they are kept. Told not alternatives, the
// sandwich's tuna (2 of 6) is judged alone and removed.
TEST(Alternatives, RelevanceJudgesAToldChoicesOptionsTogether) {
  const std::string task =
      "threshold: 0.5\n"
      "demonstrations:\n  - A X B\n  - A Y B\n  - A B\n";
  Model alone = Model::learn(parse_task_yaml(task, "xy.yaml"));
  EXPECT_NE(alone.removal("X"), nullptr);
  EXPECT_NE(alone.removal("Y"), nullptr);
  Model told = Model::learn(parse_task_yaml(task + "alternatives: [[X, Y]]\n", "xy.yaml"));
  EXPECT_EQ(told.removal("X"), nullptr);
  EXPECT_EQ(told.removal("Y"), nullptr);
  Constraints c = Constraints::learn(told);
  ASSERT_EQ(c.choices().size(), 1u);
  EXPECT_EQ(ids_of(c, c.choices()[0]), (std::vector<std::string>{"X", "Y"}));
  EXPECT_FALSE(c.choices()[0].required);

  EXPECT_EQ(Model::learn(sandwich_with("")).removal("Tu"), nullptr);
  Model no = Model::learn(sandwich_with("not_alternatives: [[Ha, Tu]]\n"));
  ASSERT_NE(no.removal("Tu"), nullptr);
  EXPECT_EQ(no.removal("Tu")->demonstrations, 2u);
}

// Ham and cheese are done together in 4 sandwiches: told alternatives, they
// are a choice all the same, and each of those demonstrations is reported.
TEST(Alternatives, AToldChoiceTheDemonstrationsBreakIsReportedNotDropped) {
  Model model = Model::learn(sandwich_with("alternatives: [[Ha, Ch]]\n"));
  Constraints c = Constraints::learn(model);
  ASSERT_EQ(c.choices().size(), 1u);
  EXPECT_EQ(ids_of(c, c.choices()[0]), (std::vector<std::string>{"Ha", "Ch"}));
  EXPECT_FALSE(c.instance(c.choices()[0].options[1]).required);
  std::size_t total = 0;
  auto breaks = told_breaks(model, 10, &total);
  ASSERT_EQ(total, 4u);
  EXPECT_EQ(breaks[0].demonstration, 0u);
  EXPECT_EQ(breaks[0].fact, "Ha or Ch are alternatives");
  EXPECT_EQ(breaks[0].what, "both Ha and Ch");
  EXPECT_EQ(model.demonstration_count(), 6u);
}

// --- kept ---------------------------------------------------------------------

TEST(Alternatives, ToldAlternativesSurviveTheModelFilePicklesAddAndMerge) {
  Task task = sandwich_with("alternatives: [[Ha, Tu]]\nnot_alternatives: [[Bu, Le]]\n");
  ASSERT_EQ(task.told.alternatives.size(), 1u);
  Model model = Model::learn(task);
  Model loaded = load_model(save_model(model), "sandwich.json");
  EXPECT_EQ(loaded.told(), task.told);
  EXPECT_EQ(loaded.told().alternatives[0].behaviors[1].where.file, "sandwich.json");
  // Pickles: version 3, the same facts and places back.
  std::string bytes = detail::save_task_binary(LoggedTask{header_of(task), event_log_of(task)});
  EXPECT_EQ(bytes[0], 3);
  LoggedTask back = detail::load_task_binary(bytes);
  EXPECT_EQ(back.header.told, task.told);
  EXPECT_EQ(back.header.told.not_alternatives[0].where.to_string(),
            task.told.not_alternatives[0].where.to_string());
  EXPECT_EQ(detail::save_task_binary(back), bytes);
  // --add keeps them.
  Model added =
      add_demonstrations(loaded, parse_task_text("Br Tu Ch Le To Br Cu\n", "more.txt")
                                     .demonstrations);
  EXPECT_EQ(added.told(), task.told);
  // merge: the same group (in any order) once, the others added.
  Model other = Model::learn(sandwich_with("alternatives: [[Tu, Ha]]\n"
                                           "not_alternatives: [[Bu, To]]\n",
                                           "other.yaml"));
  Model merged = merge_models(loaded, other);
  EXPECT_EQ(merged.told().alternatives.size(), 1u);
  EXPECT_EQ(merged.told().not_alternatives.size(), 2u);
  // The JSON layout reads back as a told file.
  EXPECT_EQ(parse_told_yaml(told_json(task.told).dump(), "told.json"), task.told);
}

TEST(Alternatives, TwoFilesThatDisagreeAreAnErrorNamingBoth) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"alternatives: [[Ha, Tu]]\n", "not_alternatives: [[Tu, Ha]]\n"},
      {"alternatives: [[Ha, Tu]]\n", "alternatives: [[Ha, Bu]]\n"},
      {"required: [Ha]\n", "alternatives: [[Ha, Tu]]\n"},
  };
  for (const auto& [a, b] : cases) {
    try {
      (void)combine_tasks(sandwich_with(a), sandwich_with(b, "other.yaml"));
      ADD_FAILURE() << "accepted: " << a << b;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("sandwich.yaml:20"), std::string::npos) << what;
      EXPECT_NE(what.find("other.yaml:20"), std::string::npos) << what;
    }
  }
}

struct BadTold {
  std::string told;
  int column;
  std::string message;
};

TEST(Alternatives, BadToldAlternativesAreRefusedWithTheirPlace) {
  const std::vector<BadTold> cases = {
      {"alternatives: [[Ha, Xx]]\n", 21, "'Xx', which is not a behavior"},
      {"alternatives: [[Ha]]\n", 16, "two behaviors or more"},
      {"alternatives: [[Ha, Ha]]\n", 21, "listed twice"},
      {"alternatives: [[Ha, Tu], [Ha, Bu]]\n", 27, "is in two groups"},
      {"not_alternatives: [[Ha, Tu], [Tu, Ha]]\n", 30, "told twice"},
      {"alternatives: [Ha, Tu]\n", 16, "list of groups"},
      {"alternatives: [[Ha, Tu]]\nnot_alternatives: [[Bu, Tu, Ha]]\n", 0,
       "told alternatives"},
      {"required: [Ha]\nalternatives: [[Ha, Tu]]\n", 0, "told required"},
  };
  for (const auto& bad : cases) {
    try {
      (void)sandwich_with(bad.told);
      ADD_FAILURE() << "accepted: " << bad.told;
    } catch (const InputError& e) {
      EXPECT_GE(e.where().line, 20) << bad.told << e.what();
      if (bad.column != 0) {
        EXPECT_EQ(e.where().column, bad.column) << bad.told << e.what();
      }
      EXPECT_NE(std::string(e.what()).find(bad.message), std::string::npos)
          << bad.told << e.what();
    }
  }
}

// --- the truthful teacher -------------------------------------------------------

// A skeleton a b c d; between b and c one of x and y (or, sometimes, none),
// never both; optional o and p, independent, between a and b, between c and
// d or last (never in the choice's place, so that x and y fill one place
// whatever else is done). The teacher knows: x and y are alternatives,
// nothing else is.
struct ChoiceTask {
  std::string text;
  bool both_options_done = false;
};

ChoiceTask random_choice_task() {
  const std::size_t n = *rc::gen::inRange<std::size_t>(2, 9);
  std::set<std::string> options_done;
  std::string text = "threshold: 0\ndemonstrations:\n";
  for (std::size_t d = 0; d < n; ++d) {
    std::vector<std::string> steps{"a", "b"};
    const int pick = *rc::gen::inRange(0, 5);  // 0, 1: x; 2, 3: y; 4: none
    if (pick < 4) {
      steps.push_back(pick < 2 ? "x" : "y");
      options_done.insert(steps.back());
    }
    steps.push_back("c");
    steps.push_back("d");
    for (const char* extra : {"o", "p"}) {
      if (*rc::gen::arbitrary<bool>()) {
        const auto c = std::find(steps.begin(), steps.end(), "c");
        switch (*rc::gen::inRange(0, 3)) {
          case 0:
            steps.insert(steps.begin() + 1, extra);
            break;
          case 1:
            steps.insert(c + 1, extra);
            break;
          default:
            steps.push_back(extra);
        }
      }
    }
    text += "  - \"";
    for (std::size_t i = 0; i < steps.size(); ++i) text += (i ? " " : "") + steps[i];
    text += "\"\n";
  }
  return ChoiceTask{text, options_done.size() == 2};
}

RC_GTEST_PROP(Alternatives, AnsweringEveryAlternativesQuestionTruthfullyGivesTheChoice,
              ()) {
  const ChoiceTask generated = random_choice_task();
  Model model = Model::learn(parse_task_yaml(generated.text, "choice.yaml"));
  std::size_t asked = 0;
  for (;;) {
    Constraints c = Constraints::learn(model);
    const Question* q = nullptr;
    auto qs = questions(model, c);
    q = alternatives_question(qs);
    if (q == nullptr) break;
    RC_ASSERT(++asked <= 12u);
    ToldGroup group;
    for (const auto& o : q->options) group.behaviors.push_back(ToldName{o, {}});
    const std::set<std::string> options(q->options.begin(), q->options.end());
    ToldFacts more;
    (options == std::set<std::string>{"x", "y"} ? more.alternatives : more.not_alternatives)
        .push_back(std::move(group));
    model = model.with_told(merge_told(model.told(), more));
  }
  Constraints c = Constraints::learn(model);
  if (generated.both_options_done) {
    RC_ASSERT(c.choices().size() == 1u);
    RC_ASSERT(c.choices()[0].told);
    auto ids = ids_of(c, c.choices()[0]);
    RC_ASSERT(std::set<std::string>(ids.begin(), ids.end()) ==
              (std::set<std::string>{"x", "y"}));
  } else {
    RC_ASSERT(c.choices().empty());
  }
  RC_ASSERT(told_breaks(model, 1).empty());
  // The ranking is a function of the model: the same questions twice.
  auto a = questions(model, c);
  auto b = questions(model, Constraints::learn(model));
  RC_ASSERT(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) RC_ASSERT(a[i].text() == b[i].text());
}

}  // namespace
}  // namespace precon::alternatives_test
