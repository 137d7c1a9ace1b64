// Checks on raw input text, done before any parser sees it.
#pragma once

#include <functional>
#include <string>
#include <string_view>

namespace precon::detail {

// Rejects binary data (NUL bytes) and invalid UTF-8, naming the line and
// column, and lines longer than `max_line_bytes` (a task's demonstration
// per line). Returns how many lines the text has (its newlines, plus one).
inline constexpr std::size_t kMaxLineBytes = std::size_t{1} << 20;
// Model files: what `learn` writes must load, and a demonstration of any
// length is one JSON string on one line, so a model file's lines are bounded
// only by the input-size limit.
inline constexpr std::size_t kUnlimitedLine = static_cast<std::size_t>(-1);
std::size_t check_text(std::string_view text, const std::string& file,
                       std::size_t max_line_bytes = kMaxLineBytes);

// Rejects YAML nested deeper than the parser can safely recurse.
void check_nesting(std::string_view text, const std::string& file);

// `text` without a leading UTF-8 byte-order mark.
[[nodiscard]] std::string_view without_bom(std::string_view text);

// Calls `line` for each line of `text` (after a byte-order mark), numbered
// from 1: LF, CR LF and a CR alone each end a line.
void for_each_line(std::string_view text,
                   const std::function<void(std::string_view, int)>& line);

// Calls `line` for each line of a plain-text task, without its comment ('#'
// to the end) and numbered from 1; then throws "no demonstrations" unless
// `line` returned true for at least one.
void for_each_demonstration_line(std::string_view text, const std::string& file,
                                 const std::function<bool(std::string_view, int)>& line);

}  // namespace precon::detail
