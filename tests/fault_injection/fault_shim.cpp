// An LD_PRELOAD library that makes the n-th call of one system call fail,
// for the fault-injection tests (tests/fault_injection_test.cpp) and slows
// writes down for the kill-during-write tests. Only calls on files under
// FAULT_PATH count: descriptors opened there for writing and their
// duplicates (write, fsync, fdatasync, close), folders opened there (fsync),
// creations there (open and openat with O_CREAT), renames and links into it,
// and opens that follow a symbolic link there (O_PATH, as precon has the
// kernel follow one); a name opened relative to a folder opened there
// (openat, renameat) is there too; with FAULT_STDOUT=1 also writes to and the
// close of descriptor 1.
//   FAULT_CALL=write|fsync|fdatasync|close|rename|open|link|follow  the call
//                      to fail (follow: as the kernel refuses to follow a
//                      link, fs.protected_symlinks, with FAULT_ERRNO=13)
//   FAULT_N=n          fail its n-th counted call (0 or unset: only count)
//   FAULT_ERRNO=e      the errno it fails with (default ENOSPC)
//   FAULT_COUNT_FILE=f at exit, "CALL COUNT" lines of the counted calls
//   FAULT_SHORT=k      write at most k bytes per counted write (short writes)
//   FAULT_DELAY_US=u   sleep u microseconds before each counted write
#include <dlfcn.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>

enum { kWrite, kFsync, kFdatasync, kClose, kRename, kOpen, kLink, kFollow, kCalls };
const char* const kNames[kCalls] = {"write",  "fsync", "fdatasync", "close",
                                    "rename", "open",  "link",      "follow"};
enum { kMaxFd = 65536 };
// 1: opened under FAULT_PATH for writing; 2: a folder there.
static unsigned char g_kind[kMaxFd];
static long g_count[kCalls];
static int g_fail_call = -1;
static long g_fail_n;
static int g_errno = ENOSPC;
static long g_short;
static long g_delay_us;
static const char* g_path;
static bool g_ready;

static void setup() {
  if (g_ready) return;
  g_ready = true;
  g_path = getenv("FAULT_PATH");
  const char* call = getenv("FAULT_CALL");
  for (int i = 0; call != nullptr && i < kCalls; ++i)
    if (strcmp(call, kNames[i]) == 0) g_fail_call = i;
  const char* n = getenv("FAULT_N");
  g_fail_n = n != nullptr ? atol(n) : 0;
  const char* e = getenv("FAULT_ERRNO");
  if (e != nullptr) g_errno = atoi(e);
  const char* s = getenv("FAULT_SHORT");
  g_short = s != nullptr ? atol(s) : 0;
  const char* d = getenv("FAULT_DELAY_US");
  g_delay_us = d != nullptr ? atol(d) : 0;
  const char* out = getenv("FAULT_STDOUT");
  if (out != nullptr && strcmp(out, "1") == 0) g_kind[1] = 1;
}

static bool under(const char* path) {
  return g_path != nullptr && *g_path != '\0' && path != nullptr &&
         strstr(path, g_path) != nullptr;
}

// A name relative to `dirfd` (openat, renameat): there when the folder is.
static bool under_at(int dirfd, const char* path) {
  if (under(path)) return true;
  return path != nullptr && path[0] != '/' && dirfd >= 0 && dirfd < kMaxFd &&
         g_kind[dirfd] == 2;
}

// Counts a call; 1 when this one must fail.
static bool fails(int call) {
  ++g_count[call];
  return call == g_fail_call && g_fail_n > 0 && g_count[call] == g_fail_n;
}

template <typename F>
F real(const char* name) {
  return reinterpret_cast<F>(dlsym(RTLD_NEXT, name));
}
#define REAL(name, type) real<type>(name)

static int after_open(int fd, bool there, int flags) {
  if (fd >= 0 && fd < kMaxFd) {
    g_kind[fd] = 0;
    if (there) {
      if ((flags & O_DIRECTORY) != 0)
        g_kind[fd] = 2;
      else if ((flags & O_ACCMODE) != O_RDONLY)
        g_kind[fd] = 1;
    }
  }
  return fd;
}

// Whether `path` (relative to `dirfd` when `at`) is a symbolic link.
static bool is_link(int dirfd, int at, const char* path) {
  struct stat info;
  int status = at ? fstatat(dirfd, path, &info, AT_SYMLINK_NOFOLLOW)
                  : fstatat(AT_FDCWD, path, &info, AT_SYMLINK_NOFOLLOW);
  return status == 0 && S_ISLNK(info.st_mode);
}

static int open_any(const char* name, int dirfd, int at, const char* path, int flags,
                    mode_t mode) {
  setup();
  bool there = at ? under_at(dirfd, path) : under(path);
  if ((flags & O_CREAT) != 0 && there && fails(kOpen)) {
    errno = g_errno;
    return -1;
  }
  if ((flags & O_PATH) != 0 && (flags & O_NOFOLLOW) == 0 && there &&
      is_link(dirfd, at, path) && fails(kFollow)) {
    errno = g_errno;
    return -1;
  }
  int fd;
  if (at) {
    fd = REAL(name, int (*)(int, const char*, int, ...))(dirfd, path, flags, mode);
  } else {
    fd = REAL(name, int (*)(const char*, int, ...))(path, flags, mode);
  }
  return after_open(fd, there, flags);
}

