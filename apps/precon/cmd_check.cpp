// precon check TASK|MODEL "STEPS": is a sequence (or a prefix of one)
// consistent with what was learned? --file checks one sequence per line,
// streaming: one line at a time from the file to the output, in the memory
// of the longest line whatever the number of lines.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <iostream>
#include <optional>

#include "apps/precon/cli_common.hpp"
#include "apps/precon/cli_warnings.hpp"
#include "apps/precon/constraints_cli.hpp"
#include "apps/precon/log_options.hpp"
#include "precon/exec/check.hpp"
#include "precon/exec/learned_task.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/present/check_output.hpp"
#include "precon/task/event_log.hpp"  // detail::plain_step_end
#include "precon/util/error.hpp"
#include "util/files.hpp"

namespace precon::cli {
namespace {

struct CheckOptions {
  LogInput log;
  std::string source;
  std::string steps;
  std::string file;
  Mode mode = Mode::imitate;
  Format format = Format::text;
  ConstraintOptions constraints;
};

constexpr std::size_t kChunk = std::size_t{1} << 16;
// Readable bytes past the end of every line a LineReader gives: the step
// parser reads a step's text a word at a time, up to 16 bytes from its start.
constexpr std::size_t kSlack = 16;

// The lines of a descriptor, read a chunk at a time: a line is a view that
// lasts until the next call, with kSlack readable bytes after it. With a
// `copy_to` descriptor, every byte read is also written there (the spool of
// a stream that is read twice).
class LineReader {
 public:
  LineReader(int fd, std::string name, int copy_to = -1)
      : fd_(fd), name_(std::move(name)), copy_to_(copy_to) {}

  // The next line without its '\n', numbered from 1; false at the end. As
  // every reader of precon's (docs/robustness.md): a byte-order mark before
  // the first line is skipped, and a '\r' not followed by '\n' ends a line
  // (old Mac files); the '\r' of "\r\n" stays, as a blank the parser skips.
  bool next(std::string_view& line) {
    for (;;) {
      if (number_ == 0 && !skip_byte_order_mark()) {
        fill();
        continue;
      }
      // Past what an earlier call scanned: a long line is scanned once.
      std::size_t from = std::max(begin_, scanned_);
      const char* base = buffer_.data();
      const void* newline = std::memchr(base + from, '\n', end_ - from);
      std::size_t until =
          newline != nullptr
              ? static_cast<std::size_t>(static_cast<const char*>(newline) - base)
              : end_;
      if (const void* cr = std::memchr(base + from, '\r', until - from)) {
        auto end = static_cast<std::size_t>(static_cast<const char*>(cr) - base);
        if (end + 1 < end_ || eof_) {
          if (end + 1 == end_ || base[end + 1] != '\n') return give(line, end);
        } else {
          fill();  // is it "\r\n"? the next byte says
          continue;
        }
      }
      if (newline != nullptr) return give(line, until);
      scanned_ = end_;
      if (eof_) {
        if (begin_ >= end_) return false;
        line = std::string_view(base + begin_, end_ - begin_);  // the last, without '\n'
        begin_ = end_;
        ++number_;
        return true;
      }
      fill();
    }
  }
  [[nodiscard]] std::size_t number() const { return number_; }

 private:
  // The line [begin_, end), ended by the byte at `end`.
  bool give(std::string_view& line, std::size_t end) {
    line = std::string_view(buffer_.data() + begin_, end - begin_);
    begin_ = end + 1;
    ++number_;
    return true;
  }

  // False while too few bytes are read to tell whether the input starts
  // with a byte-order mark.
  bool skip_byte_order_mark() {
    if (bom_checked_) return true;
    if (end_ - begin_ < 3 && !eof_) return false;
    bom_checked_ = true;
    if (end_ - begin_ >= 3 &&
        std::memcmp(buffer_.data() + begin_, "\xEF\xBB\xBF", 3) == 0)
      begin_ += 3;
    return true;
  }

