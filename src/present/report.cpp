#include "present/report.hpp"

#include <algorithm>
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "formats/dot/dot.hpp"
#include "formats/task_graph/task_graph.hpp"
#include "learn/normalize.hpp"
#include "learn/precondition_graph.hpp"
#include "learn/unit_log.hpp"
#include "precon/exec/learned_task.hpp"
#include "precon/exec/policy.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/learn/parameters.hpp"
#include "precon/present/explain.hpp"
#include "precon/util/error.hpp"
#include "precon/util/hash.hpp"
#include "present/describe.hpp"
#include "util/markup.hpp"
#include "util/strings.hpp"
#include "util/symbols_key.hpp"

namespace precon {
namespace {

// What one page shows of a large log, so that it stays quick to write and to
// render: the first variants, repeats and graphs, and a pointer to the rest.
constexpr std::size_t kShownVariants = 200;
constexpr std::size_t kListedDemonstrations = 20;  // in a variant's tooltip
constexpr std::size_t kShownRepeats = 100;
// A precondition graph with more states than this is not drawn (Graphviz
// takes minutes on one of thousands); the page says how to draw it alone.
constexpr std::size_t kDrawnStates = 300;

// The page's style: screen first, then print. No external fonts or images,
// so the file reads the same offline and years later.
constexpr const char* kStyle = R"CSS(
:root { --ink:#1d2330; --muted:#5c6473; --line:#d5d9e0; --robot:#2d6cb5;
  --robot-bg:#e4eefa; --helper:#b8611a; --helper-bg:#fcebd9; --removed:#a33;
  --gen:#6b3fa0; --paper:#fff; }
* { box-sizing: border-box; }
body { margin: 0; color: var(--ink); background: #f5f6f8; font: 15px/1.5
  system-ui, -apple-system, "Segoe UI", Roboto, "Helvetica Neue", Arial, sans-serif; }
main { max-width: 1180px; margin: 0 auto; padding: 24px 28px 48px; background: var(--paper);
  min-height: 100vh; }
header h1 { margin: 0 0 4px; font-size: 1.7em; }
.meta { color: var(--muted); margin: 0; }
nav.toc { margin: 14px 0 8px; display: flex; flex-wrap: wrap; gap: 6px 18px; font-size: .92em; }
nav.toc a { color: var(--robot); text-decoration: none; }
section { margin-top: 30px; }
h2 { font-size: 1.25em; border-bottom: 2px solid var(--line); padding-bottom: 4px; }
h3 { font-size: 1.05em; margin: 18px 0 6px; }
table { border-collapse: collapse; }
table.catalogue td, table.catalogue th { border-bottom: 1px solid var(--line);
  padding: 4px 12px 4px 0; text-align: left; vertical-align: top; }
table.catalogue th { font-weight: 600; color: var(--muted); font-size: .9em; }
.scroll { overflow-x: auto; }
table.demos td, table.demos th { padding: 3px 4px; text-align: center; white-space: nowrap; }
table.demos th { color: var(--muted); font-weight: 600; text-align: right; padding-right: 10px; }
table.demos tbody tr:nth-child(odd) { background: #fafbfc; }
.step { display: inline-block; min-width: 3.2em; padding: 1px 6px; border: 1px solid var(--line);
  border-radius: 4px; background: #fff; font-family: ui-monospace, "DejaVu Sans Mono",
  Menlo, monospace; font-size: .9em; }
del.removed { color: var(--removed); text-decoration: line-through 2px; }
del.removed .step { border-style: dashed; border-color: var(--removed); color: var(--removed); }
.generalized { display: inline-flex; gap: 4px; padding: 2px 4px; border: 2px solid var(--gen);
  border-radius: 6px; position: relative; }
.generalized::before { content: attr(data-unit); position: absolute; top: -0.9em; left: 4px;
  font-size: .68em; color: var(--gen); background: var(--paper); padding: 0 3px; }
.generalized.named::before { content: none; }
.repeat { display: inline-flex; gap: 2px; padding: 1px 3px; border-bottom: 3px double var(--muted); }
.repeat .total { font-size: .75em; color: var(--muted); align-self: center; }
.legend { color: var(--muted); font-size: .9em; margin: 6px 0 10px; }
.legend > span { margin-right: 18px; }
ul.findings li { margin: 3px 0; }
.none { color: var(--muted); font-style: italic; }
.graphs { display: flex; flex-wrap: wrap; gap: 18px; align-items: flex-start; }
figure.graph { margin: 0; padding: 10px; border: 1px solid var(--line); border-radius: 8px;
  background: #fff; max-width: 100%; }
figure.graph figcaption { font-weight: 600; margin-bottom: 4px; }
figure.graph figcaption .sub { font-weight: normal; color: var(--muted); font-size: .9em; }
figure.graph svg { max-width: 100%; height: auto; display: block; }
ol.timeline { list-style: none; margin: 8px 0; padding: 0; display: flex; flex-wrap: wrap;
  gap: 6px; counter-reset: none; }
ol.timeline li { display: flex; flex-direction: column; align-items: center; min-width: 4.6em;
  padding: 4px 6px; border-radius: 6px; border: 2px solid; font-size: .9em; }
ol.timeline li.robot { border-color: var(--robot); background: var(--robot-bg); }
ol.timeline li.helper { border-color: var(--helper); background: var(--helper-bg);
  border-style: dashed; }
ol.timeline li.ignored { opacity: .65; text-decoration: line-through; }
pre.explain { background: #fafbfc; border: 1px solid var(--line); border-radius: 8px;
  padding: 10px 14px; overflow-x: auto; font-size: .9em; }
table.demos th .count { color: var(--muted); font-weight: normal; }
ol.timeline .n { font-size: .72em; color: var(--muted); }
ol.timeline .what { font-family: ui-monospace, "DejaVu Sans Mono", Menlo, monospace;
  font-weight: 600; }
ol.timeline .who { font-size: .72em; text-transform: uppercase; letter-spacing: .04em; }
ol.timeline li.robot .who { color: var(--robot); }
ol.timeline li.helper .who { color: var(--helper); }
.outcome { margin: 4px 0; }
.outcome .badge { display: inline-block; padding: 0 8px; border-radius: 10px; font-weight: 600;
  background: #e7f4e8; color: #1e6b2a; }
.outcome .badge.diverged, .outcome .badge.stuck { background: #fbe3e3; color: #8a1f1f; }
.warning { color: #8a5a00; }
footer { margin-top: 40px; color: var(--muted); font-size: .85em; }
@media (max-width: 700px) { main { padding: 14px; } }
@page { margin: 14mm; }
@media print {
  body { background: #fff; font-size: 10pt; }
  main { max-width: none; padding: 0; min-height: 0; }
  nav.toc { display: none; }
  * { -webkit-print-color-adjust: exact; print-color-adjust: exact; }
  figure.graph, ol.timeline li, table.demos tr, .execution-run { break-inside: avoid; }
  h2, h3 { break-after: avoid; }
  .scroll { overflow: visible; }
}
)CSS";

// "F(2)" in a step box, with the behavior's catalogue name as its tooltip.
std::string step_html(const Model& model, const Step& step) {
  const BehaviorSpec* spec = model.catalogue().find(step.behavior);
  std::string title = spec != nullptr && !spec->name.empty()
                          ? " title=\"" + html_escape(spec->name) + "\""
                          : "";
  return "<span class=\"step\"" + title + ">" + html_escape(format_step(step)) +
         "</span>";
}

// What the page computes reads the compact logs (4 bytes a step) and the
// prefix index, never a Step, a UnitStep or a precondition graph per
// demonstration: at 100,000 demonstrations those cost a gigabyte and
// seconds, and the page shows a few hundred rows (issue 32).

// Per catalogue behavior: whether it was removed as irrelevant.
std::vector<char> removed_mask(const Model& m) {
  std::vector<char> mask(m.catalogue().behaviors().size(), 0);
  for (const auto& r : m.removed()) {
    if (auto b = m.catalogue().index_of(r.behavior)) mask[*b] = 1;
  }
  return mask;
}

// Where each demonstration's arguments start among the model's (which are
// in the log's order), and one more entry, the end: demonstration d's are
// [starts[d], starts[d + 1]). Empty for a model without arguments.
std::vector<std::size_t> argument_starts(const Model& m) {
  const auto& arguments = m.parameters().arguments;
  if (arguments.empty()) return {};
  const std::size_t n = m.demonstration_count();
  std::vector<std::size_t> starts(n + 1, arguments.size());
  for (std::size_t i = arguments.size(); i-- > 0;) starts[arguments[i].demonstration] = i;
  // A demonstration without arguments starts (and ends) where the next does.
  for (std::size_t d = n; d-- > 0;) starts[d] = std::min(starts[d], starts[d + 1]);
  return starts;
}

// Demonstration d as the teacher did it, with its arguments (`starts`:
// argument_starts; empty, none).
std::vector<Step> raw_steps(const Model& m, std::size_t d,
                            const std::vector<std::size_t>& starts) {
  const EventLog& log = m.event_log();
  const auto& behaviors = m.catalogue().behaviors();
  std::vector<Step> steps;
  for (std::uint32_t s : log.demonstration(d)) {
    const Symbol& symbol = log.symbol(s);
    steps.push_back(Step{behaviors[symbol.behavior].id, symbol.amount, {}});
  }
  if (starts.empty()) return steps;
  const auto& arguments = m.parameters().arguments;
  for (std::size_t i = starts[d]; i < starts[d + 1]; ++i)
    steps.at(arguments[i].step).arguments = arguments[i].arguments;
  return steps;
}

// Normalization's runs (learn/normalize.hpp, RunReader): a demonstration's
// kept steps, consecutive steps of one behavior joined into one of their
// total. A run of two or more steps is a repeat; the runs are the
// aggregated steps.
using detail::RunReader;

// Demonstration d after removal and aggregation (Normalized::aggregated).
std::vector<Step> aggregated_steps(const Model& m, std::size_t d) {
  const std::vector<char> removed = removed_mask(m);
  RunReader reader(m.event_log(), removed);
  std::vector<Step> out;
  for (const auto& run : reader.read(d))
    out.push_back(Step{m.catalogue().behaviors()[run.behavior].id, run.total, {}});
  return out;
}

// The first `limit` repeats of the log in demonstration order
// (Normalized::repeats cut to `limit`), and how many there are in all.
struct Repeats {
  std::vector<Repeat> first;
  std::size_t count = 0;
};

Repeats repeats_of(const Model& m, std::size_t limit) {
  const EventLog& log = m.event_log();
  const std::vector<char> removed = removed_mask(m);
  RunReader reader(log, removed);
  Repeats out;
  for (std::size_t d = 0; d < log.demonstration_count(); ++d) {
    for (const auto& run : reader.read(d)) {
      if (run.parts < 2) continue;
      if (out.count++ >= limit) continue;
      Repeat repeat{d, m.catalogue().behaviors()[run.behavior].id, {}, run.total};
      for (std::uint32_t s : reader.parts(run))
        repeat.parts.push_back(log.symbol(s).amount);
      out.first.push_back(std::move(repeat));
    }
  }
  return out;
}

// Demonstrations done step for step alike, in the order each first
// appears: a log of 100,000 runs of a few variants is a few rows. Only the
// first few of each variant's demonstrations are kept (its tooltip lists
// them), and its count.
struct Variant {
  std::size_t first = 0;  // its first demonstration
  std::size_t count = 0;  // demonstrations of it
  // The next ones, ascending, up to kListedDemonstrations with the first
  // (empty for the many variants done once: no allocation each).
  std::vector<std::size_t> more;
};

// The variants of demonstrations numbered by `group` (group_sequences'
// numbering: in order of first demonstration): each with its first
// demonstration, its count and the next few.
std::vector<Variant> variants_of_groups(const std::vector<std::uint32_t>& group) {
  std::vector<Variant> out;
  for (std::size_t d = 0; d < group.size(); ++d) {
    if (group[d] == out.size()) {
      out.push_back(Variant{d, 1, {}});
      continue;
    }
    Variant& v = out[group[d]];
    if (v.count++ < kListedDemonstrations) v.more.push_back(d);
  }
  return out;
}

// A variant is a sequence of steps: with their arguments when the task has
// them (`starts`: a variant of their text, the logs of such a model are
// small: learning them reads every step as text anyway), else the event
// log's symbols as they are.
std::vector<Variant> variants_of(const Model& m, const std::vector<std::size_t>& starts) {
  if (!starts.empty()) {
    std::map<std::string, std::uint32_t> index;
    std::vector<std::uint32_t> group(m.demonstration_count());
    for (std::size_t d = 0; d < group.size(); ++d) {
      const auto made = static_cast<std::uint32_t>(index.size());
      group[d] = index.emplace(format_steps(raw_steps(m, d, starts)), made).first->second;
    }
    return variants_of_groups(group);
  }
  const EventLog& log = m.event_log();
  return variants_of_groups(detail::group_sequences(
      log.demonstration_count(), [&](std::size_t d) { return log.demonstration(d); }));
}

class ReportWriter {
 public:
  ReportWriter(LearnedTask& task, const ReportOptions& options)
      : task_(task),
        model_(task.shared_model()),
        m_(*model_),
        options_(options),
        argument_starts_(argument_starts(m_)) {
    for (const auto& r : m_.removed()) removed_.insert(r.behavior);
    // Learned only for a task with parameters: the page of one without is
    // the page of before.
    if (m_.has_parameters()) parameters_ = task_.parameters();
  }

  std::string write() {
    std::string title = m_.header().name.empty() ? "precon report" : m_.header().name;
    out_ +=
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
        "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
        "<meta name=\"generator\" content=\"precon report\">\n<title>" +
        html_escape(title) + " · precon report</title>\n<style>" + kStyle +
        "</style>\n</head>\n<body>\n<main>\n";
    write_header(title);
    write_catalogue();
    write_demonstrations();
    write_learned();
    write_requirements();
    write_graphs();
    write_execution();
    out_ +=
        "<footer>Made by precon from <i>Learning to Generalize from Demonstrations</i> "
        "(Browne &amp; Nicolescu, 2012). Labels as in Chapter 3: behavior, level, and "
        "<code>_n</code> on final states.</footer>\n</main>\n</body>\n</html>\n";
    return out_;
  }

 private:
  void write_header(const std::string& title) {
    out_ += "<header>\n<h1>" + html_escape(title) + "</h1>\n<p class=\"meta\">";
    std::vector<std::string> meta;
    if (!options_.source.empty())
      meta.push_back("<code>" + html_escape(options_.source) + "</code>");
    meta.push_back(count_noun(m_.demonstration_count(), "demonstration"));
    meta.push_back(count_noun(m_.units().size(), "learned unit"));
    meta.push_back("relevance threshold " +
                   html_escape(m_.header().threshold.to_string()));
    meta.push_back("mode " + std::string(to_string(options_.mode)));
    meta.push_back("seed " + std::to_string(options_.seed));
    out_ += join(meta, " · ") + "</p>\n</header>\n";
    out_ +=
        "<nav class=\"toc\"><a href=\"#catalogue\">Catalogue</a>"
        "<a href=\"#demonstrations\">Demonstrations</a><a href=\"#learned\">What was "
        "learned</a><a href=\"#requires\">What they require</a><a "
        "href=\"#graphs\">Precondition graphs</a><a href=\"#execution\">"
        "Execution</a></nav>\n";
  }

  // What the constraint model makes of a behavior, in explain's words:
  // "required", "optional", "one of Ha or Tu" (a choice), per occurrence
  // when they differ ("Br#1 required, Br#2 optional").
  [[nodiscard]] std::string status(const Constraints& c,
                                   const std::string& behavior) const {
    if (const Removal* r = m_.removal(behavior)) {
      return "<del class=\"removed\">removed</del> (in " +
             std::to_string(r->demonstrations) + " of " + std::to_string(r->of) + ")";
    }
    auto where = m_.locate(behavior);
    if (!where) return "<span class=\"none\">never demonstrated</span>";
    const Unit& unit = m_.unit(where->unit);
    std::string out = html_escape(occurrences_status(c, where->unit));
    if (unit.members.size() > 1)
      out += ", in the generalized behavior <b>" + html_escape(unit.id) + "</b>";
    return out;
  }

  // "required" when every occurrence of the unit is; otherwise each
  // occurrence with its own ("Br#1 required, Br#2 optional").
  [[nodiscard]] static std::string occurrences_status(const Constraints& c, UnitId unit) {
    std::vector<std::pair<std::string, std::string>> kinds;  // instance, kind
    for (const Instance& i : c.instances()) {
      if (i.unit != unit) continue;
      std::string kind = i.required ? "required" : "optional";
      if (i.choice) kind = "one of " + c.describe(c.choices()[*i.choice]);
      kinds.emplace_back(i.id, std::move(kind));
    }
    // Without an instance, nothing of the unit is ever asked for.
    if (kinds.empty()) return "optional";
    bool alike = std::all_of(kinds.begin(), kinds.end(), [&](const auto& k) {
      return k.second == kinds.front().second;
    });
    if (alike) return kinds.front().second;
    std::vector<std::string> parts;
    for (const auto& [id, kind] : kinds) parts.push_back(id + " " + kind);
    return join(parts, ", ");
  }

  void write_catalogue() {
    std::shared_ptr<const Constraints> learned = task_.constraints();
    out_ += "<section id=\"catalogue\">\n<h2>Catalogue</h2>\n";
    if (!m_.header().catalogue_given) {
      out_ +=
          "<p class=\"legend\">The task file gave no catalogue: these are the behaviors "
          "and amounts seen in the demonstrations.</p>\n";
    }
    out_ +=
        "<table class=\"catalogue\">\n<thead><tr><th>ID</th><th>Behavior</th><th>Amounts "
        "in "
        "one step</th><th>Unit</th><th>Demonstrations</th><th>Learned "
        "as</th></tr></thead>\n"
        "<tbody>\n";
    const std::vector<std::size_t> with =
        demonstrations_containing(m_.event_log(), m_.catalogue().behaviors().size());
    for (std::size_t b = 0; b < m_.catalogue().behaviors().size(); ++b) {
      const BehaviorSpec& spec = m_.catalogue().behaviors()[b];
      std::vector<std::string> amounts;
      for (const auto& a : spec.amounts) amounts.push_back(html_escape(a.to_string()));
      out_ += "<tr class=\"behavior\" data-behavior=\"" + html_escape(spec.id) +
              "\"><td><code>" + html_escape(spec.id) + "</code></td><td>" +
              html_escape(spec.name) + "</td><td>" + join(amounts, ", ") + "</td><td>" +
              html_escape(spec.unit) + "</td><td>" + std::to_string(with[b]) + " of " +
              std::to_string(m_.demonstration_count()) + "</td><td>" +
              status(*learned, spec.id) + "</td></tr>\n";
    }
    out_ += "</tbody>\n</table>\n";
    out_ +=
        "<p class=\"legend\">Learned as: <i>required</i> (in every demonstration), "
        "<i>optional</i> (some demonstrations leave it out: <code>check</code> never "
        "asks for it), <i>one of</i> a choice (exactly one option is done), or "
        "<i>removed</i> as irrelevant (in fewer demonstrations than the threshold); as "
        "<code>precon explain</code> says.</p>\n</section>\n";
  }

  [[nodiscard]] bool is_removed(const Step& step) const {
    return removed_.count(step.behavior) != 0;
  }

  // The raw step after `i` that survived removal, or the end.
  [[nodiscard]] static std::size_t next_kept(const std::vector<Step>& raw, std::size_t i,
                                             const std::set<std::string>& removed) {
    while (i < raw.size() && removed.count(raw[i].behavior) != 0) ++i;
    return i;
  }

  [[nodiscard]] std::string removed_cell(const Step& step) const {
    const Removal* r = m_.removal(step.behavior);
    std::string why = r == nullptr
                          ? "removed"
                          : "removed: in " + std::to_string(r->demonstrations) + " of " +
                                std::to_string(r->of) + " demonstrations";
    return "<td><del class=\"removed\" title=\"" + html_escape(why) + "\">" +
           step_html(m_, step) + "</del></td>";
  }

  // One demonstration as table cells: one column per step as the teacher did
  // it; a generalized behavior's steps share one boxed cell, repeats one
  // underlined group with their total, removed steps are struck through.
  [[nodiscard]] std::string demonstration_cells(std::size_t d) const {
    const std::vector<Step> raw = raw_steps(m_, d, argument_starts_);
    const std::vector<Step> aggregated = aggregated_steps(m_, d);
    const UnitSequence units = m_.unit_log().sequence(d);
    std::string cells;
    std::size_t i = 0;
    std::size_t a = 0;
    for (const auto& occurrence : units) {
      while (i < raw.size() && is_removed(raw[i])) cells += removed_cell(raw[i++]);
      const Unit& unit = m_.unit(occurrence.unit);
      std::size_t start = i;
      std::string inner;
      for (std::size_t member = 0; member < unit.members.size(); ++member, ++a) {
        if (member > 0) {
          while (i < raw.size() && is_removed(raw[i])) {
            inner += "<del class=\"removed\">" + step_html(m_, raw[i++]) + "</del>";
          }
        }
        if (a >= aggregated.size() || i >= raw.size() ||
            raw[i].behavior != aggregated[a].behavior) {
          throw std::logic_error("report: demonstration " + std::to_string(d + 1) +
                                 " does not match its normalized form");
        }
        // The aggregated step: its raw run, with removed steps inside it.
        std::string run;
        std::size_t parts = 0;
        while (i < raw.size() && raw[i].behavior == aggregated[a].behavior) {
          run += step_html(m_, raw[i++]);
          ++parts;
          std::size_t next = next_kept(raw, i, removed_);
          if (next >= raw.size() || raw[next].behavior != aggregated[a].behavior) break;
          while (i < next)
            run += "<del class=\"removed\">" + step_html(m_, raw[i++]) + "</del>";
        }
        if (parts > 1) {
          run = "<span class=\"repeat\" title=\"repeated: done as one step of " +
                html_escape(aggregated[a].amount.to_string()) + "\">" + run +
                "<span class=\"total\">= " +
                html_escape(format_step(aggregated[a].behavior, aggregated[a].amount)) +
                "</span></span>";
        }
        inner += run;
      }
      if (unit.members.size() > 1) {
        inner = "<span class=\"generalized\" data-unit=\"" + html_escape(unit.id) +
                "\" title=\"generalized behavior " + html_escape(unit.id) + "\">" +
                inner + "</span>";
      }
      std::size_t span = i - start;
      cells += "<td" +
               (span > 1 ? " colspan=\"" + std::to_string(span) + "\"" : std::string()) +
               ">" + inner + "</td>";
    }
    while (i < raw.size()) cells += removed_cell(raw[i++]);
    return cells;
  }

  // "1", or "2 ×3" with the demonstrations in its tooltip (the first few).
  [[nodiscard]] static std::string variant_heading(const Variant& v) {
    if (v.count == 1) return std::to_string(v.first + 1);
    std::vector<std::string> which{std::to_string(v.first + 1)};
    for (std::size_t d : v.more) which.push_back(std::to_string(d + 1));
    if (v.count > kListedDemonstrations) which.push_back("...");
    return "<span title=\"demonstrations " + join(which, ", ") + "\">" +
           std::to_string(v.first + 1) + " <span class=\"count\">×" +
           std::to_string(v.count) + "</span></span>";
  }

  void write_demonstrations() {
    out_ += "<section id=\"demonstrations\">\n<h2>Demonstrations</h2>\n";
    out_ +=
        "<p class=\"legend\"><span><del class=\"removed\"><span "
        "class=\"step\">X(1)</span>"
        "</del> removed as irrelevant</span><span><span class=\"generalized\" "
        "data-unit=\"a+b\"><span class=\"step\">a(1)</span><span "
        "class=\"step\">b(1)</span>"
        "</span> a generalized behavior</span><span><span class=\"repeat\"><span "
        "class=\"step\">St(1)</span><span class=\"step\">St(2)</span><span "
        "class=\"total\">"
        "= St(3)</span></span> a repeat, done as one total</span><span><span "
        "class=\"count\">×3</span> a variant done in 3 demonstrations</span></p>\n";
    std::vector<Variant> all = variants_of(m_, argument_starts_);
    if (all.size() < m_.demonstration_count()) {
      out_ += "<p class=\"meta\">" +
              count_noun(m_.demonstration_count(), "demonstration") + " in " +
              count_noun(all.size(), "variant") +
              " (demonstrations done step for step alike), each shown once with its "
              "first demonstration and how many did it.</p>\n";
    }
    out_ += "<div class=\"scroll\"><table class=\"demos\">\n<tbody>\n";
    for (std::size_t v = 0; v < all.size() && v < kShownVariants; ++v) {
      out_ += "<tr class=\"demonstration\"><th>" + variant_heading(all[v]) + "</th>" +
              demonstration_cells(all[v].first) + "</tr>\n";
    }
    out_ += "</tbody>\n</table></div>\n";
    if (all.size() > kShownVariants) {
      std::size_t rest = 0;
      for (std::size_t v = kShownVariants; v < all.size(); ++v) rest += all[v].count;
      out_ += "<p class=\"none\">and " +
              count_noun(all.size() - kShownVariants, "more variant") + " (" +
              count_noun(rest, "demonstration") +
              "), not shown: what they share is under <a href=\"#requires\">What the "
              "demonstrations require</a>.</p>\n";
    }
    out_ += "</section>\n";
  }

  void write_learned() {
    out_ += "<section id=\"learned\">\n<h2>What was learned</h2>\n";
    if (std::string why = nothing_learned_text(m_); !why.empty())
      out_ += "<p class=\"warning nothing-learned\">" + html_escape(why) + "</p>\n";
    out_ += "<h3>Removed behaviors</h3>\n";
    if (m_.removed().empty()) {
      out_ += "<p class=\"none\">none: every behavior is in at least " +
              html_escape(m_.header().threshold.to_string()) +
              " of the demonstrations</p>\n";
    } else {
      out_ += "<ul class=\"findings removed-list\">\n";
      for (const auto& r : m_.removed()) {
        out_ += "<li class=\"removed-behavior\"><del class=\"removed\"><code>" +
                html_escape(r.behavior) + "</code></del>: in " +
                std::to_string(r.demonstrations) + " of " + std::to_string(r.of) +
                " demonstrations, below the threshold " +
                html_escape(m_.header().threshold.to_string()) + "</li>\n";
      }
      out_ += "</ul>\n";
    }
    out_ += "<h3>Generalized behaviors</h3>\n";
    std::string generalized;
    for (const auto& unit : m_.units()) {
      if (unit.members.size() < 2) continue;
      std::vector<std::string> members;
      for (const auto& m : unit.members)
        members.push_back("<code>" + html_escape(m) + "</code>");
      generalized +=
          "<li class=\"generalized-behavior\"><span class=\"generalized named\">" +
          html_escape(unit.id) + "</span> " + join(members, " then ") +
          ", always done consecutively: one graph</li>\n";
    }
    out_ += generalized.empty() ? "<p class=\"none\">none</p>\n"
                                : "<ul class=\"findings\">\n" + generalized + "</ul>\n";
    out_ += "<h3>Repeated behaviors</h3>\n";
    const Repeats repeats = repeats_of(m_, kShownRepeats);
    if (repeats.count == 0) {
      out_ += "<p class=\"none\">none</p>\n";
    } else {
      out_ += "<ul class=\"findings\">\n";
      for (const Repeat& r : repeats.first) {
        std::vector<std::string> parts;
        for (const auto& p : r.parts)
          parts.push_back(html_escape(format_step(r.behavior, p)));
        out_ += "<li class=\"repeated-behavior\">demonstration " +
                std::to_string(r.demonstration + 1) + ": <code>" + join(parts, " ") +
                "</code> → <code>" + html_escape(r.behavior) + "</code> total " +
                html_escape(r.total.to_string()) + "</li>\n";
      }
      out_ += "</ul>\n";
      if (repeats.count > kShownRepeats) {
        out_ += "<p class=\"none\">and " +
                count_noun(repeats.count - kShownRepeats, "more repeat") +
                " (<code>precon explain</code> sums them up per behavior)</p>\n";
      }
    }
    if (parameters_) write_parameters();
    out_ += "</section>\n";
  }

  // What was learned of the behaviors' parameters, the world and "all of
  // them" (docs/parameters.md), a line each as explain says it.
  void write_parameters() {
    out_ += "<h3 id=\"parameters\">Parameters, the world and \"all of them\"</h3>\n";
    const std::vector<std::string> lines = describe_parameters(*parameters_, m_.header());
    if (lines.empty()) {
      out_ +=
          "<p class=\"none\">none: the demonstrations show nothing of the "
          "parameters</p>\n";
      return;
    }
    out_ += "<ul class=\"findings parameters\">\n";
    for (const std::string& line : lines)
      out_ += "<li class=\"parameter\">" + html_escape(line) + "</li>\n";
    out_ += "</ul>\n";
  }

  // explain's findings (docs/constraints.md) and the precedence task graph:
  // what every demonstration shares, however many variants there are.
  void write_requirements() {
    std::shared_ptr<const Constraints> learned = task_.constraints();
    const Constraints& c = *learned;
    out_ += "<section id=\"requires\">\n<h2>What the demonstrations require</h2>\n";
    out_ +=
        "<p class=\"legend\">What <code>precon explain</code> finds (the constraints "
        "<code>--mode generalize</code> obeys and <code>check</code> tests), and the "
        "precedence task graph: an arrow x → y says x is required before y. The "
        "graph is the transitive reduction: an order that follows from a chain of "
        "arrows (x → y → z gives x before z) is required but not drawn; a dashed "
        "arrow is a habit, kept by the demonstrations but not required.</p>\n";
    const std::string explained =
        parameters_ ? explain_text(m_, c, *parameters_) : explain_text(m_, c);
    out_ += "<pre class=\"explain\">" + html_escape(explained) + "</pre>\n";
    std::string dot = precedence_graph_dot(
        c, m_.header().name.empty() ? "precedence" : m_.header().name, {},
        parameters_ ? unit_parameter_labels(m_, *parameters_)
                    : std::vector<std::string>{});
    out_ +=
        "<figure class=\"graph\" id=\"precedence\">\n<figcaption>Precedence "
        "<span class=\"sub\">" +
        precedence_caption(c) + "</span></figcaption>\n" +
        inline_svg(options_.render_svg ? options_.render_svg(dot)
                                       : render_dot(dot, "svg", options_.rendering)) +
        "</figure>\n</section>\n";
  }

  // "17 required orders, drawn as their transitive reduction: 9 arrows; 8
  // implied by chains of arrows, not drawn":
  // the count is of the whole relation, the drawing leaves out what a chain
  // of arrows implies, so the two numbers differ.
  [[nodiscard]] static std::string precedence_caption(const Constraints& c) {
    std::size_t all = c.precedence().size();
    std::size_t drawn = c.reduction().size();
    std::string out = count_noun(all, "required order");
    if (all == 0) return out;
    if (drawn == all) return out + ", each drawn as an arrow";
    return out + ", drawn as their transitive reduction: " + count_noun(drawn, "arrow") +
           "; " + std::to_string(all - drawn) + " implied by chains of arrows, not drawn";
  }

  // Graphviz's SVG without its XML prolog and doctype, ready to inline.
  [[nodiscard]] static std::string inline_svg(const std::string& svg) {
    std::size_t start = svg.find("<svg");
    if (start == std::string::npos) throw InputError("Graphviz returned no SVG");
    return svg.substr(start);
  }

  void write_graphs() {
    out_ += "<section id=\"graphs\">\n<h2>Precondition graphs</h2>\n";
    out_ +=
        "<p class=\"legend\">One graph per learned unit (Section 3.3): the root on top, "
        "what preceded it below, one level per row: level 1 is the <i>first</i> step "
        "of a history, level 2 the second, and so on (<code>c3</code>: c was the third "
        "step; with IDs that end in a digit, <code>b12:3</code>). <b>Double border</b>: "
        "a final "
        "state, with <code>_n</code> the times the root followed that history; "
        "<b>NULL</b>: the root was done first; a <span style=\"color:#b03a2e\">dashed "
        "arrow</span> goes back to the root when it occurred earlier in the same "
        "history (Figure 3.4), and what followed continues from the root.</p>\n";
    out_ += "<div class=\"graphs\">\n";
    const std::vector<std::size_t> sizes =
        graph_sizes(m_.prefix_index(), m_.units().size());
    for (UnitId u = 0; u < m_.units().size(); ++u) {
      const Unit& unit = m_.unit(u);
      DotOptions dot_options;
      dot_options.id_prefix = "g" + std::to_string(u);
      dot_options.title = false;  // the figure's caption says it
      std::size_t states = sizes[u];
      std::string drawing;
      if (states > kDrawnStates) {
        drawing = "<p class=\"none\">" + count_noun(states, "state") +
                  ": too many to draw on this page. <code>precon graph " +
                  html_escape(options_.source.empty() ? "TASK" : options_.source) +
                  " --behavior " + html_escape(unit.id) + " --format svg -o " +
                  html_escape(unit.id) + ".svg</code> draws it alone.</p>\n";
      } else {
        const std::string dot = graph_dot(m_, build_graph(m_.unit_log(), u), dot_options);
        drawing =
            inline_svg(options_.render_svg ? options_.render_svg(dot)
                                           : render_dot(dot, "svg", options_.rendering));
      }
      std::string sub = "in " + std::to_string(unit.demonstrations) + " of " +
                        std::to_string(m_.demonstration_count()) + " demonstrations";
      std::vector<std::string> names;
      for (const auto& member : unit.members) {
        const BehaviorSpec* spec = m_.catalogue().find(member);
        if (spec != nullptr && !spec->name.empty()) names.push_back(spec->name);
      }
      if (parameters_) {
        std::vector<std::string> labels;
        for (const auto& member : unit.members) {
          std::string label = behavior_with_parameters(m_, *parameters_, member);
          if (!label.empty()) labels.push_back(std::move(label));
        }
        if (!labels.empty()) sub = join(labels, ", ") + " · " + sub;
      }
      if (!names.empty()) sub = join(names, " + ") + " · " + sub;
      if (unit.members.size() > 1) sub = "generalized behavior · " + sub;
      out_ += "<figure class=\"graph\" id=\"graph-" + std::to_string(u) +
              "\" data-unit=\"" + html_escape(unit.id) + "\">\n<figcaption>" +
              html_escape(unit.id) + " <span class=\"sub\">" + html_escape(sub) +
              "</span></figcaption>\n" + drawing + "</figure>\n";
    }
    out_ += "</div>\n</section>\n";
  }

  // A step of a run as `run` prints it: with its arguments when it has any.
  [[nodiscard]] static std::string executed_step(const ExecutedStep& s) {
    if (s.arguments.empty()) return format_step(s.behavior, s.amount);
    Step step;
    step.behavior = s.behavior;
    step.amount = s.amount;
    step.arguments = s.arguments;
    return format_step(step);
  }

  // A run as `run` makes it: with what was learned of parameters (the world
  // the task's objects, the steps with their arguments) when there is any.
  [[nodiscard]] SessionState run_of(const std::shared_ptr<const Policy>& policy,
                                    std::vector<HelperEvent> helpers) const {
    if (!parameters_) return execute(model_, policy, options_.seed, std::move(helpers));
    return execute(Session(model_, policy, options_.seed, parameters_),
                   std::move(helpers));
  }

  [[nodiscard]] std::string timeline(const SessionState& state,
                                     const std::string& id) const {
    std::string out = "<ol class=\"timeline\" id=\"" + id + "\">\n";
    for (std::size_t i = 0; i < state.steps.size(); ++i) {
      const ExecutedStep& s = state.steps[i];
      std::string who(to_string(s.actor));
      std::string cls = who + (s.ignored ? " ignored" : "");
      const BehaviorSpec* spec = m_.catalogue().find(s.behavior);
      std::string title =
          who + ": " + (spec != nullptr && !spec->name.empty() ? spec->name : s.behavior);
      if (s.ignored) title += " (ignored: not in the model)";
      out += "<li class=\"" + cls + "\" title=\"" + html_escape(title) +
             "\"><span class=\"n\">" + std::to_string(i + 1) +
             "</span><span class=\"what\">" + html_escape(executed_step(s)) +
             "</span><span class=\"who\">" + who + "</span></li>\n";
    }
    out += "</ol>\n";
    return out;
  }

  [[nodiscard]] std::string run_html(const SessionState& state, const std::string& id,
                                     const std::string& heading) const {
    std::size_t helper = 0;
    for (const auto& s : state.steps) helper += s.actor == Actor::helper ? 1 : 0;
    std::string outcome(to_string(state.outcome));
    std::string out = "<div class=\"execution-run\" id=\"" + id + "\">\n<h3>" + heading +
                      "</h3>\n" + timeline(state, "timeline-" + id);
    out += "<p class=\"outcome\"><span class=\"badge " + outcome + "\">" + outcome +
           "</span> " + count_noun(state.steps.size(), "step") + ": " +
           std::to_string(state.steps.size() - helper) + " by the robot, " +
           std::to_string(helper) + " by the helper</p>\n";
    if (state.divergence) {
      out += "<p class=\"warning\">diverged at step " +
             std::to_string(state.divergence->step + 1) + ": " +
             html_escape(state.divergence->message) + "</p>\n";
    }
    for (const auto& w : state.warnings) {
      out += "<p class=\"warning\">warning: " + html_escape(w) + "</p>\n";
    }
    return out + "</div>\n";
  }

  void write_execution() {
    std::shared_ptr<const Policy> policy = task_.policy(options_.mode);
    out_ += "<section id=\"execution\">\n<h2>Execution</h2>\n";
    out_ += std::string("<p class=\"legend\"><span>") +
            (options_.mode == Mode::imitate
                 ? "Section 3.4, <code>--mode imitate</code>: the robot follows the "
                   "demonstrations' histories"
                 : "<code>--mode generalize</code>: the robot executes what the "
                   "demonstrations require (above), not one demonstrated history") +
            ", seed " + std::to_string(options_.seed) +
            ".</span><span style=\"color:var(--robot)\">■ robot step</span><span "
            "style=\"color:var(--helper)\">▨ helper step (dashed)</span></p>\n";
    SessionState alone = run_of(policy, {});
    out_ += run_html(alone, "run-alone", "The robot alone");
    if (options_.helpers.empty()) {
      out_ +=
          "<div class=\"execution-run\" id=\"run-helper\">\n<h3>With a helper</h3>\n"
          "<p class=\"none\">No helper events were given (<code>precon report TASK -o "
          "FILE --helper \"K: STEP\"</code>).</p>\n</div>\n";
    } else {
      std::vector<std::string> events;
      for (const auto& e : options_.helpers) {
        events.push_back("<code>" + html_escape(format_helper_event(e)) + "</code>");
      }
      SessionState helped = run_of(policy, options_.helpers);
      out_ += run_html(helped, "run-helper", "With the helper: " + join(events, ", "));
    }
    out_ += "</section>\n";
  }

  LearnedTask& task_;
  std::shared_ptr<const Model> model_;
  const Model& m_;
  const ReportOptions& options_;
  std::vector<std::size_t> argument_starts_;  // argument_starts(m_)
  // What was learned of parameters; null for a task without them.
  std::shared_ptr<const ParameterModel> parameters_;
  std::set<std::string> removed_;
  std::string out_;
};

}  // namespace

std::string report_html(LearnedTask& task, const ReportOptions& options) {
  return ReportWriter(task, options).write();
}

std::string report_html(const std::shared_ptr<const Model>& model,
                        const ReportOptions& options) {
  if (!model) throw InputError("report_html: no model");
  LearnedTask task(model);
  return report_html(task, options);
}

}  // namespace precon
