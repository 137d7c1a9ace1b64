// Checks on raw input text, done before any parser sees it.
#pragma once

#include <functional>
#include <string>
#include <string_view>

namespace precon::detail {

// Rejects binary data (NUL bytes) and invalid UTF-8, naming the line and
// column. Returns how many lines the text has (its newlines, plus one).
std::size_t check_text(std::string_view text, const std::string& file);

// Rejects YAML nested deeper than the parser can safely recurse.
void check_nesting(std::string_view text, const std::string& file);

// Calls `line` for each line of a plain-text task, without its comment ('#'
// to the end) and numbered from 1; then throws "no demonstrations" unless
// `line` returned true for at least one.
void for_each_demonstration_line(std::string_view text, const std::string& file,
                                 const std::function<bool(std::string_view, int)>& line);

}  // namespace precon::detail
