#include "precon/task/demonstration.hpp"

#include <utility>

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

  // The whole text as arguments, "toy=t1, distance=10" (a log's
  // precon:arguments): none for a blank text.
  std::vector<Argument> read_argument_list() {
    std::vector<Argument> arguments;
    if (at_end()) return arguments;
    read_named_argument(arguments.emplace_back());
    while (pos_ < text_.size() && text_[pos_] == ',') {
      ++pos_;
      read_named_argument(arguments.emplace_back());
    }
    if (pos_ < text_.size()) fail(describe_unexpected("',' or the end after the argument"));
    return arguments;
  }

  [[nodiscard]] bool at_end() {
    skip_space();
    return pos_ >= text_.size();
  }

  // Into `step`, every field set: a Step made in place, not moved there.
  void read(Step& step) {
    skip_space();
    step.where = here();
    step.amount = Amount{1};
    step.arguments.clear();
    std::size_t begin = pos_;
    if (pos_ >= text_.size() || !is_id_start(text_[pos_])) {
      fail(describe_unexpected("a behavior ID (a letter, then letters, digits or '_')"));
    }
    while (pos_ < text_.size() && is_id_char(text_[pos_])) ++pos_;
    step.behavior.assign(text_.substr(begin, pos_ - begin));
    if (pos_ < text_.size() && text_[pos_] == '+') {
      fail(
          "'+' is reserved for generalized behaviors (B+E+V); write the members as "
          "separate steps");
    }
    std::size_t after_id = pos_;
    skip_space();
    if (pos_ < text_.size() && text_[pos_] == '(') {
      ++pos_;
      read_parenthesis(step);
    } else {
      pos_ = after_id;
      if (pos_ < text_.size() && !is_space(text_[pos_])) {
        fail(describe_unexpected("'(' or a space after the behavior ID"));
      }
    }
  }

 private:
  // What is between a step's parentheses, the '(' read: "2", "toy=t1",
  // "2, toy=t1, distance=10". The first item is the amount unless it is an
  // argument (a name and '='); an amount alone reads as it always did.
  void read_parenthesis(Step& step) {
    reserve_arguments(step);
    skip_space();
    Location where = here();
    std::string_view token = read_token();
    skip_space();
    if (pos_ < text_.size() && text_[pos_] == '=') {
      read_argument(token, std::move(where), step.arguments.emplace_back());
    } else {
      if (pos_ >= text_.size() || (text_[pos_] != ')' && text_[pos_] != ',')) {
        fail(describe_unexpected("')' to close the amount"));
      }
      if (token.empty())
        throw InputError("expected an amount between the parentheses", where);
      step.amount = parse_amount(token, where);
    }
    while (pos_ < text_.size() && text_[pos_] == ',') {
      ++pos_;
      read_named_argument(step.arguments.emplace_back());
    }
    if (pos_ >= text_.size() || text_[pos_] != ')') {
      fail(describe_unexpected("',' or ')' after the argument"));
    }
    ++pos_;
  }

  // Room for the arguments up to the closing parenthesis (an '=' each): the
  // vector grown one by one moved every argument read before.
  void reserve_arguments(Step& step) const {
    std::size_t count = 0;
    for (std::size_t at = pos_; at < text_.size() && text_[at] != ')'; ++at)
      count += text_[at] == '=' ? 1 : 0;
    if (count > 1) step.arguments.reserve(count);
  }

  // "name=value", spaces around it skipped, into `out`.
  void read_named_argument(Argument& out) {
    skip_space();
    Location at = here();
    std::string_view name = read_token();
    skip_space();
    if (pos_ >= text_.size() || text_[pos_] != '=') {
      if (name.empty()) fail(describe_unexpected("an argument such as toy=blue_toy"));
      throw InputError("expected an argument NAME=VALUE such as toy=blue_toy, found '" +
                           printable(name) + "'",
                       at);
    }
    read_argument(name, std::move(at), out);
  }

  // The characters up to a delimiter of the parentheses' items.
  std::string_view read_token() {
    std::size_t begin = pos_;
    while (pos_ < text_.size() && text_[pos_] != ')' && text_[pos_] != '(' &&
           text_[pos_] != ',' && text_[pos_] != '=' && !is_space(text_[pos_])) {
      ++pos_;
    }
    return text_.substr(begin, pos_ - begin);
  }

  // "name=value", the name read and pos_ at the '=', into `out` (made in
  // place: an Argument moved into the step was one more made and freed).
  // `where` is moved into it: a copy of it was a copy of the file's name an
  // argument.
  void read_argument(std::string_view name, Location where, Argument& out) {
    if (!is_valid_behavior_id(name)) {
      throw InputError("invalid parameter name '" + printable(name) +
                           "': expected a letter, then letters, digits or '_'",
                       where);
    }
    ++pos_;  // '='
    skip_space();
    const std::size_t value_begin = pos_;  // its Location made only for an error
    std::string_view value = read_token();
    if (value.empty()) fail(describe_unexpected("a value after '" + std::string(name) + "='"));
    if (!is_valid_behavior_id(value) && !Amount::parse(value)) {
      pos_ = value_begin;
      throw InputError("invalid value '" + printable(value) + "' for '" + std::string(name) +
                           "': expected an object's name (a letter, then letters, digits "
                           "or '_') or a number (10, 0.5, 1/2)",
                       here());
    }
    skip_space();
    out.name.assign(name);
    out.value.assign(value);
    out.where = std::move(where);
  }

  static Amount parse_amount(std::string_view token, const Location& where) {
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
  // The caller's: a reader lives within the call that makes it, and a copy
  // of the file's name a step was one more string made and freed per step.
  const Location& start_;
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
  reader.read(out);
  pos = reader.position();
  return true;
}

}  // namespace detail

