// Issue 32: a model file loads without relearning (the units and removals it
// keeps, with its demonstrations, rebuild the model in one pass), and
// merging adds up what two models learned. Both must be exactly what
// learning gives: the same model, the same file byte for byte, the same
// outputs of run, check and explain; and a file edited by hand is refused
// where it was edited.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "formats/model_file/model_file_detail.hpp"
#include "learn/merge.hpp"
#include "learn/unit_log.hpp"
#include "precon/exec/check.hpp"
#include "precon/exec/learned_task.hpp"
#include "precon/exec/run.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/learn/model.hpp"
#include "precon/present/explain.hpp"
#include "precon/util/error.hpp"
#include "present/check_output.hpp"
#include "tests/corpus_support.hpp"

namespace precon {
namespace {

using test::Corpus;
using test::random_corpus;

// What a user sees of a model: a run in each mode, the check of every
// demonstration in each mode, and explain.
std::string outputs(const std::shared_ptr<const Model>& model) {
  LearnedTask learned(model);
  std::string out;
  for (Mode mode : {Mode::imitate, Mode::generalize}) {
    SessionState run = execute(model, learned.policy(mode), 7);
    out += format_execution(run.steps, true) + "\n";
    Checker checker = learned.checker(mode);
    const Task& task = model->build_task();
    for (const auto& demonstration : task.demonstrations)
      out += check_text(checker.check(demonstration.steps)) + "\n";
  }
  out += explain_text(*model, *learned.constraints());
  return out;
}

bool same_unit_logs(const UnitLog& a, const UnitLog& b) {
  if (a.demonstration_count() != b.demonstration_count() ||
      a.symbol_count() != b.symbol_count())
    return false;
  for (std::uint32_t s = 0; s < a.symbol_count(); ++s)
    if (!(a.symbol(s) == b.symbol(s))) return false;
  for (std::size_t d = 0; d < a.demonstration_count(); ++d) {
    auto x = a.demonstration(d);
    auto y = b.demonstration(d);
    if (!std::equal(x.begin(), x.end(), y.begin(), y.end())) return false;
  }
  return true;
}

RC_GTEST_PROP(ModelLoad, LoadingIsLearning, ()) {
  Corpus corpus = random_corpus(1, 30, true);
  const std::size_t n = corpus.generator.options().demonstrations;
  auto learned = std::make_shared<const Model>(Model::learn(corpus.slice(0, n)));
  const std::string file = save_model(*learned);
  const std::size_t relearned = detail::models_relearned_on_load();
  auto loaded = std::make_shared<const Model>(load_model(file, "m.json"));
  RC_ASSERT(detail::models_relearned_on_load() ==
            relearned);  // put together, not learned
  RC_ASSERT(save_model(*loaded) == file);
  RC_ASSERT(same_unit_logs(loaded->unit_log(), learned->unit_log()));
  RC_ASSERT(loaded->removed().size() == learned->removed().size());
  RC_ASSERT(outputs(loaded) == outputs(learned));
}

// The error load_model gives for `text`, or "" when it loads.
std::string load_error(const std::string& text) {
  try {
    (void)load_model(text, "m.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Where load_model puts an error about the member `key`'s value: the line
// and column of its first byte in the compact dump `text`.
std::string place_of(const std::string& text, const std::string& key) {
  const std::size_t at = text.find("\"" + key + "\":") + key.size() + 3;
  return "m.json:1:" + std::to_string(at + 1) + ": ";
}

RC_GTEST_PROP(ModelLoad, AnEditedUnitIsRefusedWhereItIs, ()) {
  Corpus corpus = random_corpus(2, 30, false);
  const std::size_t n = corpus.generator.options().demonstrations;
  auto j = nlohmann::json::parse(save_model(Model::learn(corpus.slice(0, n))));
  auto& units = j["learned"]["units"];
  const std::size_t u = *rc::gen::inRange<std::size_t>(0, units.size());
  switch (*rc::gen::inRange(0, 4)) {
    case 0: {  // one demonstration more or fewer
      const auto was = units[u]["demonstrations"].get<std::size_t>();
      units[u]["demonstrations"] = was < n ? was + 1 : was - 1;
      break;
    }
    case 1:  // two units as one, or one member left out
      if (units.size() > 1) {
        for (const auto& m : units[u + 1 < units.size() ? u + 1 : u - 1]["members"])
          units[u]["members"].push_back(m);
      } else {
        units[u]["members"].push_back("nobody");
      }
      break;
    case 2:  // the units in another order
      if (units.size() < 2)
        units[u]["id"] = "renamed";
      else
        std::swap(units[0], units[units.size() - 1]);
      break;
    default:  // a behavior said to be removed
      j["learned"]["removed_details"].push_back(
          {{"behavior", units[u]["members"][0]}, {"demonstrations", 1}, {"of", n}});
      j["learned"]["removed"].push_back(units[u]["members"][0]);
  }
  // Without a new checksum, the checksum says so; with one, "learned" does.
  std::string edited = j.dump();
  std::string error = load_error(edited);
  RC_ASSERT(error.find(place_of(edited, "checksum") +
                       "model file checksum does not match") == 0);
  j["checksum"] = detail::model_checksum(j.dump());
  const std::string resealed = j.dump();
  error = load_error(resealed);
  RC_ASSERT(error.find(place_of(resealed, "learned") + "model file is inconsistent") ==
            0);
}

RC_GTEST_PROP(ModelLoad, EditedStatisticsAreRefusedByTheChecksum, ()) {
  Corpus corpus = random_corpus(2, 30, false);
  const std::size_t n = corpus.generator.options().demonstrations;
  auto j = nlohmann::json::parse(save_model(Model::learn(corpus.slice(0, n))));
  auto& instances = j["constraint_statistics"]["instances"];
  const std::size_t i = *rc::gen::inRange<std::size_t>(0, instances.size());
  instances[i]["same_position"] = 0;
  instances[i]["support"] = instances[i]["support"].get<std::size_t>() == 1 ? 2 : 1;
  const std::string edited = j.dump();
  RC_ASSERT(load_error(edited).find(place_of(edited, "checksum") +
                                    "model file checksum does not match") == 0);
}

// Reading a file's demonstrations in two parts at once (load_model's way
// from detail::kModelPartsFrom demonstrations on) against reading them in
// one piece, the specification: the same model, or the same error.
struct Loaded {
  std::string error;  // what load_model threw, or ""
  std::string saved;  // the model saved again, and what a user sees of it
  std::string seen;
};

Loaded load_with(const std::string& text, std::size_t parts_from) {
  Loaded out;
  try {
    auto model = std::make_shared<const Model>(
        detail::load_model_in_parts_from(text, "m.json", parts_from));
    out.saved = save_model(*model);
    out.seen = outputs(model);
  } catch (const InputError& e) {
    out.error = e.what();
  }
  return out;
}

// `j` with its checksum made again for what it now holds.
std::string resealed(nlohmann::json j) {
  j["checksum"] = detail::model_checksum(j.dump());
  return j.dump();
}

RC_GTEST_PROP(ModelLoad, ReadingInTwoPartsIsReadingInOne, ()) {
  Corpus corpus = random_corpus(2, 40, true);
  const std::size_t n = corpus.generator.options().demonstrations;
  const std::string file = save_model(Model::learn(corpus.slice(0, n)));
  auto j = nlohmann::json::parse(file);
  // Case IDs, some of them needing escapes, for half the files.
  if (*rc::gen::arbitrary<bool>()) {
    nlohmann::json cases = nlohmann::json::array();
    for (std::size_t d = 0; d < n; ++d)
      cases.push_back(*rc::gen::element<std::string>(
          "c" + std::to_string(d), "", "a \"quoted\" case", "\xc3\xa9t\xc3\xa9"));
    j["cases"] = std::move(cases);
  }
  const std::string valid = resealed(j);
  const std::size_t before = detail::models_read_in_parts();
  const Loaded parts = load_with(valid, 2);
  RC_ASSERT(detail::models_read_in_parts() == before + 1);  // the way was taken
  const Loaded one = load_with(valid, std::numeric_limits<std::size_t>::max());
  RC_ASSERT(one.error.empty());
  RC_ASSERT(parts.error == one.error);
  RC_ASSERT(parts.saved == one.saved);
  RC_ASSERT(parts.seen == one.seen);
  if (!j.contains("cases")) RC_ASSERT(parts.saved == file);

  // A demonstration edited, by a byte or whole, with the checksum made
  // again or not: the same error from both, or the same model.
  const std::size_t d = *rc::gen::inRange<std::size_t>(0, n);
  std::string text = j["demonstrations"][d].get<std::string>();
  switch (*rc::gen::inRange(0, 5)) {
    case 0:
      text = "";
      break;
    case 1:
      text += " zz(1)";  // a behavior the catalogue lacks
      break;
    case 2:
      text += " " + text.substr(0, text.find(' '));  // a step more
      break;
    case 3:
      text[*rc::gen::inRange<std::size_t>(0, text.size())] =
          *rc::gen::element('(', ')', ' ', '[', 'x', '\\', '"', '\n', '7');
      break;
    default:
      text = text.substr(text.find(' ') == std::string::npos ? 0 : text.find(' ') + 1);
  }
  j["demonstrations"][d] = text;
  if (j.contains("cases") && *rc::gen::arbitrary<bool>()) j["cases"].erase(0);
  const std::string edited = *rc::gen::arbitrary<bool>() ? resealed(j) : j.dump();
  const Loaded edited_parts = load_with(edited, 2);
  const Loaded edited_one = load_with(edited, std::numeric_limits<std::size_t>::max());
  RC_ASSERT(edited_parts.error == edited_one.error);
  RC_ASSERT(edited_parts.saved == edited_one.saved);
  RC_ASSERT(edited_parts.seen == edited_one.seen);
}

RC_GTEST_PROP(ModelMerge, MergingTwoFilesIsLearningTheirUnion, ()) {
  Corpus corpus = random_corpus(2, 40, true);
  const std::size_t n = corpus.generator.options().demonstrations;
  const std::size_t cut = *rc::gen::inRange<std::size_t>(1, n);
  const std::string at_once = save_model(Model::learn(corpus.slice(0, n)));
  Model first = load_model(save_model(Model::learn(corpus.slice(0, cut))), "a.json");
  Model second = load_model(save_model(Model::learn(corpus.slice(cut, n))), "b.json");
  std::size_t replanned = 0;
  const Model merged = detail::merge_from_statistics(first, second, &replanned);
  RC_CLASSIFY(replanned == 0, "both parts' statistics as they are");
  RC_CLASSIFY(replanned > 0, "a part normalized again under the union's plan");
  RC_ASSERT(save_model(merged) == at_once);
  RC_ASSERT(save_model(merge_models(first, second)) == at_once);
  // Models learned here, without a file's statistics, merge alike.
  RC_ASSERT(save_model(merge_models(Model::learn(corpus.slice(0, cut)),
                                    Model::learn(corpus.slice(cut, n)))) == at_once);
}

// Both parts' statistics are taken as they are when the parts remove what
// the union removes and no generalized behavior changes: the common case of
// shards of one log.
TEST(ModelMerge, ShardsOfOneLogMergeFromTheirStatistics) {
  for (std::size_t optional : {0, 40}) {
    GenerateOptions options;
    options.behaviors = 12;
    options.demonstrations = 400;
    options.optional_percent = optional;
    const Corpus corpus{TaskGenerator(options), false, "1/2"};
    Model first = Model::learn(corpus.slice(0, 150));
    Model second = Model::learn(corpus.slice(150, 400));
    Model at_once = Model::learn(corpus.slice(0, 400));
    EXPECT_EQ(at_once.removed().empty(), optional == 0);
    std::size_t replanned = 1;
    const Model merged = detail::merge_from_statistics(first, second, &replanned);
    EXPECT_EQ(replanned, 0U) << optional;
    EXPECT_EQ(save_model(merged), save_model(at_once));
  }
}

// A part whose removals the union does not share is normalized again under
// the union's plan, the other's statistics kept: c is in both of the first
// part's demonstrations (kept there) and in none of the second's four (1/2
// threshold: removed from the union, 2 of 6), and d the other way round.
TEST(ModelMerge, APartTheUnionRemovesOtherwiseIsNormalizedAgain) {
  const Model first = Model::learn(parse_logged_text("a c b\nc a b\n", "a.txt"));
  const Model second = Model::learn(parse_logged_text("a b\nb a\na b\na b\n", "b.txt"));
  const Model at_once =
      Model::learn(parse_logged_text("a c b\nc a b\na b\nb a\na b\na b\n", "a.txt"));
  ASSERT_NE(at_once.removal("c"), nullptr);
  ASSERT_EQ(first.removal("c"), nullptr);
  std::size_t replanned = 0;
  const Model merged = detail::merge_from_statistics(first, second, &replanned);
  EXPECT_EQ(replanned, 1U);
  EXPECT_EQ(save_model(merged), save_model(at_once));
}

}  // namespace
}  // namespace precon
