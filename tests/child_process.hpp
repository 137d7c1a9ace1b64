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
#include <string_view>
#include <vector>

namespace precon::test {

class ChildProcess {
 public:
  // Runs PRECON_BINARY with `args`; stderr goes to `stderr_path` (or is kept),
  // with the variables of `environment` ("NAME=VALUE") set besides ours.
  explicit ChildProcess(const std::vector<std::string>& args,
                        const std::string& stderr_path = "/dev/null",
                        const std::vector<std::string>& environment = {}) {
    // A child that died must fail the test, not kill it with SIGPIPE.
    ::signal(SIGPIPE, SIG_IGN);
    int in[2];
    int out[2];
    if (::pipe(in) != 0 || ::pipe(out) != 0) throw std::runtime_error("pipe failed");
    // Made before the fork: the child of a process with threads may only
    // make async-signal-safe calls until it execs.
    std::vector<std::string> variables = environment;
    auto named = [](const std::string& variable, const char* other) {
      std::string name = variable.substr(0, variable.find('=') + 1);
      return std::string_view(other).starts_with(name);
    };
    for (char** e = environ; *e != nullptr; ++e) {
      bool replaced = false;
      for (const auto& v : environment) replaced = replaced || named(v, *e);
      if (!replaced) variables.emplace_back(*e);
    }
    std::vector<char*> envp;
    for (auto& v : variables) envp.push_back(v.data());
    envp.push_back(nullptr);
    std::vector<std::string> copies = args;
    std::string binary = PRECON_BINARY;
    std::vector<char*> argv;
    argv.push_back(binary.data());
    for (auto& a : copies) argv.push_back(a.data());
    argv.push_back(nullptr);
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
      ::execve(binary.c_str(), argv.data(), envp.data());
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
