#include "formats/csv/csv_log.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdint>
#include <numeric>
#include <optional>
#include <unordered_map>
#include <vector>

#include "formats/csv/csv_scanner.hpp"
#include "task/case_order.hpp"
#include "formats/event_log/activity_names.hpp"
#include "formats/event_log/iso8601.hpp"
#include "formats/event_log/log_builder.hpp"
#include "formats/event_log/log_event.hpp"
#include "precon/util/error.hpp"
#include "task/step_text_table.hpp"
#include "util/files.hpp"
#include "util/huge_pages.hpp"
#include "util/strings.hpp"
#include "util/text_checks.hpp"

namespace precon {
namespace {

using detail::case_before;
using detail::CsvScanner;
using detail::Field;
using detail::Instant;

// --- the input: all of a text, or a file's chunks ----------------------------

// The text the reader scans: from the first byte it still needs to where the
// input has been read (and checked) so far.
class TextWindow {
 public:
  virtual ~TextWindow() = default;
  [[nodiscard]] virtual std::string_view text() const = 0;
  // Whether text() runs to the end of the input.
  [[nodiscard]] virtual bool complete() const = 0;
  // Drops the first `consumed` bytes of text() and reads more of the input.
  virtual void advance(std::size_t consumed) = 0;
  // Whether the input can be read again from its start (rewind).
  [[nodiscard]] virtual bool can_rewind() const = 0;
  virtual void rewind() = 0;
  // The input's size in bytes when known, else 0.
  [[nodiscard]] virtual std::size_t size_hint() const = 0;
  // Checks the text not read yet, after an error in what was read: an
  // error in the text itself (binary data, invalid UTF-8, a line too long)
  // is the one reported, wherever it is, as when the text is checked whole.
  virtual void check_rest() = 0;
};

// A text in memory, checked whole (as every reader checks a text) first.
class WholeText final : public TextWindow {
 public:
  WholeText(std::string_view text, const std::string& file) : size_(text.size()) {
    (void)detail::check_text(text, file);
    text_ = detail::without_bom(text);
  }
  [[nodiscard]] std::string_view text() const override { return text_; }
  [[nodiscard]] bool complete() const override { return true; }
  void advance(std::size_t) override {}
  [[nodiscard]] bool can_rewind() const override { return true; }
  void rewind() override {}
  [[nodiscard]] std::size_t size_hint() const override { return size_; }
  void check_rest() override {}

 private:
  std::string_view text_;
  std::size_t size_;
};

// detail::check_text over an input that comes in pieces: each piece is
// checked as it is read, before it is scanned, and its errors are placed in
// the whole input (lines and columns counted on from the pieces before).
// Pieces end at whole characters and never between a CR and its LF.
class TextChecker {
 public:
  explicit TextChecker(const std::string& file) : file_(&file) {}

  void check(std::string_view piece) {
    if (piece.empty()) return;
    std::size_t first_end = piece.find_first_of("\r\n");
    if (first_end == std::string_view::npos) {
      check_line_part(piece);
      return;
    }
    bool crlf = piece[first_end] == '\r' && first_end + 1 < piece.size() &&
                piece[first_end + 1] == '\n';
    std::size_t head = first_end + (crlf ? 2 : 1);
    check_line_part(piece.substr(0, head));
    check_line_part(piece.substr(head));
  }

