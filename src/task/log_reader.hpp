// The reader of step notation into an event log, one demonstration at a
// time: what parse_logged_text (task/event_log.hpp), the model file's reader
// and Python's from_lines read demonstrations with. Private to precon.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "precon/task/event_log.hpp"
#include "precon/util/error.hpp"

namespace precon {

namespace detail {
class StepTextTable;  // task/step_text_table.hpp

// A plain-text task (one demonstration a line, with states in brackets)
// read into Steps and validated: parse_task_text, and parse_logged_text for
// a text with arguments or states.
[[nodiscard]] Task read_text_task(std::string_view text, const std::string& file);
}  // namespace detail

// Reads demonstrations in step notation into a LoggedTask's event log. Each
// distinct step text is read once: checked against the catalogue when the
// header says it was given, else added to it (as validate() does). Steps'
// arguments and states in brackets go to the task's `parameters`, which
// validate_parameters then checks.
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
  // The symbol of the step at `pos` when its text up to the next space is
  // one read before (then `pos` moves past it); nullptr otherwise.
  const std::uint32_t* known_step(std::string_view text, std::size_t& pos) const;
  // The step at `pos`, the `index`th of its demonstration.
  std::uint32_t read_step(std::string_view text, std::size_t& pos, const Location& start,
                          std::size_t index);
  // The symbol of a step read, its arguments kept in the task's parameters.
  std::uint32_t intern_step(Step& step, std::size_t index);
  // A demonstration's text with states ("[t1 box] Put(toy=t1)") read whole.
  void read_with_states(std::string_view text, const Location& start);

  LoggedTask& out_;
  std::unique_ptr<detail::StepTextTable> by_text_;
};

}  // namespace precon
