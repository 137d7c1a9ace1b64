// Importing event logs, over random tasks whose activity names need mapping
// (spaces, punctuation, quotes, newlines, Unicode, a leading digit): rows in
// any order give the model sorted rows give; XES and CSV of the same
// demonstrations give the same model; each name is kept and its ID maps back.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>

#include "formats/csv/csv_log.hpp"
#include "formats/event_log/activity_names.hpp"
#include "formats/xes/xes_reader.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/learn/model.hpp"

namespace precon {
namespace {

const std::vector<std::string> kNames = {
    "Add flour",  "stir, twice", "say \"hi\"", "Café",        "1st step", "b_c",
    "pour\nmilk", "x",           "a-b",        "&lt;tag&gt;", "  ",       "日本"};

struct Event {
  int demonstration;
  std::string name;
  Amount amount;
  int second;  // its time: seconds after midnight
};

// Random demonstrations: events with increasing times within each.
rc::Gen<std::vector<Event>> random_events() {
  return rc::gen::exec([] {
    int names = *rc::gen::inRange(1, static_cast<int>(kNames.size()) + 1);
    int count = *rc::gen::inRange(1, 6);
    std::vector<Event> events;
    for (int d = 0; d < count; ++d) {
      int length = *rc::gen::inRange(1, 8);
      int second = 0;
      for (int s = 0; s < length; ++s) {
        second += *rc::gen::inRange(0, 3);  // equal times happen
        events.push_back(
            Event{d, kNames[static_cast<std::size_t>(*rc::gen::inRange(0, names))],
                  Amount(*rc::gen::inRange(1, 5), *rc::gen::element(1, 2, 4)), second});
      }
    }
    return events;
  });
}

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string xml_escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '"')
      out += "&quot;";
    else if (c == '\n')
      out += "&#10;";
    else
      out += c;
  }
  return out;
}

std::string time_of(int second) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "2024-05-01T%02d:%02d:%02dZ", second / 3600,
                second / 60 % 60, second % 60);
  return buffer;
}

std::string csv(const std::vector<Event>& events) {
  std::string out = "case:concept:name,concept:name,time:timestamp,qty\n";
  for (const Event& e : events) {
    out += std::to_string(e.demonstration) + "," + quoted(e.name) + "," +
           time_of(e.second) + "," + e.amount.to_string() + "\n";
  }
  return out;
}

// Events in file order, each demonstration a trace (in order of first event).
std::string xes(const std::vector<Event>& events) {
  std::string out = "<log xmlns=\"http://www.xes-standard.org/\">\n";
  int max = 0;
  for (const Event& e : events) max = std::max(max, e.demonstration);
  for (int d = 0; d <= max; ++d) {
    // Named as the CSV names the case: both logs keep the same case IDs.
    out += "<trace><string key=\"concept:name\" value=\"" + std::to_string(d) +
           "\"/>\n";
    for (const Event& e : events) {
      if (e.demonstration != d) continue;
      out += "<event><string key=\"concept:name\" value=\"" + xml_escaped(e.name) +
             "\"/><float key=\"qty\" value=\"" + e.amount.to_string() +
             "\"/><date key=\"time:timestamp\" value=\"" + time_of(e.second) +
             "\"/></event>\n";
    }
    out += "</trace>\n";
  }
  return out + "</log>\n";
}

LogReadOptions with_amounts() {
  LogReadOptions o;
  o.amount_column = "qty";
  o.amount_key = "qty";
  o.sort_by_time = true;
  return o;
}

std::string model_of(LoggedTask logged) {
  return save_model(Model::learn(std::move(logged)));
}

// Amounts that are no finite decimal ("1/3") are written as fractions,
// which XES's float attributes cannot hold, but Amount::parse reads both.
RC_GTEST_PROP(LogImport, UnsortedRowsGiveTheModelSortedRowsGive, ()) {
  auto events = *random_events();
  auto shuffled =
      *rc::gen::container<std::vector<int>>(events.size(), rc::gen::arbitrary<int>());
  std::vector<std::size_t> order(events.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return shuffled[a] < shuffled[b];
  });
  std::vector<Event> unsorted;
  for (std::size_t i : order) unsorted.push_back(events[i]);
  // The rows sorted: by case, then time, equal times in the shuffled order.
  std::vector<Event> sorted = unsorted;
  std::stable_sort(sorted.begin(), sorted.end(), [](const Event& a, const Event& b) {
    return a.demonstration != b.demonstration ? a.demonstration < b.demonstration
                                              : a.second < b.second;
  });
  std::string expected = model_of(parse_csv_log(csv(sorted), "s.csv", with_amounts()));
  RC_ASSERT(model_of(parse_csv_log(csv(unsorted), "u.csv", with_amounts())) == expected);
  // XES of the same events, in the same shuffled order, sorted by time.
  RC_ASSERT(model_of(parse_xes(xes(unsorted), "u.xes", with_amounts())) == expected);
}

RC_GTEST_PROP(LogImport, EachNameIsKeptAndItsIdMapsBack, ()) {
  auto events = *random_events();
  LoggedTask logged = parse_csv_log(csv(events), "n.csv", with_amounts());
  for (const Event& e : events) {
    const BehaviorSpec* spec = logged.header.catalogue.find(activity_id(e.name));
    RC_ASSERT(spec != nullptr);
    RC_ASSERT((spec->name.empty() ? spec->id : spec->name) == e.name);
    RC_ASSERT(activity_name_of(spec->id) == std::optional<std::string>(e.name));
  }
  // The steps, in order, are the events sorted by demonstration and time.
  std::vector<Event> sorted = events;
  std::stable_sort(sorted.begin(), sorted.end(), [](const Event& a, const Event& b) {
    return a.demonstration != b.demonstration ? a.demonstration < b.demonstration
                                              : a.second < b.second;
  });
  std::size_t i = 0;
  for (std::size_t d = 0; d < logged.log.demonstration_count(); ++d) {
    for (std::uint32_t s : logged.log.demonstration(d)) {
      const Symbol& symbol = logged.log.symbol(s);
      RC_ASSERT(logged.header.catalogue.behaviors()[symbol.behavior].id ==
                activity_id(sorted[i].name));
      RC_ASSERT(symbol.amount == sorted[i].amount);
      ++i;
    }
  }
  RC_ASSERT(i == events.size());
}

}  // namespace
}  // namespace precon
