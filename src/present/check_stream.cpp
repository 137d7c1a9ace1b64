// check --file: the sequences of a file, checked one line at a time from the
// input to the output (src/present/check_output.hpp).
#include <algorithm>
#include <set>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "exec/step_reader.hpp"
#include "precon/exec/parameters.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/event_log.hpp"
#include "precon/task/task.hpp"
#include "present/check_output.hpp"
#include "util/line_reader.hpp"
#include "util/strings.hpp"

namespace precon {
namespace {

constexpr std::size_t kWriteChunk = std::size_t{1} << 16;

// A sequence line: not blank, not a comment ('#').
bool is_sequence(std::string_view line) {
  auto first = line.find_first_not_of(" \t\r");
  return first != std::string_view::npos && line[first] != '#';
}

// The reports of many sequences as one output, a report at a time: text
// ("line N: " and check_text) or the JSON array, in pieces of about
// kWriteChunk bytes. `none` is the text when there is no sequence. Each
// report written is given back to `checker` (Checker::recycle), whose next
// reports write into its strings.
class ReportStream {
 public:
  ReportStream(CheckFormat format, std::string none,
               const std::function<void(std::string_view)>& write, Checker& checker)
      : json_(format == CheckFormat::json),
        none_(std::move(none)),
        write_(write),
        checker_(checker) {
    out_.reserve(kWriteChunk + 4096);
  }

  // `logged`: what an event log calls the sequence (null for a text file).
  void add(CheckReport&& report, std::size_t line, const LoggedCase* logged = nullptr) {
    // Written straight into the buffer: the JSON as the dump(2) of the
    // array of the reports, each with its "line", would write it.
    if (json_) {
      out_ += first_ ? "[\n  " : ",\n  ";
      append_check_json(out_, report, line, 1, logged);
    } else {
      append_place(line, logged);
      append_check_text(out_, report);
    }
    first_ = false;
    checker_.recycle(std::move(report));
    if (out_.size() >= kWriteChunk) {
      write_(out_);
      out_.clear();
    }
  }

  void finish() {
    if (json_) {
      out_ += first_ ? "[]\n" : "\n]\n";
    } else if (first_) {
      // Silence would look like a check that never ran.
      out_ += none_;
    }
    write_(out_);
    out_.clear();
  }

 private:
  // "line 3: "; in an event log, `trace 2 "tea 2" (line 30): ` (XES: the
  // trace's number, and its concept:name when it has one) or `case "c1"
  // (line 2): ` (CSV): an XML line alone does not say which trace it is.
  void append_place(std::size_t line, const LoggedCase* logged) {
    if (logged == nullptr) {
      out_ += "line ";
      append_decimal(out_, line);
      out_ += ": ";
      return;
    }
    if (logged->trace != 0) {
      out_ += "trace ";
      append_decimal(out_, logged->trace);
      if (!logged->name.empty()) out_ += ' ';
    } else {
      out_ += "case ";
    }
    if (!logged->name.empty()) {
      out_ += '"';
      out_ += printable(logged->name);
      out_ += '"';
    }
    out_ += " (line ";
    append_decimal(out_, line);
    out_ += "): ";
  }

  bool json_;
  std::string none_;
  const std::function<void(std::string_view)>& write_;
  Checker& checker_;
  std::string out_;
  bool first_ = true;
};

// check --file's lines for a task with parameters: each line a demonstration
// in the plain-text notation (steps with their arguments, states in
// brackets), read whole and each step validated as the step reader does
// (the fast path of plain steps is for tasks without parameters).
class DemonstrationLines {
 public:
  DemonstrationLines(std::string name, const Checker& checker,
                     const std::function<void(const std::string&)>& note)
      : name_(std::move(name)), checker_(checker), note_(note) {}

  // The demonstration of line `number`; an InputError at its place when it
  // does not read or the catalogue does not allow one of its steps.
  Demonstration read(std::string_view line, std::size_t number) {
    Demonstration demo =
        parse_demonstration(line, Location{name_, static_cast<int>(number), 1});
    for (const Step& step : demo.steps) {
      std::optional<std::string> said = validate_step(checker_.model().header(), step);
      if (!said || !note_ || noted_.size() > kMaxNotes) continue;
      if (!noted_.insert(format_step(step.behavior, step.amount)).second) continue;
      note_(noted_.size() > kMaxNotes
                ? name_ + ": more amounts the demonstrations never did; not noted each"
                : step.where.to_string() + ": " + *said);
    }
    return demo;
  }

  // The same steps located in the checked model, for Checker::check.
  std::span<const LocatedStep> locate(const std::vector<Step>& steps) {
    located_.clear();
    for (const Step& step : steps)
      located_.push_back(LocatedStep{&step, checker_.locate(step.behavior)});
    return located_;
  }

 private:
  static constexpr std::size_t kMaxNotes = 10;  // as the step reader's

