#include "util/files.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <ostream>
#include <set>

#include "precon/util/error.hpp"
#include "precon/util/hash.hpp"
#include "util/huge_pages.hpp"

namespace precon {
namespace {

constexpr std::size_t kChunk = std::size_t{1} << 16;

// --- input limit -----------------------------------------------------------

// Process state, set by the front end (set_default_input_limit).
InputLimit& default_limit() {
  static InputLimit limit;
  return limit;
}

MarkupLimit& default_markup_limit() {
  static MarkupLimit limit;
  return limit;
}

// Reads what `fd` holds into `out`: first the `expected` bytes that a
// regular file's size promises, into room already there, then whatever else
// comes (a file that grew, a pipe) in chunks, never past `limit` bytes
// (throws for `name`). false with errno set on a read error.
bool read_all(int fd, std::string& out, std::size_t expected, std::uint64_t limit,
              const std::string& name) {
  out.resize(expected);
  std::size_t have = 0;
  while (have < expected) {
    ssize_t n = ::read(fd, out.data() + have, expected - have);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return false;
    if (n == 0) break;
    have += static_cast<std::size_t>(n);
  }
  out.resize(have);
  char chunk[kChunk];
  for (;;) {
    ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return false;
    if (n == 0) return true;
    if (out.size() + static_cast<std::uint64_t>(n) > limit) throw_input_too_large(name);
    out.append(chunk, static_cast<std::size_t>(n));
  }
}

// --- signal cleanup ----------------------------------------------------------

// Paths to remove if a signal ends the program (remove_pending_files). Fixed
// storage and atomic states, because a signal handler may only read memory
// and call unlink(): 0 free, 1 being filled, 2 armed.
struct CleanupSlot {
  std::atomic<int> state{0};
  char path[PATH_MAX];
};
constexpr int kCleanupSlots = 64;
CleanupSlot g_cleanup[kCleanupSlots];

int register_cleanup(const std::string& path) {
  if (path.size() >= PATH_MAX) return -1;
  for (int i = 0; i < kCleanupSlots; ++i) {
    int expected = 0;
    if (g_cleanup[i].state.compare_exchange_strong(expected, 1)) {
      std::memcpy(g_cleanup[i].path, path.c_str(), path.size() + 1);
      g_cleanup[i].state.store(2);
      return i;
    }
  }
  return -1;  // 64 files at once: the rest are only removed on errors
}

void unregister_cleanup(int slot) {
  if (slot >= 0) g_cleanup[slot].state.store(0);
}

// Blocks the cleanup signals on this thread while a file is created and
// registered (or removed and unregistered): a signal in between would leave
// it behind, or remove another program's file of the same name.
class SignalBlock {
 public:
  SignalBlock() {
    sigset_t set;
    sigemptyset(&set);
    for (int s : detail::kCleanupSignals) sigaddset(&set, s);
    ::pthread_sigmask(SIG_BLOCK, &set, &old_);
  }
  SignalBlock(const SignalBlock&) = delete;
  SignalBlock& operator=(const SignalBlock&) = delete;
  ~SignalBlock() { ::pthread_sigmask(SIG_SETMASK, &old_, nullptr); }

