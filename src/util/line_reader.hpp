// Lines of a file or a stream, a chunk at a time, for readers that stream
// (check --file): memory of the longest line, whatever the number of lines.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "util/files.hpp"

namespace precon::detail {

// Readable bytes past the end of every line a LineReader gives: a parser
// may read a word at a time, up to this many bytes from a text's start.
inline constexpr std::size_t kLineSlack = 16;

// The lines of a descriptor: a line is a view that lasts until the next
// call, with kLineSlack readable bytes after it. With a `copy_to`
// descriptor, every byte read is also written there (the spool of a stream
// that is read twice). More than `limit` bytes in all is an InputError
// (endless input ends there, not when memory or disk is full).
class LineReader {
 public:
  LineReader(int fd, std::string name, std::uint64_t limit, int copy_to = -1);

  // The next line without its '\n', numbered from 1; false at the end. As
  // every reader of precon's (docs/robustness.md): a byte-order mark before
  // the first line is skipped, and a '\r' not followed by '\n' ends a line
  // (old Mac files); the '\r' of "\r\n" stays, as a blank a parser skips.
  bool next(std::string_view& line);
  [[nodiscard]] std::size_t number() const { return number_; }
  [[nodiscard]] const std::string& name() const { return name_; }

 private:
  bool give(std::string_view& line, std::size_t end);
  bool skip_byte_order_mark();
  void fill();

  int fd_;
  std::string name_;
  std::uint64_t limit_;
  int copy_to_;
  std::string buffer_ = std::string(kLineSlack, '\0');
  std::size_t end_ = 0;      // the bytes read: [0, end_)
  std::size_t begin_ = 0;    // where the next line starts
  std::size_t scanned_ = 0;  // no '\n' in [begin_, scanned_)
  std::size_t number_ = 0;
  bool eof_ = false;
  bool bom_checked_ = false;
  std::uint64_t total_ = 0;  // bytes read, at most limit_
};

// A file ("-": standard input) read twice: once by `first_pass` (which
// validates, so that bad input fails before any output), then by lines().
// A regular file is read as it is; anything else (stdin, a pipe) is copied
// into an unnamed temporary file during the first pass.
class RereadableInput {
 public:
  RereadableInput(const std::string& path, std::uint64_t limit,
                  const std::function<void(LineReader&)>& first_pass);
  [[nodiscard]] LineReader lines() const;
  // "<stdin>" for "-".
  [[nodiscard]] const std::string& name() const { return name_; }

 private:
  std::string name_;
  std::uint64_t limit_;
  FileDescriptor fd_;
  std::unique_ptr<FileDescriptor> spool_;
};

}  // namespace precon::detail
