// Reading and writing whole files. A write goes to a temporary file in the
// same directory that replaces the target only once all of it is written and
// flushed to disk, so a failed or interrupted write leaves the old file as
// it was.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>
#include <string_view>

namespace precon {

// A file's bytes; "-" is standard input. A directory, or anything else that
// is not a regular file or a stream, is an InputError naming the path; a
// failing system call is a SystemError.
[[nodiscard]] std::string read_file(const std::string& path);

// Replaces `path` with `content`, atomically (see above). Throws SystemError
// with the path and the system's reason when any step fails.
void write_file_atomically(const std::string& path, std::string_view content);

// The same, for content written piece by piece into a stream (a generated
// log that should never sit whole in memory). A stream error is a failure.
void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& write);

// Owns a file descriptor: closes it when it goes out of scope, on the error
// paths too. One made with `owned` false (standard input, say) is only used.
class FileDescriptor {
 public:
  explicit FileDescriptor(int fd, bool owned = true) : fd_(fd), owned_(owned) {}
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  ~FileDescriptor();
  [[nodiscard]] int get() const { return fd_; }
  // Closes it now: close()'s errno, 0 when it succeeded.
  int close();

 private:
  int fd_;
  bool owned_;
};

// Writes all of `data` to `fd`, through short writes and interruptions:
// 0, or the errno of the failure.
[[nodiscard]] int write_all(int fd, std::string_view data);

}  // namespace precon
