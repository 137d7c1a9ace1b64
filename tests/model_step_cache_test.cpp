// The model file's reader of its demonstrations (formats/model_file/
// step_cache.hpp): a cache in front of LogReader, which is its
// specification. Over random texts of steps, the tricky ones among them
// ("St (1/4)", "a(1)b(1)", arguments, states, tabs, doubled spaces, long
// IDs, bad amounts), reading with the cache gives what LogReader alone
// gives: the same log, catalogue, parameters and errors.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <string>
#include <vector>

#include "formats/model_file/step_cache.hpp"
#include "precon/task/event_log.hpp"
#include "precon/util/error.hpp"
#include "task/log_reader.hpp"

namespace precon {
namespace {

// The cache reading texts that are views of one buffer, as a model file's
// are of the file, which it may read up to the buffer's end: each text
// followed by what a file has after one (a quote, a comma, spaces, steps).
class ViewedReader {
 public:
  explicit ViewedReader(LoggedTask& out) : reader_(out) {}
  bool read(const std::string& text, const Location& start) {
    std::string file = text + "\", \"b(1) a(1)\" ";
    return reader_.read(std::string_view(file).substr(0, text.size()), start,
                        file.data() + file.size());
  }

 private:
  detail::CachedStepReader reader_;
};

// What reading gave: each text's result (read, empty, or the error), then
// the log, catalogue and parameters.
template <class Reader>
std::string read_all(const std::vector<std::string>& texts, bool catalogue_given) {
  LoggedTask out;
  out.header.catalogue_given = catalogue_given;
  if (catalogue_given) {
    for (const char* id :
         {"a", "b", "St", "abcdefghijk", "abcdefghijkl", "abcdefghijklm"}) {
      BehaviorSpec spec;
      spec.id = id;
      spec.amounts = {Amount(1, 4), Amount(1, 2), Amount(1), Amount(2)};
      out.header.catalogue.add(std::move(spec));
    }
  }
  std::string said;
  {
    Reader reader(out);
    for (const std::string& text : texts) {
      try {
        said += reader.read(text, Location{"m.json", 0, 1}) ? "read\n" : "empty\n";
      } catch (const InputError& e) {
        said += std::string("error: ") + e.what() + "\n";
        break;  // a model file's reading stops at its first error
      }
    }
  }
  const EventLog& log = out.log;
  for (std::size_t d = 0; d < log.demonstration_count(); ++d) {
    said += std::to_string(log.line(d)) + ":";
    for (std::uint32_t s : log.demonstration(d)) said += " " + std::to_string(s);
    said += "\n";
  }
  for (std::uint32_t s = 0; s < log.symbol_count(); ++s)
    said += std::to_string(log.symbol(s).behavior) + " " +
            log.symbol(s).amount.to_string() + "\n";
  for (const BehaviorSpec& spec : out.header.catalogue.behaviors()) {
    said += spec.id + ":";
    for (const Amount& amount : spec.amounts) said += " " + amount.to_string();
    said += "\n";
  }
  for (const auto& step : out.parameters.arguments) {
    said += "arguments " + std::to_string(step.demonstration) + " " +
            std::to_string(step.step);
    for (const Argument& argument : step.arguments)
      said += " " + argument.name + "=" + argument.value;
    said += "\n";
  }
  for (const auto& demo : out.parameters.states) {
    said += "states " + std::to_string(demo.demonstration);
    for (const StepState& state : demo.states) said += " " + std::to_string(state.step);
    said += "\n";
  }
  return said;
}

// A test's words: a few, so that each comes back often (the cache learns
// a word from a text made of cached words only), mostly a model file's
// steps, the rest each something the cache must leave to LogReader.
std::vector<std::string> random_words() {
  static const std::vector<std::string> kWords = {"a(1)",
                                                  "a(0.5)",
                                                  "b(1/4)",
                                                  "b(2)",
                                                  "St(1)",
                                                  "a(1/2)",
                                                  "b(1)",
                                                  "a(2)",
                                                  "St",
                                                  "(1/4)",
                                                  "a",
                                                  "a(1)b(1)",
                                                  "a(1, toy=t1)",
                                                  "b(toy=t1)",
                                                  "[t1]",
                                                  "a([)",
                                                  "a(x)",
                                                  "a(0)",
                                                  "a()",
                                                  "c(1)",
                                                  "a+b(1)",
                                                  "abcdefghijk(1)",
                                                  "abcdefghijkl(1)",
                                                  "abcdefghijklm(1)",
                                                  "abcdefghijklm(2)",
                                                  "a(1)\tb(1)",
                                                  "a(1))",
                                                  "a((1)",
                                                  "b(1/4"};
  const auto n = *rc::gen::inRange<std::size_t>(1, 6);
  std::vector<std::string> words;
  for (std::size_t i = 0; i < n; ++i) words.push_back(*rc::gen::elementOf(kWords));
  return words;
}

std::string random_text(const std::vector<std::string>& words) {
  static const std::vector<std::string> kSeparators = {" ",  " ",  " ",  " ",
                                                       "  ", "\t", " \r"};
  const auto n = *rc::gen::inRange<std::size_t>(0, 7);
  std::string text = *rc::gen::element<std::string>("", "", "", " ");
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) text += *rc::gen::elementOf(kSeparators);
    text += *rc::gen::elementOf(words);
  }
  if (*rc::gen::inRange(0, 8) == 0) text += " ";
  return text;
}