 private:
  // A piece whose first line goes on from column_ (its other lines start at 1).
  void check_line_part(std::string_view piece) {
    if (piece.empty()) return;
    std::size_t before = column_ - 1;  // characters of its first line already checked
    std::size_t lines = 0;
    try {
      // The limit is in bytes: what is left of it after the line's bytes so far.
      lines = detail::check_text(piece, *file_, detail::kMaxLineBytes - line_bytes_);
    } catch (const InputError& e) {
      Location at = e.where();
      if (at.line == 1) at.column += static_cast<int>(before);
      at.line += line_ - 1;
      throw InputError(e.message(), at);
    }
    line_ += static_cast<int>(lines) - 1;
    std::size_t last_end = piece.find_last_of("\r\n");
    std::string_view tail =
        last_end == std::string_view::npos ? piece : piece.substr(last_end + 1);
    std::size_t characters =
        static_cast<std::size_t>(std::count_if(tail.begin(), tail.end(), [](char c) {
          return (static_cast<unsigned char>(c) & 0xC0) != 0x80;
        }));
    column_ = (last_end == std::string_view::npos ? column_ : 1) + characters;
    line_bytes_ = (last_end == std::string_view::npos ? line_bytes_ : 0) + tail.size();
  }

  const std::string* file_;
  int line_ = 1;
  std::size_t column_ = 1;      // of the next character
  std::size_t line_bytes_ = 0;  // of the line so far
};

// Where a checked piece may end in bytes read so far (the input goes on):
// before a character whose bytes are not all there, and before a final CR
// (its LF may come next).
std::size_t safe_end(std::string_view bytes) {
  std::size_t end = bytes.size();
  std::size_t lead = end;
  while (lead > 0 && end - lead < 4 &&
         (static_cast<unsigned char>(bytes[lead - 1]) & 0xC0) == 0x80) {
    --lead;
  }
  if (lead > 0) {
    auto c = static_cast<unsigned char>(bytes[lead - 1]);
    std::size_t length = c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : c >= 0xC0 ? 2 : 1;
    if (end - (lead - 1) < length) end = lead - 1;
  }
  if (end > 0 && bytes[end - 1] == '\r') --end;
  return end;
}

// A file read in chunks: only the bytes from the record being read on are
// held (a record longer than a chunk grows the buffer to hold it).
class ChunkedText final : public TextWindow {
 public:
  ChunkedText(const detail::ByteSource& source, const std::string& file,
              std::size_t chunk_bytes)
      : source_(source),
        file_(file),
        chunk_(std::max<std::size_t>(chunk_bytes, 1)),
        checker_(file) {
    fill();
  }

  [[nodiscard]] std::string_view text() const override {
    if (!bom_checked_) return {};  // not scanned before the mark is known
    return visible();
  }
  [[nodiscard]] bool complete() const override {
    return eof_ && checked_ == buffer_.size();
  }
  void advance(std::size_t consumed) override {
    begin_ += consumed;
    fill();
  }
  [[nodiscard]] bool can_rewind() const override { return bool(source_.rewind); }
  void rewind() override {
    source_.rewind();
    buffer_.clear();
    begin_ = checked_ = 0;
    total_ = 0;
    eof_ = false;
    bom_checked_ = false;
    text_failed_ = false;
    checker_ = TextChecker(file_);
    fill();
  }
  [[nodiscard]] std::size_t size_hint() const override { return source_.size_hint; }
  void check_rest() override {
    if (text_failed_) return;  // that error is the one
    while (!complete()) advance(text().size());
  }

 private:
  // Keeps the bytes from begin_ on and reads at least a chunk more (as much
  // again as is kept, for a long record: it is scanned again from its start
  // each time, so a record of n bytes costs O(n) to read).
  void fill() {
    buffer_.erase(0, begin_);
    checked_ -= begin_;
    begin_ = 0;
    std::size_t want = buffer_.size() + std::max(chunk_, buffer_.size());
    while (!eof_ && buffer_.size() < want) {
      std::size_t have = buffer_.size();
      buffer_.resize(want);
      std::size_t n = source_.read(buffer_.data() + have, want - have);
      buffer_.resize(have + n);
      total_ += n;
      if (total_ > input_limit()) throw_input_too_large(file_);
      if (n == 0) eof_ = true;
    }
    std::size_t end =
        eof_ ? buffer_.size()
             : checked_ + safe_end(std::string_view(buffer_).substr(checked_));
    try {
      checker_.check(std::string_view(buffer_).substr(checked_, end - checked_));
    } catch (const InputError&) {
      text_failed_ = true;
      throw;
    }
    checked_ = end;
    skip_bom();
  }

