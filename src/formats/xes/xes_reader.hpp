// XES event logs (IEEE 1849): one trace is one demonstration, its events'
// concept:name the behaviors (docs/formats.md, "XES").
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "precon/formats/event_log.hpp"
#include "precon/task/event_log.hpp"

namespace precon {

// A streaming XES reader: the text is fed in chunks of any size, and only
// the trace being read is held besides the log being built. Both the
// namespaced header PM4Py and ProM write (xmlns="http://www.xes-standard.org/")
// and a namespace-free one are read. Errors are InputErrors at the
// FILE:LINE:COL of the element (or of the XML error).
class XesReader {
 public:
  XesReader(std::string file, const LogReadOptions& options);
  ~XesReader();
  XesReader(const XesReader&) = delete;
  XesReader& operator=(const XesReader&) = delete;

  void feed(std::string_view chunk);
  // Ends the text: the log read.
  [[nodiscard]] LoggedTask finish();

  struct State;  // src/formats/xes/xes_reader.cpp (the XML tokenizer's handler)

 private:
  std::unique_ptr<State> state_;
};

// Reads an XES file, gzipped or not ("-" is standard input), in chunks:
// memory proportional to the model, not the file.
[[nodiscard]] LoggedTask read_xes_file(const std::string& path,
                                       const LogReadOptions& options);
// The same for a text in memory (gzipped or not).
[[nodiscard]] LoggedTask parse_xes(std::string_view text, const std::string& file,
                                   const LogReadOptions& options);

}  // namespace precon
