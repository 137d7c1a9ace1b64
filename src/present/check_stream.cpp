// check --file: the sequences of a file, checked one line at a time from the
// input to the output (src/present/check_output.hpp).
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "exec/step_reader.hpp"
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
// kWriteChunk bytes. `none` is the text when there is no sequence.
class ReportStream {
 public:
  ReportStream(CheckFormat format, std::string none,
               const std::function<void(std::string_view)>& write)
      : json_(format == CheckFormat::json), none_(std::move(none)), write_(write) {
    out_.reserve(kWriteChunk + 4096);
  }

  // `logged`: what an event log calls the sequence (null for a text file).
  void add(const CheckReport& report, std::size_t line,
           const LoggedCase* logged = nullptr) {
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
  std::string out_;
  bool first_ = true;
};


}  // namespace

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
                     const std::function<void(const std::string&)>& note) {
  const std::string name = path == "-" ? "<stdin>" : path;
  detail::LocatingStepReader reader(name, checker, note);
  detail::RereadableInput input(path, input_limit, [&](detail::LineReader& lines) {
    for (std::string_view line; lines.next(line);) {
      if (is_sequence(line)) reader.validate(line, lines.number(), /*padded=*/true);
    }
  });
  detail::LineReader lines = input.lines();
  ReportStream out(
      format, "no sequences in " + name + " (only blank lines and # comments)\n", write);
  std::vector<LocatedStep> steps;
  for (std::string_view line; lines.next(line);) {
    if (!is_sequence(line)) continue;
    reader.read(line, lines.number(), steps, /*padded=*/true);
    out.add(checker.check(std::span<const LocatedStep>(steps)), lines.number());
  }
  out.finish();
}

void check_log(Checker& checker, const LoggedTask& logged, CheckFormat format,
               const std::function<void(std::string_view)>& write,
               const std::function<void(const std::string&)>& note) {
  const auto& behaviors = logged.header.catalogue.behaviors();
  validate_symbols(checker.model().header(), logged, note);
  ReportStream out(format,
                   "no sequences in " + logged.header.source + " (no case with a step)\n",
                   write);
  std::vector<Step> steps;
  for (std::size_t d = 0; d < logged.log.demonstration_count(); ++d) {
    steps.clear();
    const Location where{logged.header.source, logged.log.line(d), 0};
    for (std::uint32_t s : logged.log.demonstration(d)) {
      const Symbol& symbol = logged.log.symbol(s);
      steps.push_back(Step{behaviors[symbol.behavior].id, symbol.amount, where});
    }
    out.add(checker.check(steps), static_cast<std::size_t>(logged.log.line(d)),
            logged.log.logged_case(d));
  }
  out.finish();
}

}  // namespace precon