 private:
  sigset_t old_{};
};

// --- locks -----------------------------------------------------------------

// Process state, set by the front end (set_removed_temporary_report).
RemovedTemporaryReport& removed_temporary_report() {
  static RemovedTemporaryReport report;
  return report;
}

std::mutex g_locks_mutex;
std::set<std::string>& held_locks() {
  static std::set<std::string> locks;
  return locks;
}

std::string directory_of(const std::string& path) {
  auto slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::string base_name(const std::string& path) {
  auto slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// "NAME.tmp." and 16 hex digits: what create_temporary names a file.
bool is_temporary_of(std::string_view entry, std::string_view base) {
  constexpr std::string_view kInfix = ".tmp.";
  if (entry.size() != base.size() + kInfix.size() + 16) return false;
  if (entry.substr(0, base.size()) != base) return false;
  if (entry.substr(base.size(), kInfix.size()) != kInfix) return false;
  for (char c : entry.substr(base.size() + kInfix.size())) {
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  }
  return true;
}

// With the target's lock held, a temporary file of it is one whose writer
// was killed (SIGKILL, a crash, a power cut): every writer holds the lock
// while its temporary file exists. Removed, and reported.
void remove_stale_temporaries(const std::string& target) {
  std::string dir = directory_of(target);
  std::string base = base_name(target);
  DIR* listing = ::opendir(dir.c_str());
  if (listing == nullptr) return;
  std::vector<std::string> stale;
  while (dirent* entry = ::readdir(listing)) {
    if (is_temporary_of(entry->d_name, base)) stale.emplace_back(entry->d_name);
  }
  ::closedir(listing);
  for (const auto& name : stale) {
    std::string path = target.find('/') == std::string::npos ? name : dir + "/" + name;
    if (::unlink(path.c_str()) == 0 && removed_temporary_report())
      removed_temporary_report()(path, target);
  }
}

// The process that made a lock file, when it says.
std::string lock_owner(const std::string& lock) {
  FileDescriptor fd(::open(lock.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC));
  if (fd.get() < 0) return {};
  char text[32] = {};
  ssize_t n = ::read(fd.get(), text, sizeof text - 1);
  if (n <= 0) return {};
  std::string pid(text, static_cast<std::size_t>(n));
  while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
  if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) return {};
  return pid;
}

// --- targets ---------------------------------------------------------------

struct Resolved {
  OutputTarget target;
  bool exists = false;
  struct stat info {};
};

// Follows symbolic links to the file they finally name (which may not
// exist yet), and says what kind of file that is.
Resolved resolve(const std::string& path) {
  Resolved r;
  if (path == "-") {
    r.target = {OutputKind::standard_output, path};
    return r;
  }
  std::string at = path;
  for (int hops = 0;; ++hops) {
    struct stat info {};
    if (::lstat(at.c_str(), &info) != 0) {
      if (errno != ENOENT) throw SystemError(path, "cannot open file", errno);
      r.target = {OutputKind::replaced, at};
      return r;
    }
    if (S_ISLNK(info.st_mode)) {
      if (hops == 40) throw SystemError(path, "cannot follow the symbolic link", ELOOP);
      std::string link(PATH_MAX, '\0');
      ssize_t n = ::readlink(at.c_str(), link.data(), link.size());
      if (n < 0) throw SystemError(path, "cannot follow the symbolic link", errno);
      link.resize(static_cast<std::size_t>(n));
      at = link.front() == '/' ? link : directory_of(at) + "/" + link;
      continue;
    }
    r.exists = true;
    r.info = info;
    if (S_ISREG(info.st_mode)) {
      r.target = {OutputKind::replaced, at};
    } else if (S_ISFIFO(info.st_mode) || S_ISCHR(info.st_mode)) {
      r.target = {OutputKind::written_through, at};
    } else if (S_ISDIR(info.st_mode)) {
      throw InputError("is a directory; expected a file", Location{path, 0, 0});
    } else {
      throw InputError(S_ISBLK(info.st_mode)
                           ? "is a block device; precon writes only files, FIFOs "
                             "and character devices"
                           : "is a socket; expected a file",
                       Location{path, 0, 0});
    }
    return r;
  }
}

// A new file beside `target` that nobody else can have opened: an
// unpredictable name, created exclusively, never through a symbolic link,
// registered for removal on a signal.
FileDescriptor create_temporary(const std::string& path, const std::string& target,
                                mode_t mode, std::string& temp, int& slot) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::uint64_t bits = 0;
    if (getrandom(&bits, sizeof bits, 0) != static_cast<ssize_t>(sizeof bits)) {
      bits = mix64(static_cast<std::uint64_t>(::getpid()) ^
                   (static_cast<std::uint64_t>(attempt) << 32) ^
                   reinterpret_cast<std::uintptr_t>(&bits));
    }
    char suffix[17];
    std::snprintf(suffix, sizeof suffix, "%016llx",
                  static_cast<unsigned long long>(bits));
    temp = target + ".tmp." + suffix;
    SignalBlock block;
    int fd =
        ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, mode);
    if (fd >= 0) {
      slot = register_cleanup(temp);
      return FileDescriptor(fd);
    }
    if (errno != EEXIST) throw SystemError(path, "cannot create a temporary file", errno);
  }
  throw SystemError(path, "cannot create a temporary file", EEXIST);
}

