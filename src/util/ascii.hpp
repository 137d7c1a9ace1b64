// Character classes of precon's own notations (step text, event logs, XML
// names), in ASCII whatever the process's locale: the same input reads the
// same everywhere, in the program and in a Python process that set a locale.
#pragma once

namespace precon::detail {

constexpr bool is_ascii_letter(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z');
}
constexpr bool is_ascii_digit(char c) { return c >= '0' && c <= '9'; }
// A behavior ID: a letter, then letters, digits and '_'.
constexpr bool is_id_start(char c) { return is_ascii_letter(c); }
constexpr bool is_id_char(char c) { return is_id_start(c) || is_ascii_digit(c) || c == '_'; }
// White space between steps, and XML's S (space, tab, carriage return, line feed).
constexpr bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

}  // namespace precon::detail
