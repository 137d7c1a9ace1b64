// The reader of step notation into an event log, one demonstration at a
// time: what parse_logged_text (task/event_log.hpp), the model file's reader
// and Python's from_lines read demonstrations with. Private to precon.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string_view>

#include "precon/task/event_log.hpp"
#include "precon/util/error.hpp"

namespace precon {

namespace detail {
class StepTextTable;  // task/step_text_table.hpp
}  // namespace detail

// Reads demonstrations in step notation into a LoggedTask's event log. Each
// distinct step text is read once: checked against the catalogue when the
// header says it was given, else added to it (as validate() does).
class LogReader {
 public:
  explicit LogReader(LoggedTask& out);
  LogReader(const LogReader&) = delete;
  LogReader& operator=(const LogReader&) = delete;
  ~LogReader();
  // Reads one demonstration's text, which starts at `start` in its file
  // (errors point into it); false when it has no steps.
  bool read(std::string_view text, const Location& start);

 private:
  std::uint32_t read_step(std::string_view text, std::size_t& pos, const Location& start);

  LoggedTask& out_;
  std::unique_ptr<detail::StepTextTable> by_text_;
};

}  // namespace precon