// The replaced file's owner (where the system lets us: root can give a
// file to anyone, others only to their own groups) and mode.
void keep_owner_and_mode(int fd, const std::string& path, const struct stat& old) {
  if (old.st_uid != ::geteuid() || old.st_gid != ::getegid()) {
    if (::fchown(fd, old.st_uid, old.st_gid) != 0) {
      if (errno != EPERM && errno != EINVAL)
        throw SystemError(path, "cannot keep the file's owner", errno);
      (void)::fchown(fd, static_cast<uid_t>(-1), old.st_gid);
    }
  }
  if (::fchmod(fd, old.st_mode & 07777) != 0)
    throw SystemError(path, "cannot keep the file's mode", errno);
}

// A rename is durable once the folder that holds it is on disk.
void sync_directory(const std::string& path, const std::string& target) {
  std::string dir = directory_of(target);
  FileDescriptor fd(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (fd.get() < 0) throw SystemError(path, "cannot flush the folder to disk", errno);
  // EINVAL: a file system that cannot sync folders (it has nothing to do).
  if (::fsync(fd.get()) != 0 && errno != EINVAL)
    throw SystemError(path, "cannot flush the folder to disk", errno);
}

// Writes through `write_into(fd)` (which returns 0 or an errno) straight to
// a written-through device or FIFO: nothing to replace.
template <typename WriteInto>
void write_directly(const std::string& path, const Resolved& r, WriteInto write_into) {
  FileDescriptor fd(::open(r.target.path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC));
  if (fd.get() < 0) throw SystemError(path, "cannot open file", errno);
  if (int error = write_into(fd.get()); error != 0)
    throw SystemError(path, "cannot write file", error);
  if (int error = fd.close(); error != 0)
    throw SystemError(path, "cannot write file", error);
}

// A regular file being replaced. Construction takes the target's lock and
// writes the new content through `write_into(fd)` into a temporary file,
// on disk when it returns; commit() renames it over the target and flushes
// the folder. A replacement never committed removes its temporary file, so
// any failure before the rename leaves the target as it was.
class Replacement {
 public:
  template <typename WriteInto>
  Replacement(const std::string& path, const Resolved& r, WriteInto write_into)
      : path_(path), target_(r.target.path), lock_(path) {
    // A replaced file's mode is set below; until then nobody else may read.
    FileDescriptor fd = create_temporary(
        path, target_, r.exists ? S_IRUSR | S_IWUSR : 0666, temp_, slot_);
    try {
      if (r.exists) keep_owner_and_mode(fd.get(), path, r.info);
      if (int error = write_into(fd.get()); error != 0)
        throw SystemError(path, "cannot write file", error);
      if (::fsync(fd.get()) != 0)
        throw SystemError(path, "cannot flush the file to disk", errno);
      if (int error = fd.close(); error != 0)
        throw SystemError(path, "cannot write file", error);
    } catch (...) {
      discard();
      throw;
    }
  }
  Replacement(const Replacement&) = delete;
  Replacement& operator=(const Replacement&) = delete;
  ~Replacement() {
    if (!committed_) discard();
  }

  void commit() {
    if (::rename(temp_.c_str(), target_.c_str()) != 0)
      throw SystemError(path_, "cannot replace the file", errno);
    committed_ = true;
    unregister_cleanup(slot_);
    sync_directory(path_, target_);
  }

 private:
  void discard() noexcept {
    SignalBlock block;
    ::unlink(temp_.c_str());
    unregister_cleanup(slot_);
    committed_ = true;  // nothing left to remove
  }

  std::string path_;
  std::string target_;
  FileLock lock_;
  std::string temp_;
  int slot_ = -1;
  bool committed_ = false;
};

// Turns badbit exceptions on for a stream while it lives, then gives the
// stream its own mask back (with the state it has then).
class BadbitThrows {
 public:
  explicit BadbitThrows(std::ostream& out) : out_(out), mask_(out.exceptions()) {
    out_.exceptions(mask_ | std::ios::badbit);
  }
  BadbitThrows(const BadbitThrows&) = delete;
  BadbitThrows& operator=(const BadbitThrows&) = delete;
  ~BadbitThrows() {
    std::ios::iostate state = out_.rdstate();
    out_.clear();
    out_.exceptions(mask_);
    try {
      out_.clear(state);  // throws only when the caller's own mask says so
    } catch (const std::ios_base::failure&) {
    }
  }

 private:
  std::ostream& out_;
  std::ios::iostate mask_;
};

// Writes `write` into the caller's standard output stream (what "-" names).
// A buffer that throws on a failed write (the checked standard output that
// apps/precon/process.cpp installs) ends it with its SystemError; a stream that goes
// bad otherwise is standard_output_error(EIO).
void write_standard_output(std::ostream* standard_output,
                           const std::function<void(std::ostream&)>& write) {
  if (standard_output == nullptr) {
    throw InputError("'-' (standard output) is not an output here; give a file");
  }
  std::ostream& out = *standard_output;
  if (!out) throw standard_output_error(EIO);
  BadbitThrows guard(out);
  try {
    write(out);
    out.flush();
  } catch (const std::ios_base::failure&) {
    throw standard_output_error(EIO);
  }
}

// A stream writer as write_to's `write_into`: the stream throws the
// SystemError of the first failed write.
auto stream_into(const std::string& path,
                 const std::function<void(std::ostream&)>& write) {
  return [&path, &write](int fd) {
    CheckedOutputBuffer buffer(fd, path);
    std::ostream out(&buffer);
    out.exceptions(std::ios::badbit);
    try {
      write(out);
      out.flush();
    } catch (const std::ios_base::failure&) {
      // The writer's own stream went bad (a failed write throws SystemError
      // from the buffer before this): the file is not what it meant to write.
      throw SystemError(path, "cannot write file", EIO);
    }
    return 0;
  };
}

// Writes `write` to where `path` leads: standard output (the caller's
// stream), a written-through device or FIFO, or a temporary file renamed over
// the target.
void write_to(const std::string& path, const std::function<void(std::ostream&)>& write,
              std::ostream* standard_output) {
  Resolved r = resolve(path);
  if (r.target.kind == OutputKind::standard_output) {
    write_standard_output(standard_output, write);
  } else if (r.target.kind == OutputKind::written_through) {
    write_directly(path, r, stream_into(path, write));
  } else {
    Replacement(path, r, stream_into(path, write)).commit();
  }
}

}  // namespace

