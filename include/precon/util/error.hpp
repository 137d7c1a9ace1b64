// Errors name their kind. Everything precon throws on purpose is an Error;
// what went wrong decides which one, and the CLI's exit code follows from it
// (docs/cli.md, "Exit codes"):
//   InputError     the input or the request is wrong: fix it (exit 2);
//   SystemError    the system refused (a file cannot be opened, a disk is
//                  full): the path and the system's reason (exit 2);
//   InternalError  an invariant of precon broke: a bug (exit 1).
// Outcomes a caller expects (stuck, diverged, done) are values, never errors.
#pragma once

#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <variant>
#include <vector>

namespace precon {

// A place in an input file. Line and column are 1-based; 0 means unknown.
struct Location {
  std::string file;
  int line = 0;
  int column = 0;

  // "FILE:LINE:COL", leaving out the parts that are unknown.
  [[nodiscard]] std::string to_string() const;
};

// The base of the three kinds. what() is "FILE:LINE:COL: message" when the
// location is known, so that the CLI can print it as it is.
class Error : public std::runtime_error {
 public:
  [[nodiscard]] const Location& where() const noexcept { return where_; }
  [[nodiscard]] const std::string& message() const noexcept { return message_; }

 protected:
  Error(std::string message, Location where);

 private:
  Location where_;
  std::string message_;
};

// A field of a request (an option of the library's: "amount key") that a
// message names: the library writes its name in words, and each front end
// spells it its own way (the CLI's --amount-key, Python's amount_key=).
struct FieldName {
  std::string name;
};

// A piece of a message: text as it is, or a field of the request.
using MessagePart = std::variant<std::string, FieldName>;

// Bad input or a bad request: a file, a flag, a step, a call that the model
// cannot take. Carries where the input is wrong when that is known, and the
// fields of the request it is about, when it is about some.
class InputError : public Error {
 public:
  explicit InputError(std::string message, Location where = {});
  // The message `before` + the field's name + `after`, the field kept as data.
  InputError(const std::string& before, FieldName field, const std::string& after,
             Location where = {});
  // The message of `parts` in order, every field kept as data (a message
  // naming two fields: {FieldName{"resume log"}, " X: give ", FieldName{...}}).
  explicit InputError(const std::vector<MessagePart>& parts, Location where = {});

  // The name of the first field the message names ("amount key"); "" for none.
  [[nodiscard]] const std::string& field() const noexcept;
  // The names of every field the message names, in its order (repeats too).
  [[nodiscard]] std::vector<std::string> fields() const;
  // The same error with every field written as `spelling` ("--amount-key")
  // where the message names it; field() stays its name.
  [[nodiscard]] InputError respelled(std::string_view spelling) const;
  // The same error with each field written as `spelling(name)`, or kept as
  // written where that is "" (a field the front end has no spelling for).
  [[nodiscard]] InputError respelled_by(
      const std::function<std::string(std::string_view name)>& spelling) const;

 private:
  struct FieldSpan {
    std::string name;
    std::size_t at = 0;    // where message() writes the field
    std::size_t size = 0;  // in how many bytes
  };
  InputError(std::string message, Location where, std::vector<FieldSpan> fields);

  std::vector<FieldSpan> fields_;
};

// A system call failed: keeps errno (code()) and the path it was about.
// what() is "PATH: what was tried: the system's message".
class SystemError : public Error {
 public:
  // `doing` says what was tried ("cannot open", "cannot write").
  SystemError(std::string path, const std::string& doing, int error_number);
  // A message that says more than "doing: the system's message" (a lock
  // held by another writer): what() is "PATH: message".
  SystemError(std::string path, std::string message, std::error_code code);

  [[nodiscard]] const std::error_code& code() const noexcept { return code_; }
  [[nodiscard]] const std::string& path() const noexcept { return where().file; }

 private:
  std::error_code code_;
};

// A broken invariant: precon itself is wrong. Never caused by input.
class InternalError : public Error {
 public:
  explicit InternalError(std::string message);
};

}  // namespace precon