  [[nodiscard]] std::string_view visible() const {
    return std::string_view(buffer_).substr(begin_, checked_ - begin_);
  }

  // A byte-order mark is checked as text, then not scanned.
  void skip_bom() {
    if (bom_checked_) return;
    constexpr std::string_view kBom = "\xEF\xBB\xBF";
    std::string_view head = visible();
    if (head.size() < kBom.size() && !complete()) return;  // decided with more bytes
    bom_checked_ = true;
    if (head.starts_with(kBom)) begin_ += kBom.size();
  }

  const detail::ByteSource& source_;
  const std::string& file_;
  std::size_t chunk_;
  TextChecker checker_;
  std::string buffer_;
  std::size_t begin_ = 0;    // the first byte still needed
  std::size_t checked_ = 0;  // the end of the checked bytes
  std::uint64_t total_ = 0;  // bytes read
  bool eof_ = false;
  bool bom_checked_ = false;
  bool text_failed_ = false;
};

// --- rows to steps -----------------------------------------------------------

// What a column is read for.
enum class Role : std::uint8_t {
  ignored,
  case_id,
  activity,
  timestamp,
  amount,
  actor,
  behavior,
  exact_amount,  // precon:amount, an amount's exact text beside its float
  arguments,     // precon:arguments, a step's arguments (docs/formats.md)
  state          // precon:state, the state recorded before the step
};
constexpr std::size_t kRoles = 10;

// An event once its row is read: its text is gone. 20 bytes (an Instant
// would align it to 24): what a log whose rows must be sorted keeps a row.
struct Row {
  std::uint32_t case_index;
  std::uint32_t step;  // a distinct (activity, amount) of the file: a RawStep
  std::uint32_t seconds_low;
  std::uint32_t seconds_high;
  std::int32_t nanos;

  Row(std::uint32_t c, std::uint32_t s, const Instant& time)
      : case_index(c),
        step(s),
        seconds_low(static_cast<std::uint32_t>(static_cast<std::uint64_t>(time.seconds))),
        seconds_high(
            static_cast<std::uint32_t>(static_cast<std::uint64_t>(time.seconds) >> 32)),
        nanos(time.nanos) {}
  [[nodiscard]] std::int64_t seconds() const {
    return static_cast<std::int64_t>(std::uint64_t{seconds_high} << 32 | seconds_low);
  }
};
static_assert(sizeof(Row) == 20);

// An event of the case being gathered (its case is the current one), in 16
// bytes: sorted by its time.
struct CaseRow {
  std::int64_t seconds;
  std::int32_t nanos;
  std::uint32_t step;
};

bool earlier(const CaseRow& a, const CaseRow& b) {
  return a.seconds != b.seconds ? a.seconds < b.seconds : a.nanos < b.nanos;
}

// Rows in blocks: a large log's rows are never copied to grow them. A block
// is reserved, not written, until rows fill it (on huge pages: written once,
// a block would otherwise cost a page fault every 4 KB).
class RowStore {
 public:
  void push_back(const Row& row) {
    if (size_ % kBlock == 0) {
      blocks_.emplace_back();
      detail::reserve_on_huge_pages(blocks_.back(), kBlock);
    }
    blocks_.back().push_back(row);
    ++size_;
  }
  [[nodiscard]] const Row& operator[](std::size_t i) const {
    return blocks_[i / kBlock][i % kBlock];
  }
  [[nodiscard]] std::size_t size() const { return size_; }

