// Properties of the exports over random tasks (issue 18, part 2): precon ->
// XES/CSV -> precon gives the same model file, also for activity names that
// need mapping to IDs and for behaviors whose names are not their IDs (F
// named "Add Flour": precon:behavior carries the ID); a task file's
// catalogue is not in a log, so such a task keeps its IDs, names, amounts
// and order, and the log is a fixed point; every XES and BehaviorTree.CPP
// document validates. Issue 33: over tasks with repeats and generalized
// behaviors, every Declare model holds on the log it was learned from, and
// a task tree is, left to right, the plan, every order it allows keeping
// the required constraints.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "formats/btcpp/btcpp.hpp"
#include "formats/declare/declare.hpp"
#include "learn/unit_log.hpp"
#include "formats/event_log/activity_names.hpp"
#include "formats/event_log/log_export.hpp"
#include "formats/json/json.hpp"
#include "precon/exec/check.hpp"
#include "precon/exec/policy_factory.hpp"
#include "precon/exec/run.hpp"
#include "precon/formats/event_log.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/task/demonstration.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/learn/parameters.hpp"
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

// A model file without its "cases" (issue 33): what a log's case IDs add.
std::string without_case_ids(const std::string& model_file) {
  auto file = nlohmann::json::parse(model_file);
  file.erase("cases");
  file.erase("checksum");
  return file.dump(2);
}

// Whether `text` is a number PM4Py (pandas, XES's xs:double) reads as one:
// a decimal float, the whole text.
bool is_float_text(const std::string& text) {
  if (text.empty()) return false;
  char* end = nullptr;
  (void)std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size();
}

// RFC 4180's records of `text`, each its fields (quotes undone).
std::vector<std::vector<std::string>> csv_records(const std::string& text) {
  std::vector<std::vector<std::string>> out(1, std::vector<std::string>(1));
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    char ch = text[i];
    if (quoted) {
      if (ch == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        out.back().back() += '"';
        ++i;
      } else if (ch == '"') {
        quoted = false;
      } else {
        out.back().back() += ch;
      }
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      out.back().emplace_back();
    } else if (ch == '\n') {
      out.emplace_back(1);
    } else {
      out.back().back() += ch;
    }
  }
  if (out.back().size() == 1 && out.back()[0].empty()) out.pop_back();
  return out;
}

// Issue 33: `amount` is numeric everywhere, as PM4Py reads it (a float
// attribute in XES, a number in CSV's column), and precon:amount beside it
// has the exact text where the float is not exact (1/3), and only there.
void expect_numeric_amounts(const std::string& log, LogFormat format) {
  if (format == LogFormat::xes) {
    RC_ASSERT(log.find("<string key=\"amount\"") == std::string::npos);
    const std::string attribute = "<float key=\"amount\" value=\"";
    for (std::size_t at = log.find(attribute); at != std::string::npos;
         at = log.find(attribute, at + 1)) {
      std::size_t start = at + attribute.size();
      std::string value = log.substr(start, log.find('"', start) - start);
      RC_ASSERT(is_float_text(value));
      const std::size_t next = log.find_first_not_of(' ', log.find('\n', start) + 1);
      const std::string exact_attribute = "<string key=\"precon:amount\" value=\"";
      if (log.compare(next, exact_attribute.size(), exact_attribute) == 0) {
        std::size_t from = next + exact_attribute.size();
        auto exact = Amount::parse(log.substr(from, log.find('"', from) - from));
        RC_ASSERT(exact.has_value());
        RC_ASSERT(!exact->is_decimal());
        RC_ASSERT(std::abs(exact->to_double() - std::strtod(value.c_str(), nullptr)) < 1e-12);
      } else {
        RC_ASSERT(Amount::parse(value).has_value());  // a decimal: the amount itself
      }
    }
    return;
  }
  auto records = csv_records(log);
  RC_ASSERT(!records.empty());
  const auto& header = records.front();
  auto column = [&](const std::string& name) {
    return std::find(header.begin(), header.end(), name) - header.begin();
  };
  const auto amount = static_cast<std::size_t>(column("amount"));
  const auto exact = static_cast<std::size_t>(column("precon:amount"));
  RC_ASSERT(amount < header.size());
  for (std::size_t r = 1; r < records.size(); ++r) {
    RC_ASSERT(records[r].size() == header.size());
    RC_ASSERT(is_float_text(records[r][amount]));
    if (exact < header.size() && !records[r][exact].empty()) {
      auto a = Amount::parse(records[r][exact]);
      RC_ASSERT(a.has_value());
      RC_ASSERT(!a->is_decimal());
      RC_ASSERT(std::abs(a->to_double() - std::strtod(records[r][amount].c_str(), nullptr)) <
                1e-12);
    }
  }
}

