#include "precon/task/event_log.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>

#include "precon/util/error.hpp"
#include "precon/util/hash.hpp"
#include "task/log_reader.hpp"
#include "task/step_reading.hpp"
#include "task/step_text_table.hpp"
#include "util/ascii.hpp"
#include "util/huge_pages.hpp"
#include "util/text_checks.hpp"

namespace precon {
namespace {

constexpr std::uint64_t kMaxSymbols = std::numeric_limits<std::uint32_t>::max();

using detail::is_id_char;
using detail::is_id_start;
bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// The length of the word at `p` up to its first space, when that is within
// 16 bytes and 16 bytes can be read there; 0 otherwise. Eight bytes at a
// time (a zero byte of word ^ spaces is a space), where a byte loop's
// branch per byte costs more than the table's lookup.
std::size_t word_length(const char* p, std::size_t left, std::uint64_t& a,
                        std::uint64_t& b) {
  if constexpr (std::endian::native != std::endian::little) return 0;
  if (left < 2 * sizeof(std::uint64_t)) return 0;
  constexpr std::uint64_t kOnes = 0x0101010101010101ULL;
  constexpr std::uint64_t kHighs = 0x8080808080808080ULL;
  constexpr std::uint64_t kSpaces = 0x2020202020202020ULL;
  // The lowest marked byte is exactly the first space (a borrow can only
  // mark bytes above a true one).
  auto first_space = [&](std::uint64_t word) {
    std::uint64_t x = word ^ kSpaces;
    std::uint64_t marks = (x - kOnes) & ~x & kHighs;
    return marks == 0 ? std::size_t{8}
                      : static_cast<std::size_t>(std::countr_zero(marks) / 8);
  };
  a = detail::step_text_load8(p);
  b = detail::step_text_load8(p + 8);
  std::size_t n = first_space(a);
  if (n < 8) return n;
  n = 8 + first_space(b);
  return n < 16 ? n : 0;
}

}  // namespace

std::size_t EventLog::SymbolKeyHash::operator()(const SymbolKey& k) const noexcept {
  std::uint64_t h = k.behavior;
  h = h * 0x9e3779b97f4a7c15ULL ^ static_cast<std::uint64_t>(k.num);
  h = h * 0x9e3779b97f4a7c15ULL ^ static_cast<std::uint64_t>(k.den);
  return static_cast<std::size_t>(h ^ (h >> 29));
}

std::uint32_t EventLog::intern(std::uint32_t behavior, const Amount& amount) {
  auto [it, inserted] =
      symbol_ids_.try_emplace(SymbolKey{behavior, amount.num(), amount.den()},
                              static_cast<std::uint32_t>(symbols_.size()));
  if (inserted) {
    if (symbols_.size() >= kMaxSymbols)
      throw InputError("too many distinct steps in one task");
    symbols_.push_back(Symbol{behavior, amount});
  }
  return it->second;
}

void EventLog::reserve_steps(std::size_t steps, std::size_t demonstrations) {
  detail::reserve_on_huge_pages(steps_, steps);
  detail::reserve_on_huge_pages(starts_, demonstrations + 1);
  detail::reserve_on_huge_pages(lines_, demonstrations);
}

void EventLog::end_demonstration(int line, std::string_view case_id) {
  if (lines_.size() >= kMaxSymbols)
    throw InputError("too many demonstrations in one task");
  // The first case ID gives the demonstrations before it empty ones.
  const bool keep = !case_id.empty() || !case_ends_.empty();
  if (keep && case_ends_.empty()) case_ends_.assign(lines_.size(), 0);
  starts_.push_back(steps_.size());
  lines_.push_back(line);
  if (keep) {
    case_bytes_.append(case_id);
    case_ends_.push_back(case_bytes_.size());
  }
}

void EventLog::set_case_ids(std::span<const std::string> case_ids) {
  if (case_ids.size() != lines_.size())
    throw InputError("expected one case ID per demonstration (" +
                     std::to_string(lines_.size()) + "), got " +
                     std::to_string(case_ids.size()));
  case_bytes_.clear();
  case_ends_.clear();
  bool any = std::any_of(case_ids.begin(), case_ids.end(),
                         [](const std::string& id) { return !id.empty(); });
  if (!any) return;
  for (const std::string& id : case_ids) {
    case_bytes_ += id;
    case_ends_.push_back(case_bytes_.size());
  }
}

std::string_view EventLog::case_id(std::size_t d) const {
  if (case_ends_.empty()) return {};
  std::uint64_t begin = d == 0 ? 0 : case_ends_[d - 1];
  return std::string_view(case_bytes_).substr(begin, case_ends_[d] - begin);
}

namespace detail {

void StepTextTable::insert(std::string_view text, std::uint32_t symbol) {
  // Only the texts of distinct steps come here; past 4 GB of long ones, the
  // rest are read without the table.
  if (texts_.size() + text.size() > std::numeric_limits<std::uint32_t>::max()) return;
  if (2 * (used_ + 1) > slots_.size()) {
    std::vector<Slot> old(slots_.size() * 2);
    old.swap(slots_);
    for (const Slot& slot : old) {
      if (slot.symbol == kEmpty) continue;
      // Distinct keys: the first empty slot of the probe is the place.
      std::size_t i = first_probe(slot.key);
      while (slots_[i].symbol != kEmpty) i = (i + 1) & (slots_.size() - 1);
      slots_[i] = slot;
    }
  }
  Key key = key_of(text);
  Slot& slot = slots_[slot_of(text, key)];
  if (slot.symbol != kEmpty) return;
  slot = Slot{key, static_cast<std::uint32_t>(texts_.size()), symbol};
  if (text.size() > kInline) texts_.append(text);
  ++used_;
}

std::size_t plain_step_end(std::string_view line, std::size_t begin) {
  std::size_t pos = begin;
  if (!is_id_start(line[pos])) return 0;
  while (pos < line.size() && is_id_char(line[pos])) ++pos;
  if (pos == line.size()) return pos;
  if (line[pos] == '(') {
    std::size_t open = pos++;
    // Arguments ("F(1, toy=t1)") are the full reader's: a step's text then
    // is more than its symbol.
    while (pos < line.size() && line[pos] != ')' && line[pos] != '(' &&
           line[pos] != '=' && line[pos] != ',' && !is_blank(line[pos])) {
      ++pos;
    }
    if (pos == line.size() || line[pos] != ')' || pos == open + 1) return 0;
    return pos + 1;
  }
  if (!is_blank(line[pos])) return 0;
  // "St (1/4)" is one step: leave a parenthesis after blanks to the reader.
  std::size_t after = pos;
  while (after < line.size() && is_blank(line[after])) ++after;
  return after < line.size() && line[after] == '(' ? 0 : pos;
}

}  // namespace detail

LogReader::LogReader(LoggedTask& out)
    : out_(out), by_text_(std::make_unique<detail::StepTextTable>()) {}
LogReader::~LogReader() = default;

bool LogReader::read(std::string_view text, const Location& start) {
  std::size_t pos = 0;
  std::size_t before = out_.log.step_count();
  if (text.find('[') != std::string_view::npos) {
    // A line with states is read whole by the full reader.
    read_with_states(text, start);
    pos = text.size();
  }
  while (true) {
    while (pos < text.size() && is_blank(text[pos])) ++pos;
    if (pos == text.size()) break;
    if (const std::uint32_t* known = known_step(text, pos)) {
      out_.log.push(*known);
      continue;
    }
    out_.log.push(read_step(text, pos, start, out_.log.step_count() - before));
  }
  if (out_.log.step_count() == before) {
    if (!out_.parameters.states.empty() &&
        out_.parameters.states.back().demonstration == out_.log.demonstration_count())
      throw InputError("a demonstration with states and no step", start);
    return false;
  }
  out_.log.end_demonstration(start.line);
  return true;
}

void LogReader::read_with_states(std::string_view text, const Location& start) {
  const std::size_t demonstration = out_.log.demonstration_count();
  Demonstration demo = parse_demonstration(text, start);
  for (std::size_t i = 0; i < demo.steps.size(); ++i)
    out_.log.push(intern_step(demo.steps[i], i));
  if (!demo.states.empty())
    out_.parameters.states.push_back(
        LogParameters::DemonstrationStates{demonstration, std::move(demo.states)});
}

const std::uint32_t* LogReader::known_step(std::string_view text,
                                           std::size_t& pos) const {
  // The text up to the next space: a step read before when the table has it
  // whole, since the table holds only plain texts (no blank in one), each
  // the step plain_step_end would find there, but for a bare ID followed
  // by blanks and a parenthesis ("St (1/4)", one step): the full reader's.
  std::uint64_t a = 0;
  std::uint64_t b = 0;
  const std::size_t n = word_length(text.data() + pos, text.size() - pos, a, b);
  if (n == 0) return nullptr;
  // Within the text (word_length read 16 bytes there): no bounds check to
  // make, so that the compiler sees the word is shorter than 16 bytes and
  // compares only the table's keys, whatever else it inlines into this
  // file's unity batch (a substr left out of line cost 3% of a plain log).
  const std::string_view word(text.data() + pos, n);
  const std::uint32_t* known =
      by_text_->find(word, detail::StepTextTable::key_of_words(a, b, n));
  if (known == nullptr) return nullptr;
  if (word.back() != ')') {
    std::size_t after = pos + n;
    while (after < text.size() && is_blank(text[after])) ++after;
    if (after < text.size() && text[after] == '(') return nullptr;
  }
  pos += n;
  return known;
}

std::uint32_t LogReader::read_step(std::string_view text, std::size_t& pos,
                                   const Location& start, std::size_t index) {
  std::size_t begin = pos;
  std::size_t end = detail::plain_step_end(text, begin);
  std::string_view plain = text.substr(begin, end - begin);
  if (end != 0) {
    if (const std::uint32_t* known = by_text_->find(plain)) {
      pos = end;
      return *known;
    }
  }
  Step step;
  detail::read_step(text, pos, start, step);
  std::uint32_t symbol = intern_step(step, index);
  if (end != 0) by_text_->insert(plain, symbol);
  return symbol;
}

std::uint32_t LogReader::intern_step(Step& step, std::size_t index) {
  if (!step.arguments.empty()) {
    out_.parameters.arguments.push_back(LogParameters::StepArguments{
        out_.log.demonstration_count(), index, std::move(step.arguments)});
  }
  Catalogue& catalogue = out_.header.catalogue;
  if (out_.header.catalogue_given) {
    detail::check_against_catalogue(step, catalogue);
  } else {
    catalogue.allow(step.behavior, step.amount);
  }
  auto behavior = static_cast<std::uint32_t>(*catalogue.index_of(step.behavior));
  return out_.log.intern(behavior, step.amount);
}

EventLog event_log_of(const Task& task) {
  EventLog log;
  std::size_t steps = 0;
  for (const auto& demo : task.demonstrations) steps += demo.steps.size();
  log.reserve_steps(steps, task.demonstrations.size());
  for (const auto& demo : task.demonstrations) {
    for (const auto& step : demo.steps) {
      auto behavior = task.catalogue.index_of(step.behavior);
      if (!behavior)
        throw InputError("unknown behavior '" + step.behavior + "'", step.where);
      log.push(log.intern(static_cast<std::uint32_t>(*behavior), step.amount));
    }
    log.end_demonstration(demo.where.line, demo.case_id);
  }
  return log;
}

Task task_of(const Task& header, const EventLog& log) {
  Task task = header;
  const auto& behaviors = task.catalogue.behaviors();
  task.demonstrations.reserve(log.demonstration_count());
  for (std::size_t d = 0; d < log.demonstration_count(); ++d) {
    Location where{task.source, log.line(d), log.line(d) > 0 ? 1 : 0};
    Demonstration demo{{}, where, std::string(log.case_id(d))};
    demo.steps.reserve(log.demonstration(d).size());
    for (std::uint32_t s : log.demonstration(d)) {
      const Symbol& symbol = log.symbol(s);
      demo.steps.push_back(Step{behaviors[symbol.behavior].id, symbol.amount,
                                Location{task.source, where.line, 0}});
    }
    task.demonstrations.push_back(std::move(demo));
  }
  return task;
}

Task detail::read_text_task(std::string_view text, const std::string& file) {
  detail::check_text(text, file);
  Task task;
  task.source = file;
  detail::for_each_demonstration_line(text, file, [&](std::string_view line, int number) {
    Demonstration demo = parse_demonstration(line, Location{file, number, 1});
    if (demo.steps.empty()) {
      if (!demo.states.empty())
        throw InputError("a demonstration with states and no step", demo.where);
      return false;
    }
    task.demonstrations.push_back(std::move(demo));
    return true;
  });
  validate(task);
  return task;
}

LogParameters parameters_of(const Task& task) {
  LogParameters out;
  for (std::size_t d = 0; d < task.demonstrations.size(); ++d) {
    const Demonstration& demo = task.demonstrations[d];
    for (std::size_t i = 0; i < demo.steps.size(); ++i) {
      if (!demo.steps[i].arguments.empty())
        out.arguments.push_back(
            LogParameters::StepArguments{d, i, demo.steps[i].arguments});
    }
    if (!demo.states.empty())
      out.states.push_back(LogParameters::DemonstrationStates{d, demo.states});
  }
  return out;
}

void apply_parameters(Task& task, const LogParameters& parameters) {
  auto& demos = task.demonstrations;
  for (const auto& given : parameters.arguments) {
    if (given.demonstration >= demos.size() ||
        given.step >= demos[given.demonstration].steps.size())
      throw InternalError("apply_parameters: arguments of a step the log does not have");
    demos[given.demonstration].steps[given.step].arguments = given.arguments;
  }
  for (const auto& given : parameters.states) {
    if (given.demonstration >= demos.size())
      throw InternalError(
          "apply_parameters: states of a demonstration the log does not have");
    demos[given.demonstration].states = given.states;
  }
}

Task task_of(const LoggedTask& logged) {
  Task task = task_of(logged.header, logged.log);
  apply_parameters(task, logged.parameters);
  return task;
}

void validate_parameters(LoggedTask& logged) {
  if (logged.parameters.empty() && logged.header.objects.empty()) {
    bool declared =
        std::any_of(logged.header.catalogue.behaviors().begin(),
                    logged.header.catalogue.behaviors().end(),
                    [](const BehaviorSpec& spec) { return !spec.parameters.empty(); });
    if (!declared) return;
  }
  if (logged.log.demonstration_count() == 0) return;
  Task task = task_of(logged);
  validate(task);
  logged.header.catalogue = task.catalogue;
  logged.parameters = parameters_of(task);
}

LoggedTask parse_logged_text(std::string_view text, const std::string& file) {
  std::size_t lines = detail::check_text(text, file);
  LoggedTask out;
  out.header.source = file;
  // A step takes at least two bytes (a letter and a separator); a
  // demonstration is at most a line.
  out.log.reserve_steps(text.size() / 2 + 1, lines);
  LogReader reader(out);
  detail::for_each_demonstration_line(text, file, [&](std::string_view line, int number) {
    return reader.read(line, Location{file, number, 1});
  });
  if (!out.parameters.empty()) {
    // Arguments or states: read again by the full reader, whose checks
    // place each error at its argument's column.
    Task task = detail::read_text_task(text, file);
    return LoggedTask{header_of(task), event_log_of(task), parameters_of(task)};
  }
  return out;
}

}  // namespace precon