 private:
  static constexpr std::size_t kBlock = std::size_t{1} << 19;  // 12 MiB
  std::vector<std::vector<Row>> blocks_;
  std::size_t size_ = 0;
};

// An activity as the rows name it: its name, and its behavior ID when a
// precon:behavior column gives one (else the ID is made from the name).
struct RawActivity {
  std::string name;
  std::string id;
};

// A distinct step of the file, made a symbol once its case is emitted: the
// catalogue then lists behaviors in the order the sorted rows first use
// them, so unsorted rows give the model sorted rows give.
struct RawStep {
  std::uint32_t activity;  // into the activities
  Amount amount;
  Location where;  // its first row
  // A row with arguments or a state is a RawStep of its own, with them
  // here (into the reader's row_parameters_): its symbol is its activity's
  // and amount's, as any step's. kNone (all ones) for the others.
  std::uint32_t parameters = 0xFFFFFFFFu;
};

// A row's precon:arguments and precon:state, read.
struct RowParameters {
  std::vector<Argument> arguments;
  std::vector<ObjectState> state;
  Location state_at;
};

struct RawStepKey {
  std::uint32_t activity;
  std::int64_t num;
  std::int64_t den;
  friend bool operator==(const RawStepKey&, const RawStepKey&) = default;
};
struct RawStepHash {
  std::size_t operator()(const RawStepKey& k) const noexcept {
    std::uint64_t h = k.activity;
    h = h * 0x9e3779b97f4a7c15ULL ^ static_cast<std::uint64_t>(k.num);
    h = h * 0x9e3779b97f4a7c15ULL ^ static_cast<std::uint64_t>(k.den);
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

struct Columns {
  std::vector<Role> roles;  // by column
  std::size_t count = 0;
};

// How rows become the log: as they come, case by case, while the cases come
// grouped and in order; else kept (20 bytes a row) and sorted at the end.
enum class Mode : std::uint8_t { grouped, kept };

class CsvLogReader {
 public:
  CsvLogReader(TextWindow& input, const std::string& file, const LogReadOptions& options,
               Mode mode)
      : input_(input),
        file_(file),
        options_(options),
        mode_(mode),
        scanner_(input.text(), file, !input.complete()),
        builder_(out_) {
    out_.header.source = file;
  }

  // The log; nullopt when the rows turned out not to be grouped by case in
  // order (grouped mode only): then read again, keeping the rows.
  std::optional<LoggedTask> read() {
    read_header();
    has_time_ = has(Role::timestamp);
    has_behavior_ = has(Role::behavior);
    has_exact_amount_ = has(Role::exact_amount);
    has_parameters_ = has(Role::arguments) || has(Role::state);
    while (true) {
      if (scanner_.at_end()) {
        if (input_.complete()) break;
        read_more();
        continue;
      }
      std::size_t start = scanner_.position();
      int line = scanner_.line();
      if (scanner_.skip_blank_line()) {  // a blank line is no row
        if (scanner_.starved()) read_more(start, line);
        continue;
      }
      std::size_t fields = scan_row();
      if (scanner_.starved()) {
        read_more(start, line);
        continue;
      }
      if (!add_row(fields, line)) return std::nullopt;
    }
    if (events_ == 0) {
      throw InputError("no events: expected rows after the header line",
                       Location{file_, 2, 1});
    }
    if (mode_ == Mode::grouped) {
      emit_case();
    } else {
      emit_kept();
    }
    if (emit_error_) throw *emit_error_;
    validate_parameters(out_);
    return std::move(out_);
  }

 private:
  [[nodiscard]] bool has(Role role) const {
    return std::find(columns_.roles.begin(), columns_.roles.end(), role) !=
           columns_.roles.end();
  }
  [[nodiscard]] const Field& get(Role role) const {
    return fields_[static_cast<std::size_t>(role)];
  }

  // The scanner's window is spent: on from `start` (the record that starved,
  // at `line`), with more of the input.
  void read_more(std::size_t start, int line) {
    input_.advance(start);
    scanner_.rewind_to_record(input_.text(), !input_.complete(), line);
  }
  void read_more() { read_more(scanner_.position(), scanner_.line()); }

  void read_header() {
    static const std::string exact_amount_column = detail::kExactAmountKey;
    static const std::string arguments_column = detail::kArgumentsKey;
    static const std::string state_column = detail::kStateKey;
    struct Wanted {
      Role role;
      const std::string* name;
      std::optional<LogOption> option;  // none: the column is optional
    };
    const std::vector<Wanted> wanted = {
        {Role::case_id, &options_.case_column, LogOption::case_column},
        {Role::activity, &options_.activity_column, LogOption::activity_column},
        {Role::timestamp, &options_.timestamp_column, LogOption::timestamp_column},
        {Role::amount, &options_.amount_column, LogOption::amount_column},
        {Role::actor, &options_.actor_column, LogOption::actor_column},
        {Role::behavior, &options_.behavior_column, std::nullopt},
        {Role::exact_amount, &exact_amount_column, std::nullopt},
        {Role::arguments, &arguments_column, std::nullopt},
        {Role::state, &state_column, std::nullopt},
    };
    while (!input_.complete() && input_.text().empty()) read_more();
    if (scanner_.at_end())
      throw InputError("empty CSV file: expected a header line naming the columns",
                       Location{file_, 1, 1});
    std::vector<std::string> names;
    while (true) {
      names.clear();
      Field field;
      bool last = false;
      while (!last) {
        last = scanner_.next(field, scratch_[0]);
        names.emplace_back(field.text);
      }
      if (!scanner_.starved()) break;
      read_more(0, 1);
    }
    columns_.count = names.size();
    columns_.roles.assign(names.size(), Role::ignored);
    for (const auto& w : wanted) {
      if (w.name->empty()) continue;
      auto it = std::find(names.begin(), names.end(), *w.name);
      bool optional =
          (w.role == Role::timestamp && *w.name == LogReadOptions{}.timestamp_column) ||
          w.role == Role::behavior || w.role == Role::exact_amount ||
          w.role == Role::arguments || w.role == Role::state;
      if (it == names.end()) {
        if (optional) continue;  // no timestamp column: the rows' order
        std::vector<std::string> shown;
        for (const auto& n : names) shown.push_back("'" + printable(n) + "'");
        throw InputError("no column '" + printable(*w.name) + "' in the header (it has " +
                             join(shown, ", ") + "): name the column with ",
                         field_of(*w.option), "", Location{file_, 1, 1});
      }
      columns_.roles[static_cast<std::size_t>(it - names.begin())] = w.role;
    }
  }

  // Scans one record's fields (the ones with a role into fields_); how many.
  std::size_t scan_row() {
    std::size_t column = 0;
    bool last = false;
    while (!last) {
      Role role = column < columns_.count ? columns_.roles[column] : Role::ignored;
      auto r = static_cast<std::size_t>(role);
      last = scanner_.next(role == Role::ignored ? ignored_ : fields_[r],
                           role == Role::ignored ? ignored_scratch_ : scratch_[r]);
      ++column;
    }
    return column;
  }

  // Reads the row just scanned; false when it breaks grouped mode's order.
  bool add_row(std::size_t fields, int line) {
    if (fields != columns_.count) {
      throw InputError("this row has " + std::to_string(fields) + " fields, the header " +
                           std::to_string(columns_.count),
                       Location{file_, line, 1});
    }
    const Field& case_field = get(Role::case_id);
    if (case_field.text.empty()) {
      throw InputError("empty case ID: expected the demonstration this event is in",
                       Location{file_, case_field.line, case_field.column});
    }
    std::uint32_t step = step_of_row();
    if (has_parameters_) step = with_parameters(step);
    Instant time = has_time_ ? time_of_row() : Instant{};
    ++events_;
    if (mode_ == Mode::kept) {
      rows_.push_back(Row(kept_case(case_field.text, line), step, time));
      return true;
    }
    if (case_rows_.empty() || case_field.text != case_name_) {
      if (!case_rows_.empty()) {
        if (!case_before(case_name_, case_field.text)) return false;
        emit_case();
      }
      case_name_.assign(case_field.text);
      case_line_ = line;
    }
    case_rows_.push_back(CaseRow{time.seconds, time.nanos, step});
    return true;
  }

  std::uint32_t kept_case(std::string_view name, int line) {
    if (const std::uint32_t* known = case_table_.find(name)) return *known;
    auto index = static_cast<std::uint32_t>(case_ids_.size());
    case_ids_.emplace_back(name);
    case_lines_.push_back(line);
    case_table_.insert(name, index);
    return index;
  }

  // The text an activity is looked up by: its name, or with a behavior ID,
  // the ID, NUL, the name (no text has a NUL: never a name alone).
  std::string_view activity_key(const Field& activity, const Field* behavior) {
    if (behavior == nullptr) return activity.text;
    key_.assign(behavior->text);
    key_ += '\0';
    key_.append(activity.text);
    return key_;
  }

  std::uint32_t step_of_row() {
    const Field& activity = get(Role::activity);
    const Field* behavior = nullptr;
    if (has_behavior_ && !get(Role::behavior).text.empty())
      behavior = &get(Role::behavior);
    std::string_view key = activity_key(activity, behavior);
    // The step of amount 1 of each activity is found by its text alone.
    const std::uint32_t* unit_step = activity_table_.find(key);
    std::uint32_t step = 0;
    if (unit_step == nullptr) {
      Location at{file_, activity.line, activity.column};
      if (activity.text.empty())
        throw InputError("empty activity name: expected a name for each event", at);
      if (behavior != nullptr) {
        at = Location{file_, behavior->line, behavior->column};
        try {
          check_behavior_attribute(behavior->text);
        } catch (const InputError& e) {
          throw InputError(e.message(), at);
        }
      }
      auto a = static_cast<std::uint32_t>(activities_.size());
      activities_.push_back(RawActivity{std::string(activity.text),
                                        behavior ? std::string(behavior->text) : ""});
      step = static_cast<std::uint32_t>(steps_.size());
      steps_.push_back(RawStep{a, Amount(1), at});
      step_ids_.emplace(RawStepKey{a, 1, 1}, step);
      activity_table_.insert(key, step);
      unit_step = &step;
    }
    step = *unit_step;
    if (options_.amount_column.empty()) return step;
    // An amount a float cannot hold (1/3) has its exact text beside it
    // (docs/formats.md, "Event logs"): that one is the amount.
    const Field& amount_field = has_exact_amount_ && !get(Role::exact_amount).text.empty()
                                    ? get(Role::exact_amount)
                                    : get(Role::amount);
    if (amount_field.text == "1") return step;
    auto amount = Amount::parse(amount_field.text);
    if (!amount) {
      throw InputError("expected an amount (2, 0.5 or 1/4), got '" +
                           printable(amount_field.text) + "'",
                       Location{file_, amount_field.line, amount_field.column});
    }
    if (*amount == Amount(1)) return step;
    std::uint32_t a = steps_[step].activity;
    auto [it, added] = step_ids_.try_emplace(RawStepKey{a, amount->num(), amount->den()},
                                             static_cast<std::uint32_t>(steps_.size()));
    if (added) {
      steps_.push_back(
          RawStep{a, *amount, Location{file_, amount_field.line, amount_field.column}});
    }
    return it->second;
  }

  // The row's step, a RawStep of its own when the row has arguments or a state.
  std::uint32_t with_parameters(std::uint32_t step) {
    const Field* arguments = has(Role::arguments) ? &get(Role::arguments) : nullptr;
    const Field* state = has(Role::state) ? &get(Role::state) : nullptr;
    const bool any = (arguments != nullptr && !arguments->text.empty()) ||
                     (state != nullptr && !state->text.empty());
    if (!any) return step;
    RowParameters read;
    if (arguments != nullptr && !arguments->text.empty())
      read.arguments = parse_arguments(arguments->text,
                                       Location{file_, arguments->line, arguments->column});
    if (state != nullptr && !state->text.empty()) {
      read.state_at = Location{file_, state->line, state->column};
      read.state = parse_state(state->text, read.state_at);
    }
    RawStep own = steps_[step];
    own.parameters = static_cast<std::uint32_t>(row_parameters_.size());
    row_parameters_.push_back(std::move(read));
    steps_.push_back(own);
    return static_cast<std::uint32_t>(steps_.size() - 1);
  }

  // The case's rows' arguments and states into the task's parameters.
  void keep_parameters() {
    const std::size_t d = out_.log.demonstration_count();
    LogParameters::DemonstrationStates states{d, {}};
    for (std::size_t i = 0; i < case_rows_.size(); ++i) {
      const std::uint32_t p = steps_[case_rows_[i].step].parameters;
      if (p == kNone) continue;
      RowParameters& row = row_parameters_[p];
      if (!row.arguments.empty())
        out_.parameters.arguments.push_back({d, i, std::move(row.arguments)});
      if (!row.state.empty())
        states.states.push_back(StepState{i, std::move(row.state), row.state_at});
    }
    if (!states.states.empty()) out_.parameters.states.push_back(std::move(states));
  }

  Instant time_of_row() const {
    const Field& t = get(Role::timestamp);
    auto parsed = detail::parse_iso8601(t.text);
    if (!parsed) {
      throw InputError(
          "expected an ISO 8601 timestamp (2024-03-01T10:15:30Z, "
          "2024-03-01 10:15:30+01:00), got '" +
              printable(t.text) + "'",
          Location{file_, t.line, t.column});
    }
    return *parsed;
  }

  std::uint32_t symbol_of(std::uint32_t step) {
    if (symbols_.size() < steps_.size()) symbols_.resize(steps_.size(), kNone);
    std::uint32_t& symbol = symbols_[step];
    if (symbol == kNone) {
      const RawStep& raw = steps_[step];
      const RawActivity& activity = activities_[raw.activity];
      symbol = activity.id.empty()
                   ? builder_.symbol(activity.name, raw.amount, raw.where)
                   : builder_.symbol(activity.name, activity.id, raw.amount, raw.where);
    }
    return symbol;
  }

  // The gathered case into the log, its rows by time (stably).
  // An error in a step's behavior (two names for one ID, amount 0) waits
  // for the rows' end: an error in a row comes first wherever it is, as when
  // all rows are read before any is emitted.
  void emit_case() {
    if (!emit_error_) {
      if (has_time_ && !std::is_sorted(case_rows_.begin(), case_rows_.end(), earlier))
        std::stable_sort(case_rows_.begin(), case_rows_.end(), earlier);
      try {
        for (const CaseRow& row : case_rows_) out_.log.push(symbol_of(row.step));
        if (has_parameters_) keep_parameters();
        out_.log.end_demonstration(case_line_, case_name_);
        if (options_.keep_cases) out_.log.add_case(LoggedCase{0, case_name_});
      } catch (const InputError& e) {
        emit_error_ = e;
      }
    }
    case_rows_.clear();
  }

  // The kept rows into the log: cases in their order, each gathered (a
  // counting sort: the rows of a case keep the file's order) and emitted as
  // a grouped case is.
  void emit_kept() {
    std::vector<std::uint32_t> order(case_ids_.size());
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
      return case_before(case_ids_[a], case_ids_[b]);
    });
    std::vector<std::size_t> start(case_ids_.size() + 1, 0);
    for (std::size_t i = 0; i < rows_.size(); ++i) ++start[rows_[i].case_index + 1];
    for (std::size_t c = 0; c < case_ids_.size(); ++c) start[c + 1] += start[c];
    std::vector<std::uint32_t> by_case(rows_.size());
    {
      std::vector<std::size_t> next(start.begin(), start.end() - 1);
      for (std::size_t i = 0; i < rows_.size(); ++i)
        by_case[next[rows_[i].case_index]++] = static_cast<std::uint32_t>(i);
    }
    out_.log.reserve_steps(rows_.size(), case_ids_.size());
    for (std::uint32_t c : order) {
      case_rows_.clear();
      for (std::size_t i = start[c]; i < start[c + 1]; ++i) {
        const Row& row = rows_[by_case[i]];
        case_rows_.push_back(CaseRow{row.seconds(), row.nanos, row.step});
      }
      case_line_ = case_lines_[c];
      case_name_ = case_ids_[c];
      emit_case();
    }
  }

  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;