  // Reads the next chunk after the unfinished line, which moves to the
  // front. The buffer holds [0, end_) and at least kSlack bytes more.
  void fill() {
    std::size_t keep = end_ - begin_;
    if (keep != 0 && begin_ != 0)
      std::memmove(buffer_.data(), buffer_.data() + begin_, keep);
    scanned_ -= std::min(scanned_, begin_);
    begin_ = 0;
    end_ = keep;
    if (buffer_.size() < end_ + kChunk + kSlack) buffer_.resize(end_ + kChunk + kSlack);
    ssize_t n = 0;
    do {
      n = ::read(fd_, buffer_.data() + end_, kChunk);
    } while (n < 0 && errno == EINTR);
    if (n < 0) throw SystemError(name_, "cannot read file", errno);
    if (n == 0) {
      eof_ = true;
      return;
    }
    // Endless input (`yes | precon check M --file -`) ends here, not when
    // memory or the spool's disk is full.
    total_ += static_cast<std::uint64_t>(n);
    if (total_ > limit_) throw_input_too_large(name_);
    if (copy_to_ >= 0) {
      std::string_view read(buffer_.data() + end_, static_cast<std::size_t>(n));
      if (int error = write_all(copy_to_, read); error != 0)
        throw SystemError(name_, "cannot copy to a temporary file", error);
    }
    end_ += static_cast<std::size_t>(n);
  }

  int fd_;
  std::string name_;
  int copy_to_;
  std::string buffer_ = std::string(kSlack, '\0');
  std::size_t end_ = 0;      // the bytes read: [0, end_)
  std::size_t begin_ = 0;    // where the next line starts
  std::size_t scanned_ = 0;  // no '\n' in [begin_, scanned_)
  std::size_t number_ = 0;
  bool eof_ = false;
  bool bom_checked_ = false;
  std::uint64_t total_ = 0;  // bytes read, at most input_limit()
  std::uint64_t limit_ = input_limit();
};

// Standard output through a buffer, every write checked: a full disk or a
// closed pipe is an error (exit 2), not a silently short report.
class Output {
 public:
  Output() {
    std::cout.flush();  // anything written through emit() goes first
    buffer_.reserve(kChunk);
  }
  void write(std::string_view text) {
    buffer_.append(text);
    flush_if_full();
  }
  // To append to directly (then flush_if_full()).
  std::string& buffer() { return buffer_; }
  void flush_if_full() {
    if (buffer_.size() >= kChunk) flush();
  }
  void flush() {
    if (int error = write_all(STDOUT_FILENO, buffer_); error != 0)
      throw standard_output_error(error);
    buffer_.clear();
  }

 private:
  std::string buffer_;
};

// A sequence line: not blank, not a comment ('#').
bool is_sequence(std::string_view line) {
  auto first = line.find_first_not_of(" \t\r");
  return first != std::string_view::npos && line[first] != '#';
}

// Reads the steps of one line after another. A log repeats a few step
// texts ("b3(0.5)") millions of times, so each distinct one written the
// common way (detail::plain_step_end) is parsed and located in the model
// once, then found whole by its bytes; the rest goes through the full step
// reader, whose errors name the file, line and column.
class StepParser {
 public:
  StepParser(std::string name, const Checker& checker)
      : name_(std::move(name)), checker_(checker), slots_(kFirstSlots) {}

  // The steps of line `number` into `steps`, located; they last until the
  // next call. `line` is a LineReader's (kSlack readable bytes after it).
  void parse(std::string_view line, std::size_t number, std::vector<LocatedStep>& steps) {
    steps.clear();
    uncommon_.clear();
    for (std::size_t pos = 0;;) {
      while (pos < line.size() && is_blank(line[pos])) ++pos;
      if (pos == line.size()) break;
      std::uint32_t known = read(line, number, pos);
      if (known != kEmpty) {
        steps.push_back(known_[known]);
      } else {
        const Step& step = uncommon_.back();
        steps.push_back(LocatedStep{&step, checker_.locate(step.behavior)});
      }
    }
  }

  // Only whether the line parses (the error when it does not).
  void validate(std::string_view line, std::size_t number) {
    uncommon_.clear();
    for (std::size_t pos = 0;;) {
      while (pos < line.size() && is_blank(line[pos])) ++pos;
      if (pos == line.size()) return;
      (void)read(line, number, pos);
    }
  }

