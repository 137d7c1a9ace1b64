// Loading a model file: its demonstrations are read straight from the text
// when they can be, and that gives exactly what reading the whole file as a
// JSON document gives, the same model or the same error.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <string>

#include "formats/json/json.hpp"
#include "formats/model_file/model_file_detail.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"
#include "tests/random_text.hpp"

namespace precon {
namespace {

using nlohmann::json;

// What loading `text` gives: the saved model, or the error's message.
std::string outcome(std::string_view text, bool whole_document) {
  try {
    Model model = whole_document ? detail::load_model_document(text, "model.json")
                                 : load_model(text, "model.json");
    return save_model(model);
  } catch (const Error& e) {
    return std::string("error: ") + e.what();
  }
}

void expect_both_ways_alike(const std::string& text) {
  RC_ASSERT(outcome(text, false) == outcome(text, true));
}

std::string saved_model() {
  std::string text = *test::random_demonstrations(
      {.behaviors = 6, .demonstrations = 8, .length = 8, .amount = 4});
  return save_model(Model::learn(parse_task_text(text, "random.txt")));
}

// The position of the first character of demonstration `d`'s text.
std::size_t demonstration_start(const std::string& saved, std::size_t d) {
  std::size_t at = saved.find("\"demonstrations\": [");
  for (std::size_t k = 0; k <= d; ++k) at = saved.find('"', saved.find('\n', at) + 1);
  return at + 1;
}

RC_GTEST_PROP(ModelFileText, ASavedModelIsReadFromItsText, ()) {
  std::string saved = saved_model();
  RC_ASSERT(detail::reads_demonstrations_from_text(saved));
  RC_ASSERT(outcome(saved, false) == saved);
  expect_both_ways_alike(saved);
}

// Written another way with the same content: compact, or with the
// demonstrations first, or a demonstration's letter as an escape.
RC_GTEST_PROP(ModelFileText, TheSameContentWrittenOtherwiseLoadsAlike, ()) {
  std::string saved = saved_model();
  json root = json::parse(saved);
  std::string compact = root.dump();
  RC_ASSERT(detail::reads_demonstrations_from_text(compact));
  RC_ASSERT(outcome(compact, false) == saved);

  std::string reordered = "{\"demonstrations\": " + root["demonstrations"].dump();
  for (const auto& [key, value] : root.items()) {
    if (key != "demonstrations") reordered += ", \"" + key + "\": " + value.dump(1);
  }
  reordered += "}";
  RC_ASSERT(detail::reads_demonstrations_from_text(reordered));
  RC_ASSERT(outcome(reordered, false) == saved);

  std::string escaped = saved;
  std::size_t d = *rc::gen::inRange<std::size_t>(0, root["demonstrations"].size());
  std::size_t at = demonstration_start(saved, d);
  escaped.replace(at, 1,
                  "\\u00" + std::string(1, "0123456789abcdef"[saved[at] >> 4]) +
                      "0123456789abcdef"[saved[at] & 0xF]);
  RC_ASSERT(detail::reads_demonstrations_from_text(escaped));
  RC_ASSERT(outcome(escaped, false) == saved);
}

// The file's checksum made again for its text as it now is.
std::string with_checksum(std::string text) {
  std::size_t at = text.find("fnv1a64:");
  text.replace(at, std::string("fnv1a64:0123456789abcdef").size(),
               detail::model_checksum(text));
  return text;
}

// A demonstration written with a character that nlohmann::json escapes (a
// tab between two steps), under a checksum made for it: loaded, and alike.
RC_GTEST_PROP(ModelFileText, ADemonstrationWithAnEscapedTabLoadsAlike, ()) {
  std::string saved = saved_model();
  std::size_t count = json::parse(saved)["demonstrations"].size();
  std::size_t d = *rc::gen::inRange<std::size_t>(0, count);
  std::size_t at = demonstration_start(saved, d);
  std::size_t space = saved.find(' ', at);
  RC_PRE(space < saved.find('"', at));  // two steps or more
  std::string tabbed = with_checksum(saved.replace(space, 1, "\\t"));
  RC_ASSERT(detail::reads_demonstrations_from_text(tabbed));
  RC_ASSERT(outcome(tabbed, false).rfind("error: ", 0) != 0);
  expect_both_ways_alike(tabbed);
}

// A changed demonstration, a demonstration that is not a string, a second
// "demonstrations", a key with an escape, a broken document: each is read
// as a whole document, or gives the error that reading does.
RC_GTEST_PROP(ModelFileText, DamagedFilesGiveTheDocumentsError, ()) {
  std::string saved = saved_model();
  std::size_t count = json::parse(saved)["demonstrations"].size();
  std::size_t d = *rc::gen::inRange<std::size_t>(0, count);
  std::size_t at = demonstration_start(saved, d);

  std::string changed = saved;
  changed[at] = changed[at] == 'b' ? 'c' : 'b';
  RC_ASSERT(outcome(changed, false).rfind("error: ", 0) == 0);
  expect_both_ways_alike(changed);

  std::string number = saved;
  number.replace(at - 1, number.find('"', at) - at + 2, "7");
  RC_ASSERT(!detail::reads_demonstrations_from_text(number));
  expect_both_ways_alike(number);

  std::string twice = saved;
  twice.insert(saved.find("\"format\""), "\"demonstrations\": [\"b0\"], ");
  RC_ASSERT(!detail::reads_demonstrations_from_text(twice));
  expect_both_ways_alike(twice);

  std::string escaped_key = saved;
  // The top-level "name" (indented by two), not a behavior's.
  escaped_key.replace(escaped_key.find("\n  \"name\"") + 3, 6, "\"n\\u0061me\"");
  RC_ASSERT(!detail::reads_demonstrations_from_text(escaped_key));
  expect_both_ways_alike(escaped_key);

  std::string cut = saved.substr(0, *rc::gen::inRange<std::size_t>(0, saved.size()));
  expect_both_ways_alike(cut);
}

}  // namespace
}  // namespace precon