  TextWindow& input_;
  const std::string& file_;
  const LogReadOptions& options_;
  Mode mode_;
  CsvScanner scanner_;
  LoggedTask out_;
  detail::LogBuilder builder_;
  Columns columns_;
  bool has_time_ = false;
  bool has_behavior_ = false;
  bool has_exact_amount_ = false;
  bool has_parameters_ = false;  // a precon:arguments or precon:state column
  std::vector<RowParameters> row_parameters_;

  std::array<std::string, kRoles> scratch_;
  std::string ignored_scratch_;
  std::array<Field, kRoles> fields_;
  Field ignored_;
  std::string key_;

  detail::StepTextTable activity_table_;  // activity key -> its step of amount 1
  std::vector<RawActivity> activities_;
  std::vector<RawStep> steps_;
  std::unordered_map<RawStepKey, std::uint32_t, RawStepHash> step_ids_;
  std::vector<std::uint32_t> symbols_;  // by step, kNone until emitted
  std::size_t events_ = 0;
  std::optional<InputError> emit_error_;

  // Grouped mode: the case being gathered.
  std::string case_name_;
  int case_line_ = 0;
  std::vector<CaseRow> case_rows_;

  // Kept mode: every row, and the cases.
  RowStore rows_;
  detail::StepTextTable case_table_;
  std::vector<std::string> case_ids_;
  std::vector<int> case_lines_;
};

// Grouped as long as the rows allow, when the input can be read again; else
// (or once they do not) keeping the rows.
LoggedTask read_csv(TextWindow& input, const std::string& file,
                    const LogReadOptions& options) {
  Mode mode = input.can_rewind() ? Mode::grouped : Mode::kept;
  while (true) {
    std::optional<LoggedTask> out;
    try {
      out = CsvLogReader(input, file, options, mode).read();
    } catch (const InputError&) {
      input.check_rest();
      throw;
    }
    if (out) return std::move(*out);
    input.rewind();
    mode = Mode::kept;
  }
}

}  // namespace

LoggedTask parse_csv_log(std::string_view text, const std::string& file,
                         const LogReadOptions& options) {
  WholeText input(text, file);
  return read_csv(input, file, options);
}

namespace detail {

LoggedTask read_csv_log(const ByteSource& source, const std::string& file,
                        const LogReadOptions& options, std::size_t chunk_bytes) {
  ChunkedText input(source, file, chunk_bytes);
  return read_csv(input, file, options);
}

}  // namespace detail

LoggedTask read_csv_log_file(const std::string& path, const LogReadOptions& options) {
  InputFile file(path);
  const std::string& name = file.name();
  int fd = file.fd();
  detail::ByteSource source;
  source.read = [&](char* data, std::size_t size) -> std::size_t {
    while (true) {
      ssize_t n = ::read(fd, data, size);
      if (n >= 0) return static_cast<std::size_t>(n);
      if (errno != EINTR) throw SystemError(name, "cannot read file", errno);
    }
  };
  // A regular file can be read again: its rows are kept only when they
  // turn out not to be grouped by case in order.
  if (file.regular() && ::lseek(fd, 0, SEEK_CUR) == 0) {
    source.rewind = [&] {
      if (::lseek(fd, 0, SEEK_SET) != 0)
        throw SystemError(name, "cannot read file", errno);
    };
    source.size_hint = static_cast<std::size_t>(file.size());
  }
  return detail::read_csv_log(source, name, options);
}

}  // namespace precon
