// Properties of the exports over random tasks (issue 18, part 2): precon ->
// XES/CSV -> precon gives the same model file, also for activity names that
// need mapping to IDs; every XES and BehaviorTree.CPP document validates.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "precon/exec/policy_factory.hpp"
#include "precon/exec/run.hpp"
#include "precon/io/btcpp.hpp"
#include "precon/io/log_export.hpp"
#include "precon/io/model_io.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/log_formats.hpp"
#include "tests/export_support.hpp"
#include "tests/test_support.hpp"

namespace precon::test {
namespace {

// Names a process-mining log may use: spaces, punctuation, quotes, XML's
// special characters, Unicode, a leading digit or '_'; some are IDs already.
const std::vector<std::string> kNames = {
    "Add flour", "Stir, gently", "Caf\xC3\xA9", "pour \"milk\"", "1st step", "a",
    "B_2",       "x < y & z",    "_lead",       "\xC3\x96len",   "it's",     "St"};
const std::vector<std::string> kAmounts = {"1", "2", "0.5", "1/3", "2.25", "7/6"};

struct RandomLog {
  std::vector<std::vector<std::pair<std::string, std::string>>> traces;  // name, amount
};

rc::Gen<RandomLog> random_log(const std::vector<std::string>& names) {
  return rc::gen::exec([names] {
    auto order = *rc::gen::arbitrary<std::vector<std::size_t>>();
    std::vector<std::string> pool = names;
    // A random subset of at least one name, in random order.
    std::size_t k = *rc::gen::inRange<std::size_t>(1, pool.size() + 1);
    for (std::size_t i = 0; i < order.size() && pool.size() > 1; ++i)
      std::swap(pool[order[i] % pool.size()], pool[i % pool.size()]);
    pool.resize(k);
    RandomLog log;
    std::size_t n = *rc::gen::inRange<std::size_t>(1, 7);
    for (std::size_t t = 0; t < n; ++t) {
      std::size_t steps = *rc::gen::inRange<std::size_t>(1, 9);
      std::vector<std::pair<std::string, std::string>> trace;
      for (std::size_t s = 0; s < steps; ++s)
        trace.emplace_back(*rc::gen::elementOf(pool), *rc::gen::elementOf(kAmounts));
      log.traces.push_back(trace);
    }
    return log;
  });
}

std::string csv_quote(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char ch : text) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

std::string csv_of(const RandomLog& log) {
  std::string out = "case:concept:name,concept:name,amount\n";
  for (std::size_t t = 0; t < log.traces.size(); ++t)
    for (const auto& [name, amount] : log.traces[t])
      out += std::to_string(t + 1) + "," + csv_quote(name) + "," + amount + "\n";
  return out;
}

std::string text_of(const RandomLog& log) {
  std::string out;
  for (const auto& trace : log.traces) {
    for (const auto& [name, amount] : trace) out += name + "(" + amount + ") ";
    out += "\n";
  }
  return out;
}

LogReadOptions read_options() {
  LogReadOptions options;
  options.amount_key = "amount";
  options.amount_column = "amount";
  return options;
}

std::shared_ptr<const Model> read_back(const std::string& text, InputFormat format) {
  return std::make_shared<const Model>(
      Model::learn(parse_event_log(text, "export", format, read_options())));
}

void expect_round_trip(const Model& model) {
  std::string file = save_model(model);
  for (auto [format, input] : {std::pair{LogFormat::xes, InputFormat::xes},
                               std::pair{LogFormat::csv, InputFormat::csv}}) {
    auto back = read_back(demonstrations_log(model, format), input);
    RC_ASSERT(save_model(*back) == file);
  }
}

RC_GTEST_PROP(ExportRoundTrip, ALogWithNamesThatNeedMappingReadsBackToTheSameModel, ()) {
  RandomLog log = *random_log(kNames);
  auto model = read_back(csv_of(log), InputFormat::csv);
  expect_round_trip(*model);
}

RC_GTEST_PROP(ExportRoundTrip, ATaskInStepNotationReadsBackToTheSameModel, ()) {
  RandomLog log = *random_log({"a", "b", "c", "St", "F", "B_2"});
  expect_round_trip(*learn_text(text_of(log)));
}

// A scratch file per process for xmllint.
std::string scratch() {
  return (std::filesystem::temp_directory_path() /
          ("precon_export_property_" + std::to_string(::getpid())))
      .string();
}

// A random log like random_log's, from a seeded engine: the schema check
// runs xmllint per document, so it takes a fixed number of tasks, not
// RapidCheck's hundred (a failure prints the document).
RandomLog seeded_log(std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  auto below = [&](std::size_t n) { return static_cast<std::size_t>(engine() % n); };
  std::vector<std::string> pool = kNames;
  std::shuffle(pool.begin(), pool.end(), engine);
  pool.resize(1 + below(pool.size()));
  RandomLog log;
  std::size_t n = 1 + below(6);
  for (std::size_t t = 0; t < n; ++t) {
    std::vector<std::pair<std::string, std::string>> trace;
    for (std::size_t steps = 1 + below(8); steps > 0; --steps)
      trace.emplace_back(pool[below(pool.size())], kAmounts[below(kAmounts.size())]);
    log.traces.push_back(trace);
  }
  return log;
}

TEST(ExportSchemas, EveryXesAndBehaviorTreeOfRandomTasksValidates) {
  if (!have_xmllint()) GTEST_SKIP() << "xmllint (libxml2-utils) is not installed";
  const std::string bt = shared_schema("behaviortree-cpp-4.10-step.xsd");
  const std::string xes = shared_schema("xes-ieee-1849-2016.xsd");
  for (std::uint64_t seed = 0; seed < 24; ++seed) {
    auto model = read_back(csv_of(seeded_log(seed)), InputFormat::csv);
    ConstraintOptions options;
    if (seed % 2 == 1) options.confidence = Amount(1, 100);  // more orders
    Constraints c = Constraints::learn(*model, options);
    SessionState state =
        execute(model, make_policy(Mode::generalize, model, options), seed);
    EXPECT_EQ(schema_errors(btcpp_task_tree(*model, c), bt, scratch() + "t"), "") << seed;
    EXPECT_EQ(schema_errors(btcpp_execution_tree(*model, state), bt, scratch() + "e"), "")
        << seed;
    EXPECT_EQ(
        schema_errors(demonstrations_log(*model, LogFormat::xes), xes, scratch() + "d"),
        "")
        << seed;
    EXPECT_EQ(
        schema_errors(execution_log(*model, state, LogFormat::xes), xes, scratch() + "x"),
        "")
        << seed;
  }
  for (const char* suffix : {"t", "e", "d", "x"})
    for (const char* ext : {".xml", ".log"})
      std::filesystem::remove(scratch() + suffix + ext);
}

}  // namespace
}  // namespace precon::test
