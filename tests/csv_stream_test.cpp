// The CSV event log reader in chunks (issue 18, "memory independent of the
// file size"): every chunk boundary (inside a row, a quoted field with a
// newline, a CR LF, a byte-order mark, a UTF-8 character) reads what the
// whole text reads, errors included; rows grouped by case in order, grouped
// out of order, or interleaved give one model, from a file that can be read
// again or from a pipe; and the precon:behavior column.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "formats/csv/csv_log.hpp"
#include "precon/formats/event_log.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"

namespace precon {
namespace csv_stream_test {  // its own names in a unity build (CMakeLists.txt)
namespace {

using namespace std::string_literals;

std::string demos(const LoggedTask& logged) {
  std::string out;
  const auto& behaviors = logged.header.catalogue.behaviors();
  for (std::size_t d = 0; d < logged.log.demonstration_count(); ++d) {
    out += std::to_string(logged.log.line(d)) + ":";
    for (std::uint32_t s : logged.log.demonstration(d)) {
      const Symbol& symbol = logged.log.symbol(s);
      out += " " + behaviors[symbol.behavior].id + "(" + symbol.amount.to_string() + ")";
    }
    out += '\n';
  }
  return out;
}

// The catalogue in order: ID = name, amounts.
std::string catalogue(const LoggedTask& logged) {
  std::string out;
  for (const auto& spec : logged.header.catalogue.behaviors()) {
    out += spec.id + "=" + spec.name + " {";
    for (const auto& amount : spec.amounts) out += amount.to_string() + " ";
    out += "}\n";
  }
  return out;
}

std::string model_of(LoggedTask logged) {
  return save_model(Model::learn(std::move(logged)));
}

// `text` as a source read `chunk` bytes at a time at most; read again from
// its start when `seekable`.
struct TextSource {
  std::string text;
  std::size_t pos = 0;
  detail::ByteSource source(bool seekable) {
    detail::ByteSource s;
    s.read = [this](char* data, std::size_t size) {
      std::size_t n = std::min(size, text.size() - pos);
      std::memcpy(data, text.data() + pos, n);
      pos += n;
      return n;
    };
    if (seekable) {
      s.rewind = [this] { pos = 0; };
      s.size_hint = text.size();
    }
    return s;
  }
};

LoggedTask chunked(const std::string& text, std::size_t chunk, bool seekable,
                   const LogReadOptions& options = {}) {
  TextSource source{text};
  return detail::read_csv_log(source.source(seekable), "c.csv", options, chunk);
}

// What reading `text` throws, "" when it reads.
std::string error_of(const std::function<LoggedTask()>& read) {
  try {
    (void)read();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const std::string kTricky =
    "\xEF\xBB\xBF"
    "case:concept:name,concept:name,time:timestamp,qty\r\n"
    "2,\"Stir, \"\"gently\"\"\",2024-01-01T10:00:00Z,1\r\n"
    "\r\n"
    "1,\"two\nlines\",2024-01-01T10:02:00Z,2\r\n"
    "1,Caf\xC3\xA9,2024-01-01T10:01:00Z,1/2\n"
    "\n"
    "10,\xE6\x97\xA5\xE6\x9C\xAC,2024-01-01T09:00:00+01:00,1\r\n"
    "2,Caf\xC3\xA9,2024-01-01T09:00:00Z,3\r\n"
    "10,x,2024-01-01T08:00:00Z,1";  // no line end at the end

LogReadOptions with_qty() {
  LogReadOptions o;
  o.amount_column = "qty";
  return o;
}

TEST(CsvStream, EveryChunkBoundaryReadsWhatTheWholeTextReads) {
  LoggedTask whole = parse_csv_log(kTricky, "c.csv", with_qty());
  const std::string expected = demos(whole) + catalogue(whole);
  ASSERT_EQ(whole.log.demonstration_count(), 3u);
  for (std::size_t chunk = 1; chunk <= kTricky.size() + 1; ++chunk) {
    for (bool seekable : {false, true}) {
      LoggedTask part = chunked(kTricky, chunk, seekable, with_qty());
      EXPECT_EQ(demos(part) + catalogue(part), expected) << chunk << " " << seekable;
    }
  }
}

TEST(CsvStream, GroupedInOrderAndNotGiveOneModel) {
  const std::string header = "case:concept:name,concept:name,time:timestamp\n";
  const std::string grouped = header +
                              "1,a,2024-01-01T10:00:00Z\n1,b,2024-01-01T09:00:00Z\n"
                              "2,c,2024-01-01T10:00:00Z\n10,a,2024-01-01T10:00:00Z\n";
  // Case 1 comes back after case 2; then cases decrease.
  const std::string back = header +
                           "1,a,2024-01-01T10:00:00Z\n2,c,2024-01-01T10:00:00Z\n"
                           "10,a,2024-01-01T10:00:00Z\n1,b,2024-01-01T09:00:00Z\n";
  const std::string down = header +
                           "10,a,2024-01-01T10:00:00Z\n2,c,2024-01-01T10:00:00Z\n"
                           "1,a,2024-01-01T10:00:00Z\n1,b,2024-01-01T09:00:00Z\n";
  LoggedTask first = parse_csv_log(grouped, "g.csv", {});
  EXPECT_EQ(demos(first), "2: b(1) a(1)\n4: c(1)\n5: a(1)\n");
  const std::string expected = model_of(std::move(first));
  for (const std::string& text : {grouped, back, down}) {
    EXPECT_EQ(model_of(parse_csv_log(text, "g.csv", {})), expected) << text;
    for (bool seekable : {false, true})
      EXPECT_EQ(model_of(chunked(text, 7, seekable)), expected) << text;
  }
}

TEST(CsvStream, ErrorsAreWhereTheWholeTextPutsThem) {
  const std::string header = "case:concept:name,concept:name,time:timestamp\n";
  const std::string rows = "1,a,2024-01-01T10:00:00Z\r\n2,\"b\nc\",2024-01-01\n";
  const std::vector<std::string> bad = {
      header + rows + "3,a,yesterday\n",
      header + rows + "3,a,2024-01-01,extra\n",
      header + rows + "3,\"open,2024-01-01\n",
      header + rows + "3,a\"b,2024-01-01\n",
      header + rows + "3,\xC3(,2024-01-01\n",  // invalid UTF-8
      header + rows + "3,\xC3",                // a character cut by the end
      header + rows + "3,a\0b,2024-01-01\n"s,
      header + rows + ",a,2024-01-01\n",
      header + rows + "3,,2024-01-01\n",
      "\xEF\xBB\xBF" + header + rows + "3,\"x\"y,2024-01-01\n",
      "\xEF\xBB",
      "\xEF\xBB\xBF",
      header,
      "case,activity\n1,a\n",
      // Several errors: one in the text comes first wherever it is, then one
      // in a row, then one in a behavior (two names for one ID).
      header + "3,a,yesterday\n" + rows + "4,\xC3(,2024-01-01\n",
      header + "1,Add flour,2024-01-01\n1,Add_20flour,2024-01-01\n" + rows + "3,b,x\n",
      header + "1,Add flour,2024-01-01\n1,Add_20flour,2024-01-01\n" + rows,
  };
  for (const std::string& text : bad) {
    std::string expected = error_of([&] { return parse_csv_log(text, "c.csv", {}); });
    ASSERT_NE(expected, "") << text;
    for (std::size_t chunk = 1; chunk <= text.size() + 1; ++chunk) {
      for (bool seekable : {false, true}) {
        EXPECT_EQ(error_of([&] { return chunked(text, chunk, seekable); }), expected)
            << text << " " << chunk;
      }
    }
  }
}

TEST(CsvStream, ALineLongerThanTheLimitIsFoundAcrossChunks) {
  std::string text = "case:concept:name,concept:name\n1,a\n1," +
                     std::string((std::size_t{1} << 20) + 10, 'x') + "\n";
  std::string expected = error_of([&] { return parse_csv_log(text, "c.csv", {}); });
  ASSERT_NE(expected.find("c.csv:3:"), std::string::npos) << expected;
  for (std::size_t chunk : {std::size_t{1000}, std::size_t{4096}, std::size_t{65536}})
    EXPECT_EQ(error_of([&] { return chunked(text, chunk, false); }), expected);
}

// Issue 35, item 16: the limit counts bytes across chunks too: a line of
// 2-byte characters is refused at half a million characters, at the column
// of the character past the limit ("1," and 524,287 of them fit).
TEST(CsvStream, TheLineLimitCountsBytesAcrossChunks) {
  std::string line = "1,";
  while (line.size() <= (std::size_t{1} << 20)) line += "\xC3\xA9";
  std::string text = "case:concept:name,concept:name\n1,a\n" + line + "\n";
  std::string expected = error_of([&] { return parse_csv_log(text, "c.csv", {}); });
  EXPECT_EQ(expected.rfind("c.csv:3:524290: line longer than 1 MiB", 0), 0U) << expected;
  for (std::size_t chunk : {std::size_t{999}, std::size_t{4096}, std::size_t{65536}})
    EXPECT_EQ(error_of([&] { return chunked(text, chunk, false); }), expected);
}

TEST(CsvStream, AFileReadsAsItsText) {
  auto path = std::filesystem::temp_directory_path() /
              ("precon_csv_stream_" + std::to_string(::getpid()) + ".csv");
  std::string text;
  text += "case:concept:name,concept:name,time:timestamp\n";
  // Enough rows for many chunks, grouped then one case back at the end.
  for (int c = 0; c < 300; ++c) {
    for (int e = 0; e < 40; ++e) {
      text += std::to_string(c) + ",Activity " + std::to_string((c * 7 + e) % 13) +
              ",2024-01-01T10:" + std::to_string(10 + (e * 17) % 40) + ":00Z\n";
    }
  }
  for (const std::string& tail : {std::string(), std::string("5,late,2024-01-01\n")}) {
    std::string all = text + tail;
    {
      std::ofstream out(path, std::ios::binary);
      out << all;
    }
    LoggedTask whole = parse_csv_log(all, path.string(), {});
    LoggedTask read = read_event_log(path.string(), {});
    EXPECT_EQ(demos(read) + catalogue(read), demos(whole) + catalogue(whole));
    EXPECT_EQ(read.header.source, path.string());
  }
  std::filesystem::remove(path);
}

// --- precon:behavior ---------------------------------------------------------

TEST(CsvStream, TheBehaviorColumnGivesIdsAndNames) {
  std::string text =
      "case:concept:name,concept:name,precon:behavior\n"
      "1,Add flour,F\n1,Stir,St\n1,x y,\n2,Add flour,F\n2,Stir,St\n2,x,x\n";
  for (std::size_t chunk : {std::size_t{3}, detail::kCsvChunkBytes}) {
    LoggedTask logged = chunked(text, chunk, true);
    EXPECT_EQ(demos(logged), "2: F(1) St(1) x_20y(1)\n5: F(1) St(1) x(1)\n");
    const auto& behaviors = logged.header.catalogue.behaviors();
    ASSERT_EQ(behaviors.size(), 4u);
    EXPECT_EQ(behaviors[3].id, "x");
    EXPECT_EQ(behaviors[3].name, "");
    EXPECT_EQ(behaviors[0].id, "F");
    EXPECT_EQ(behaviors[0].name, "Add flour");
    EXPECT_EQ(behaviors[1].id, "St");
    EXPECT_EQ(behaviors[1].name, "Stir");
    EXPECT_EQ(behaviors[2].name, "x y");
  }
  // Another column name, or none: then it is an ordinary column.
  LogReadOptions o;
  o.behavior_column = "id";
  EXPECT_EQ(demos(parse_csv_log("case:concept:name,concept:name,id\n1,Add flour,F\n",
                                "o.csv", o)),
            "2: F(1)\n");
  o.behavior_column.clear();
  EXPECT_EQ(
      demos(parse_csv_log(
          "case:concept:name,concept:name,precon:behavior\n1,Add flour,F\n", "o.csv", o)),
      "2: Add_20flour(1)\n");
}

TEST(CsvStream, BehaviorConflictsAreErrorsAtTheirCell) {
  const std::string header = "case:concept:name,concept:name,precon:behavior\n";
  auto error = [&](const std::string& rows) {
    return error_of([&] { return parse_csv_log(header + rows, "b.csv", {}); });
  };
  EXPECT_EQ(
      error("1,Add flour,1F\n"),
      "b.csv:2:13: precon:behavior: expected a behavior ID (a letter, then letters, "
      "digits or '_'), got '1F'");
  // One ID, two names.
  std::string two_names = error("1,Add flour,F\n1,Flour,F\n");
  EXPECT_NE(two_names.find("b.csv:3:9: "), std::string::npos) << two_names;
  EXPECT_NE(two_names.find("'F' has two names"), std::string::npos) << two_names;
  // One name, two IDs.
  std::string two_ids = error("1,Add flour,F\n2,Add flour,G\n");
  EXPECT_NE(two_ids.find("b.csv:3:13: "), std::string::npos) << two_ids;
  EXPECT_NE(two_ids.find("'Add flour' names two behaviors"), std::string::npos)
      << two_ids;
  // A name without the ID and the same name with one: two IDs too.
  EXPECT_NE(error("1,Add flour,\n1,Add flour,F\n"), "");
}

// --- rows in any grouping -----------------------------------------------------

// Case IDs in the reader's order (digits by number, "01" before "1", then bytes).
const std::vector<std::string> kCases = {"01", "1", "2", "10", "A", "a", "a b"};
const std::vector<std::string> kNames = {
    "Add flour", "stir, twice", "say \"hi\"", "Caf\xC3\xA9", "1st", "two\nlines", "x"};

struct Event {
  std::size_t demonstration;
  std::string name;
  Amount amount;
  int second;
};

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string csv(const std::vector<Event>& events) {
  std::string out = "case:concept:name,concept:name,time:timestamp,qty\r\n";
  for (const Event& e : events) {
    char time[32];
    std::snprintf(time, sizeof time, "2024-01-01T10:%02d:%02dZ", e.second / 60,
                  e.second % 60);
    out += quoted(kCases[e.demonstration]) + "," + quoted(e.name) + "," + time + "," +
           e.amount.to_string() + "\r\n";
  }
  return out;
}

// `items` in a random order.
template <typename T>
std::vector<T> shuffled(const std::vector<T>& items) {
  auto keys =
      *rc::gen::container<std::vector<int>>(items.size(), rc::gen::arbitrary<int>());
  std::vector<std::size_t> order(items.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return keys[a] < keys[b]; });
  std::vector<T> out;
  for (std::size_t i : order) out.push_back(items[i]);
  return out;
}

// Events of each case in order (as the sorted file lists them).
std::vector<std::vector<Event>> random_cases() {
  std::size_t count = *rc::gen::inRange<std::size_t>(1, kCases.size() + 1);
  std::vector<std::vector<Event>> cases(count);
  for (std::size_t d = 0; d < count; ++d) {
    int length = *rc::gen::inRange(1, 8);
    int second = 0;
    for (int s = 0; s < length; ++s) {
      second += *rc::gen::inRange(0, 3);  // equal times happen
      cases[d].push_back(Event{d, *rc::gen::elementOf(kNames),
                               Amount(*rc::gen::inRange(1, 4), *rc::gen::element(1, 2)),
                               second});
    }
    // Rows of one case in another order: the reader sorts them by time,
    // equal times in this order.
    auto keys =
        *rc::gen::container<std::vector<int>>(cases[d].size(), rc::gen::inRange(0, 3));
    std::vector<std::size_t> order(cases[d].size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return keys[a] < keys[b]; });
    std::vector<Event> shuffled;
    for (std::size_t i : order) shuffled.push_back(cases[d][i]);
    cases[d] = shuffled;
  }
  return cases;
}

RC_GTEST_PROP(CsvStream, SortedGroupedAndInterleavedRowsGiveOneModel, ()) {
  auto cases = random_cases();
  // Sorted: cases in order, each by time (stably).
  std::vector<Event> sorted;
  for (const auto& c : cases) {
    std::vector<Event> rows = c;
    std::stable_sort(rows.begin(), rows.end(),
                     [](const Event& a, const Event& b) { return a.second < b.second; });
    sorted.insert(sorted.end(), rows.begin(), rows.end());
  }
  // Grouped: cases in a random order, each as generated.
  std::vector<std::size_t> case_order(cases.size());
  for (std::size_t i = 0; i < case_order.size(); ++i) case_order[i] = i;
  case_order = shuffled(case_order);
  std::vector<Event> grouped;
  for (std::size_t c : case_order)
    grouped.insert(grouped.end(), cases[c].begin(), cases[c].end());
  // Interleaved: a random merge of the cases, each case's rows kept in order.
  std::vector<std::size_t> picks;
  for (std::size_t c = 0; c < cases.size(); ++c)
    picks.insert(picks.end(), cases[c].size(), c);
  picks = shuffled(picks);
  std::vector<Event> interleaved;
  std::vector<std::size_t> next(cases.size(), 0);
  for (std::size_t c : picks) interleaved.push_back(cases[c][next[c]++]);

  LogReadOptions o;
  o.amount_column = "qty";
  const std::string expected = model_of(parse_csv_log(csv(sorted), "s.csv", o));
  for (const auto* rows : {&sorted, &grouped, &interleaved}) {
    std::string text = csv(*rows);
    RC_ASSERT(model_of(parse_csv_log(text, "s.csv", o)) == expected);
    std::size_t chunk = *rc::gen::inRange<std::size_t>(1, 80);
    bool seekable = *rc::gen::arbitrary<bool>();
    RC_ASSERT(model_of(chunked(text, chunk, seekable, o)) == expected);
  }
}

}  // namespace
}  // namespace csv_stream_test
}  // namespace precon
