#include "util/files.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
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

// --- names -----------------------------------------------------------------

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

bool all_digits(std::string_view text) {
  return !text.empty() && text.find_first_not_of("0123456789") == std::string_view::npos;
}

// The longest name the folder's file system takes (255 bytes on most).
std::size_t name_limit(int folder) {
  long limit = ::fpathconf(folder, _PC_NAME_MAX);
  return limit > 0 ? static_cast<std::size_t>(limit) : NAME_MAX;
}

// `name` cut to at most `room` bytes for a name made from it (TARGET.lock,
// TARGET.tmp.…): as it is when it fits; else its first bytes (whole UTF-8
// characters) and "~" and a hash of all of it, so that two long names with
// one start keep apart and a long name that the file system takes can be
// written (its temporary file's name was 21 bytes longer, and refused).
std::string fitted(const std::string& name, std::size_t room) {
  if (name.size() <= room) return name;
  constexpr std::size_t kHashPart = 17;  // "~" and 16 hex digits
  std::size_t keep = room > kHashPart ? room - kHashPart : 0;
  while (keep > 0 && (static_cast<unsigned char>(name[keep]) & 0xC0) == 0x80) --keep;
  Fnv1a hash;
  hash += name;
  return name.substr(0, keep) + "~" +
         hash.hex().substr(std::string_view("fnv1a64:").size());
}

constexpr std::string_view kTemporaryInfix = ".tmp.";
constexpr std::size_t kTemporarySuffix = kTemporaryInfix.size() + 16;  // 16 hex digits
constexpr std::string_view kLockSuffix = ".lock";

// "STEM.tmp." and 16 hex digits: what create_temporary names a file.
bool is_temporary_of(std::string_view entry, std::string_view stem) {
  if (entry.size() != stem.size() + kTemporarySuffix) return false;
  if (entry.substr(0, stem.size()) != stem) return false;
  if (entry.substr(stem.size(), kTemporaryInfix.size()) != kTemporaryInfix) return false;
  for (char c : entry.substr(stem.size() + kTemporaryInfix.size())) {
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  }
  return true;
}

// The symbolic link `at` points to ("" when it is none or cannot be read).
std::string read_link(const std::string& at) {
  std::string link(PATH_MAX, '\0');
  ssize_t n = ::readlink(at.c_str(), link.data(), link.size());
  if (n <= 0 || static_cast<std::size_t>(n) == link.size()) return {};
  link.resize(static_cast<std::size_t>(n));
  return link;
}

// --- descriptors named by path -------------------------------------------------

// A descriptor that a path names through /proc.
struct NamedDescriptor {
  int fd = -1;
  bool own = false;  // this process's (/proc/self/fd/N and its aliases)
};

// The process whose descriptor folder `folder` (a path without links) is:
// /proc/PID/fd or /proc/PID/task/TID/fd.
std::optional<long> descriptor_folder_process(std::string_view folder) {
  constexpr std::string_view kProc = "/proc/";
  constexpr std::string_view kFd = "/fd";
  if (!folder.starts_with(kProc) || !folder.ends_with(kFd)) return std::nullopt;
  std::string_view middle =
      folder.substr(kProc.size(), folder.size() - kProc.size() - kFd.size());
  std::string_view pid = middle.substr(0, middle.find('/'));
  std::string_view rest = middle.substr(pid.size());
  constexpr std::string_view kTask = "/task/";
  if (!all_digits(pid) || pid.size() > 9) return std::nullopt;
  if (!rest.empty() &&
      !(rest.starts_with(kTask) && all_digits(rest.substr(kTask.size()))))
    return std::nullopt;
  return std::stol(std::string(pid));
}

// The descriptor `at` is, when it is an entry of a descriptor folder.
std::optional<NamedDescriptor> descriptor_entry(const std::string& at) {
  std::string name = base_name(at);
  if (!all_digits(name) || name.size() > 9) return std::nullopt;
  char folder[PATH_MAX];
  if (::realpath(directory_of(at).c_str(), folder) == nullptr) return std::nullopt;
  std::optional<long> process = descriptor_folder_process(folder);
  if (!process) return std::nullopt;
  return NamedDescriptor{std::stoi(name), *process == static_cast<long>(::getpid())};
}

