// A task file's `demonstrations:` list in its common form, read without
// yaml-cpp: at the speed of the plain text form (issue 35, item 9: a 2.2 MB
// YAML task took 8 s and 341 MB in yaml-cpp, its scanner and node tree).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "precon/formats/task_file.hpp"

namespace precon::detail {

// One item of the list: its text (a view into the task file's text) and
// where that text starts (1-based); quoted, the item (yaml-cpp's node, the
// demonstration's place) starts at the quote, a column before.
struct PlainItem {
  std::string_view text;
  int line = 0;
  int column = 0;
  bool quoted = false;
};

struct PlainDemonstrations {
  // The task file with the list taken out: its key's line reads
  // `demonstrations: []` and each item's line is empty, so that every other
  // line and column is where it was.
  std::string rest;
  int key_line = 0;  // the line of `demonstrations:`
  std::vector<PlainItem> items;
};

// The list when it has the form whose YAML meaning is its text as it is: the
// top-level key `demonstrations:` alone on its line at column 1, then only
// items `- TEXT` at one indentation, blank lines and comment lines, up to a
// line at column 1 that starts a new key (or the end); each TEXT one line of
// ASCII letters, digits, spaces and `_ ( ) . / + - = , [ ]` (steps with
// arguments, states in brackets), either unquoted, starting with a letter,
// digit or `_`, and no null (`~`, `null`), or in quotes alone on its line
// (`"TEXT"`, `'TEXT'`: a scene first, `"[t1 box] Put(toy=t1)"`), not blank.
// Anything else (escapes or other characters in quotes, flow lists, a step
// list per item, comments after an item, tabs, carriage returns, a text
// continued on the next line, non-ASCII names): nullopt, and the caller
// reads the file with yaml-cpp, which gives the same task
// (tests/plain_demonstrations_test.cpp: a property over random task files).
[[nodiscard]] std::optional<PlainDemonstrations> split_plain_demonstrations(
    std::string_view text);

// The items as demonstrations added to `task` (not validated), each where
// yaml-cpp's reading puts it, or the error it gives for the first item whose
// steps are wrong, at the same place.
void add_plain_demonstrations(const PlainDemonstrations& plain, const std::string& file,
                              Task& task);

// The task read through yaml-cpp's node tree alone, whatever its size: what
// parse_task_yaml must agree with (its tests' reference).
[[nodiscard]] Task parse_task_yaml_tree(std::string_view text, const std::string& file,
                                        TaskUse use = TaskUse::learning);

}  // namespace precon::detail
