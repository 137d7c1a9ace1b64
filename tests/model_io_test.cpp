// Loading a model file with the one JSON reader: what `learn` writes reads
// back identically; the same content laid out otherwise (compact,
// reordered, escaped, a byte-order mark) gives the same model; and every
// damaged file gives an InputError at file:line:column.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "formats/binary/binary.hpp"
#include "formats/json/json.hpp"
#include "formats/model_file/model_file_detail.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"
#include "precon/util/hash.hpp"
#include "tests/random_text.hpp"

namespace precon::model_io_test {
namespace {

using nlohmann::json;

// What loading `text` gives: the saved model, or the error's message. An
// error without a line and column fails the property.
std::string outcome(std::string_view text) {
  try {
    return save_model(load_model(text, "model.json"));
  } catch (const InputError& e) {
    RC_ASSERT(e.where().line > 0);
    RC_ASSERT(e.where().column > 0);
    return std::string("error: ") + e.what();
  }
}

bool is_error(const std::string& outcome) { return outcome.rfind("error: ", 0) == 0; }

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

// The file's checksum made again for its text as it now is.
std::string with_checksum(std::string text) {
  const std::string key = "\"checksum\": \"";
  std::size_t at = text.find(key);
  if (at == std::string::npos) return text;
  at += key.size();
  text.replace(at, text.find('"', at) - at, detail::model_checksum(text));
  return text;
}

RC_GTEST_PROP(ModelFileText, ASavedModelReadsBackIdentically, ()) {
  std::string saved = saved_model();
  RC_ASSERT(outcome(saved) == saved);
  RC_ASSERT(detail::model_checksum(saved) == json::parse(saved)["checksum"]);
}

// Written another way with the same content: compact, with the
// demonstrations first, a demonstration's letter as an escape, a
// byte-order mark and other whitespace.
RC_GTEST_PROP(ModelFileText, TheSameContentWrittenOtherwiseLoadsAlike, ()) {
  std::string saved = saved_model();
  json root = json::parse(saved);
  RC_ASSERT(outcome(root.dump()) == saved);

  std::string reordered = "{\"demonstrations\": " + root["demonstrations"].dump();
  for (const auto& [key, value] : root.items()) {
    if (key != "demonstrations") reordered += ", \"" + key + "\": " + value.dump(1);
  }
  reordered += "}";
  RC_ASSERT(outcome(reordered) == saved);

  std::string escaped = saved;
  std::size_t d = *rc::gen::inRange<std::size_t>(0, root["demonstrations"].size());
  std::size_t at = demonstration_start(saved, d);
  escaped.replace(at, 1,
                  "\\u00" + std::string(1, "0123456789abcdef"[saved[at] >> 4]) +
                      "0123456789abcdef"[saved[at] & 0xF]);
  RC_ASSERT(outcome(escaped) == saved);

  std::string spaced = "\xEF\xBB\xBF\r\n" + root.dump(*rc::gen::inRange(0, 5)) + "\t\n";
  RC_ASSERT(outcome(spaced) == saved);
}

// A demonstration written with a character that nlohmann::json escapes (a
// tab between two steps), under a checksum made for it: loaded, as a model
// whose demonstration has a tab.
RC_GTEST_PROP(ModelFileText, ADemonstrationWithAnEscapedTabLoads, ()) {
  std::string saved = saved_model();
  std::size_t count = json::parse(saved)["demonstrations"].size();
  std::size_t d = *rc::gen::inRange<std::size_t>(0, count);
  std::size_t at = demonstration_start(saved, d);
  std::size_t space = saved.find(' ', at);
  RC_PRE(space < saved.find('"', at));  // two steps or more
  std::string tabbed = with_checksum(saved.replace(space, 1, "\\t"));
  RC_ASSERT(!is_error(outcome(tabbed)));
}

// The content's compact JSON, every key but "checksum" (nlohmann::json
// sorts the keys): what the checksum is taken over (docs/formats.md).
std::string content_of(const std::string& text) {
  json root = json::parse(text);
  root.erase("checksum");
  return root.dump();
}

std::string xxh64_hex(std::string_view bytes) {
  char digits[17];
  std::snprintf(digits, sizeof digits, "%016llx",
                static_cast<unsigned long long>(detail::xxh64(bytes)));
  return std::string("xxh64:") + digits;
}

std::string fnv1a_hex(std::string_view bytes) {
  Fnv1a hash;
  hash += bytes;
  return hash.hex();
}

// `text` as version `version`, with the checksum `checksum`.
std::string as_version(const std::string& text, int version,
                       const std::string& checksum) {
  json root = json::parse(text);
  root["version"] = version;
  root["checksum"] = checksum;
  return root.dump(2);
}

// Version 6: the checksum is XXH64 over the content (the whole compact
// text at once, against the reader's and the writer's pieces); a file of
// versions 1 to 5 keeps FNV-1a, and loads to the same model. Neither hash
// passes for the other's version: a checksum's meaning is its version's.
RC_GTEST_PROP(ModelFileText, TheChecksumIsXxh64FromVersionSixFnvBefore, ()) {
  const std::string saved = saved_model();
  RC_ASSERT(json::parse(saved)["version"] == kModelFormatVersion);
  const std::string content = content_of(saved);
  RC_ASSERT(json::parse(saved)["checksum"] == xxh64_hex(content));
  const int old =
      *rc::gen::inRange(kModelFormatVersionWithoutTold, kModelFormatVersionXxh64);
  RC_ASSERT(outcome(as_version(
                saved, old, fnv1a_hex(content_of(as_version(saved, old, ""))))) == saved);
  const std::string old_with_xxh64 =
      as_version(saved, old, xxh64_hex(content_of(as_version(saved, old, ""))));
  RC_ASSERT(outcome(old_with_xxh64).find("model file checksum does not match") !=
            std::string::npos);
  const std::string new_with_fnv =
      as_version(saved, kModelFormatVersion, fnv1a_hex(content));
  RC_ASSERT(outcome(new_with_fnv).find("model file checksum does not match") !=
            std::string::npos);
}

// A byte of a version 6 file changed so that it is still a valid file of
// valid steps (another amount of a demonstration's step) is caught by the
// checksum, at the checksum's place.
RC_GTEST_PROP(ModelFileText, AChangedByteOfVersionSixIsCaughtByTheChecksum, ()) {
  const std::string saved = saved_model();
  std::size_t count = json::parse(saved)["demonstrations"].size();
  std::size_t at = demonstration_start(saved, *rc::gen::inRange<std::size_t>(0, count));
  const std::size_t digit = saved.find_first_of("123456789", at);
  RC_PRE(digit < saved.find('"', at));
  std::string changed = saved;
  changed[digit] = changed[digit] == '1' ? '2' : '1';
  const std::string result = outcome(changed);
  RC_ASSERT(result.find("model file checksum does not match") != std::string::npos);
  const std::size_t checksum_at = saved.find("\"xxh64:");
  const std::size_t line =
      1 + static_cast<std::size_t>(std::count(
              saved.begin(), saved.begin() + static_cast<long>(checksum_at), '\n'));
  RC_ASSERT(result.find("model.json:" + std::to_string(line) + ":") != std::string::npos);
}

// A changed demonstration, a demonstration that is not a string, a second
// "demonstrations", a broken or cut document, a byte changed anywhere:
// each is an error at file:line:column (outcome checks it), never a crash
// or a model that saves otherwise than it read.
RC_GTEST_PROP(ModelFileText, DamagedFilesGiveAnErrorThatSaysWhere, ()) {
  std::string saved = saved_model();
  std::size_t count = json::parse(saved)["demonstrations"].size();
  std::size_t d = *rc::gen::inRange<std::size_t>(0, count);
  std::size_t at = demonstration_start(saved, d);

  std::string changed = saved;
  changed[at] = changed[at] == 'b' ? 'c' : 'b';
  RC_ASSERT(is_error(outcome(changed)));
  RC_ASSERT(is_error(outcome(with_checksum(changed))));

  std::string number = saved;
  number.replace(at - 1, number.find('"', at) - at + 2, "7");
  RC_ASSERT(is_error(outcome(number)));

  std::string twice = saved;
  twice.insert(saved.find("\"format\""), "\"demonstrations\": [\"b0\"], ");
  RC_ASSERT(outcome(twice).find("the key 'demonstrations' is given twice") !=
            std::string::npos);

  std::string cut = saved.substr(0, *rc::gen::inRange<std::size_t>(0, saved.size()));
  RC_ASSERT(is_error(outcome(cut)));

  std::string mutated = saved;
  std::size_t where = *rc::gen::inRange<std::size_t>(0, saved.size());
  mutated[where] = *rc::gen::element('{', '}', '[', ']', ',', ':', '"', '\\', '0', '9',
                                     'x', ' ', '\n', '\0', '\x80', '\xFF');
  std::string result = outcome(mutated);
  if (!is_error(result)) RC_ASSERT(outcome(result) == result);
  std::string resealed;
  try {
    resealed = outcome(with_checksum(mutated));
  } catch (const InputError& e) {
    RC_ASSERT(e.where().line > 0);  // not JSON any more: no checksum to make
    return;
  }
  if (!is_error(resealed)) RC_ASSERT(outcome(resealed) == resealed);
}

// The error of `text`, loaded as "m.json".
std::string error_of(const std::string& text) {
  try {
    (void)load_model(text, "m.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(loaded)";
}

// The model of "F G\nG F\n" as `learn` writes it, with `from` replaced by
// `to` (and the checksum made again when `reseal`).
std::string edited(const std::string& from, const std::string& to, bool reseal = true) {
  std::string saved = save_model(Model::learn(parse_task_text("F G\nG F\n", "m.txt")));
  auto at = saved.find(from);
  if (at == std::string::npos) return "(" + from + " not found)";
  saved.replace(at, from.size(), to);
  return reseal ? with_checksum(saved) : saved;
}

// Where `needle` is in `text`, as "LINE:COLUMN".
std::string position_of(const std::string& text, const std::string& needle) {
  std::size_t at = text.find(needle);
  if (at == std::string::npos) return "(" + needle + " not found)";
  std::size_t line_start = text.rfind('\n', at);
  line_start = line_start == std::string::npos ? 0 : line_start + 1;
  std::size_t line = 1 + static_cast<std::size_t>(std::count(
                             text.begin(), text.begin() + static_cast<long>(at), '\n'));
  return std::to_string(line) + ":" + std::to_string(at - line_start + 1);
}

TEST(ModelFileErrors, SayWhereAndWhatWasExpected) {
  std::string text = edited("\"catalogue_given\": false", "\"catalogue_given\": 1");
  EXPECT_EQ(error_of(text),
            "m.json:" + position_of(text, "1,\n") +
                ": malformed model file: \"catalogue_given\": expected true "
                "or false, got a number");

  text = edited("\"name\": \"\"", "\"name\": []");  // the first behavior's
  EXPECT_EQ(error_of(text),
            "m.json:" + position_of(text, "[],") +
                ": malformed model file: \"behaviors\": \"name\": expected a "
                "string, got a list");

  text = edited("\"threshold\": \"0.5\"", "\"threshold\": \"2\"");
  EXPECT_EQ(error_of(text),
            "m.json:" + position_of(text, "\"2\"") + ": invalid threshold in model file");

  text = edited("\"id\": \"G\"", "\"id\": \"G\", \"id\": \"H\"", false);
  EXPECT_EQ(error_of(text),
            "m.json:" + position_of(text, "\"id\": \"H\"") +
                ": invalid JSON: the key 'id' is given twice in one object");

  text = edited("\"demonstrations\": [", "\"demonstrations\": [\"\", ");
  EXPECT_EQ(error_of(text),
            "m.json:" + position_of(text, "\"\", ") + ": empty demonstration");

  text = edited("\"F(1) G(1)\"", "\"F(1) G(\"");
  // The demonstration's closing quote: its text ends there.
  EXPECT_EQ(error_of(text),
            "m.json:" + position_of(text, "\",\n    \"G(1) F(1)") +
                ": expected ')' to close the amount, found the end of the line");

  text = edited(",\n  \"version\"", ",\n  \"version\"", false);
  text.replace(text.find("\"format\""), 0, "\"extra\": [1,], ");
  EXPECT_EQ(error_of(text), "m.json:" + position_of(text, "], ") +
                                ": invalid JSON: expected a value, got ']'");

  text = edited("\"format\": \"precon-model\"", "\"format\": \"precon-mode\"");
  EXPECT_EQ(error_of(text), "m.json:" + position_of(text, "\"precon-mode\"") +
                                ": not a precon model file (expected \"format\": "
                                "\"precon-model\")");

  text = edited("\"learned\": {", "\"learned\": {\"x\": 1, ");
  EXPECT_NE(error_of(text).find("m.json:" + position_of(text, "{\"x\"") +
                                ": model file is inconsistent"),
            std::string::npos)
      << error_of(text);

  text = edited("\"checksum\": \"xxh64:", "\"checksum\": \"xxh64:0", false);
  EXPECT_NE(error_of(text).find("m.json:" + position_of(text, "\"xxh64:") +
                                ": model file checksum does not match"),
            std::string::npos)
      << error_of(text);
}

// More instances than the reader takes on trust (it checks their number
// against the model before making their table): the model loads back.
TEST(ModelFileText, AModelWithManyInstancesReadsBackIdentically) {
  std::string line;
  for (int i = 0; i < 520; ++i) line += "A B ";  // 1,040 instances
  std::string saved =
      save_model(Model::learn(parse_task_text(line + "\nB A\n", "many.txt")));
  ASSERT_GT(json::parse(saved)["constraint_statistics"]["instances"].size(), 1024U);
  EXPECT_EQ(save_model(load_model(saved, "many.json")), saved);
}

// A file that claims more instances than its model has is refused before
// their table (instances squared) is made.
TEST(ModelFileErrors, TooManyInstancesAreRefusedBeforeTheirTable) {
  json root = json::parse(save_model(Model::learn(parse_task_text("A B\n", "m.txt"))));
  json& stats = root["constraint_statistics"];
  for (int i = 0; i < 3000; ++i) stats["instances"].push_back(stats["instances"][0]);
  stats["count_votes"][0] = json::array();
  for (int i = 0; i < 3003; ++i) stats["count_votes"][0].push_back(0);
  root.erase("checksum");
  root["checksum"] = detail::model_checksum(root.dump());
  std::string message = error_of(root.dump());
  EXPECT_NE(
      message.find("constraint_statistics: the constraint statistics do not fit the "
                   "model: one entry per instance expected"),
      std::string::npos)
      << message;
}

TEST(ModelFileErrors, NotAnObjectIsNotAModelFile) {
  EXPECT_EQ(error_of("  [1, 2]"),
            "m.json:1:3: not a precon model file (expected an object with \"format\": "
            "\"precon-model\")");
  EXPECT_EQ(error_of("[1, 2"),
            "m.json:1:6: invalid JSON: expected ',' or ']', got the end "
            "of the text");
  EXPECT_EQ(error_of("{\"format\": \"precon-model\"}"),
            "m.json:1:1: model file has no 'version'");
}

}  // namespace
}  // namespace precon::model_io_test
