#include "util/process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "precon/util/error.hpp"

extern char** environ;

namespace precon {
namespace {

// A pipe whose ends close themselves, so that every error path is clean.
class Pipe {
 public:
  Pipe() {
    if (::pipe2(fds_.data(), O_CLOEXEC) != 0) {
      throw SystemError("pipe", "cannot create a pipe", errno);
    }
  }
  Pipe(const Pipe&) = delete;
  Pipe& operator=(const Pipe&) = delete;
  ~Pipe() {
    close_read();
    close_write();
  }
  [[nodiscard]] int read_end() const { return fds_[0]; }
  [[nodiscard]] int write_end() const { return fds_[1]; }
  void close_read() { close_end(0); }
  void close_write() { close_end(1); }

 private:
  void close_end(std::size_t i) {
    if (fds_[i] >= 0) ::close(fds_[i]);
    fds_[i] = -1;
  }
  std::array<int, 2> fds_{-1, -1};
};

// Writing to a pipe whose reader has gone raises SIGPIPE, which would kill the
// whole program. Block it on this thread while we write, and discard one that
// became pending, without touching the process-wide disposition.
class SigpipeBlock {
 public:
  SigpipeBlock() {
    sigemptyset(&set_);
    sigaddset(&set_, SIGPIPE);
    sigset_t pending;
    sigpending(&pending);
    was_pending_ = sigismember(&pending, SIGPIPE) == 1;
    blocked_ =
        pthread_sigmask(SIG_BLOCK, &set_, &old_) == 0 && sigismember(&old_, SIGPIPE) == 0;
  }
  SigpipeBlock(const SigpipeBlock&) = delete;
  SigpipeBlock& operator=(const SigpipeBlock&) = delete;
  ~SigpipeBlock() {
    if (!blocked_) return;
    if (!was_pending_) {
      timespec zero{0, 0};
      while (sigtimedwait(&set_, nullptr, &zero) == SIGPIPE) {
      }
    }
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }

 private:
  sigset_t set_{};
  sigset_t old_{};
  bool blocked_ = false;
  bool was_pending_ = false;
};

void set_nonblocking(int fd) { ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK); }

// Feeds stdin and drains stdout and stderr together: a program that writes a
// lot before reading all its input would otherwise deadlock with us.
// With a timeout, gives up (result.timed_out) once `deadline` has passed.
void exchange(Pipe& in, Pipe& out, Pipe& err, std::string_view input,
              ProcessResult& result, std::chrono::milliseconds timeout,
              std::chrono::steady_clock::time_point deadline) {
  SigpipeBlock no_sigpipe;
  set_nonblocking(in.write_end());
  std::size_t written = 0;
  if (input.empty()) in.close_write();
  std::array<char, 65536> buffer{};
  while (true) {
    std::array<pollfd, 3> fds{};
    nfds_t count = 0;
    if (out.read_end() >= 0) fds[count++] = {out.read_end(), POLLIN, 0};
    if (err.read_end() >= 0) fds[count++] = {err.read_end(), POLLIN, 0};
    if (in.write_end() >= 0) fds[count++] = {in.write_end(), POLLOUT, 0};
    if (count == 0) break;
    int wait_ms = -1;
    if (timeout != kNoTimeout) {
      auto left = std::chrono::ceil<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) {
        result.timed_out = true;
        return;
      }
      wait_ms = static_cast<int>(std::min<std::int64_t>(left.count(), 1 << 30));
    }
    int ready = ::poll(fds.data(), count, wait_ms);
    if (ready < 0) {
      if (errno == EINTR) continue;
      throw SystemError("poll", "cannot wait for a helper program", errno);
    }
    if (ready == 0) continue;  // the deadline, checked above
    for (nfds_t i = 0; i < count; ++i) {
      if (fds[i].revents == 0) continue;
      int fd = fds[i].fd;
      if (fd == in.write_end()) {
        ssize_t n = ::write(fd, input.data() + written, input.size() - written);
        if (n > 0) written += static_cast<std::size_t>(n);
        // EPIPE: the program stopped reading; its exit status tells why.
        if ((n < 0 && errno != EAGAIN && errno != EINTR) || written == input.size()) {
          in.close_write();
        }
        continue;
      }
      ssize_t n = ::read(fd, buffer.data(), buffer.size());
      if (n > 0) {
        (fd == out.read_end() ? result.out : result.err)
            .append(buffer.data(), static_cast<std::size_t>(n));
      } else if (n == 0 || (errno != EAGAIN && errno != EINTR)) {
        if (fd == out.read_end()) {
          out.close_read();
        } else {
          err.close_read();
        }
      }
    }
  }
}

}  // namespace

ProcessResult run_process(const std::vector<std::string>& argv, std::string_view input,
                          std::chrono::milliseconds timeout) {
  if (argv.empty()) throw InternalError("run_process: no program given");
  auto deadline = std::chrono::steady_clock::now() + timeout;
  Pipe in;
  Pipe out;
  Pipe err;

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in.read_end(), STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&actions, out.write_end(), STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, err.write_end(), STDERR_FILENO);

  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);

  // A process group of its own: a timeout kills what it started too (a
  // shell script's children would otherwise live on, holding our pipes).
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);

  pid_t pid = 0;
  int spawned = posix_spawnp(&pid, args[0], &actions, &attributes, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  if (spawned != 0) {
    throw SystemError(argv[0], "cannot run", spawned);
  }
  // Our copies of the child's ends: without closing them we would never see
  // end-of-file on its output.
  in.close_read();
  out.close_write();
  err.close_write();

  ProcessResult result;
  try {
    exchange(in, out, err, input, result, timeout, deadline);
  } catch (...) {
    ::kill(-pid, SIGKILL);
    int ignored = 0;
    ::waitpid(pid, &ignored, 0);
    throw;
  }
  if (result.timed_out) ::kill(-pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw SystemError(argv[0], "cannot wait for the program", errno);
  }
  if (WIFEXITED(status)) {
    result.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    result.signal = WTERMSIG(status);
  }
  return result;
}

}  // namespace precon
