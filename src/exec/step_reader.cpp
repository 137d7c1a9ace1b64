#include "exec/step_reader.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <optional>
#include <utility>

#include "precon/learn/model.hpp"
#include "precon/task/task.hpp"
#include "precon/util/error.hpp"
#include "task/step_reading.hpp"

namespace precon::detail {
namespace {

bool is_step_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// The bytes of `word` that are ' ', '\t' or '\r': the lowest set bit is the
// first of them (a borrow only marks bytes above a true match).
std::uint64_t blank_bytes(std::uint64_t word) {
  constexpr std::uint64_t kOnes = 0x0101010101010101ULL;
  constexpr std::uint64_t kHighs = 0x8080808080808080ULL;
  auto zeros = [](std::uint64_t x) { return (x - kOnes) & ~x & kHighs; };
  return zeros(word ^ (kOnes * ' ')) | zeros(word ^ (kOnes * '\t')) |
         zeros(word ^ (kOnes * '\r'));
}

// The offset of the first blank among the 16 bytes of `a` then `b`; 16 when
// there is none.
std::size_t first_blank(std::uint64_t a, std::uint64_t b) {
  if (std::uint64_t m = blank_bytes(a); m != 0)
    return static_cast<std::size_t>(std::countr_zero(m)) / 8;
  if (std::uint64_t m = blank_bytes(b); m != 0)
    return 8 + static_cast<std::size_t>(std::countr_zero(m)) / 8;
  return 16;
}

// Where the text from `pos` to the next blank ends. Sixteen bytes at a time
// (a branch per byte would be mispredicted at the end of every step) where
// the line has them, or has kLineSlack readable bytes after it (`padded`);
// byte by byte near the end of any other line.
std::size_t text_end(std::string_view line, std::size_t pos, bool padded) {
  if constexpr (std::endian::native == std::endian::little) {
    while (pos < line.size() && (padded || line.size() - pos >= 16)) {
      std::uint64_t a = 0;
      std::uint64_t b = 0;
      std::memcpy(&a, line.data() + pos, 8);
      std::memcpy(&b, line.data() + pos + 8, 8);
      if (std::size_t blank = first_blank(a, b); blank < 16)
        return std::min(pos + blank, line.size());
      pos += 16;
    }
    if (pos >= line.size()) return line.size();
  }
  while (pos < line.size() && !is_step_blank(line[pos])) ++pos;
  return pos;
}

}  // namespace

LocatingStepReader::LocatingStepReader(std::string name, const Checker& checker,
                                       Note note)
    : name_(std::move(name)), checker_(checker), note_(std::move(note)) {}

void LocatingStepReader::check_catalogue(const Step& step, std::size_t number) {
  std::optional<std::string> said = validate_step(checker_.model().header(), step);
  if (!said || !note_ || noted_.size() > kMaxNotes) return;
  std::string text = format_step(step.behavior, step.amount);
  if (std::find(noted_.begin(), noted_.end(), text) != noted_.end()) return;
  noted_.push_back(std::move(text));
  if (noted_.size() > kMaxNotes) {
    note_(name_ + ": more amounts the demonstrations never did; not noted each");
    return;
  }
  note_(Location{name_, static_cast<int>(number), step.where.column}.to_string() + ": " +
        *said);
}

void LocatingStepReader::read(std::string_view line, std::size_t number,
                              std::vector<LocatedStep>& steps, bool padded) {
  steps.clear();
  uncommon_.clear();
  for (std::size_t pos = 0;;) {
    while (pos < line.size() && is_step_blank(line[pos])) ++pos;
    if (pos == line.size()) break;
    std::uint32_t known = read_one(line, number, pos, padded);
    if (known != kUncommon) {
      steps.push_back(known_[known]);
    } else {
      const Step& step = uncommon_.back();
      steps.push_back(LocatedStep{&step, checker_.locate(step.behavior)});
    }
  }
}

void LocatingStepReader::validate(std::string_view line, std::size_t number,
                                  bool padded) {
  uncommon_.clear();
  for (std::size_t pos = 0;;) {
    while (pos < line.size() && is_step_blank(line[pos])) ++pos;
    if (pos == line.size()) return;
    (void)read_one(line, number, pos, padded);
  }
}

std::uint32_t LocatingStepReader::read_one(std::string_view line, std::size_t number,
                                           std::size_t& pos, bool padded) {
  // The text up to the next blank, unless a '(' follows after blanks
  // ("St (1/4)" is one step): a text known to be a whole plain step. From a
  // padded line, its first 16 bytes are loaded once, for its end and its key.
  std::size_t end = 0;
  std::optional<StepTextTable::Key> key;
  if (std::endian::native == std::endian::little && padded) {
    std::uint64_t a = 0;
    std::uint64_t b = 0;
    std::memcpy(&a, line.data() + pos, 8);
    std::memcpy(&b, line.data() + pos + 8, 8);
    const std::size_t blank = first_blank(a, b);
    end = std::min(blank < 16 ? pos + blank : text_end(line, pos + 16, padded),
                   line.size());
    if (end - pos <= StepTextTable::kInline)
      key = StepTextTable::key_of_words(a, b, end - pos);
  } else {
    end = text_end(line, pos, padded);
  }
  std::size_t after = end;
  while (after < line.size() && is_step_blank(line[after])) ++after;
  const bool whole = after == line.size() || line[after] != '(';
  const std::string_view text = line.substr(pos, end - pos);
  if (whole) {
    if (const std::uint32_t* known =
            key ? by_text_.find(text, *key) : by_text_.find(text)) {
      pos = after;  // the blanks after it are skipped anyway
      return *known;
    }
  }
  const bool plain = whole && plain_step_end(line, pos) == end;
  // Without the file's name, which every step would copy; an error gets it
  // back.
  const Location at{"", static_cast<int>(number), 1};
  Step step;
  try {
    read_step(line, pos, at, step);
    check_catalogue(step, number);
  } catch (const InputError& e) {
    Location where = e.where();
    where.file = name_;
    throw InputError(e.message(), where);
  }
  step.where = Location{};
  if (!plain || known_.size() >= kMaxKnown) {
    uncommon_.push_back(std::move(step));
    return kUncommon;
  }
  steps_.push_back(std::move(step));
  known_.push_back(LocatedStep{&steps_.back(), checker_.locate(steps_.back().behavior)});
  auto index = static_cast<std::uint32_t>(known_.size() - 1);
  by_text_.insert(text, index);
  return index;
}

}  // namespace precon::detail