  std::string name_;
  const Checker& checker_;
  const std::function<void(const std::string&)>& note_;
  std::set<std::string> noted_;
  std::vector<LocatedStep> located_;
};

// check_sequences for a task with parameters: every line read first (bad
// input is an error before anything is written), then each checked.
void check_demonstration_lines(Checker& checker, const std::string& path,
                               std::uint64_t input_limit, ReportStream& out,
                               const std::function<void(const std::string&)>& note,
                               const ArgumentCheck& arguments) {
  DemonstrationLines reader(path == "-" ? "<stdin>" : path, checker, note);
  detail::RereadableInput input(path, input_limit, [&](detail::LineReader& lines) {
    for (std::string_view line; lines.next(line);) {
      if (is_sequence(line)) (void)reader.read(line, lines.number());
    }
  });
  detail::LineReader lines = input.lines();
  for (std::string_view line; lines.next(line);) {
    if (!is_sequence(line)) continue;
    const Demonstration demo = reader.read(line, lines.number());
    CheckReport report = checker.check(reader.locate(demo.steps));
    add_argument_check(report, arguments, checker.model().header(), demo.steps,
                       demo.states);
    out.add(std::move(report), lines.number());
  }
}

}  // namespace

void add_argument_check(CheckReport& report, const ArgumentCheck& arguments,
                        const Task& header, const std::vector<Step>& steps,
                        const std::vector<StepState>& states) {
  if (!arguments.active()) return;
  // The scene goes first, as a demonstration's state before step 0.
  if (!arguments.world.empty() && (states.empty() || states.front().step != 0)) {
    std::vector<StepState> with_scene = arguments.world;
    with_scene.insert(with_scene.end(), states.begin(), states.end());
    add_argument_problems(report,
                          check_arguments(*arguments.model, header, steps, with_scene));
    return;
  }
  add_argument_problems(report, check_arguments(*arguments.model, header, steps, states));
}

void validate_symbols(const Task& task, const LoggedTask& logged,
                      const std::function<void(const std::string&)>& note) {
  const auto& behaviors = logged.header.catalogue.behaviors();
  std::vector<char> seen(logged.log.symbol_count(), 0);
  for (std::size_t d = 0; d < logged.log.demonstration_count(); ++d) {
    for (std::uint32_t s : logged.log.demonstration(d)) {
      if (seen[s] != 0) continue;
      seen[s] = 1;
      const Symbol& symbol = logged.log.symbol(s);
      const Step step{behaviors[symbol.behavior].id, symbol.amount,
                      Location{logged.header.source, logged.log.line(d), 0}};
      if (auto said = validate_step(task, step); said && note)
        note(step.where.to_string() + ": " + *said);
    }
  }
}

void check_sequences(Checker& checker, const std::string& path, CheckFormat format,
                     std::uint64_t input_limit,
                     const std::function<void(std::string_view)>& write,
                     const std::function<void(const std::string&)>& note,
                     const ArgumentCheck& arguments) {
  const std::string name = path == "-" ? "<stdin>" : path;
  if (arguments.active()) {
    ReportStream out(format,
                     "no sequences in " + name + " (only blank lines and # comments)\n",
                     write, checker);
    check_demonstration_lines(checker, path, input_limit, out, note, arguments);
    out.finish();
    return;
  }
  detail::LocatingStepReader reader(name, checker, note);
  detail::RereadableInput input(path, input_limit, [&](detail::LineReader& lines) {
    for (std::string_view line; lines.next(line);) {
      if (is_sequence(line)) reader.validate(line, lines.number(), /*padded=*/true);
    }
  });
  detail::LineReader lines = input.lines();
  ReportStream out(format,
                   "no sequences in " + name + " (only blank lines and # comments)\n",
                   write, checker);
  std::vector<LocatedStep> steps;
  for (std::string_view line; lines.next(line);) {
    if (!is_sequence(line)) continue;
    reader.read(line, lines.number(), steps, /*padded=*/true);
    out.add(checker.check(std::span<const LocatedStep>(steps)), lines.number());
  }
  out.finish();
}

void check_log_reports(Checker& checker, const LoggedTask& logged,
                       const ArgumentCheck& arguments,
                       const std::function<void(std::size_t, CheckReport&&)>& each) {
  const auto& behaviors = logged.header.catalogue.behaviors();
  // The log's arguments and states are in its order: one cursor each.
  const LogParameters& given = logged.parameters;
  auto next_arguments = given.arguments.begin();
  auto next_states = given.states.begin();
  const std::vector<StepState> no_states;
  std::vector<Step> steps;
  for (std::size_t d = 0; d < logged.log.demonstration_count(); ++d) {
    steps.clear();
    const Location where{logged.header.source, logged.log.line(d), 0};
    for (std::uint32_t s : logged.log.demonstration(d)) {
      const Symbol& symbol = logged.log.symbol(s);
      steps.push_back(Step{behaviors[symbol.behavior].id, symbol.amount, where});
    }
    CheckReport report = checker.check(steps);
    if (arguments.active()) {
      for (; next_arguments != given.arguments.end() && next_arguments->demonstration == d;
           ++next_arguments) {
        if (next_arguments->step < steps.size())
          steps[next_arguments->step].arguments = next_arguments->arguments;
      }
      const bool has_states = next_states != given.states.end() && next_states->demonstration == d;
      add_argument_check(report, arguments, checker.model().header(), steps,
                         has_states ? next_states->states : no_states);
      if (has_states) ++next_states;
    }
    each(d, std::move(report));
  }
}

void check_log(Checker& checker, const LoggedTask& logged, CheckFormat format,
               const std::function<void(std::string_view)>& write,
               const std::function<void(const std::string&)>& note,
               const ArgumentCheck& arguments) {
  validate_symbols(checker.model().header(), logged, note);
  ReportStream out(format,
                   "no sequences in " + logged.header.source + " (no case with a step)\n",
                   write, checker);
  check_log_reports(checker, logged, arguments, [&](std::size_t d, CheckReport&& report) {
    out.add(std::move(report), static_cast<std::size_t>(logged.log.line(d)),
            logged.log.logged_case(d));
  });
  out.finish();
}

}  // namespace precon