// The descriptor `path` names: an entry of /proc/PID/fd (or of /dev/fd, a
// link to /proc/self/fd), or a link that leads to one (/dev/stdout). Links
// are read here only to recognize such a name: what is then written is the
// descriptor itself, or a file the kernel opens, never a path found here.
std::optional<NamedDescriptor> named_descriptor(const std::string& path) {
  std::string at = path;
  for (int hops = 0; hops < 40; ++hops) {
    struct stat info {};
    int status = ::lstat(at.c_str(), &info);
    if (status == 0 && !S_ISLNK(info.st_mode)) return std::nullopt;
    if (status != 0 && errno != ENOENT) return std::nullopt;
    // A closed descriptor's entry is not there, and is still one.
    if (auto named = descriptor_entry(at)) return named;
    if (status != 0) return std::nullopt;
    std::string link = read_link(at);
    if (link.empty()) return std::nullopt;
    at = link.front() == '/' ? link : directory_of(at) + "/" + link;
  }
  return std::nullopt;
}

}  // namespace

// --- targets ---------------------------------------------------------------

namespace detail {

// Where a write goes, found by the kernel's path walk (its rules for
// symbolic links, fs.protected_symlinks, apply). A replaced file is a name
// in a folder held open: the temporary file, the rename and the lock are
// made relative to it (openat, renameat), never by a path walked again.
struct OutputPlace {
  OutputTarget target;
  FileDescriptor folder{-1};
  std::string folder_path;  // "" for the current folder of a bare name
  std::string name;         // the file's name in `folder`
  bool exists = false;      // a file to replace (its stat in `info`)
  // A link to nothing: its target is made (through the link, by the kernel)
  // when the write starts; until then `folder` and `name` are the link's.
  bool dangling = false;
  bool created = false;  // that target, made empty: removed if the write fails
  struct stat info {};

  // The file's stat, not following a link (false with errno on failure).
  bool look(struct stat& found) const {
    return ::fstatat(folder.get(), name.c_str(), &found, AT_SYMLINK_NOFOLLOW) == 0;
  }
  // The path of an entry of the folder, for messages and the signal registry.
  [[nodiscard]] std::string path_of(const std::string& entry) const {
    if (folder_path.empty()) return entry;
    return folder_path == "/" ? "/" + entry : folder_path + "/" + entry;
  }
};

}  // namespace detail

