// A Checker checks sequence after sequence (precon check --file): each
// report is the one checking that sequence alone gives, and finds what the
// specification says it finds (tests/check_oracle.cpp); an imitate
// check counts the demonstrations it follows and names the first few; the
// JSON writer of check --file writes what check_json(...).dump(2) writes.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "formats/json/json.hpp"
#include "learn/normalize.hpp"
#include "learn/unit_log.hpp"
#include "precon/exec/check.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "present/check_output.hpp"
#include "present/graph_formats.hpp"
#include "tests/check_oracle.hpp"
#include "tests/random_generate.hpp"
#include "tests/random_text.hpp"
#include "tests/test_support.hpp"
#include "tools/generate.hpp"

namespace precon {
namespace {

rc::Gen<std::string> stream_demonstrations() {
  // Small random logs (anything goes), and generated ones with chains,
  // optional steps and repeats, large enough that a prefix is shared by
  // many demonstrations.
  return rc::gen::oneOf(
      test::random_demonstrations({.behaviors = 5, .demonstrations = 10, .length = 7}),
      rc::gen::exec([] {
        return generated_text(TaskGenerator(*test::random_generate_options(8, 200)));
      }));
}

using test::learn;

// Sequences to check: demonstrations, their prefixes, and both with steps
// swapped, dropped, repeated or never demonstrated.
std::vector<std::vector<Step>> sequences_for(const Model& model) {
  const auto& demos = model.build_task().demonstrations;
  auto count = *rc::gen::inRange<std::size_t>(1, 12);
  std::vector<std::vector<Step>> out;
  for (std::size_t i = 0; i < count; ++i) {
    std::vector<Step> steps =
        demos[*rc::gen::inRange<std::size_t>(0, demos.size())].steps;
    switch (*rc::gen::inRange(0, 6)) {
      case 0:
        break;
      case 1:
        steps.resize(*rc::gen::inRange<std::size_t>(0, steps.size() + 1));
        break;
      case 2:
        if (steps.size() >= 2) {
          auto a = *rc::gen::inRange<std::size_t>(0, steps.size());
          auto b = *rc::gen::inRange<std::size_t>(0, steps.size());
          std::swap(steps[a], steps[b]);
        }
        break;
      case 3:
        if (!steps.empty())
          steps.erase(steps.begin() + *rc::gen::inRange<std::ptrdiff_t>(
                                          0, static_cast<std::ptrdiff_t>(steps.size())));
        break;
      case 4:
        if (!steps.empty())
          steps.push_back(steps[*rc::gen::inRange<std::size_t>(0, steps.size())]);
        break;
      default:
        steps.insert(
            steps.begin() + *rc::gen::inRange<std::ptrdiff_t>(
                                0, static_cast<std::ptrdiff_t>(steps.size()) + 1),
            Step{"zz", Amount(1), {}});
        break;
    }
    out.push_back(std::move(steps));
  }
  return out;
}

void assert_same(const CheckReport& a, const CheckReport& b) {
  RC_ASSERT(check_json(a).dump() == check_json(b).dump());
  RC_ASSERT(check_text(a) == check_text(b));
}

// The report states what the oracle (written from docs/constraints.md)
// finds: the same constraints broken at the same steps, missing, extra and
// amounts, the same verdicts (the wording of messages and notes aside).
void assert_finds(const CheckReport& report, const test::CheckFindings& expected) {
  // The broken constraints are listed by step, then kind, then text
  // (docs/constraints.md): the order is part of the report.
  if (report.mode() == Mode::generalize) {
    const auto& broken = report.generalize().broken;
    RC_ASSERT(std::is_sorted(broken.begin(), broken.end(),
                             [](const BrokenConstraint& a, const BrokenConstraint& b) {
                               return std::tie(a.step, a.kind, a.constraint) <
                                      std::tie(b.step, b.kind, b.constraint);
                             }));
  }
  test::CheckFindings found = test::findings_of(report);
  if (!(found == expected))
    RC_FAIL("found " + test::describe(found) + "\nexpected " + test::describe(expected));
}

// One Checker for all the sequences and one per sequence give the same
// reports, and each finds what the oracle finds (the habits it breaks too),
// in both modes, at the default confidence and with every candidate order
// required. The one Checker is given back some of its reports to write the
// next into (Checker::recycle, what check --file does): the reports are
// the same.
RC_GTEST_PROP(CheckStream, ACheckerChecksEachSequenceAsAloneAndAsSpecified, ()) {
  auto model = learn(*stream_demonstrations());
  std::vector<std::vector<Step>> sequences = sequences_for(*model);
  for (const ConstraintOptions& options : {ConstraintOptions{}, test::always_before()}) {
    auto c = test::constraints_of(*model, options);
    for (Mode mode : {Mode::imitate, Mode::generalize}) {
      Checker checker(model, c, mode);
      for (const auto& steps : sequences) {
        CheckReport streamed = checker.check(steps);
        assert_same(streamed, check(model, *c, steps, mode));
        assert_finds(streamed, test::oracle_check(model, *c, steps, mode));
        if (*rc::gen::inRange(0, 4) != 0) checker.recycle(std::move(streamed));
      }
    }
  }
}

double rounded_to_4(double strength) { return std::round(strength * 10000) / 10000; }

// A report's JSON as docs/constraints.md ("JSON") describes it, key by key.
nlohmann::json documented_json(const CheckReport& r) {
  nlohmann::json out = {{"mode", std::string(to_string(r.mode()))},
                        {"steps", r.steps},
                        {"ok", r.consistent && r.complete},
                        {"consistent", r.consistent},
                        {"complete", r.complete},
                        {"notes", r.notes}};
  out["first_error"] = r.first_error ? nlohmann::json(*r.first_error) : nlohmann::json();
  if (r.mode() == Mode::imitate) {
    const ImitateFindings& i = r.imitate();
    out["followed"] = i.followed;
    out["demonstrations"] = {{"count", i.demonstrations},
                             {"first", i.first_demonstrations}};
    out["leaves"] = i.leaves.empty() ? nlohmann::json() : nlohmann::json(i.leaves);
    return out;
  }
  const GeneralizeFindings& g = r.generalize();
  nlohmann::json broken = nlohmann::json::array();
  for (const auto& b : g.broken) {
    broken.push_back({{"kind", std::string(to_string(b.kind))},
                      {"constraint", b.constraint},
                      {"step", b.step},
                      {"message", b.message},
                      {"strength", rounded_to_4(b.strength)}});
  }
  nlohmann::json extra = nlohmann::json::array();
  for (const auto& [what, step] : g.extra)
    extra.push_back({{"instance", what}, {"step", step}});
  nlohmann::json amounts = nlohmann::json::array();
  for (const auto& a : g.amounts) {
    amounts.push_back({{"instance", a.instance},
                       {"behavior", a.behavior},
                       {"name", a.name},
                       {"target", amount_json(a.target)},
                       {"actual", amount_json(a.actual)},
                       {"step", a.step},
                       {"pending", a.pending}});
  }
  out["broken"] = broken;
  out["missing"] = g.missing;
  out["extra"] = extra;
  out["amounts"] = amounts;
  return out;
}

// What append_check_json(out, r, line, depth) must write: the documented
// JSON (with "line" when given) nested `depth` arrays deep, as the dump(2)
// of those arrays writes it, or the error that dump throws; and
// check_json(r) is that value.
std::string dumped(const CheckReport& r, std::optional<std::size_t> line,
                   std::size_t depth) {
  nlohmann::json j = documented_json(r);
  try {
    RC_ASSERT(check_json(r) == j);
  } catch (const nlohmann::json::exception&) {
    // Text that is not UTF-8: the writer refuses it, as dump does below.
  }
  if (line) j["line"] = *line;
  for (std::size_t d = 0; d < depth; ++d) j = nlohmann::json::array({j});
  try {
    return j.dump(2);
  } catch (const nlohmann::json::exception& e) {
    return std::string("error: ") + e.what();
  }
}

std::string written(const CheckReport& r, std::optional<std::size_t> line,
                    std::size_t depth) {
  // The arrays around it as dump(2) writes them: "[\n  " ... "\n]".
  std::string out;
  for (std::size_t d = 0; d < depth; ++d) out += "[\n" + std::string(2 * (d + 1), ' ');
  try {
    append_check_json(out, r, line, depth);
  } catch (const nlohmann::json::exception& e) {
    return std::string("error: ") + e.what();
  }
  for (std::size_t d = depth; d-- > 0;) out += "\n" + std::string(2 * d, ' ') + "]";
  return out;
}

// Nothing, or any number.
std::optional<std::size_t> maybe_number() {
  if (*rc::gen::arbitrary<bool>()) return std::nullopt;
  return *rc::gen::arbitrary<std::size_t>();
}

// check_json builds its value from the description the text writer writes
// (no text parsed back): the value dumps to that text, and it is refused
// when it is made exactly when the text writer refuses it (not UTF-8).
void assert_value_is_the_text(const CheckReport& r) {
  const std::string text = written(r, std::nullopt, 0);
  const bool refused = text.starts_with("error: ");
  try {
    nlohmann::json value = check_json(r);
    RC_ASSERT(!refused);
    RC_ASSERT(value.dump(2) == text);
  } catch (const nlohmann::json::exception& e) {
    RC_ASSERT(refused);
    RC_ASSERT(text == std::string("error: ") + e.what());
  }
}

void assert_written_as_dumped(const CheckReport& r) {
  std::optional<std::size_t> line = maybe_number();
  auto depth = *rc::gen::inRange<std::size_t>(0, 4);
  RC_ASSERT(written(r, line, depth) == dumped(r, line, depth));
  assert_value_is_the_text(r);
  std::string text = "before ";
  append_check_text(text, r);
  RC_ASSERT(text == "before " + check_text(r));
}

// check --file writes each report without building its JSON value: byte for
// byte what check_json(r).dump(2) writes, in the array or alone, on the
// reports of real checks in both modes.
RC_GTEST_PROP(CheckStream, TheJsonWriterWritesWhatCheckJsonDumps, ()) {
  auto model = learn(*stream_demonstrations());
  std::vector<std::vector<Step>> sequences = sequences_for(*model);
  auto c = test::constraints_of(
      *model, *rc::gen::element(ConstraintOptions{}, test::always_before()));
  for (Mode mode : {Mode::imitate, Mode::generalize}) {
    Checker checker(model, c, mode);
    for (const auto& steps : sequences) assert_written_as_dumped(checker.check(steps));
  }
}

// Text the writer must escape as nlohmann does, among plain IDs: any ASCII,
// and UTF-8 pieces.
rc::Gen<std::string> report_text() {
  return rc::gen::oneOf(
      rc::gen::map(rc::gen::arbitrary<std::string>(),
                   [](std::string text) {
                     for (char& c : text) c = static_cast<char>(c & 0x7f);
                     return text;
                   }),
      rc::gen::exec([] {
        auto pieces =
            *rc::gen::container<std::vector<std::string>>(rc::gen::element<std::string>(
                "b1", "St", " before ", "→", "é", "\"", "\\", "/", "\n", "\t", "\r", "\b",
                "\f", std::string(1, '\0'), "\x01", "\x1f", "\x7f", "{}", "[1]"));
        std::string out;
        for (const auto& p : pieces) out += p;
        return out;
      }));
}

// Sometimes not UTF-8 (a byte that cannot start a character, a character
// cut short), which nlohmann refuses to write.
std::string maybe_invalid(std::string text) {
  if (*rc::gen::inRange(0, 20) == 0)
    text += *rc::gen::element<std::string>("\xff", "\xc3");
  return text;
}

rc::Gen<double> strength() {
  return rc::gen::oneOf(
      rc::gen::arbitrary<double>(),
      rc::gen::map(rc::gen::inRange(0, 10001), [](int k) { return k / 10000.0; }),
      rc::gen::element(0.0, -0.0, 1.0, 0.76, 0.99995, 1e-5, 2.5e-5, 123456.789, 1e300,
                       std::numeric_limits<double>::quiet_NaN(),
                       std::numeric_limits<double>::infinity(),
                       -std::numeric_limits<double>::infinity()));
}

rc::Gen<Amount> amount() {
  return rc::gen::exec([] {
    auto num = *rc::gen::inRange<std::int64_t>(0, 100000);
    auto den =
        *rc::gen::element<std::int64_t>(1, 2, 3, 4, 5, 7, 8, 10, 16, 1000, 1024, 999983);
    return Amount(num, den);
  });
}

// Random reports, whatever a check could give: every field, text that needs
// escaping or is not UTF-8, any double, fractions and decimals.
RC_GTEST_PROP(CheckStream, TheJsonWriterWritesWhatCheckJsonDumpsOfAnyReport, ()) {
  CheckReport r;
  if (*rc::gen::element(Mode::imitate, Mode::generalize) == Mode::generalize)
    r.findings = GeneralizeFindings{};
  r.steps = *rc::gen::arbitrary<std::size_t>();
  r.consistent = *rc::gen::arbitrary<bool>();
  r.complete = *rc::gen::arbitrary<bool>();
  r.first_error = maybe_number();
  auto few = [](auto gen) {
    return rc::gen::resize(
        6, rc::gen::container<std::vector<typename decltype(gen)::ValueType>>(gen));
  };
  r.notes = *few(report_text());
  if (!r.notes.empty()) r.notes.back() = maybe_invalid(r.notes.back());
  if (r.mode() == Mode::imitate) {
    ImitateFindings& i = r.imitate();
    i.followed = *rc::gen::arbitrary<std::size_t>();
    i.demonstrations = *rc::gen::arbitrary<std::size_t>();
    i.first_demonstrations = *few(rc::gen::arbitrary<std::size_t>());
    i.leaves = *rc::gen::oneOf(rc::gen::just(std::string()), report_text());
    assert_written_as_dumped(r);
    return;
  }
  GeneralizeFindings& g = r.generalize();
  g.missing = *few(report_text());
  for (std::size_t i = *rc::gen::inRange(0, 4); i > 0; --i) {
    g.broken.push_back(BrokenConstraint{
        *rc::gen::element(ConstraintKind::precedence, ConstraintKind::strict_sequence,
                          ConstraintKind::fixed_position),
        *report_text(), *rc::gen::arbitrary<std::size_t>(), maybe_invalid(*report_text()),
        *strength()});
  }
  for (std::size_t i = *rc::gen::inRange(0, 4); i > 0; --i)
    g.extra.emplace_back(*report_text(), *rc::gen::arbitrary<std::size_t>());
  for (std::size_t i = *rc::gen::inRange(0, 4); i > 0; --i) {
    g.amounts.push_back(AmountDifference{*report_text(), *report_text(), *amount(),
                                         *amount(), *rc::gen::arbitrary<std::size_t>(),
                                         *rc::gen::arbitrary<bool>()});
  }
  assert_written_as_dumped(r);
}

// Brute force over the normalized demonstrations: a sequence built from a
// demonstration's first units (then perhaps one unit more) follows exactly
// the demonstrations that begin with the units it followed; the report
// counts them and names the first ones, ascending, 1-based.
RC_GTEST_PROP(CheckStream, ImitateCountsTheDemonstrationsItFollowsAndNamesTheFirst, ()) {
  auto model = learn(*stream_demonstrations());
  const UnitLog& log = model->unit_log();
  auto units_of = [&](std::size_t d) {
    std::vector<UnitId> out;
    for (std::uint32_t s : log.demonstration(d)) out.push_back(log.unit_of(s));
    return out;
  };
  auto begin_with = [&](const std::vector<UnitId>& history) {
    std::vector<std::size_t> out;
    for (std::size_t d = 0; d < log.demonstration_count(); ++d) {
      std::vector<UnitId> units = units_of(d);
      if (units.size() >= history.size() &&
          std::equal(history.begin(), history.end(), units.begin()))
        out.push_back(d + 1);
    }
    return out;
  };
  std::vector<UnitId> demo =
      units_of(*rc::gen::inRange<std::size_t>(0, log.demonstration_count()));
  std::vector<UnitId> history(
      demo.begin(), demo.begin() + *rc::gen::inRange<std::ptrdiff_t>(
                                       0, static_cast<std::ptrdiff_t>(demo.size()) + 1));
  std::vector<Step> steps;
  auto add = [&](UnitId u) {
    for (const auto& member : model->unit(u).members)
      steps.push_back(Step{member, Amount(1), {}});
  };
  for (UnitId u : history) {
    // Two units in a row never end and start with one behavior (repeats
    // are aggregated first); if they did, the check would read a repeat.
    // (Computed first: RC_PRE's expression capture does not short-circuit.)
    bool apart = steps.empty() || steps.back().behavior != model->unit(u).members.front();
    RC_PRE(apart);
    add(u);
  }
  std::size_t followed = steps.size();
  if (*rc::gen::arbitrary<bool>()) {
    // One unit more, unless it would be read as a repeat of the last step.
    auto extra = *rc::gen::inRange<UnitId>(0, model->units().size());
    if (steps.empty() || steps.back().behavior != model->unit(extra).members.front()) {
      add(extra);
      history.push_back(extra);
      if (!begin_with(history).empty()) {
        followed = steps.size();
      } else {
        history.pop_back();
      }
    }
  }
  std::vector<std::size_t> expected = begin_with(history);
  CheckReport r = check_imitate(model, steps);
  RC_ASSERT(r.imitate().followed == followed);
  RC_ASSERT(r.imitate().demonstrations == expected.size());
  expected.resize(std::min(expected.size(), kFirstDemonstrations));
  RC_ASSERT(r.imitate().first_demonstrations == expected);
  nlohmann::json j = check_json(r)["demonstrations"];
  RC_ASSERT(j["count"] == r.imitate().demonstrations);
  RC_ASSERT(j["first"] == nlohmann::json(expected));
}

// sim-3 has 3 demonstrations: up to 5 the text names them as before; past
// that it counts the rest.
TEST(CheckStream, ImitateTextNamesTheFirstFewAndCountsTheRest) {
  auto model = test::load_example("sim-3");
  CheckReport r = check_imitate(model, {});
  EXPECT_EQ(r.imitate().demonstrations, 3u);
  EXPECT_EQ(r.imitate().first_demonstrations, (std::vector<std::size_t>{1, 2, 3}));
  EXPECT_NE(check_text(r).find("follows demonstrations 1, 2, 3 for 0 steps"),
            std::string::npos)
      << check_text(r);
  std::string text;
  for (int d = 0; d < 8; ++d) text += "a b c\n";
  text += "b a c\n";
  auto many = learn(text);
  CheckReport a = check_imitate(many, parse_steps("a"));
  EXPECT_EQ(a.imitate().demonstrations, 8u);
  EXPECT_EQ(a.imitate().first_demonstrations, (std::vector<std::size_t>{1, 2, 3, 4, 5}));
  // One step, one noun (issue 34, "Confusing": "1 steps").
  EXPECT_NE(check_text(a).find("imitate check of 1 step: "), std::string::npos)
      << check_text(a);
  EXPECT_NE(
      check_text(a).find("follows demonstrations 1, 2, 3, 4, 5 and 3 more for 1 step"),
      std::string::npos)
      << check_text(a);
  EXPECT_EQ(check_json(a)["demonstrations"],
            (nlohmann::json{{"count", 8}, {"first", {1, 2, 3, 4, 5}}}));
  CheckReport b = check_imitate(many, parse_steps("b"));
  EXPECT_EQ(b.imitate().demonstrations, 1u);
  EXPECT_EQ(b.imitate().first_demonstrations, (std::vector<std::size_t>{9}));
}

// One parse per format enum, whose error lists what it takes, for the front
// ends that get a format as text (Python's format=; issue 30, item 7).
TEST(CheckStream, AFormatByNameIsOneOfTheListedOrAnErrorListingThem) {
  EXPECT_EQ(check_format_names(), (std::vector<std::string>{"text", "json"}));
  for (const auto& name : check_format_names())
    EXPECT_EQ(check_format_name(check_format_from_name(name)), name);
  for (const auto& name : graph_format_names())
    EXPECT_EQ(graph_format_name(graph_format_from_name(name)), name);
  try {
    (void)check_format_from_name("JSON");
    FAIL() << "took JSON";
  } catch (const InputError& e) {
    EXPECT_EQ(e.message(), "format: expected one of text, json, got 'JSON'");
    EXPECT_EQ(e.field(), "format");
  }
  try {
    (void)graph_format_from_name("pdf");
    FAIL() << "took pdf";
  } catch (const InputError& e) {
    EXPECT_EQ(e.message(),
              "format: expected one of text, json, dot, svg, png, btcpp, got 'pdf'");
  }
}

}  // namespace
}  // namespace precon
