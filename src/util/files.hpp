// Reading and writing whole files, as safely as git writes its index
// (docs/robustness.md, "Files"):
//   - a write goes to a temporary file beside the target (an unpredictable
//     name, created exclusively, never through a symbolic link), flushed to
//     disk, renamed over the target, and the folder flushed too: a failed or
//     interrupted write leaves the old file whole, a finished one survives a
//     crash;
//   - while it writes, precon holds TARGET.lock (created with O_EXCL), so
//     that two writers of one file fail clearly instead of losing one's work;
//   - every temporary file and lock is in a registry that a signal handler
//     may empty (detail::remove_pending_files): the program's handlers of
//     SIGINT, SIGTERM and SIGHUP do (apps/precon/process.cpp), so that an
//     interrupted write leaves nothing behind;
//   - the replaced file keeps its mode (and owner, where the system allows);
//   - "-" is standard output; a FIFO or a character device (/dev/null) is
//     written through, never replaced; so is a descriptor of the process
//     named through /proc (/dev/stdout, /dev/stderr, /dev/fd/N): written as
//     it is, so that a shell's `>> a.log` appends;
//   - a symbolic link is followed by the kernel, never by precon, so that
//     the system's rules apply (fs.protected_symlinks refuses another user's
//     link in a shared sticky folder), and the file it reached is replaced
//     (the link stays); every later call is relative to that file's folder,
//     opened once (openat, renameat);
//   - the temporary file's and the lock's names fit the folder's name limit
//     (a long target name keeps its start and a hash of the whole);
//   - every input is at most input_limit() bytes.
// Nothing here reads the environment, installs a signal handler or touches
// the process's standard output stream: the front end (apps/precon/, the
// Python module) owns the process and passes what it decides in.
#pragma once

#include <signal.h>

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <optional>
#include <streambuf>
#include <string>
#include <string_view>
#include <vector>

namespace precon {

class SystemError;

// The most bytes one input may have, and how the front end lets its user
// raise it (the error message says, when it is not empty).
struct InputLimit {
  std::uint64_t bytes = std::uint64_t{1} << 30;  // 1 GiB
  std::string raised_with;  // "--max-input-size or PRECON_MAX_INPUT_BYTES"
};
// The input limit is process state, set once at start-up by the front end
// (the program from --max-input-size or PRECON_MAX_INPUT_BYTES, the Python
// module from PRECON_MAX_INPUT_BYTES): every reader of every format checks
// it (read_file, InputFile, the XES and CSV streaming readers), and a limit
// passed down would have to thread through every loader's signature for a
// value that one run never changes. Not thread-safe to set while inputs are
// read. Until it is set: 1 GiB, and no hint in the message.
void set_default_input_limit(InputLimit limit);
// The bytes of the limit in force.
[[nodiscard]] std::uint64_t input_limit();
// "1048576", "64K", "512M", "2G", "1T" (powers of 1024) from 1 byte up:
// nullopt when it is not such a size.
[[nodiscard]] std::optional<std::uint64_t> parse_byte_size(std::string_view text);
// The error for `name` (a file, "<stdin>") past the limit.
[[noreturn]] void throw_input_too_large(const std::string& name);

// The most bytes one construct of an XML file (a tag with its attribute
// values, a comment, a CDATA section, a processing instruction) may have:
// the XES reader holds one construct whole until it ends, so this bounds its
// memory on a file whose gzip hides one huge value. Process state like the
// input limit (the program sets it from --max-markup-size).
struct MarkupLimit {
  std::uint64_t bytes = std::uint64_t{1} << 20;  // 1 MiB
  std::string raised_with;                       // "--max-markup-size"
};
void set_default_markup_limit(MarkupLimit limit);
[[nodiscard]] const MarkupLimit& markup_limit();
// "1 MiB", "512 KiB", "1000 bytes".
[[nodiscard]] std::string byte_size_text(std::uint64_t bytes);

// Told of each temporary file that FileLock removes because a killed writer
// left it: the file removed and the target it was a temporary of. The front
// end says it its own way (the program: "precon: removed PATH, left by an
// interrupted write of TARGET" on stderr); the library writes to no stream
// of the process. Process state like the input limit: set once at start-up,
// before files are written (not thread-safe to set while they are). Until it
// is set, or when it is empty, the files are removed without a word.
using RemovedTemporaryReport =
    std::function<void(const std::string& removed, const std::string& target)>;
void set_removed_temporary_report(RemovedTemporaryReport report);

// A file's bytes; "-" is standard input. A directory (also as stdin) is an
// InputError naming the path ("is a directory; expected a file"); more than
// input_limit() bytes is an InputError; a failing system call is a
// SystemError.
[[nodiscard]] std::string read_file(const std::string& path);

// Replaces `path` with `content`, atomically and durably (see above). Throws
// SystemError with the path and the system's reason when any step fails, and
// an InputError for a target that cannot be written as a file (a directory, a
// block device, a socket).
//
// "-" is the caller's `standard_output` stream (the library never picks
// one): written into it and flushed, its exceptions(badbit) on for the
// write, so that a buffer that throws on a failed write (the program's
// checked standard output) ends the write with its SystemError; a stream that goes
// bad otherwise is standard_output_error(EIO). Without a stream, "-" is an
// InputError.
void write_file_atomically(const std::string& path, std::string_view content,
                           std::ostream* standard_output = nullptr);

// The same, for content written piece by piece into a stream (a generated
// log that should never sit whole in memory). The stream throws the
// SystemError of the first failed write, which ends `write` at once.
void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& write,
                           std::ostream* standard_output = nullptr);