namespace {

using detail::OutputPlace;

// The folder `folder` of `path`, opened by the kernel's path walk. Its
// failure names the path given and the folder: "out/m.json: its folder out/
// does not exist", not a file precon would have made there (its lock).
FileDescriptor open_folder(const std::string& path, const std::string& folder) {
  FileDescriptor fd(
      ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (fd.get() >= 0) return fd;
  int error = errno;
  std::string named = folder.ends_with('/') ? folder : folder + "/";
  std::error_code code(error, std::system_category());
  if (error == ENOENT)
    throw SystemError(path, "its folder " + named + " does not exist", code);
  if (error == ENOTDIR) {
    throw SystemError(
        path, "its folder " + named + " is not a folder (a part of it is a file)", code);
  }
  throw SystemError(path, "cannot open its folder " + named, error);
}

bool same_file(const struct stat& a, const struct stat& b) {
  return a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

[[noreturn]] void throw_changed(const std::string& path) {
  throw SystemError(path, "changed while precon opened it; try again",
                    std::error_code(ESTALE, std::system_category()));
}

// The kernel would not follow the link at `place`: its reason, and for
// EACCES from another user's link in a shared sticky folder, why.
[[noreturn]] void throw_unfollowed(const std::string& path, const OutputPlace& place,
                                   int error) {
  std::string doing = "cannot follow the symbolic link";
  struct stat link {};
  struct stat folder {};
  if (error == EACCES && place.look(link) && ::fstat(place.folder.get(), &folder) == 0 &&
      (folder.st_mode & S_ISVTX) != 0 && link.st_uid != ::geteuid() &&
      link.st_uid != folder.st_uid) {
    doing +=
        " (another user's link in a shared sticky folder, which the system refuses to "
        "follow: fs.protected_symlinks)";
  }
  throw SystemError(path, doing, error);
}

// What kind of file `info` is, for a write to `path`: a regular file is
// replaced, a FIFO or a character device written through, anything else
// refused.
OutputKind kind_of(const std::string& path, const struct stat& info) {
  if (S_ISREG(info.st_mode)) return OutputKind::replaced;
  if (S_ISFIFO(info.st_mode) || S_ISCHR(info.st_mode)) return OutputKind::written_through;
  if (S_ISDIR(info.st_mode))
    throw InputError("is a directory; expected a file", Location{path, 0, 0});
  throw InputError(S_ISBLK(info.st_mode)
                       ? "is a block device; precon writes only files, FIFOs "
                         "and character devices"
                       : "is a socket; expected a file",
                   Location{path, 0, 0});
}

// Moves `place` to the file `fd` is open on (which the kernel reached
// through a link): its folder opened, and checked to hold that very file
// under that name, so that the rename replaces what the kernel reached.
void move_to_file_of(const std::string& path, int fd, const struct stat& info,
                     OutputPlace& place) {
  std::string final_path = read_link("/proc/self/fd/" + std::to_string(fd));
  if (final_path.empty() || final_path.front() != '/')
    throw SystemError(path,
                      "cannot follow the symbolic link (its target is found in /proc)",
                      errno != 0 ? errno : ENOENT);
  place.folder_path = directory_of(final_path);
  place.name = base_name(final_path);
  place.folder = open_folder(path, place.folder_path);
  struct stat there {};
  if (!place.look(there) || !same_file(there, info)) throw_changed(path);
  place.target.path = final_path;
}

// `place` is a symbolic link: the kernel follows it (O_PATH opens without
// touching the file), and says what it reached, or that it may not.
void follow_link(const std::string& path, OutputPlace& place) {
  FileDescriptor reached(
      ::openat(place.folder.get(), place.name.c_str(), O_PATH | O_CLOEXEC));
  if (reached.get() < 0) {
    int error = errno;
    if (error != ENOENT) throw_unfollowed(path, place, error);
    place.dangling = true;  // made when the write starts (Replacement)
    place.target.kind = OutputKind::replaced;
    return;
  }
  struct stat info {};
  if (::fstat(reached.get(), &info) != 0)
    throw SystemError(path, "cannot open file", errno);
  place.target.kind = kind_of(path, info);
  // A FIFO or a device is opened through the link when written.
  if (place.target.kind != OutputKind::replaced) return;
  move_to_file_of(path, reached.get(), info, place);
  place.exists = true;
  place.info = info;
}

// Where a write to `path` goes (see files.hpp): its folder opened by the
// kernel, and what its last component is, looked at without following it.
OutputPlace resolve(const std::string& path) {
  OutputPlace place;
  place.target.path = path;
  if (path == "-") {
    place.target.kind = OutputKind::standard_output;
    return place;
  }
  if (auto named = named_descriptor(path)) {
    place.target.kind = OutputKind::descriptor;
    place.target.descriptor = named->own ? named->fd : -1;
    return place;
  }
  place.folder_path = path.find('/') == std::string::npos ? "" : directory_of(path);
  place.name = base_name(path);
  place.folder = open_folder(path, place.folder_path);
  if (place.name.empty())  // "out/": the folder itself
    throw InputError("is a directory; expected a file", Location{path, 0, 0});
  struct stat info {};
  if (!place.look(info)) {
    if (errno != ENOENT) throw SystemError(path, "cannot open file", errno);
    place.target.kind = OutputKind::replaced;  // a new file
    return place;
  }
  if (S_ISLNK(info.st_mode)) {
    follow_link(path, place);
    return place;
  }
  place.target.kind = kind_of(path, info);
  place.exists = place.target.kind == OutputKind::replaced;
  place.info = info;
  return place;
}

// With the target's lock held, a temporary file of it is one whose writer
// was killed (SIGKILL, a crash, a power cut): every writer holds the lock
// while its temporary file exists. Removed, and reported.
void remove_stale_temporaries(const OutputPlace& place) {
  int copy = ::fcntl(place.folder.get(), F_DUPFD_CLOEXEC, 0);
  if (copy < 0) return;
  DIR* listing = ::fdopendir(copy);
  if (listing == nullptr) {
    ::close(copy);
    return;
  }
  ::rewinddir(listing);  // the copy shares the folder's reading position
  std::string stem =
      fitted(place.name, name_limit(place.folder.get()) - kTemporarySuffix);
  std::vector<std::string> stale;
  while (dirent* entry = ::readdir(listing)) {
    if (is_temporary_of(entry->d_name, stem)) stale.emplace_back(entry->d_name);
  }
  ::closedir(listing);
  std::string target = place.path_of(place.name);
  for (const auto& name : stale) {
    if (::unlinkat(place.folder.get(), name.c_str(), 0) == 0 &&
        removed_temporary_report())
      removed_temporary_report()(place.path_of(name), target);
  }
}

// The process that made the lock file open at `fd`, when it says.
std::string lock_owner(int fd) {
  char text[32] = {};
  ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
  if (n <= 0) return {};
  std::string pid(text, static_cast<std::size_t>(n));
  while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
  if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) return {};
  return pid;
}

// Whether process `pid` (a lock's owner) is gone: kill(pid, 0) finds no such
// process. Another user's process (EPERM) is there; so is any pid that is
// not a plain positive number here.
bool process_gone(const std::string& pid) {
  if (pid.empty() || pid.size() > 9) return false;
  long number = std::strtol(pid.c_str(), nullptr, 10);
  if (number <= 0) return false;
  return ::kill(static_cast<pid_t>(number), 0) != 0 && errno == ESRCH;
}

// Whether `name` in `folder` is still the file open at `fd`.
bool still_named(int fd, int folder, const std::string& name) {
  struct stat opened {};
  struct stat named {};
  return ::fstat(fd, &opened) == 0 &&
         ::fstatat(folder, name.c_str(), &named, AT_SYMLINK_NOFOLLOW) == 0 &&
         opened.st_dev == named.st_dev && opened.st_ino == named.st_ino;
}

// What is at `name` in `folder` when an exclusive create of the lock found
// one there.
enum class HeldLock { busy, stale, gone };

// A lock file left by a writer that is gone: nobody holds its flock (every
// writer holds it while it writes, and the kernel releases it whatever ends
// the process) and the process it names does not exist (or it names none:
// its writer was killed before it wrote its pid). `owner` is set to
// the process it names. With the flock held, the stale file is removed (the
// name checked to be that file still), so that the caller's next exclusive
// create takes the lock over; a second process that looked at the same file
// finds the flock taken, or the name gone. `gone`: the name went away
// meanwhile (its writer finished): try again.
HeldLock look_at_held_lock(int folder, const std::string& name, std::string& owner) {
  FileDescriptor fd(::openat(folder, name.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC));
  if (fd.get() < 0) return errno == ENOENT ? HeldLock::gone : HeldLock::busy;
  owner = lock_owner(fd.get());
  if (::flock(fd.get(), LOCK_EX | LOCK_NB) != 0) return HeldLock::busy;
  struct stat held {};
  struct stat there {};
  if (::fstat(fd.get(), &held) != 0) return HeldLock::busy;
  if (::fstatat(folder, name.c_str(), &there, AT_SYMLINK_NOFOLLOW) != 0)
    return errno == ENOENT ? HeldLock::gone : HeldLock::busy;
  if (held.st_dev != there.st_dev || held.st_ino != there.st_ino) return HeldLock::gone;
  owner = lock_owner(fd.get());  // read again under the flock
  // No pid, and no flock: its writer was killed between creating it and
  // writing the pid, or is between creating it and taking the flock, and
  // then finds its name gone once it has the flock, and starts again.
  if (!owner.empty() && !process_gone(owner)) return HeldLock::busy;
  if (::unlinkat(folder, name.c_str(), 0) != 0) return HeldLock::busy;
  return HeldLock::stale;
}

// A new file beside the target that nobody else can have opened: an
// unpredictable name, created exclusively in the target's folder, never
// through a symbolic link, registered for removal on a signal.
FileDescriptor create_temporary(const std::string& path, const OutputPlace& place,
                                mode_t mode, std::string& temp, int& slot) {
  std::string stem =
      fitted(place.name, name_limit(place.folder.get()) - kTemporarySuffix);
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
    temp = stem + std::string(kTemporaryInfix) + suffix;
    SignalBlock block;
    int fd = ::openat(place.folder.get(), temp.c_str(),
                      O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, mode);
    if (fd >= 0) {
      slot = register_cleanup(place.path_of(temp));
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

// Writes through `write_into(fd)` (which returns 0 or an errno) to a target
// that is written in place, never replaced: a FIFO or a device (opened
// through a link by the kernel, and checked to be one still), or a
// descriptor named by path: this process's own written as it is (a
// shell's `>> a.log` appends; /dev/stdout after what `standard_output`
// holds), another's file opened by the kernel and appended to.
template <typename WriteInto>
void write_in_place(const std::string& path, const OutputPlace& place,
                    WriteInto write_into, std::ostream* standard_output) {
  if (place.target.kind == OutputKind::descriptor && place.target.descriptor >= 0) {
    if (place.target.descriptor == STDOUT_FILENO && standard_output != nullptr)
      standard_output->flush();
    if (int error = write_into(place.target.descriptor); error != 0)
      throw SystemError(path, "cannot write file", error);
    return;
  }
  FileDescriptor fd(place.target.kind == OutputKind::descriptor
                        ? ::open(path.c_str(), O_WRONLY | O_APPEND | O_NOCTTY | O_CLOEXEC)
                        : ::openat(place.folder.get(), place.name.c_str(),
                                   O_WRONLY | O_NOCTTY | O_CLOEXEC));
  if (fd.get() < 0) throw SystemError(path, "cannot open file", errno);
  struct stat info {};
  if (::fstat(fd.get(), &info) != 0) throw SystemError(path, "cannot open file", errno);
  // A regular file put there since: written in place it would be neither
  // old nor new (and another process's descriptor may be one, appended to).
  if (place.target.kind == OutputKind::written_through && S_ISREG(info.st_mode))
    throw_changed(path);
  if (int error = write_into(fd.get()); error != 0)
    throw SystemError(path, "cannot write file", error);
  if (int error = fd.close(); error != 0)
    throw SystemError(path, "cannot write file", error);
}

// A regular file being replaced. Construction takes the target's lock and
// writes the new content through `write_into(fd)` into a temporary file,
// on disk when it returns; commit() renames it over the target and flushes
// the folder. A replacement never committed removes its temporary file
// (and a dangling link's target it made), so any failure before the rename
// leaves the target as it was.
class Replacement {
 public:
  template <typename WriteInto>
  Replacement(const std::string& path, OutputPlace place, WriteInto write_into)
      : path_(path), place_(std::move(place)), lock_(place_, path) {
    if (place_.dangling) make_link_target();
    // A replaced file's mode is set below; until then nobody else may read.
    FileDescriptor fd = create_temporary(
        path, place_, place_.exists ? S_IRUSR | S_IWUSR : 0666, temp_, slot_);
    try {
      if (place_.exists) keep_owner_and_mode(fd.get(), path, place_.info);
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
    if (::renameat(place_.folder.get(), temp_.c_str(), place_.folder.get(),
                   place_.name.c_str()) != 0)
      throw SystemError(path_, "cannot replace the file", errno);
    committed_ = true;
    unregister_cleanup(slot_);
    // A rename is durable once the folder that holds it is on disk. EINVAL:
    // a file system that cannot sync folders (it has nothing to do).
    if (::fsync(place_.folder.get()) != 0 && errno != EINVAL)
      throw SystemError(path_, "cannot flush the folder to disk", errno);
  }

 private:
  // The target a dangling link names, made empty through the link by the
  // kernel (which may refuse it), so that the file it made is the one
  // replaced: precon never follows the link itself.
  void make_link_target() {
    FileDescriptor made(::openat(place_.folder.get(), place_.name.c_str(),
                                 O_WRONLY | O_CREAT | O_NOCTTY | O_NONBLOCK | O_CLOEXEC,
                                 0666));
    if (made.get() < 0) throw_unfollowed(path_, place_, errno);
    struct stat info {};
    if (::fstat(made.get(), &info) != 0)
      throw SystemError(path_, "cannot open file", errno);
    if (!S_ISREG(info.st_mode)) throw_changed(path_);
    move_to_file_of(path_, made.get(), info, place_);
    place_.dangling = false;
    place_.info = info;
    // Empty: made now (or just before by another, and empty still).
    place_.created = info.st_size == 0;
    place_.exists = !place_.created;
  }

  void discard() noexcept {
    SignalBlock block;
    if (!temp_.empty()) ::unlinkat(place_.folder.get(), temp_.c_str(), 0);
    unregister_cleanup(slot_);
    committed_ = true;  // nothing left to remove
    struct stat now {};
    if (place_.created && place_.look(now) && same_file(now, place_.info) &&
        now.st_size == 0)
      ::unlinkat(place_.folder.get(), place_.name.c_str(), 0);
  }

  std::string path_;
  OutputPlace place_;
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

// A stream writer as a `write_into`: the stream throws the SystemError of
// the first failed write.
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
// stream), a target written in place, or a temporary file renamed over the
// target.
void write_to(const std::string& path, const std::function<void(std::ostream&)>& write,
              std::ostream* standard_output) {
  OutputPlace place = resolve(path);
  if (place.target.kind == OutputKind::standard_output) {
    write_standard_output(standard_output, write);
  } else if (place.target.kind == OutputKind::replaced) {
    Replacement(path, std::move(place), stream_into(path, write)).commit();
  } else {
    write_in_place(path, place, stream_into(path, write), standard_output);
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
  OutputPlace place = resolve(path);
  auto write_content = [&](int fd) { return write_all(fd, content); };
  if (place.target.kind == OutputKind::standard_output) {
    write_standard_output(standard_output, [&](std::ostream& out) {
      out.write(content.data(), static_cast<std::streamsize>(content.size()));
    });
  } else if (place.target.kind == OutputKind::replaced) {
    Replacement(path, std::move(place), write_content).commit();
  } else {
    write_in_place(path, place, write_content, standard_output);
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
    OutputPlace place = resolve(file.path);
    if (place.target.kind == OutputKind::standard_output) {
      write_standard_output(standard_output, file.write);
    } else if (place.target.kind == OutputKind::replaced) {
      pending.push_back(std::make_unique<Replacement>(
          file.path, std::move(place), stream_into(file.path, file.write)));
    } else {
      write_in_place(file.path, place, stream_into(file.path, file.write),
                     standard_output);
    }
  }
  for (auto& replacement : pending) replacement->commit();
}

FileLock::FileLock(const std::string& path) { take(resolve(path), path); }

FileLock::FileLock(const detail::OutputPlace& place, const std::string& path) {
  take(place, path);
}

void FileLock::take(const detail::OutputPlace& place, const std::string& path) {
  if (place.target.kind != OutputKind::replaced) return;
  const int folder = place.folder.get();
  std::string name = fitted(place.name, name_limit(folder) - kLockSuffix.size()) +
                     std::string(kLockSuffix);
  std::string lock = place.path_of(name);
  // A failure names the path given first: the lock is precon's, not the user's.
  const std::string cannot_create = "cannot create its lock file " + lock;
  // Which locks this process holds: by the folder itself, however named.
  struct stat folder_info {};
  if (::fstat(folder, &folder_info) != 0) throw SystemError(path, cannot_create, errno);
  std::string key = std::to_string(folder_info.st_dev) + ":" +
                    std::to_string(folder_info.st_ino) + "/" + name;
  {
    std::lock_guard<std::mutex> guard(g_locks_mutex);
    if (held_locks().count(key) != 0) return;  // this process holds it already
  }
  FileDescriptor copy(::fcntl(folder, F_DUPFD_CLOEXEC, 0));
  if (copy.get() < 0) throw SystemError(path, cannot_create, errno);
  // A few rounds: a lock whose writer is gone is removed and created again,
  // and one that went away as it was looked at is created again.
  for (int round = 0;; ++round) {
    SignalBlock block;
    int fd = ::openat(folder, name.c_str(),
                      O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd < 0) {
      int error = errno;
      if (error != EEXIST) throw SystemError(path, cannot_create, error);
      std::string owner;
      HeldLock held = round < 4 ? look_at_held_lock(folder, name, owner) : HeldLock::busy;
      // Taken over: said as a killed writer's temporary file is.
      if (held == HeldLock::stale && removed_temporary_report())
        removed_temporary_report()(lock, path);
      if (held != HeldLock::busy) continue;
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
    // The flock first, then the pid: a lock without its flock is one whose
    // writer is gone (look_at_held_lock). One taken over between the
    // create and the flock is no longer at the name: start again.
    // A file system without flock (NFS without its lock manager) refuses
    // it to every writer alike: its locks are then never taken over.
    bool flocked = ::flock(fd, LOCK_EX) == 0;
    if (flocked && !still_named(fd, folder, name)) {
      unregister_cleanup(slot_);
      if (round < 8) continue;
      throw SystemError(path, cannot_create, EAGAIN);
    }
    int error = write_all(fd, std::to_string(::getpid()) + "\n");
    // The pid written, the file is closed as every written file is, its
    // close checked (a file system may report a failed write only there),
    // and the flock held on a read-only descriptor of it. In the moment
    // between, the lock names a running writer: nobody takes it over.
    FileDescriptor held(-1);
    if (error == 0) {
      held = FileDescriptor(::openat(folder, name.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC));
      error = held.get() < 0 ? errno : owned.close();
    }
    if (error == 0 && flocked && ::flock(held.get(), LOCK_EX) != 0) error = errno;
    if (error != 0) {
      ::unlinkat(folder, name.c_str(), 0);
      unregister_cleanup(slot_);
      throw SystemError(path, "cannot write its lock file " + lock, error);
    }
    lock_fd_ = std::move(held);
    break;
  }
  lock_ = std::move(lock);
  name_ = std::move(name);
  key_ = std::move(key);
  folder_ = std::move(copy);
  {
    std::lock_guard<std::mutex> guard(g_locks_mutex);
    held_locks().insert(key_);
  }
  // A dangling link's lock is beside the link: no temporaries of its target there.
  if (!place.dangling) remove_stale_temporaries(place);
}

FileLock::~FileLock() {
  if (lock_.empty()) return;
  {
    std::lock_guard<std::mutex> guard(g_locks_mutex);
    held_locks().erase(key_);
  }
  SignalBlock block;
  // Removed before its flock is released (lock_fd_ closes after this):
  // whoever takes the flock next finds the name gone.
  ::unlinkat(folder_.get(), name_.c_str(), 0);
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

FileDescriptor& FileDescriptor::operator=(FileDescriptor&& other) noexcept {
  if (this != &other) {
    if (owned_ && fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    owned_ = other.owned_;
    other.fd_ = -1;
  }
  return *this;
}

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