extern "C" {

int open(const char* path, int flags, ...) {
  va_list args;
  va_start(args, flags);
  mode_t mode =
      (flags & (O_CREAT | __O_TMPFILE)) != 0 ? static_cast<mode_t>(va_arg(args, int)) : 0;
  va_end(args);
  return open_any("open", 0, 0, path, flags, mode);
}
int open64(const char* path, int flags, ...) {
  va_list args;
  va_start(args, flags);
  mode_t mode =
      (flags & (O_CREAT | __O_TMPFILE)) != 0 ? static_cast<mode_t>(va_arg(args, int)) : 0;
  va_end(args);
  return open_any("open64", 0, 0, path, flags, mode);
}
int openat(int dirfd, const char* path, int flags, ...) {
  va_list args;
  va_start(args, flags);
  mode_t mode =
      (flags & (O_CREAT | __O_TMPFILE)) != 0 ? static_cast<mode_t>(va_arg(args, int)) : 0;
  va_end(args);
  return open_any("openat", dirfd, 1, path, flags, mode);
}
int openat64(int dirfd, const char* path, int flags, ...) {
  va_list args;
  va_start(args, flags);
  mode_t mode =
      (flags & (O_CREAT | __O_TMPFILE)) != 0 ? static_cast<mode_t>(va_arg(args, int)) : 0;
  va_end(args);
  return open_any("openat64", dirfd, 1, path, flags, mode);
}

ssize_t write(int fd, const void* data, size_t size) {
  setup();
  if (fd >= 0 && fd < kMaxFd && g_kind[fd] == 1) {
    if (fails(kWrite)) {
      errno = g_errno;
      return -1;
    }
    if (g_delay_us > 0) usleep(static_cast<useconds_t>(g_delay_us));
    if (g_short > 0 && size > static_cast<size_t>(g_short))
      size = static_cast<size_t>(g_short);
  }
  return REAL("write", ssize_t(*)(int, const void*, size_t))(fd, data, size);
}

// A duplicate is the same open file: its writes count as the original's.
static int after_dup(int fd, int copy) {
  if (fd >= 0 && fd < kMaxFd && copy >= 0 && copy < kMaxFd) g_kind[copy] = g_kind[fd];
  return copy;
}
int dup(int fd) {
  setup();
  return after_dup(fd, REAL("dup", int (*)(int))(fd));
}
int dup2(int fd, int to) {
  setup();
  return after_dup(fd, REAL("dup2", int (*)(int, int))(fd, to));
}
int dup3(int fd, int to, int flags) {
  setup();
  return after_dup(fd, REAL("dup3", int (*)(int, int, int))(fd, to, flags));
}

static int sync_any(const char* name, int call, int fd) {
  setup();
  if (fd >= 0 && fd < kMaxFd && g_kind[fd] != 0 && fails(call)) {
    errno = g_errno;
    return -1;
  }
  return REAL(name, int (*)(int))(fd);
}
int fsync(int fd) { return sync_any("fsync", kFsync, fd); }
int fdatasync(int fd) { return sync_any("fdatasync", kFdatasync, fd); }

int close(int fd) {
  setup();
  bool counted = fd >= 0 && fd < kMaxFd && g_kind[fd] == 1;
  if (fd >= 0 && fd < kMaxFd) g_kind[fd] = 0;
  int result = REAL("close", int (*)(int))(fd);
  // Linux releases the descriptor even when close() reports an error.
  if (counted && fails(kClose)) {
    errno = g_errno;
    return -1;
  }
  return result;
}

int rename(const char* from, const char* to) {
  setup();
  if ((under(from) || under(to)) && fails(kRename)) {
    errno = g_errno;
    return -1;
  }
  return REAL("rename", int (*)(const char*, const char*))(from, to);
}
int renameat(int from_dir, const char* from, int to_dir, const char* to) {
  setup();
  if ((under_at(from_dir, from) || under_at(to_dir, to)) && fails(kRename)) {
    errno = g_errno;
    return -1;
  }
  return REAL("renameat", int (*)(int, const char*, int, const char*))(from_dir, from,
                                                                       to_dir, to);
}
int link(const char* from, const char* to) {
  setup();
  if (under(to) && fails(kLink)) {
    errno = g_errno;
    return -1;
  }
  return REAL("link", int (*)(const char*, const char*))(from, to);
}
int linkat(int from_dir, const char* from, int to_dir, const char* to, int flags) {
  setup();
  if (under(to) && fails(kLink)) {
    errno = g_errno;
    return -1;
  }
  return REAL("linkat", int (*)(int, const char*, int, const char*, int))(
      from_dir, from, to_dir, to, flags);
}

}  // extern "C"

__attribute__((destructor)) static void report_counts() {
  const char* file = getenv("FAULT_COUNT_FILE");
  if (file == nullptr) return;
  int fd = static_cast<int>(
      syscall(SYS_openat, AT_FDCWD, file, O_WRONLY | O_CREAT | O_TRUNC, 0644));
  if (fd < 0) return;
  char line[64];
  for (int i = 0; i < kCalls; ++i) {
    int n = snprintf(line, sizeof line, "%s %ld\n", kNames[i], g_count[i]);
    syscall(SYS_write, fd, line, static_cast<size_t>(n));
  }
  syscall(SYS_close, fd);
}