// Several files written as one: each replaced file's new content is written
// and flushed to disk before the first is renamed into place, so a failure
// while writing any of them (a full disk, a signal) leaves every target as it
// was. Only a failing rename itself, after earlier ones succeeded, can leave
// some replaced (the error says which). Standard output and written-through
// targets are written in turn, as they come.
struct FileContent {
  std::string path;
  std::function<void(std::ostream&)> write;
};
void write_files_atomically(const std::vector<FileContent>& files,
                            std::ostream* standard_output = nullptr);

// Where a write to `path` goes.
enum class OutputKind {
  standard_output,  // "-"
  replaced,         // a regular file, or none yet: replaced atomically
  written_through,  // a FIFO or a character device: opened and written
  descriptor,       // /dev/stdout, /dev/fd/N, /proc/PID/fd/N: written in place
};
struct OutputTarget {
  OutputKind kind = OutputKind::replaced;
  // A replaced file's final path (past symbolic links, as the kernel
  // followed them); otherwise the path as given.
  std::string path;
  // This process's descriptor that a `descriptor` target names (1 for
  // /dev/stdout); -1 for another process's (/proc/PID/fd/N: the kernel
  // opens its file, which is appended to).
  int descriptor = -1;
};
[[nodiscard]] OutputTarget resolve_output(const std::string& path);

// Owns a file descriptor: closes it when it goes out of scope, on the error
// paths too. One made with `owned` false (standard input, say) is only used.
class FileDescriptor {
 public:
  explicit FileDescriptor(int fd, bool owned = true) : fd_(fd), owned_(owned) {}
  FileDescriptor(FileDescriptor&& other) noexcept : fd_(other.fd_), owned_(other.owned_) {
    other.fd_ = -1;
  }
  FileDescriptor& operator=(FileDescriptor&& other) noexcept;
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

namespace detail {
// A resolved output target (files.cpp): the folder open, the name in it.
struct OutputPlace;
}  // namespace detail

// TARGET.lock beside the (resolved) target of `path`, held from construction
// to destruction: what makes a read-modify-write (`learn M --add X -o M`)
// safe against a second writer. A lock held by another process is a
// SystemError naming the lock file and what to do if it is stale. A lock
// left by a writer that is gone (no process holds its flock, and the process
// it names does not exist) is removed, told to the RemovedTemporaryReport,
// and taken over. Taking it
// also removes temporary files of the target left by a writer that was
// killed (they cannot be in use: their writer held this lock), each told to
// the front end's RemovedTemporaryReport. write_file_atomically takes it
// unless this process holds it. For standard output, written-through and
// descriptor targets it does nothing. A dangling symbolic link's lock is
// beside the link (its target's folder is known only once it exists).
class FileLock {
 public:
  explicit FileLock(const std::string& path);
  // The lock of a target resolved already (by its writer: not looked up again).
  FileLock(const detail::OutputPlace& place, const std::string& path);
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  ~FileLock();

