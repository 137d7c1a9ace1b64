// The demonstrations in compact form: one 32-bit symbol per step.
//
// Event logs hold millions of steps; as `Step`s (a behavior string and a
// location each) they would cost about 90 bytes a step. Here a step is the
// number of a distinct (behavior, amount) pair, its symbol, so a log costs 4
// bytes a step plus 12 a demonstration. Learning (normalize.hpp) reads this
// form; a `Task` is made from it only when a caller asks for one.
//
// Private: include "precon/learn/model.hpp", which includes this
// (docs/development.md, "The public API").
#pragma once
// IWYU pragma: private, include "precon/learn/model.hpp"

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "precon/task/amount.hpp"
#include "precon/task/task.hpp"

namespace precon {

// A distinct step: a catalogue behavior (its position) done with an amount.
struct Symbol {
  std::uint32_t behavior = 0;
  Amount amount{1};
};

// What an event log calls one of its demonstrations: XES's trace number
// (1-based, every <trace> of the file counted, those with no step too; 0 for
// CSV) and its case's name (the trace's concept:name, CSV's case ID; empty
// when it has none).
struct LoggedCase {
  std::uint32_t trace = 0;
  std::string name;
};

namespace detail {
// `steps` appended to `out`, each symbol s as `symbols[s]`: a log's steps
// appended to another's (EventLog, UnitLog).
inline void push_translated(std::vector<std::uint32_t>& out,
                            std::span<const std::uint32_t> steps,
                            const std::uint32_t* symbols) {
  const std::size_t at = out.size();
  out.resize(at + steps.size());
  std::uint32_t* to = out.data() + at;
  for (std::size_t i = 0; i < steps.size(); ++i) to[i] = symbols[steps[i]];
}
}  // namespace detail

class EventLog {
 public:
  // The symbol for (behavior, amount), added when new.
  std::uint32_t intern(std::uint32_t behavior, const Amount& amount);
  // Appends a step to the demonstration being written.
  void push(std::uint32_t symbol) { steps_.push_back(symbol); }
  // Appends the steps [first, last) in one piece (a stored log read back:
  // one copy, where a push per step checks the room each time).
  template <typename Steps>
  void push_all(Steps first, Steps last) {
    steps_.insert(steps_.end(), first, last);
  }
  // Appends `steps` of another log, each symbol s as `symbols[s]`.
  void push_translated(std::span<const std::uint32_t> steps,
                       const std::uint32_t* symbols) {
    detail::push_translated(steps_, steps, symbols);
  }
  // Closes the demonstration being written; `line` is where it starts in its
  // file (0 when it has no line), `case_id` the case it was read from (a
  // log's case ID, the trace's concept:name; empty when it has none).
  void end_demonstration(int line, std::string_view case_id = {});
  // Room for this many steps and demonstrations. Pages reserved but never
  // written cost no memory, so upper bounds are fine; growing a large buffer
  // instead costs fresh pages for each copy.
  void reserve_steps(std::size_t steps, std::size_t demonstrations);

  [[nodiscard]] std::size_t demonstration_count() const { return lines_.size(); }
  [[nodiscard]] std::size_t step_count() const { return steps_.size(); }
  [[nodiscard]] std::span<const std::uint32_t> demonstration(std::size_t d) const {
    return {steps_.data() + starts_[d], steps_.data() + starts_[d + 1]};
  }
  [[nodiscard]] int line(std::size_t d) const { return lines_[d]; }
  // Demonstration d's case ID ("" when it has none).
  [[nodiscard]] std::string_view case_id(std::size_t d) const;
  // Gives the demonstrations these case IDs, one each (a file that keeps
  // them apart from the steps: the model file's "cases").
  void set_case_ids(std::span<const std::string> case_ids);
  // Whether some demonstration has a case ID.
  [[nodiscard]] bool has_case_ids() const { return !case_ends_.empty(); }
  // What the file calls each demonstration, in order, when its reader was
  // asked (LogReadOptions::keep_cases: what check --file names in its
  // reports); otherwise none is kept: a log of a million cases does not keep
  // names nobody reads.
  void add_case(LoggedCase logged) { cases_.push_back(std::move(logged)); }
  // Demonstration d's, or null when none was kept.
  [[nodiscard]] const LoggedCase* logged_case(std::size_t d) const {
    return d < cases_.size() ? &cases_[d] : nullptr;
  }
  [[nodiscard]] const Symbol& symbol(std::uint32_t s) const { return symbols_[s]; }
  [[nodiscard]] std::size_t symbol_count() const { return symbols_.size(); }