 private:
  // A text of up to 16 bytes as two words (its bytes, in order) and its
  // length.
  struct Key {
    std::uint64_t a = 0;
    std::uint64_t b = 0;
    std::size_t length = 0;
    friend bool operator==(const Key&, const Key&) = default;
  };
  struct Slot {
    Key key;
    std::uint32_t step = kEmpty;  // index into known_
  };
  static constexpr std::uint32_t kEmpty = 0xFFFFFFFFu;
  static constexpr std::size_t kInline = kSlack;
  // At most this many texts are known (half the slots), so that a file of
  // ever new amounts does not grow the memory with its length.
  static constexpr std::size_t kSlots = std::size_t{1} << 16;
  // The table starts small and doubles when half full: a log's hundred or
  // so distinct steps then sit in a few pages, not spread over 2 MB (a TLB
  // miss per step).
  static constexpr std::size_t kFirstSlots = std::size_t{1} << 10;

  static bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

  // The bytes of each word that are ' ', '\t' or '\r': the lowest set bit
  // is the first of them (a borrow only marks bytes above a true match).
  static std::uint64_t blanks(std::uint64_t word) {
    constexpr std::uint64_t kOnes = 0x0101010101010101ULL;
    constexpr std::uint64_t kHighs = 0x8080808080808080ULL;
    auto zeros = [](std::uint64_t x) { return (x - kOnes) & ~x & kHighs; };
    return zeros(word ^ (kOnes * ' ')) | zeros(word ^ (kOnes * '\t')) |
           zeros(word ^ (kOnes * '\r'));
  }

  static std::uint64_t low_bytes(std::size_t n) {
    return n >= 8 ? ~std::uint64_t{0} : (std::uint64_t{1} << (8 * n)) - 1;
  }

  // The text from `pos` to the next blank as a key, a word at a time (its
  // length more than kInline when it is longer). A branch per byte would be
  // mispredicted at the end of every step.
  static Key key_at(std::string_view line, std::size_t pos) {
    Key key;
    std::size_t left = line.size() - pos;
    if constexpr (std::endian::native == std::endian::little) {
      std::memcpy(&key.a, line.data() + pos, sizeof key.a);
      std::memcpy(&key.b, line.data() + pos + sizeof key.a, sizeof key.b);
      std::size_t length = kInline + 1;
      if (std::uint64_t m = blanks(key.a); m != 0) {
        length = static_cast<std::size_t>(std::countr_zero(m)) / 8;
      } else if (m = blanks(key.b); m != 0) {
        length = 8 + static_cast<std::size_t>(std::countr_zero(m)) / 8;
      }
      key.length = std::min(length, left);
      key.a &= low_bytes(key.length);
      key.b &= key.length > 8 ? low_bytes(key.length - 8) : 0;
    } else {
      std::size_t i = 0;
      for (; i < left && i <= kInline && !is_blank(line[pos + i]); ++i) {
        auto byte = std::uint64_t{static_cast<unsigned char>(line[pos + i])};
        if (i < 8) {
          key.a |= byte << (8 * i);
        } else if (i < kInline) {
          key.b |= byte << (8 * (i - 8));
        }
      }
      key.length = i;
    }
    return key;
  }

  // The slot of `key`, or the empty one where it goes.
  std::size_t slot_of(const Key& key) const {
    std::uint64_t h =
        (key.a * 0x9e3779b97f4a7c15ULL) ^ (key.b * 0xc2b2ae3d27d4eb4fULL) ^ key.length;
    const std::size_t mask = slots_.size() - 1;
    std::size_t slot = static_cast<std::size_t>(h >> 48) & mask;
    while (slots_[slot].step != kEmpty && !(slots_[slot].key == key))
      slot = (slot + 1) & mask;
    return slot;
  }

