// The precon program as a child process with its stdin and stdout on pipes,
// so that a test can hold a conversation with it line by line.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace precon::test {

class ChildProcess {
 public:
  // Runs PRECON_BINARY with `args`; stderr goes to `stderr_path` (or is kept).
  explicit ChildProcess(const std::vector<std::string>& args,
                        const std::string& stderr_path = "/dev/null") {
    // A child that died must fail the test, not kill it with SIGPIPE.
    ::signal(SIGPIPE, SIG_IGN);
    int in[2];
    int out[2];
    if (::pipe(in) != 0 || ::pipe(out) != 0) throw std::runtime_error("pipe failed");
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      ::dup2(in[0], STDIN_FILENO);
      ::dup2(out[1], STDOUT_FILENO);
      int err = ::open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (err >= 0) ::dup2(err, STDERR_FILENO);
      ::close(in[0]);
      ::close(in[1]);
      ::close(out[0]);
      ::close(out[1]);
      std::vector<char*> argv;
      std::string binary = PRECON_BINARY;
      argv.push_back(binary.data());
      std::vector<std::string> copies = args;
      for (auto& a : copies) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(binary.c_str(), argv.data());
      ::_exit(127);
    }
    ::close(in[0]);
    ::close(out[1]);
    to_child_ = ::fdopen(in[1], "w");
    from_child_ = ::fdopen(out[0], "r");
  }

  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  ~ChildProcess() {
    close_input();
    if (from_child_ != nullptr) std::fclose(from_child_);
    if (pid_ > 0 && !waited_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }

  [[nodiscard]] pid_t pid() const { return pid_; }

  void write_line(const std::string& line) {
    std::fputs(line.c_str(), to_child_);
    std::fputc('\n', to_child_);
    std::fflush(to_child_);
  }

  // One line from the child's stdout without its newline; false at EOF.
  bool read_line(std::string& line) {
    line.clear();
    int c;
    while ((c = std::fgetc(from_child_)) != EOF) {
      if (c == '\n') return true;
      line.push_back(static_cast<char>(c));
    }
    return !line.empty();
  }

  // Everything the child writes until it closes stdout.
  std::string read_all() {
    std::string all;
    int c;
    while ((c = std::fgetc(from_child_)) != EOF) all.push_back(static_cast<char>(c));
    return all;
  }

  void close_input() {
    if (to_child_ != nullptr) std::fclose(to_child_);
    to_child_ = nullptr;
  }

  // Closes stdin and waits; the exit code, or -1 if it did not exit normally.
  int wait() {
    close_input();
    int status = 0;
    ::waitpid(pid_, &status, 0);
    waited_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

 private:
  pid_t pid_ = -1;
  bool waited_ = false;
  std::FILE* to_child_ = nullptr;
  std::FILE* from_child_ = nullptr;
};

}  // namespace precon::test