 private:
  struct SymbolKey {
    std::uint32_t behavior;
    std::int64_t num;
    std::int64_t den;
    friend bool operator==(const SymbolKey&, const SymbolKey&) = default;
  };
  struct SymbolKeyHash {
    std::size_t operator()(const SymbolKey& k) const noexcept;
  };

  std::vector<std::uint32_t> steps_;
  std::vector<std::uint64_t> starts_{0};  // demonstration d is [starts_[d], starts_[d+1])
  std::vector<int> lines_;
  // The case IDs back to back, case_ends_[d] the end of demonstration d's;
  // both empty while no demonstration has one (a task file's log).
  std::string case_bytes_;
  std::vector<std::uint64_t> case_ends_;
  std::vector<LoggedCase> cases_;
  std::vector<Symbol> symbols_;
  std::unordered_map<SymbolKey, std::uint32_t, SymbolKeyHash> symbol_ids_;
};

// What a log's symbols do not hold (parameters.hpp): the arguments of each
// step that has some and the states of each demonstration that records
// some, both in the log's order. Empty for a task without them, which costs
// nothing more than it did.
struct LogParameters {
  struct StepArguments {
    std::size_t demonstration = 0;
    std::size_t step = 0;  // within the demonstration
    std::vector<Argument> arguments;
  };
  struct DemonstrationStates {
    std::size_t demonstration = 0;
    std::vector<StepState> states;
  };
  std::vector<StepArguments> arguments;
  std::vector<DemonstrationStates> states;

  [[nodiscard]] bool empty() const { return arguments.empty() && states.empty(); }
};

// A task whose demonstrations are held as an event log: `header` has the
// name, threshold, catalogue, objects and source, and no demonstrations.
struct LoggedTask {
  Task header;
  EventLog log;
  LogParameters parameters{};
};

// The arguments and states of a task's demonstrations (none for a task of
// the thesis).
[[nodiscard]] LogParameters parameters_of(const Task& task);

// Gives the demonstrations of `task` (task_of's) their arguments and states.
void apply_parameters(Task& task, const LogParameters& parameters);

// task_of(logged.header, logged.log) with the arguments and states.
[[nodiscard]] Task task_of(const LoggedTask& logged);

// A logged task with arguments or states checked as validate() checks a
// task (the catalogue's parameters, or inferred ones without it; objects;
// states), each number argument's number set; nothing is done for one
// without them.
void validate_parameters(LoggedTask& logged);

// The compact form of a validated task's demonstrations (against its catalogue).
[[nodiscard]] EventLog event_log_of(const Task& task);

// The task back with its demonstrations as steps: `header` with the log's
// demonstrations. A step's location is its demonstration's line (no column).
[[nodiscard]] Task task_of(const Task& header, const EventLog& log);

// Parses a plain-text task (one demonstration a line, as parse_task_text)
// straight into an event log: same errors, same catalogue, without building a
// Step per step. The catalogue is made from the steps seen. A text whose
// steps have arguments or states (docs/formats.md) is read again by
// parse_task_text's reader, to check them, and they are kept in
// `parameters`.
[[nodiscard]] LoggedTask parse_logged_text(std::string_view text,
                                           const std::string& file);

// Appends `log`'s demonstrations to `out` (an EventLog or a UnitLog), each of
// `log`'s symbols translated into one of `out`'s once, where demonstration d
// first uses it, by `translate(symbol, d)` (called in that order, before
// any demonstration is appended); `end(d)` closes demonstration d in `out`.
// What concatenating logs costs: a table lookup per step, written a
// demonstration at a time.
template <typename Out, typename Log, typename Translate, typename End>
void append_translated(Out& out, const Log& log, Translate translate, End end) {
  constexpr std::uint32_t kUnseen = 0xFFFFFFFFu;
  std::vector<std::uint32_t> symbols(log.symbol_count(), kUnseen);
  // A log uses each of its symbols (a view may not: it stops at the end).
  std::size_t unseen = symbols.size();
  for (std::size_t d = 0; d < log.demonstration_count() && unseen > 0; ++d) {
    for (std::uint32_t s : log.demonstration(d)) {
      if (symbols[s] != kUnseen) continue;
      symbols[s] = translate(s, d);
      --unseen;
    }
  }
  for (std::size_t d = 0; d < log.demonstration_count(); ++d) {
    out.push_translated(log.demonstration(d), symbols.data());
    end(d);
  }
}

}  // namespace precon