 private:
  void take(const detail::OutputPlace& place, const std::string& path);

  std::string lock_;  // its path; empty: nothing to release
  std::string name_;  // its name in the folder
  std::string key_;   // the folder's device and inode, and the name
  FileDescriptor folder_{-1};
  // The lock file, open with its flock held while the lock is: the kernel
  // releases it when the process ends, however it ends, which tells a lock
  // left by a killed writer from a held one.
  FileDescriptor lock_fd_{-1};
  int slot_ = -1;  // its entry in the signal cleanup registry
};

namespace detail {

// The signals whose handlers may call remove_pending_files(): blocked on the
// writing thread while a file is created and registered (or removed and
// unregistered), so that a handler never sees half an entry.
inline constexpr int kCleanupSignals[] = {SIGINT, SIGTERM, SIGHUP};

// Removes every temporary file and lock being written now (unlink() only:
// async-signal-safe). For a signal handler that then ends the process: the
// files stay registered. The program installs such handlers
// (apps/precon/process.cpp, install_cleanup_on_signals); the Python module
// does not (Python's own SIGINT is a KeyboardInterrupt, which unwinds and so
// removes them). Another embedder that wants the cleanup on a signal calls
// this from its handler of one of kCleanupSignals, then re-raises.
void remove_pending_files() noexcept;

}  // namespace detail

// An input opened for reading, checked as read_file checks it ("-" is
// standard input, named "<stdin>"): a directory is an InputError naming the
// path ("is a directory; expected a file"), a regular file larger than
// input_limit() an InputError, a failing call a SystemError.
class InputFile {
 public:
  explicit InputFile(const std::string& path);
  [[nodiscard]] int fd() const { return fd_.get(); }
  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] bool regular() const { return regular_; }
  // A regular file's size; 0 for others (pipes: unknown until read).
  [[nodiscard]] std::uint64_t size() const { return size_; }

 private:
  std::string name_;
  FileDescriptor fd_;
  bool regular_ = false;
  std::uint64_t size_ = 0;
};

// Writes all of `data` to `fd`, through short writes and interruptions:
// 0, or the errno of the failure.
[[nodiscard]] int write_all(int fd, std::string_view data);

// A stream buffer over a descriptor whose every write is checked: the first
// failure throws SystemError(name, failure, errno) ("NAME: cannot write
// file: REASON"), and an ostream with exceptions(badbit) passes that on to
// its writer. Flushes on sync().
class CheckedOutputBuffer : public std::streambuf {
 public:
  CheckedOutputBuffer(int fd, std::string name,
                      std::string failure = "cannot write file");
  CheckedOutputBuffer(const CheckedOutputBuffer&) = delete;
  CheckedOutputBuffer& operator=(const CheckedOutputBuffer&) = delete;
  ~CheckedOutputBuffer() override;
  // Writes what is buffered: 0, or the errno of the failure (no throw).
  int drain() noexcept;
  // Whether anything was ever written (or tried).
  [[nodiscard]] bool used() const { return used_; }

 protected:
  int_type overflow(int_type c) override;
  std::streamsize xsputn(const char* data, std::streamsize size) override;
  int sync() override;

 private:
  [[noreturn]] void fail(int error);
  int fd_;
  std::string name_;
  std::string failure_;
  int error_ = 0;
  bool used_ = false;
  char* buffer_;
};

// "write error on standard output: REASON" (exit 2): the one message for a
// failed write to standard output, from any command.
[[nodiscard]] SystemError standard_output_error(int error);

}  // namespace precon