std::vector<Step> parse_steps(std::string_view text, const Location& start) {
  StepReader reader(text, start);
  std::vector<Step> steps;
  while (!reader.at_end()) reader.read(steps.emplace_back());
  return steps;
}

namespace {

using detail::shifted;

// The state in brackets at text[open] ('['), pos moved past its ']'.
StepState read_bracketed_state(std::string_view text, std::size_t& pos,
                               const Location& start, std::size_t step) {
  const std::size_t open = pos;
  const std::size_t close = text.find(']', open);
  if (close == std::string_view::npos)
    throw InputError("expected ']' to close the state opened here", shifted(start, open));
  StepState state;
  state.step = step;
  state.where = shifted(start, open);
  state.objects =
      parse_state(text.substr(open + 1, close - open - 1), shifted(start, open + 1));
  pos = close + 1;
  if (pos < text.size() && !is_space(text[pos]))
    throw InputError("expected a space after the state's ']', found '" +
                         character_at(text, pos) + "'",
                     shifted(start, pos));
  return state;
}

}  // namespace

Demonstration parse_demonstration(std::string_view text, const Location& start) {
  Demonstration demo;
  demo.where = start;
  std::size_t pos = 0;
  while (true) {
    while (pos < text.size() && is_space(text[pos])) ++pos;
    if (pos >= text.size()) break;
    if (text[pos] == '[') {
      const std::size_t step = demo.steps.size();
      if (!demo.states.empty() && demo.states.back().step == step)
        throw InputError("two states before one step: write them as one [...]",
                         shifted(start, pos));
      demo.states.push_back(read_bracketed_state(text, pos, start, step));
      continue;
    }
    // Read in place: a Step moved into the vector was one more made and freed.
    detail::read_step(text, pos, start, demo.steps.emplace_back());
  }
  return demo;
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

std::vector<Argument> parse_arguments(std::string_view text, const Location& start) {
  StepReader reader(text, start);
  return reader.read_argument_list();
}

std::string format_arguments(const std::vector<Argument>& arguments) {
  std::string out;
  for (const auto& argument : arguments) {
    if (!out.empty()) out += ", ";
    out += argument.name;
    out += '=';
    out += argument.value;
  }
  return out;
}

std::string format_step(std::string_view behavior, const Amount& amount) {
  return std::string(behavior) + "(" + amount.to_string() + ")";
}

std::string format_step(const Step& step) {
  if (step.arguments.empty()) return format_step(step.behavior, step.amount);
  return step.behavior + "(" + step.amount.to_string() + ", " +
         format_arguments(step.arguments) + ")";
}

std::string format_steps(const std::vector<Step>& steps) {
  std::string out;
  for (const auto& step : steps) {
    if (!out.empty()) out += ' ';
    out += format_step(step);
  }
  return out;
}

std::string format_demonstration(const Demonstration& demo) {
  std::string out;
  std::size_t next_state = 0;
  auto states_before = [&](std::size_t step) {
    while (next_state < demo.states.size() && demo.states[next_state].step <= step) {
      if (!out.empty()) out += ' ';
      out += '[';
      out += format_state(demo.states[next_state].objects);
      out += ']';
      ++next_state;
    }
  };
  for (std::size_t i = 0; i < demo.steps.size(); ++i) {
    states_before(i);
    if (!out.empty()) out += ' ';
    out += format_step(demo.steps[i]);
  }
  states_before(demo.steps.size());
  return out;
}

}  // namespace precon
