#include "precon/task/demonstration.hpp"

#include "task/step_reading.hpp"
#include "util/ascii.hpp"
#include "util/strings.hpp"

namespace precon {
namespace {

using detail::is_id_char;
using detail::is_id_start;
using detail::is_space;

// Reads steps one at a time, tracking the column for error messages.
class StepReader {
 public:
  StepReader(std::string_view text, const Location& start, std::size_t pos = 0)
      : text_(text), start_(start), pos_(pos) {}

  [[nodiscard]] std::size_t position() const { return pos_; }

  [[nodiscard]] bool at_end() {
    skip_space();
    return pos_ >= text_.size();
  }

  Step read() {
    skip_space();
    Step step;
    step.where = here();
    std::size_t begin = pos_;
    if (pos_ >= text_.size() || !is_id_start(text_[pos_])) {
      fail(describe_unexpected("a behavior ID (a letter, then letters, digits or '_')"));
    }
    while (pos_ < text_.size() && is_id_char(text_[pos_])) ++pos_;
    step.behavior = std::string(text_.substr(begin, pos_ - begin));
    if (pos_ < text_.size() && text_[pos_] == '+') {
      fail(
          "'+' is reserved for generalized behaviors (B+E+V); write the members as "
          "separate steps");
    }
    std::size_t after_id = pos_;
    skip_space();
    if (pos_ < text_.size() && text_[pos_] == '(') {
      ++pos_;
      step.amount = read_amount();
    } else {
      pos_ = after_id;
      if (pos_ < text_.size() && !is_space(text_[pos_])) {
        fail(describe_unexpected("'(' or a space after the behavior ID"));
      }
    }
    return step;
  }

 private:
  Amount read_amount() {
    skip_space();
    Location where = here();
    std::size_t begin = pos_;
    while (pos_ < text_.size() && text_[pos_] != ')' && text_[pos_] != '(' &&
           !is_space(text_[pos_])) {
      ++pos_;
    }
    std::string_view token = text_.substr(begin, pos_ - begin);
    skip_space();
    if (pos_ >= text_.size() || text_[pos_] != ')') {
      fail(describe_unexpected("')' to close the amount"));
    }
    ++pos_;
    if (token.empty())
      throw InputError("expected an amount between the parentheses", where);
    auto amount = Amount::parse(token);
    if (!amount) {
      throw InputError("invalid amount '" + std::string(token) +
                           "': expected a decimal (0.5) or a fraction (1/4)",
                       where);
    }
    if (amount->is_zero()) {
      throw InputError("amount must be greater than 0, got '" + std::string(token) + "'",
                       where);
    }
    return *amount;
  }

  void skip_space() {
    while (pos_ < text_.size() && is_space(text_[pos_])) ++pos_;
  }

  [[nodiscard]] Location here() const {
    Location where = start_;
    if (where.column > 0) where.column += static_cast<int>(pos_);
    return where;
  }

  [[nodiscard]] std::string describe_unexpected(const std::string& expected) const {
    if (pos_ >= text_.size())
      return "expected " + expected + ", found the end of the line";
    // The whole character (é, not its first byte), and a control character
    // escaped.
    return "expected " + expected + ", found '" + character_at(text_, pos_) + "'";
  }

  [[noreturn]] void fail(const std::string& message) const {
    throw InputError(message, here());
  }

  std::string_view text_;
  Location start_;
  std::size_t pos_ = 0;
};

}  // namespace

bool is_valid_behavior_id(std::string_view id) {
  if (id.empty() || !is_id_start(id.front())) return false;
  for (char c : id) {
    if (!is_id_char(c)) return false;
  }
  return true;
}

namespace detail {

bool read_step(std::string_view text, std::size_t& pos, const Location& start,
               Step& out) {
  StepReader reader(text, start, pos);
  if (reader.at_end()) return false;
  out = reader.read();
  pos = reader.position();
  return true;
}

}  // namespace detail

std::vector<Step> parse_steps(std::string_view text, const Location& start) {
  StepReader reader(text, start);
  std::vector<Step> steps;
  while (!reader.at_end()) steps.push_back(reader.read());
  return steps;
}

Step parse_step(std::string_view text, const Location& start) {
  auto steps = parse_steps(text, start);
  if (steps.size() != 1) {
    throw InputError(
        "expected exactly one step such as E(1), got " + std::to_string(steps.size()),
        start);
  }
  return steps.front();
}

std::string format_step(std::string_view behavior, const Amount& amount) {
  return std::string(behavior) + "(" + amount.to_string() + ")";
}

std::string format_steps(const std::vector<Step>& steps) {
  std::string out;
  for (const auto& step : steps) {
    if (!out.empty()) out += ' ';
    out += format_step(step.behavior, step.amount);
  }
  return out;
}

}  // namespace precon
