// One case order for every log reader, and case IDs kept (issue 33): a CSV
// log's rows in any order, and split by case into any partitions learned in
// case order (precon.dask's rounds), give one model; each demonstration keeps
// its case ID through the model file, the binary format and the exports.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "formats/binary/binary.hpp"
#include "formats/csv/csv_log.hpp"
#include "formats/event_log/log_export.hpp"
#include "formats/json/json.hpp"
#include "formats/model_file/model_file_detail.hpp"
#include "formats/xes/xes_reader.hpp"
#include "learn/shard.hpp"
#include "learn/shard_order.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"
#include "task/case_order.hpp"

namespace precon {
namespace {

using detail::case_before;

const std::vector<std::string> kActivities = {"Add flour", "Stir", "pour, milk", "B",
                                              "Café"};
// Case IDs that sort differently by bytes and by number, and some that are
// no numbers.
const std::vector<std::string> kCaseIds = {"1",  "2",     "10",  "01",      "007",
                                           "a",  "B",     "c10", "c9",      "case 3",
                                           "ü",  "x,y",   "-1",  "1.5",     "99999999999999999999"};

struct Row {
  std::string case_id;
  std::string activity;
  int second;  // distinct within a case: the order is the times'
};

// Random cases, each of random steps at increasing times.
rc::Gen<std::vector<Row>> random_rows() {
  return rc::gen::exec([] {
    auto ids = *rc::gen::unique<std::vector<std::string>>(
        rc::gen::elementOf(kCaseIds));
    RC_PRE(!ids.empty());
    std::vector<Row> rows;
    for (const auto& id : ids) {
      int length = *rc::gen::inRange(1, 6);
      int second = *rc::gen::inRange(0, 100);
      for (int s = 0; s < length; ++s) {
        second += *rc::gen::inRange(1, 4);
        rows.push_back(Row{id, *rc::gen::elementOf(kActivities), second});
      }
    }
    return rows;
  });
}

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string csv_of(const std::vector<Row>& rows) {
  std::string out = "case:concept:name,concept:name,time:timestamp\n";
  for (const Row& r : rows) {
    char time[32];
    std::snprintf(time, sizeof time, "2024-05-01T10:%02d:%02dZ", r.second / 60,
                  r.second % 60);
    out += quoted(r.case_id) + "," + quoted(r.activity) + "," + time + "\n";
  }
  return out;
}

std::vector<Row> shuffled(std::vector<Row> rows) {
  auto keys = *rc::gen::container<std::vector<int>>(rows.size(), rc::gen::arbitrary<int>());
  std::vector<std::size_t> order(rows.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return keys[a] < keys[b]; });
  std::vector<Row> out;
  for (std::size_t i : order) out.push_back(rows[i]);
  return out;
}

LoggedTask read_csv(const std::vector<Row>& rows) {
  return parse_csv_log(csv_of(rows), "log.csv", LogReadOptions{});
}

std::vector<std::string> case_ids_of(const EventLog& log) {
  std::vector<std::string> out;
  for (std::size_t d = 0; d < log.demonstration_count(); ++d)
    out.emplace_back(log.case_id(d));
  return out;
}

// precon.dask's rounds over these shards, in case order (python/precon/dask.py).
Model learn_in_case_order(const std::vector<LoggedTask>& shards) {
  return learn_sharded_in_case_order(shards);
}

TEST(CaseOrder, NumbersFirstByValueThenBytes) {
  std::vector<std::string> ids = {"b", "10", "a", "2", "02", "-1", "1.5", "Z", "0"};
  std::sort(ids.begin(), ids.end(), [](const auto& a, const auto& b) {
    return case_before(a, b);
  });
  EXPECT_EQ(ids, (std::vector<std::string>{"0", "02", "2", "10", "-1", "1.5", "Z", "a", "b"}));
}

RC_GTEST_PROP(CaseIds, ShuffledRowsGiveOneModelInCaseOrder, ()) {
  auto rows = *random_rows();
  LoggedTask logged = read_csv(rows);
  std::vector<std::string> ids = case_ids_of(logged.log);
  // Every case once, in case order.
  RC_ASSERT(std::is_sorted(ids.begin(), ids.end(), [](const auto& a, const auto& b) {
    return case_before(a, b);
  }));
  std::map<std::string, int> cases;
  for (const Row& r : rows) cases[r.case_id] = 1;
  RC_ASSERT(ids.size() == cases.size());
  std::string expected = save_model(Model::learn(std::move(logged)));
  RC_ASSERT(save_model(Model::learn(read_csv(shuffled(rows)))) == expected);
}

RC_GTEST_PROP(CaseIds, AnySplitByCaseLearnedInCaseOrderIsTheWholeLog, ()) {
  auto rows = shuffled(*random_rows());
  std::string expected = save_model(Model::learn(read_csv(rows)));
  // Each case in a random partition (as ddf.shuffle puts them), rows kept.
  const int partitions = *rc::gen::inRange(1, 5);
  std::map<std::string, int> partition_of;
  std::vector<std::vector<Row>> parts(static_cast<std::size_t>(partitions));
  for (const Row& r : rows) {
    auto [it, added] = partition_of.emplace(r.case_id, 0);
    if (added) it->second = *rc::gen::inRange(0, partitions);
    parts[static_cast<std::size_t>(it->second)].push_back(r);
  }
  std::vector<LoggedTask> shards;
  for (const auto& part : parts)
    if (!part.empty()) shards.push_back(read_csv(part));
  RC_ASSERT(save_model(learn_in_case_order(shards)) == expected);
}

RC_GTEST_PROP(CaseIds, KeptThroughTheModelFileBinaryAndExports, ()) {
  auto rows = shuffled(*random_rows());
  Model model = Model::learn(read_csv(rows));
  const std::vector<std::string> ids = case_ids_of(model.event_log());
  std::string file = save_model(model);
  Model loaded = load_model(file, "m.json");
  RC_ASSERT(case_ids_of(loaded.event_log()) == ids);
  RC_ASSERT(save_model(loaded) == file);
  Model unpickled = detail::load_model_binary(detail::save_model_binary(model));
  RC_ASSERT(case_ids_of(unpickled.event_log()) == ids);
  LoggedTask task{model.header(), model.event_log()};
  RC_ASSERT(case_ids_of(detail::load_task_binary(detail::save_task_binary(task)).log) ==
            ids);
  // The exports name each trace by its case ID and read back to the model.
  std::string csv = demonstrations_log(model, LogFormat::csv);
  RC_ASSERT(save_model(Model::learn(parse_csv_log(csv, "e.csv", LogReadOptions{}))) ==
            file);
  std::string xes = demonstrations_log(model, LogFormat::xes);
  LoggedTask from_xes = parse_xes(xes, "e.xes", LogReadOptions{});
  RC_ASSERT(case_ids_of(from_xes.log) == ids);
  RC_ASSERT(save_model(Model::learn(std::move(from_xes))) == file);
}

TEST(CaseIds, ALogWithoutCaseIdsIsWrittenAsBefore) {
  LoggedTask text = parse_logged_text("A B\nB A\n", "t.txt");
  Model model = Model::learn(std::move(text));
  EXPECT_FALSE(model.event_log().has_case_ids());
  std::string file = save_model(model);
  EXPECT_EQ(file.find("\"cases\""), std::string::npos);
  EXPECT_NE(demonstrations_log(model, LogFormat::csv).find("\n2,"), std::string::npos);
  // The binary format's version 1 bytes: no case IDs after the steps.
  std::string bytes = detail::save_model_binary(model);
  EXPECT_EQ(bytes[0], 1);
}

TEST(CaseIds, TheModelFileChecksTheirCount) {
  Model model = Model::learn(parse_csv_log(
      "case:concept:name,concept:name\nx,A\ny,B\n", "l.csv", LogReadOptions{}));
  std::string file = save_model(model);
  ASSERT_NE(file.find("\"cases\": [\n    \"x\",\n    \"y\"\n  ]"), std::string::npos)
      << file;
  // A file without "cases" (an older precon's) loads, without case IDs.
  auto without = nlohmann::json::parse(file);
  without.erase("cases");
  without.erase("checksum");
  without["checksum"] = detail::model_checksum(without.dump());
  EXPECT_FALSE(load_model(without.dump(2), "old.json").event_log().has_case_ids());
  auto short_of = nlohmann::json::parse(file);
  short_of["cases"] = {"x"};
  short_of.erase("checksum");
  short_of["checksum"] = detail::model_checksum(short_of.dump());
  try {
    (void)load_model(short_of.dump(2), "short.json");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("short.json:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("one case ID per demonstration (2), got 1"),
              std::string::npos)
        << e.what();
  }
}

TEST(CaseIds, XesKeepsTheTraceOrderAndNames) {
  LoggedTask logged = parse_xes(
      "<log><trace><string key=\"concept:name\" value=\"z\"/>"
      "<event><string key=\"concept:name\" value=\"A\"/></event></trace>"
      "<trace><string key=\"concept:name\" value=\"a\"/>"
      "<event><string key=\"concept:name\" value=\"B\"/></event></trace></log>",
      "l.xes", LogReadOptions{});
  EXPECT_EQ(case_ids_of(logged.log), (std::vector<std::string>{"z", "a"}));
}

}  // namespace
}  // namespace precon
