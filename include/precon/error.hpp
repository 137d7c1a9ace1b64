// Errors: one base class for bad input and misuse, carrying where it happened.
#pragma once

#include <stdexcept>
#include <string>

namespace precon {

// A place in an input file. Line and column are 1-based; 0 means unknown.
struct Location {
  std::string file;
  int line = 0;
  int column = 0;

  // "FILE:LINE:COL", leaving out the parts that are unknown.
  [[nodiscard]] std::string to_string() const;
};

// Bad input or misuse of the API. what() is "FILE:LINE:COL: message" when the
// location is known, so that the CLI can print it as it is.
class Error : public std::runtime_error {
 public:
  explicit Error(std::string message, Location where = {});

  [[nodiscard]] const Location& where() const noexcept { return where_; }
  [[nodiscard]] const std::string& message() const noexcept { return message_; }

 private:
  Location where_;
  std::string message_;
};

}  // namespace precon