// --- input -------------------------------------------------------------------

std::uint64_t input_limit() { return default_limit().bytes; }

void set_default_input_limit(InputLimit limit) { default_limit() = std::move(limit); }

void set_default_markup_limit(MarkupLimit limit) {
  default_markup_limit() = std::move(limit);
}

const MarkupLimit& markup_limit() { return default_markup_limit(); }

std::string byte_size_text(std::uint64_t bytes) {
  static constexpr const char* kUnits[] = {"bytes", "KiB", "MiB", "GiB", "TiB"};
  std::size_t unit = 0;
  while (unit + 1 < std::size(kUnits) && bytes % 1024 == 0 && bytes >= 1024) {
    bytes /= 1024;
    ++unit;
  }
  return std::to_string(bytes) + " " + kUnits[unit];
}

void set_removed_temporary_report(RemovedTemporaryReport report) {
  removed_temporary_report() = std::move(report);
}

std::optional<std::uint64_t> parse_byte_size(std::string_view text) {
  std::uint64_t unit = 1;
  if (!text.empty()) {
    switch (text.back()) {
      case 'K':
      case 'k':
        unit = std::uint64_t{1} << 10;
        break;
      case 'M':
      case 'm':
        unit = std::uint64_t{1} << 20;
        break;
      case 'G':
      case 'g':
        unit = std::uint64_t{1} << 30;
        break;
      case 'T':
      case 't':
        unit = std::uint64_t{1} << 40;
        break;
      default:
        break;
    }
    if (unit != 1) text.remove_suffix(1);
  }
  if (text.empty() || text.size() > 19) return std::nullopt;
  std::uint64_t value = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
    value = value * 10 + static_cast<std::uint64_t>(c - '0');
  }
  if (value == 0 || value > std::numeric_limits<std::uint64_t>::max() / unit)
    return std::nullopt;
  return value * unit;
}