RC_GTEST_PROP(ModelStepCache, ReadsWhatLogReaderReads, ()) {
  const auto count = *rc::gen::inRange<std::size_t>(1, 30);
  const std::vector<std::string> words = random_words();
  std::vector<std::string> texts;
  for (std::size_t i = 0; i < count; ++i) texts.push_back(random_text(words));
  const bool given = *rc::gen::arbitrary<bool>();
  RC_ASSERT(read_all<detail::CachedStepReader>(texts, given) ==
            read_all<LogReader>(texts, given));
}

TEST(ModelStepCache, ServesAModelFilesStepsOnceRead) {
  LoggedTask out;
  detail::CachedStepReader reader(out);
  const Location at{"m.json", 0, 1};
  EXPECT_TRUE(reader.read("a(1) b(0.5) abcdefghijk(1)", at));
  EXPECT_EQ(reader.cached(), 3u);
  EXPECT_TRUE(reader.read("b(0.5) abcdefghijk(1) a(1) a(1)", at));
  EXPECT_EQ(reader.cached(), 3u);  // nothing new to learn
  // A step 16 bytes long, and "St (1/4)", one step of two words: not cached.
  EXPECT_TRUE(reader.read("abcdefghijklm(1) St (1/4)", at));
  EXPECT_EQ(reader.cached(), 3u);
  ASSERT_EQ(out.log.demonstration_count(), 3u);
  const std::vector<std::uint32_t> second(out.log.demonstration(1).begin(),
                                          out.log.demonstration(1).end());
  EXPECT_EQ(second, (std::vector<std::uint32_t>{1, 2, 0, 0}));
  EXPECT_EQ(out.log.demonstration(2).size(), 2u);
  EXPECT_EQ(out.log.symbol(4).amount, Amount(1, 4));  // St (1/4)
}

TEST(ModelStepCache, OnlyStepsReadTheSameAnywhereAreStrict) {
  using detail::CachedStepReader;
  EXPECT_TRUE(CachedStepReader::strict_step("b17(0.5)"));
  EXPECT_TRUE(CachedStepReader::strict_step("St(1/4)"));
  EXPECT_FALSE(CachedStepReader::strict_step("St"));         // "St (1/4)" is one step
  EXPECT_FALSE(CachedStepReader::strict_step("a(1)b(1)"));   // two
  EXPECT_FALSE(CachedStepReader::strict_step("a(toy=t1)"));  // arguments
  EXPECT_FALSE(CachedStepReader::strict_step("a(1,"));
  EXPECT_FALSE(CachedStepReader::strict_step("a()"));
  EXPECT_FALSE(CachedStepReader::strict_step("a([)"));
  EXPECT_FALSE(CachedStepReader::strict_step("1a(1)"));
}

}  // namespace
}  // namespace precon
