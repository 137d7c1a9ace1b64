// The steps of many sequences in step notation, read and located for a
// Checker (check --file, and any caller that checks a stream of lines). A
// log repeats a few step texts ("b3(0.5)") millions of times: each distinct
// one written the common way (detail::plain_step_end) is read by the step
// reader and located in the model once, then found whole by its bytes
// (detail::StepTextTable); everything else goes through the step reader
// (detail::read_step), whose errors name the file, line and column.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "precon/exec/check.hpp"
#include "precon/task/demonstration.hpp"
#include "task/step_reading.hpp"
#include "task/step_text_table.hpp"
#include "util/line_reader.hpp"  // kLineSlack

namespace precon::detail {

class LocatingStepReader {
 public:
  // What validate_step notes about a step, located ("f.txt:3:7: ...").
  using Note = std::function<void(const std::string& note)>;

  // Errors name `name` as the file. `checker` must outlive the reader. Each
  // distinct step is checked against the checked task's catalogue when it
  // is first read (validate_step): a step the catalogue does not allow is
  // an InputError at its place; without a catalogue, the first kMaxNotes of
  // its notes go to `note`, each once.
  LocatingStepReader(std::string name, const Checker& checker, Note note = {});

  // The steps of line `number` into `steps`, located; they last until the
  // next call. `padded`: kLineSlack bytes after the line may be read (a
  // LineReader's lines), which spares the end of each line a byte loop.
  void read(std::string_view line, std::size_t number, std::vector<LocatedStep>& steps,
            bool padded = false);
  // Only whether the line reads (the InputError when it does not).
  void validate(std::string_view line, std::size_t number, bool padded = false);

 private:
  // At most this many texts are kept, so that a file of ever new amounts
  // does not grow the memory with its length.
  static constexpr std::size_t kMaxKnown = std::size_t{1} << 15;
  static constexpr std::uint32_t kUncommon = 0xFFFFFFFFu;
  static constexpr std::size_t kMaxNotes = 10;

  // The step at `pos`, moving `pos` past it: its index in known_, or
  // kUncommon for one not kept there (then the back of uncommon_).
  std::uint32_t read_one(std::string_view line, std::size_t number, std::size_t& pos,
                         bool padded);
  // validate_step for a step just read on line `number`.
  void check_catalogue(const Step& step, std::size_t number);

  std::string name_;
  const Checker& checker_;
  Note note_;
  std::vector<std::string> noted_;  // the steps noted (at most kMaxNotes)
  StepTextTable by_text_;           // a plain step's text -> its index in known_
  std::deque<Step> steps_;          // a deque: a step read stays where it is
  std::vector<LocatedStep> known_;  // steps_, each located once
  std::deque<Step> uncommon_;       // the line's steps not kept in steps_
};

}  // namespace precon::detail