void throw_input_too_large(const std::string& name) {
  const InputLimit& limit = default_limit();
  std::string how =
      limit.raised_with.empty() ? "" : " (raise it with " + limit.raised_with + ")";
  throw InputError("larger than the input limit of " + byte_size_text(limit.bytes) + how,
                   Location{name, 0, 0});
}

InputFile::InputFile(const std::string& path)
    : name_(path == "-" ? "<stdin>" : path),
      fd_(path == "-" ? FileDescriptor(STDIN_FILENO, /*owned=*/false)
                      : FileDescriptor(::open(path.c_str(), O_RDONLY | O_CLOEXEC))) {
  if (fd_.get() < 0) throw SystemError(path, "cannot open file", errno);
  struct stat info {};
  if (::fstat(fd_.get(), &info) != 0) throw SystemError(name_, "cannot read file", errno);
  if (S_ISDIR(info.st_mode)) {
    throw InputError("is a directory; expected a file", Location{name_, 0, 0});
  }
  regular_ = S_ISREG(info.st_mode);
  if (regular_) size_ = static_cast<std::uint64_t>(info.st_size);
  if (size_ > input_limit()) throw_input_too_large(name_);
}

std::string read_file(const std::string& path) {
  InputFile file(path);
  // Sized up front: growing the string would hold two copies of a large log.
  // Files whose size is unknown up front (pipes, /proc) are read to the end.
  auto expected = static_cast<std::size_t>(file.size());
  std::string content;
  detail::reserve_on_huge_pages(content, expected);
  if (!read_all(file.fd(), content, expected, input_limit(), file.name()))
    throw SystemError(file.name(), "cannot read file", errno);
  return content;
}

// --- output ------------------------------------------------------------------

OutputTarget resolve_output(const std::string& path) { return resolve(path).target; }

void write_file_atomically(const std::string& path, std::string_view content,
                           std::ostream* standard_output) {
  Resolved r = resolve(path);
  auto write_content = [&](int fd) { return write_all(fd, content); };
  if (r.target.kind == OutputKind::standard_output) {
    write_standard_output(standard_output, [&](std::ostream& out) {
      out.write(content.data(), static_cast<std::streamsize>(content.size()));
    });
  } else if (r.target.kind == OutputKind::written_through) {
    write_directly(path, r, write_content);
  } else {
    Replacement(path, r, write_content).commit();
  }
}

void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& write,
                           std::ostream* standard_output) {
  write_to(path, write, standard_output);
}

void write_files_atomically(const std::vector<FileContent>& files,
                            std::ostream* standard_output) {
  // Every replaced file is written and on disk before the first rename.
  std::vector<std::unique_ptr<Replacement>> pending;
  for (const FileContent& file : files) {
    Resolved r = resolve(file.path);
    if (r.target.kind == OutputKind::standard_output) {
      write_standard_output(standard_output, file.write);
    } else if (r.target.kind == OutputKind::written_through) {
      write_directly(file.path, r, stream_into(file.path, file.write));
    } else {
      pending.push_back(std::make_unique<Replacement>(
          file.path, r, stream_into(file.path, file.write)));
    }
  }
  for (auto& replacement : pending) replacement->commit();
}

