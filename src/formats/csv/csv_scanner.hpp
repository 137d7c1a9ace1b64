// RFC 4180 records read one field at a time (the CSV event log and
// interval readers).
#pragma once

#include <string>
#include <string_view>

#include "precon/util/error.hpp"

namespace precon::detail {

// One field of the record being read: its text (unquoted, with "" read as
// ") and where it starts.
struct Field {
  std::string_view text;
  int line = 0;
  int column = 0;
};

// Reads RFC 4180 records from a text, one field at a time, without a copy
// unless a quoted field has "" in it.
//
// The text may be a window of a longer input (`partial`: more follows it):
// then a record that runs to the window's end may go on past it, and the
// scanner stops there and says it is starved() instead of ending the record
// or calling it unterminated; its reader reads more and scans the record
// again from its start (rewind_to_record).
class CsvScanner {
 public:
  CsvScanner(std::string_view text, const std::string& file, bool partial = false)
      : text_(text), file_(file), partial_(partial) {}

  [[nodiscard]] bool at_end() const { return pos_ >= text_.size(); }
  [[nodiscard]] int line() const { return line_; }
  [[nodiscard]] int column() const { return static_cast<int>(pos_ - line_start_) + 1; }
  // Where the record being read starts in the window (a record starts a line).
  [[nodiscard]] std::size_t position() const { return pos_; }
  // Whether a record ran to the end of a partial window: what was read of it
  // is not to be used.
  [[nodiscard]] bool starved() const { return starved_; }
  // Scans `text` next: the window from the record that starved (at `line`).
  void rewind_to_record(std::string_view text, bool partial, int line) {
    text_ = text;
    partial_ = partial;
    starved_ = false;
    pos_ = 0;
    line_start_ = 0;
    line_ = line;
  }

  // Reads the next field into `field` (its text valid until the next call
  // with the same `scratch`); true when it ended its record.
  bool next(Field& field, std::string& scratch) {
    field.line = line_;
    field.column = column();
    if (pos_ < text_.size() && text_[pos_] == '"') return quoted(field, scratch);
    std::size_t begin = pos_;
    const char* p = text_.data();
    const std::size_t n = text_.size();
    while (pos_ < n && p[pos_] != ',' && p[pos_] != '\n' && p[pos_] != '\r') {
      if (p[pos_] == '"') {
        throw InputError(
            "a quote inside an unquoted field: quote the whole field "
            "(RFC 4180: \"a \"\"b\"\" c\")",
            here());
      }
      ++pos_;
    }
    field.text = text_.substr(begin, pos_ - begin);
    return end_field();
  }

  // Skips an empty line at the scanner's place.
  bool skip_blank_line() {
    if (text_[pos_] != '\n' && text_[pos_] != '\r') return false;
    return end_field();
  }

  [[nodiscard]] Location here() const { return Location{file_, line_, column()}; }

 private:
  bool quoted(Field& field, std::string& scratch) {
    Location open = here();
    ++pos_;
    std::size_t begin = pos_;
    bool copied = false;
    while (true) {
      if (pos_ >= text_.size()) {
        if (partial_) return starve();
        throw InputError("unterminated quoted field: expected a closing '\"'", open);
      }
      char c = text_[pos_];
      if (c == '"') {
        if (pos_ + 1 == text_.size() && partial_) return starve();  // "" or the end?
        if (pos_ + 1 < text_.size() && text_[pos_ + 1] == '"') {
          if (!copied) scratch.assign(text_.substr(begin, pos_ - begin));
          copied = true;
          scratch += '"';
          pos_ += 2;
          continue;
        }
        break;
      }
      if (c == '\n') new_line(pos_ + 1);
      if (copied) scratch += c;
      ++pos_;
    }
    field.text = copied ? std::string_view(scratch) : text_.substr(begin, pos_ - begin);
    ++pos_;  // the closing quote
    if (pos_ < text_.size() && text_[pos_] != ',' && text_[pos_] != '\n' &&
        text_[pos_] != '\r') {
      throw InputError("expected ',' or the end of the line after a quoted field",
                       here());
    }
    return end_field();
  }

  bool end_field() {
    if (pos_ >= text_.size()) return partial_ ? starve() : true;
    char c = text_[pos_];
    if (c == ',') {
      ++pos_;
      return false;
    }
    if (c == '\r' && pos_ + 1 == text_.size() && partial_) return starve();  // CR LF?
    if (c == '\r') ++pos_;
    if (pos_ < text_.size() && text_[pos_] == '\n') ++pos_;
    new_line(pos_);
    return true;
  }

  // Ends the record where the window ends (the caller reads more).
  bool starve() {
    starved_ = true;
    pos_ = text_.size();
    return true;
  }

  void new_line(std::size_t start) {
    ++line_;
    line_start_ = start;
  }

  std::string_view text_;
  const std::string& file_;
  std::size_t pos_ = 0;
  std::size_t line_start_ = 0;
  int line_ = 1;
  bool partial_ = false;
  bool starved_ = false;
};

}  // namespace precon::detail
