// The step reader's pieces that other readers share (the log reader, check
// --file's step reader, the catalogue check of merged and bound tasks):
// private, not installed.
#pragma once

#include <cstddef>
#include <string_view>

#include "precon/task/catalogue.hpp"
#include "precon/task/demonstration.hpp"
#include "precon/util/error.hpp"

namespace precon::detail {
// Reads the step at or after `pos` in `text` (which starts at `start` in its
// file) and moves `pos` past it; false when only whitespace is left.
bool read_step(std::string_view text, std::size_t& pos, const Location& start, Step& out);
// Throws Error at the step's location unless the catalogue allows it.
void check_against_catalogue(const Step& step, const Catalogue& catalogue);

// The end of the step starting at `begin` when it is written the common way,
// "F", "F(2)" or "F(1/2)": then equal texts are equal steps and the text can
// be looked up whole. 0 for anything else (spaces inside, errors), which the
// full step reader handles.
[[nodiscard]] std::size_t plain_step_end(std::string_view line, std::size_t begin);

// Where text[offset] is, for a text starting at `start` in its file (the
// column moves; an unknown column stays unknown).
[[nodiscard]] inline Location shifted(const Location& start, std::size_t offset) {
  Location where = start;
  if (where.column > 0) where.column += static_cast<int>(offset);
  return where;
}

}  // namespace precon::detail