FileLock::FileLock(const std::string& path) {
  Resolved r = resolve(path);
  if (r.target.kind != OutputKind::replaced) return;
  std::string lock = r.target.path + ".lock";
  {
    std::lock_guard<std::mutex> guard(g_locks_mutex);
    if (held_locks().count(lock) != 0) return;  // this process holds it already
  }
  {
    SignalBlock block;
    int fd =
        ::open(lock.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd < 0) {
      int error = errno;
      if (error != EEXIST) throw SystemError(lock, "cannot create the lock file", error);
      std::string owner = lock_owner(lock);
      throw SystemError(lock,
                        "another precon" +
                            (owner.empty() ? "" : " (process " + owner + ")") +
                            " is writing " + path +
                            "; if none is running, one was killed while "
                            "writing: remove " +
                            lock + " and try again",
                        std::error_code(EEXIST, std::system_category()));
    }
    FileDescriptor owned(fd);
    slot_ = register_cleanup(lock);
    lock_ = lock;
    std::string pid = std::to_string(::getpid()) + "\n";
    int error = write_all(fd, pid);
    if (error == 0) error = owned.close();
    if (error != 0) {
      ::unlink(lock.c_str());
      unregister_cleanup(slot_);
      lock_.clear();
      throw SystemError(lock, "cannot write the lock file", error);
    }
  }
  {
    std::lock_guard<std::mutex> guard(g_locks_mutex);
    held_locks().insert(lock_);
  }
  remove_stale_temporaries(r.target.path);
}

FileLock::~FileLock() {
  if (lock_.empty()) return;
  {
    std::lock_guard<std::mutex> guard(g_locks_mutex);
    held_locks().erase(lock_);
  }
  SignalBlock block;
  ::unlink(lock_.c_str());
  unregister_cleanup(slot_);
}

namespace detail {

void remove_pending_files() noexcept {
  for (auto& slot : g_cleanup) {
    if (slot.state.load() == 2) ::unlink(slot.path);
  }
}

}  // namespace detail

// --- descriptors ---------------------------------------------------------------

FileDescriptor::~FileDescriptor() {
  if (owned_ && fd_ >= 0) ::close(fd_);
}

int FileDescriptor::close() {
  int fd = fd_;
  fd_ = -1;
  if (!owned_ || fd < 0) return 0;
  // Linux closes the descriptor even when close() fails (EINTR too): never
  // retry, but the error is the write's (NFS reports a full disk here).
  return ::close(fd) == 0 ? 0 : errno;
}

int write_all(int fd, std::string_view data) {
  while (!data.empty()) {
    ssize_t n = ::write(fd, data.data(), data.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    data.remove_prefix(static_cast<std::size_t>(n));
  }
  return 0;
}

CheckedOutputBuffer::CheckedOutputBuffer(int fd, std::string name, std::string failure)
    : fd_(fd),
      name_(std::move(name)),
      failure_(std::move(failure)),
      buffer_(new char[kChunk]) {
  setp(buffer_, buffer_ + kChunk);
}

CheckedOutputBuffer::~CheckedOutputBuffer() {
  (void)drain();
  delete[] buffer_;
}

int CheckedOutputBuffer::drain() noexcept {
  if (pptr() != pbase()) used_ = true;
  if (error_ == 0) {
    error_ = write_all(
        fd_, std::string_view(pbase(), static_cast<std::size_t>(pptr() - pbase())));
  }
  setp(buffer_, buffer_ + kChunk);
  return error_;
}

void CheckedOutputBuffer::fail(int error) { throw SystemError(name_, failure_, error); }

CheckedOutputBuffer::int_type CheckedOutputBuffer::overflow(int_type c) {
  if (int error = drain(); error != 0) fail(error);
  if (c != traits_type::eof()) {
    *pptr() = static_cast<char>(c);
    pbump(1);
  }
  return traits_type::not_eof(c);
}

std::streamsize CheckedOutputBuffer::xsputn(const char* data, std::streamsize size) {
  auto n = static_cast<std::size_t>(size);
  if (n <= static_cast<std::size_t>(epptr() - pptr())) {
    std::memcpy(pptr(), data, n);
    pbump(static_cast<int>(n));
    return size;
  }
  // Larger than the room left: what is buffered, then this, straight out.
  if (int error = drain(); error != 0) fail(error);
  if (n < kChunk) {
    std::memcpy(pptr(), data, n);
    pbump(static_cast<int>(n));
    return size;
  }
  used_ = true;
  if (error_ = write_all(fd_, std::string_view(data, n)); error_ != 0) fail(error_);
  return size;
}

int CheckedOutputBuffer::sync() {
  if (int error = drain(); error != 0) fail(error);
  return 0;
}

SystemError standard_output_error(int error) {
  return SystemError("", "write error on standard output", error);
}

}  // namespace precon