  // The step at `pos`, moving `pos` past it: its index in known_, or kEmpty
  // for one not kept there (then the back of uncommon_).
  std::uint32_t read(std::string_view line, std::size_t number, std::size_t& pos) {
    // The text up to the next blank, unless a '(' follows after blanks
    // ("St (1/4)" is one step): a text known to be a whole plain step.
    Key key = key_at(line, pos);
    std::size_t end = pos + key.length;
    if (key.length > kInline) {
      while (end < line.size() && !is_blank(line[end])) ++end;
      key.length = end - pos;
    }
    std::size_t after = end;
    while (after < line.size() && is_blank(line[after])) ++after;
    bool whole = key.length <= kInline && (after == line.size() || line[after] != '(');
    std::size_t slot = 0;
    if (whole) {
      slot = slot_of(key);
      if (slots_[slot].step != kEmpty) {
        pos = after;  // the blanks after it are skipped anyway
        return slots_[slot].step;
      }
    }
    bool plain = whole && detail::plain_step_end(line, pos) == end;
    // Without the file's name, which every step would copy; an error gets
    // it back.
    const Location at{"", static_cast<int>(number), 1};
    Step step;
    try {
      detail::read_step(line, pos, at, step);
    } catch (const InputError& e) {
      Location where = e.where();
      where.file = name_;
      throw InputError(e.message(), where);
    }
    step.where = Location{};
    if (!plain || 2 * steps_.size() >= kSlots) {
      uncommon_.push_back(std::move(step));
      return kEmpty;
    }
    steps_.push_back(std::move(step));
    known_.push_back(
        LocatedStep{&steps_.back(), checker_.locate(steps_.back().behavior)});
    auto index = static_cast<std::uint32_t>(known_.size() - 1);
    slots_[slot] = Slot{key, index};
    if (2 * known_.size() >= slots_.size() && slots_.size() < kSlots) grow();
    return index;
  }

  // Twice the slots, every known text moved to its place among them.
  void grow() {
    std::vector<Slot> old(slots_.size() * 2);
    old.swap(slots_);
    for (const Slot& s : old) {
      if (s.step != kEmpty) slots_[slot_of(s.key)] = s;
    }
  }

  std::string name_;
  const Checker& checker_;
  std::vector<Slot> slots_;         // open addressing: a plain step's text -> known_
  std::deque<Step> steps_;          // a deque: a step read stays where it is
  std::vector<LocatedStep> known_;  // steps_, each located once
  std::deque<Step> uncommon_;       // the line's steps not kept in steps_
};

// Every line parses (and is dropped): bad input fails before any output.
void validate(LineReader& lines, StepParser& parser) {
  for (std::string_view line; lines.next(line);) {
    if (is_sequence(line)) parser.validate(line, lines.number());
  }
}

// A file read twice: a regular file is, as it is; anything else (stdin, a
// pipe) is copied into an unnamed temporary file while it is validated.
class Input {
 public:
  Input(const std::string& path, StepParser& parser)
      : name_(path == "-" ? "<stdin>" : path),
        fd_(path == "-" ? FileDescriptor(STDIN_FILENO, /*owned=*/false)
                        : FileDescriptor(::open(path.c_str(), O_RDONLY | O_CLOEXEC))) {
    if (fd_.get() < 0) throw SystemError(path, "cannot open file", errno);
    struct stat info {};
    if (::fstat(fd_.get(), &info) != 0)
      throw SystemError(name_, "cannot read file", errno);
    if (S_ISDIR(info.st_mode))
      throw InputError("is a directory; expected a file", Location{name_, 0, 0});
    if (S_ISREG(info.st_mode)) {
      LineReader lines(fd_.get(), name_);
      validate(lines, parser);
      if (::lseek(fd_.get(), 0, SEEK_SET) != 0)
        throw SystemError(name_, "cannot read file", errno);
      return;
    }
    spool_ = std::make_unique<FileDescriptor>(make_spool());
    LineReader lines(fd_.get(), name_, spool_->get());
    validate(lines, parser);
    if (::lseek(spool_->get(), 0, SEEK_SET) != 0)
      throw SystemError(name_, "cannot read the temporary copy", errno);
  }