// The log reads back to the model, its demonstrations named by the case IDs
// the export gave them (a task file's numbered from 1); that model's log
// reads back to it byte for byte.
void expect_round_trip(const Model& model, LogFormat format) {
  InputFormat input = format == LogFormat::xes ? InputFormat::xes : InputFormat::csv;
  const std::string exported = demonstrations_log(model, format);
  expect_numeric_amounts(exported, format);
  auto back = read_back(exported, input);
  RC_ASSERT(without_case_ids(save_model(*back)) == without_case_ids(save_model(model)));
  RC_ASSERT(save_model(*read_back(demonstrations_log(*back, format), input)) ==
            save_model(*back));
}

// Both formats; CSV has no place for the task's name, so `model` has none.
void expect_round_trip(const Model& model) {
  expect_round_trip(model, LogFormat::xes);
  expect_round_trip(model, LogFormat::csv);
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

// ---- Tasks with a catalogue whose names are not their IDs -------------------

// IDs, some of them another ID's or name's mapped form; names with spaces,
// punctuation, XML's and CSV's special characters, Unicode, names that are
// another behavior's ID or mapped form, or their own behavior's ID.
const std::vector<std::string> kIds = {"F",           "St",     "a",         "b",
                                       "Add_20Flour", "x__1st", "Caf_C3_A9", "B_2"};
const std::vector<std::string> kCatalogueNames = {
    "Add Flour", "Stir, gently", "Caf\xC3\xA9",   "1st",       "b",           "a",
    "F",         "Add_20Flour",  "pour \"milk\"", "x < y & z", "\xC3\x96len", "it's",
    "St",        "back\\slash",  "Add flour"};

struct CatalogueTask {
  bool named = false;  // the task's name
  std::vector<std::string> ids;
  std::vector<std::string> names;                 // "" for none
  std::vector<std::vector<std::string>> amounts;  // allowed, per behavior
  std::vector<std::vector<std::pair<std::size_t, std::string>>> demonstrations;
};

// A YAML double-quoted scalar.
std::string yaml_quoted(const std::string& text) {
  std::string out = "\"";
  for (char ch : text) {
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out + "\"";
}

std::string yaml_of(const CatalogueTask& task) {
  std::string out = task.named ? "name: \"random & \\\"named\\\" <task>\"\n" : "";
  out += "behaviors:\n";
  for (std::size_t b = 0; b < task.ids.size(); ++b) {
    out += "  " + task.ids[b] + ": {";
    if (!task.names[b].empty()) out += "name: " + yaml_quoted(task.names[b]) + ", ";
    out += "unit: cup, amounts: [";
    for (std::size_t k = 0; k < task.amounts[b].size(); ++k)
      out += (k > 0 ? ", " : "") + yaml_quoted(task.amounts[b][k]);
    out += "]}\n";
  }
  out += "demonstrations:\n";
  for (const auto& demonstration : task.demonstrations) {
    out += "  -";
    for (const auto& [b, amount] : demonstration)
      out += " " + task.ids[b] + "(" + amount + ")";
    out += "\n";
  }
  return out;
}

rc::Gen<CatalogueTask> random_catalogue_task() {
  return rc::gen::exec([] {
    CatalogueTask task;
    task.named = *rc::gen::arbitrary<bool>();
    std::size_t k = *rc::gen::inRange<std::size_t>(1, 6);
    std::vector<std::string> ids = kIds, names = kCatalogueNames;
    for (std::size_t i = 0; i < k; ++i) {
      std::swap(ids[i], ids[*rc::gen::inRange(i, ids.size())]);
      std::swap(names[i], names[*rc::gen::inRange(i, names.size())]);
      task.ids.push_back(ids[i]);
      // One name a behavior (distinct: one name naming two behaviors is no
      // log precon reads), or none.
      task.names.push_back(*rc::gen::inRange(0, 4) == 0 ? std::string() : names[i]);
      std::vector<std::string> allowed;
      for (const std::string& amount : kAmounts)
        if (allowed.empty() || *rc::gen::inRange(0, 2) == 0) allowed.push_back(amount);
      task.amounts.push_back(allowed);
    }
    std::size_t n = *rc::gen::inRange<std::size_t>(1, 6);
    for (std::size_t d = 0; d < n; ++d) {
      std::vector<std::pair<std::size_t, std::string>> demonstration;
      for (std::size_t steps = *rc::gen::inRange<std::size_t>(1, 8); steps > 0; --steps) {
        std::size_t b = *rc::gen::inRange<std::size_t>(0, k);
        demonstration.emplace_back(b, *rc::gen::elementOf(task.amounts[b]));
      }
      task.demonstrations.push_back(demonstration);
    }
    return task;
  });
}

// The demonstrations in step notation, by ID: "F(2) St(1)\n...".
std::string demonstrations_text(const Model& model) {
  const EventLog& log = model.event_log();
  const auto& behaviors = model.catalogue().behaviors();
  std::string out;
  for (std::size_t d = 0; d < log.demonstration_count(); ++d) {
    for (std::uint32_t s : log.demonstration(d)) {
      const Symbol& symbol = log.symbol(s);
      out += behaviors.at(symbol.behavior).id + "(" + symbol.amount.to_string() + ") ";
    }
    out += "\n";
  }
  return out;
}

// What a log holds of a model: each behavior's ID and the activity shown.
std::string behaviors_text(const Model& model) {
  std::string out;
  for (const BehaviorSpec& spec : model.catalogue().behaviors())
    out += spec.id + "=" + activity_name(model, spec.id) + "\n";
  return out;
}

// The behaviors of `model` that its demonstrations do, as behaviors_text.
std::string done_behaviors_text(const Model& model) {
  std::vector<bool> done(model.catalogue().behaviors().size());
  const EventLog& log = model.event_log();
  for (std::uint32_t s = 0; s < log.symbol_count(); ++s)
    done.at(log.symbol(s).behavior) = true;
  std::string out;
  for (std::size_t b = 0; b < done.size(); ++b) {
    const std::string& id = model.catalogue().behaviors()[b].id;
    if (done[b]) out += id + "=" + activity_name(model, id) + "\n";
  }
  return out;
}

std::vector<std::string> sorted_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  for (std::size_t end; (end = text.find('\n', start)) != std::string::npos;
       start = end + 1)
    lines.push_back(text.substr(start, end - start));
  std::sort(lines.begin(), lines.end());
  return lines;
}

// The rule (docs/formats.md, "Event logs out"): a task with a catalogue
// reads back with the same demonstrations (IDs, amounts, order), names and
// task name (XES); the catalogue's allowed amounts, units, order and
// undemonstrated behaviors are not in a log. The log read back is then exactly the same
// log written again, and the model read back (which has no catalogue section) round-trips
// exactly, byte for byte.
RC_GTEST_PROP(ExportRoundTrip, ATaskWithNamedBehaviorsKeepsItsIdsNamesAndAmounts, ()) {
  CatalogueTask task = *random_catalogue_task();
  std::string yaml = yaml_of(task);
  RC_LOG() << yaml;
  auto model =
      std::make_shared<const Model>(Model::learn(parse_task_yaml(yaml, "t.yaml")));
  for (auto [format, input] : {std::pair{LogFormat::xes, InputFormat::xes},
                               std::pair{LogFormat::csv, InputFormat::csv}}) {
    std::string log = demonstrations_log(*model, format);
    auto back = read_back(log, input);
    RC_ASSERT(demonstrations_text(*back) == demonstrations_text(*model));
    // The same behaviors, in the order first done rather than declared.
    RC_ASSERT(sorted_lines(behaviors_text(*back)) ==
              sorted_lines(done_behaviors_text(*model)));
    RC_ASSERT(!back->header().catalogue_given);
    if (format == LogFormat::xes) RC_ASSERT(back->header().name == model->header().name);
    RC_ASSERT(demonstrations_log(*back, format) == log);
    // With no catalogue section, exact (CSV: the name is not in it).
    if (format == LogFormat::csv || back->header().name.empty())
      expect_round_trip(*back);
    else
      expect_round_trip(*back, LogFormat::xes);
    // An execution is one trace: its steps read back in order, named alike.
    SessionState state = execute(model, make_policy(Mode::imitate, model), 7);
    if (state.steps.empty()) continue;  // every behavior removed: no event to read
    auto run = read_back(execution_log(*model, state, format), input);
    std::string steps;
    for (const ExecutedStep& s : state.steps)
      steps += s.behavior + "(" + s.amount.to_string() + ") ";
    RC_ASSERT(demonstrations_text(*run) == steps + "\n");
    for (const BehaviorSpec& spec : run->catalogue().behaviors())
      RC_ASSERT(activity_name(*run, spec.id) == activity_name(*model, spec.id));
  }
}

// Issue 18's example: F named "Add Flour" is exported as the activity "Add
// Flour" with precon:behavior F, and reads back as F named "Add Flour" (not
// as Add_20Flour); a behavior named by its ID needs no attribute.
TEST(ExportRoundTrip, FNamedAddFlourReadsBackAsF) {
  auto model = std::make_shared<const Model>(Model::learn(parse_task_yaml(
      "behaviors:\n  F: {name: Add Flour, amounts: [1, 2]}\n  St: {amounts: [1]}\n"
      "demonstrations:\n  - F(2) St\n  - St F(1)\n",
      "f.yaml")));
  std::string xes = demonstrations_log(*model, LogFormat::xes);
  EXPECT_NE(xes.find("<string key=\"concept:name\" value=\"Add Flour\"/>\n      "
                     "<string key=\"precon:behavior\" value=\"F\"/>"),
            std::string::npos)
      << xes;
  EXPECT_NE(xes.find("<extension name=\"precon\" prefix=\"precon\""), std::string::npos);
  EXPECT_EQ(xes.find("<string key=\"precon:behavior\" value=\"St\"/>"),
            std::string::npos);
  std::string csv = demonstrations_log(*model, LogFormat::csv);
  EXPECT_EQ(csv,
            "case:concept:name,concept:name,precon:behavior,amount\n"
            "1,Add Flour,F,2\n1,St,St,1\n2,St,St,1\n2,Add Flour,F,1\n");
  for (auto [text, input] :
       {std::pair{xes, InputFormat::xes}, std::pair{csv, InputFormat::csv}}) {
    auto back = read_back(text, input);
    const BehaviorSpec* f = back->catalogue().find("F");
    ASSERT_NE(f, nullptr) << text;
    EXPECT_EQ(f->name, "Add Flour");
    EXPECT_EQ(back->catalogue().find("Add_20Flour"), nullptr);
    EXPECT_EQ(demonstrations_text(*back), "F(2) St(1) \nSt(1) F(1) \n");
  }
}

// A log of plain IDs is as it was before precon:behavior: no extension, no
// column.
TEST(ExportRoundTrip, ALogOfPlainIdsHasNoBehaviorAttribute) {
  auto model = learn_text("a b(2)\nb a\n");
  EXPECT_EQ(demonstrations_log(*model, LogFormat::csv),
            "case:concept:name,concept:name,amount\n1,a,1\n1,b,2\n2,b,1\n2,a,1\n");
  std::string xes = demonstrations_log(*model, LogFormat::xes);
  EXPECT_EQ(xes.find("prefix=\"precon\""), std::string::npos) << xes;
  EXPECT_EQ(xes.find("precon:behavior"), std::string::npos) << xes;
}

// ---- Trees and Declare models over tasks with repeats and generalized
// behaviors (issue 33) ---------------------------------------------------------

// Demonstrations made of blocks (1 to 3 behaviors each, always together and
// in order: generalized behaviors), in random orders, some left out; each
// behavior a run of 1 to 3 steps (a repeat: one step for precon, as many
// events for Declare); now and then a stray step of z (removed, or between
// members).
rc::Gen<std::string> random_block_task() {
  return rc::gen::exec([] {
    const std::vector<std::string> pool = {"a", "b", "c", "d", "e", "f", "g", "h"};
    std::vector<std::vector<std::string>> blocks;
    std::size_t used = 0;
    for (std::size_t k = *rc::gen::inRange<std::size_t>(1, 5); k > 0 && used < pool.size();
         --k) {
      std::size_t size = std::min(*rc::gen::inRange<std::size_t>(1, 4), pool.size() - used);
      blocks.emplace_back(pool.begin() + static_cast<std::ptrdiff_t>(used),
                          pool.begin() + static_cast<std::ptrdiff_t>(used + size));
      used += size;
    }
    const std::vector<std::string> amounts = {"1", "1", "0.5", "1/3", "2"};
    std::string text;
    for (std::size_t d = *rc::gen::inRange<std::size_t>(1, 7); d > 0; --d) {
      std::vector<std::size_t> order(blocks.size());
      for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
      for (std::size_t i = order.size(); i > 1; --i)
        std::swap(order[i - 1], order[*rc::gen::inRange<std::size_t>(0, i)]);
      std::string line;
      for (std::size_t b : order) {
        if (*rc::gen::inRange(0, 8) == 0) continue;  // left out
        for (const std::string& behavior : blocks[b]) {
          if (*rc::gen::inRange(0, 12) == 0) line += "z ";
          for (std::size_t run = *rc::gen::inRange<std::size_t>(1, 4); run > 0; --run)
            line += behavior + "(" + *rc::gen::elementOf(amounts) + ") ";
        }
      }
      if (line.empty()) line = blocks.front().front() + " ";
      text += line + "\n";
    }
    return text;
  });
}

ConstraintOptions random_options() {
  ConstraintOptions options;
  if (*rc::gen::arbitrary<bool>()) options.confidence = Amount(1, 100);  // more orders
  return options;
}

void expect_declare_holds_on_its_log(const Model& model, const ConstraintOptions& options) {
  std::string decl = declare_model(model, Constraints::learn(model, options));
  RC_LOG() << decl;
  std::vector<ltlf::Trace> traces = csv_traces(demonstrations_log(model, LogFormat::csv));
  std::vector<std::string> problems = model_of_log_problems(decl, traces);
  RC_ASSERT(problems.empty());
}

RC_GTEST_PROP(DeclareOnItsLog, EveryDemonstrationSatisfiesEveryConstraintWritten, ()) {
  std::string text = *random_block_task();
  RC_LOG() << text;
  expect_declare_holds_on_its_log(*learn_text(text), random_options());
}

// Names Declare4Py cannot read, names that are other behaviors' IDs, Unicode.
RC_GTEST_PROP(DeclareOnItsLog, NamedBehaviorsAreTheLogsActivitiesOrLeftOut, ()) {
  CatalogueTask task = *random_catalogue_task();
  std::string yaml = yaml_of(task);
  RC_LOG() << yaml;
  Model model = Model::learn(parse_task_yaml(yaml, "t.yaml"));
  expect_declare_holds_on_its_log(model, random_options());
}

// The steps the plan does, as it does them (a total in the fewest amounts
// one step may do: St(4) St(1) for 5).
std::string plan_steps(const SessionState& plan) {
  std::string out;
  for (const ExecutedStep& step : plan.steps)
    out += (out.empty() ? "" : " ") + format_step(step.behavior, step.amount);
  return out;
}

std::string joined(const std::vector<std::string>& steps) {
  std::string out;
  for (const std::string& step : steps) out += (out.empty() ? "" : " ") + step;
  return out;
}

// Run left to right, the task tree does the plan (`run --mode generalize`);
// with every Parallel's children the other way round, and interleaved at
// random (an asynchronous Step), it still keeps every required constraint
// (the checker finds it consistent and complete, when the constraints can
// all hold); and BehaviorTree.CPP's port type rules load it.
RC_GTEST_PROP(TaskTreeOrder, LeftToRightIsThePlanAndEveryAllowedOrderKeepsTheConstraints,
              ()) {
  std::string text = *random_block_task();
  RC_LOG() << text;
  auto model = learn_text(text);
  ConstraintOptions options = random_options();
  auto c = std::make_shared<const Constraints>(Constraints::learn(*model, options));
  auto policy = make_policy(Mode::generalize, model, options);
  SessionState plan = execute(model, policy, 0);
  std::string xml = btcpp_task_tree(*model, *c, plan.history);
  RC_LOG() << xml;
  RC_ASSERT(btcpp_load_errors(xml).empty());
  BtNode document = read_xml(xml);
  const BtNode* main = tree_by_id(document, "Task");
  RC_ASSERT(main != nullptr);
  std::vector<std::string> left_to_right, reversed;
  tree_steps(*main, false, left_to_right);
  tree_steps(*main, true, reversed);
  RC_ASSERT(joined(left_to_right) == plan_steps(plan));
  // When the learned constraints cannot all hold, the plan relaxes some
  // (its warning says which), and so does the tree, which is the plan.
  RC_CLASSIFY(!policy->warnings().empty(), "constraints that cannot all hold");
  if (!policy->warnings().empty()) return;
  Checker checker(model, c, Mode::generalize);
  std::mt19937_64 random(*rc::gen::arbitrary<std::uint64_t>());
  std::vector<std::vector<std::string>> orders{left_to_right, reversed};
  for (int k = 0; k < 3; ++k) orders.push_back(allowed_order(*main, random));
  for (const auto& order : orders) {
    CheckReport report = checker.check(parse_steps(joined(order)));
    RC_LOG() << joined(order);
    RC_ASSERT(report.consistent);
    RC_ASSERT(report.complete);
  }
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
  const std::string xes = xes_schema();
  for (std::uint64_t seed = 0; seed < 24; ++seed) {
    auto model = read_back(csv_of(seeded_log(seed)), InputFormat::csv);
    ConstraintOptions options;
    if (seed % 2 == 1) options.confidence = Amount(1, 100);  // more orders
    Constraints c = Constraints::learn(*model, options);
    SessionState state =
        execute(model, make_policy(Mode::generalize, model, options), seed);
    SessionState plan =
        execute(model, make_policy(Mode::generalize, model, options), 0);
    EXPECT_EQ(schema_errors(btcpp_task_tree(*model, c, plan.history), bt, scratch() + "t"),
              "")
        << seed;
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
  // Logs with precon:behavior (and the precon extension) validate too.
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    auto model = std::make_shared<const Model>(Model::learn(parse_task_yaml(
        "behaviors:\n  F: {name: Add Flour}\n  b: {name: \"a & <b>\"}\n  a: {}\n"
        "demonstrations:\n  - F b a\n  - a F\n",
        "t.yaml")));
    SessionState state = execute(model, make_policy(Mode::imitate, model), seed);
    EXPECT_EQ(
        schema_errors(demonstrations_log(*model, LogFormat::xes), xes, scratch() + "d"),
        "");
    EXPECT_EQ(
        schema_errors(execution_log(*model, state, LogFormat::xes), xes, scratch() + "x"),
        "");
  }
  for (const char* suffix : {"t", "e", "d", "x"})
    for (const char* ext : {".xml", ".log"})
      std::filesystem::remove(scratch() + suffix + ext);
}

// With parameters (issue 36): random behaviors of random tasks given one to
// three parameters, each learned as a constant, a number's target or
// nothing (the controller's blackboard entry), some quantified: the task
// tree and an execution validate against the schema of a factory that
// registers their Step_<behavior> actions, and load by the port type rules.
TEST(ExportSchemas, EveryBehaviorTreeWithParametersOfRandomTasksValidates) {
  if (!have_xmllint()) GTEST_SKIP() << "xmllint (libxml2-utils) is not installed";
  for (std::uint64_t seed = 0; seed < 12; ++seed) {
    auto model = read_back(csv_of(seeded_log(seed)), InputFormat::csv);
    std::mt19937_64 engine(seed);
    Task header = header_of(model->header());
    Catalogue catalogue;
    ParameterModel parameters;
    std::map<std::string, std::vector<std::string>> actions;
    for (BehaviorSpec spec : header.catalogue.behaviors()) {
      if (engine() % 2 == 0) {
        std::vector<std::string> ports{"amount", "behavior"};
        for (std::size_t k = 0, n = 1 + engine() % 3; k < n; ++k) {
          ParameterSpec p;
          p.name = "p" + std::to_string(k);
          p.kind = engine() % 2 == 0 ? ParameterKind::object : ParameterKind::number;
          LearnedParameter learned;
          learned.behavior = spec.id;
          learned.name = p.name;
          learned.kind = p.kind;
          std::uint64_t how = engine() % 3;
          if (how == 0)
            learned.constant = p.kind == ParameterKind::number ? "2.5" : "thing_1";
          if (how == 1 && p.kind == ParameterKind::number) learned.target = Amount(7, 3);
          parameters.parameters.push_back(learned);
          spec.parameters.push_back(p);
          ports.push_back(p.name);
        }
        if (engine() % 3 == 0 && spec.parameters.front().kind == ParameterKind::object)
          parameters.quantifiers.push_back(
              Quantifier{spec.id, spec.parameters.front().name, {}, 2, {1, 2}});
        actions["Step_" + spec.id] = ports;
      }
      catalogue.add(spec);
    }
    header.catalogue = catalogue;
    Constraints c = Constraints::learn(*model);
    SessionState plan = execute(model, make_policy(Mode::generalize, model), 0);
    std::string schema = btcpp_schema_with_actions(actions, scratch() + "s.xsd");
    std::string tree = btcpp_task_tree(*model, c, plan.history, parameters, header);
    EXPECT_EQ(schema_errors(tree, schema, scratch() + "p"), "") << seed << "\n" << tree;
    EXPECT_TRUE(btcpp_load_errors(tree).empty()) << seed << "\n" << tree;
    std::string run = btcpp_execution_tree(*model, plan, parameters, header, {});
    EXPECT_EQ(schema_errors(run, schema, scratch() + "r"), "") << seed << "\n" << run;
  }
  std::filesystem::remove(scratch() + "s.xsd");
  for (const char* suffix : {"p", "r"})
    for (const char* ext : {".xml", ".log"})
      std::filesystem::remove(scratch() + suffix + ext);
}

}  // namespace
}  // namespace precon::test