  [[nodiscard]] LineReader lines() const {
    return LineReader(spool_ ? spool_->get() : fd_.get(), name_);
  }
  [[nodiscard]] const std::string& name() const { return name_; }

 private:
  // A temporary file in $TMPDIR (or /tmp), removed from the folder at once:
  // nothing is left behind however the program ends.
  static int make_spool() {
    std::string path =
        (std::filesystem::temp_directory_path() / "precon-check-XXXXXX").string();
    int fd = ::mkstemp(path.data());
    if (fd < 0) throw SystemError(path, "cannot create a temporary file", errno);
    ::unlink(path.c_str());
    return fd;
  }

  std::string name_;
  FileDescriptor fd_;
  std::unique_ptr<FileDescriptor> spool_;
};

// --file: each line's report as it is checked. The JSON is byte for byte
// the dump(2) of the array of reports: "[]" when there are none.
void check_file(Checker& checker, const std::string& path, bool json) {
  StepParser parser(path == "-" ? "<stdin>" : path, checker);
  Input input(path, parser);
  LineReader lines = input.lines();
  Output out;
  std::vector<LocatedStep> steps;
  bool first = true;
  for (std::string_view line; lines.next(line);) {
    if (!is_sequence(line)) continue;
    parser.parse(line, lines.number(), steps);
    CheckReport report = checker.check(std::span<const LocatedStep>(steps));
    // Written straight into the output's buffer: the JSON as the dump(2)
    // of the array of the reports, each with its "line", would write it.
    std::string& text = out.buffer();
    if (json) {
      text += first ? "[\n  " : ",\n  ";
      append_check_json(text, report, lines.number(), 1);
    } else {
      text += "line ";
      std::array<char, 24> number{};
      text.append(
          number.data(),
          std::to_chars(number.data(), number.data() + number.size(), lines.number())
              .ptr);
      text += ": ";
      append_check_text(text, report);
    }
    out.flush_if_full();
    first = false;
  }
  if (json) out.write(first ? "[]\n" : "\n]\n");
  out.flush();
}

void run_check(const CheckOptions& opt) {
  if (opt.steps.empty() == opt.file.empty()) {
    throw InputError("check: give either STEPS or --file FILE (one of them)");
  }
  Mode mode = opt.mode;
  auto model = load(opt.source, opt.log);
  warn_if_nothing_learned("check", *model);
  const ConstraintOptions& options = opt.constraints;
  // Imitate mode follows the histories: the constraint model is not learned.
  LearnedTask task(model);
  Checker checker = task.checker(mode, options);
  if (!opt.file.empty()) {
    if (check_log_file(checker, opt.file, opt.log, opt.format == Format::json)) return;
    check_file(checker, opt.file, opt.format == Format::json);
    return;
  }
  CheckReport report = checker.check(parse_steps(opt.steps, Location{"STEPS", 1, 1}));
  emit(opt.format == Format::json ? check_json(report).dump(2) + "\n"
                                  : check_text(report) + names_legend(*model));
}

}  // namespace

void add_check_command(CLI::App& app) {
  auto opt = std::make_shared<CheckOptions>();
  CLI::App* cmd = app.add_subcommand(
      "check",
      "Check a sequence of steps (complete or in progress) against what was learned");
  add_source_option(*cmd, opt->source);
  add_log_options(*cmd, opt->log);
  cmd->add_option("STEPS", opt->steps, "The steps done so far, e.g. \"F(2) Sa(1) E(2)\"");
  cmd->add_option("--file", opt->file,
                  "Check every sequence in this file, one per line; '-' reads stdin");
  add_mode_option(
      *cmd, opt->mode,
      "imitate: against the demonstrated histories (Section 3.4); generalize: "
      "against the learned constraints (precedence, strict sequences, fixed "
      "positions, counts, amounts)");
  add_format_option(*cmd, opt->format, {Format::text, Format::json});
  add_constraint_options(*cmd, opt->constraints);
  cmd->callback([opt, cmd] {
    warn_if_constraint_flags_unused(*cmd, opt->mode);
    run_check(*opt);
  });
}

}  // namespace precon::cli
