// What the tests of `precon web`'s connections share (web_limits_test.cpp,
// web_soak_test.cpp): the program on a free port of 127.0.0.1 or a server
// in the test's own process, raw connections that send what a client
// would not, and bounded waits, so that no test can hang.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <memory>
#include <optional>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "precon/exec/learned_task.hpp"
#include "serve/web.hpp"
#include "tests/child_process.hpp"
#include "tests/test_support.hpp"

namespace precon::test {

// Long enough for a busy machine; a hang fails the test, it does not stop it.
constexpr auto kPatience = std::chrono::seconds(60);

// `precon web ARGS --port 0` as a child process.
class WebChild {
 public:
  explicit WebChild(std::vector<std::string> args,
                    const std::string& stderr_path = "/dev/null") {
    args.insert(args.begin(), "web");
    args.push_back("--port");
    args.push_back("0");
    child_ = std::make_unique<ChildProcess>(args, stderr_path);
  }
  // Reads the URL line: false when the program printed none (it failed).
  bool start(const std::string& host_pattern = "127\\.0\\.0\\.1") {
    std::string line;
    if (!child_->read_line(line)) return false;
    url_line_ = line;
    std::smatch m;
    std::regex url("^precon web: http://" + host_pattern +
                   ":([0-9]+)/\\?token=([0-9a-f]{32})$");
    if (!std::regex_match(line, m, url)) return false;
    port_ = std::stoi(m[1]);
    token_ = m[2];
    return true;
  }
  [[nodiscard]] int port() const { return port_; }
  [[nodiscard]] const std::string& token() const { return token_; }
  [[nodiscard]] const std::string& url_line() const { return url_line_; }
  [[nodiscard]] pid_t pid() const { return child_->pid(); }
  void signal(int number) const { ::kill(child_->pid(), number); }

  // Whether it ended within `patience` (not reaped: exit_code() does that),
  // calling `meanwhile` every 100 ms while it runs.
  template <typename Meanwhile>
  bool ended_within(std::chrono::seconds patience, Meanwhile meanwhile) {
    auto until = std::chrono::steady_clock::now() + patience;
    while (std::chrono::steady_clock::now() < until) {
      siginfo_t info{};
      if (::waitid(P_PID, static_cast<id_t>(child_->pid()), &info,
                   WEXITED | WNOHANG | WNOWAIT) == 0 &&
          info.si_pid != 0)
        return true;
      meanwhile();
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  }
  bool ended_within(std::chrono::seconds patience) {
    return ended_within(patience, [] {});
  }
  // Its exit code, or -1 when a signal ended it (ChildProcess::wait).
  int exit_code() { return child_->wait(); }
  // Its raw wait status.
  int wait_status() {
    int status = 0;
    ::waitpid(child_->pid(), &status, 0);
    return status;
  }

 private:
  std::unique_ptr<ChildProcess> child_;
  std::string url_line_;
  std::string token_;
  int port_ = 0;
};

// A WebServer in the test's process, serving on a thread of its own.
class InProcessWeb {
 public:
  InProcessWeb(const std::string& example, const WebLimits& limits) {
    WebOptions options;
    options.task = std::make_shared<LearnedTask>(load_example(example));
    options.port = 0;
    options.limits = limits;
    server_ = std::make_unique<WebServer>(std::move(options));
    port_ = server_->listen();
    thread_ = std::thread([this] { server_->serve(); });
  }
  ~InProcessWeb() {
    server_->stop();
    thread_.join();
  }
  InProcessWeb(const InProcessWeb&) = delete;
  InProcessWeb& operator=(const InProcessWeb&) = delete;
  [[nodiscard]] int port() const { return port_; }
  [[nodiscard]] const std::string& token() const { return server_->token(); }

 private:
  std::unique_ptr<WebServer> server_;
  int port_ = 0;
  std::thread thread_;
};

// A TCP connection to 127.0.0.1:port, from `from` (another loopback
// address is another client), closed when it goes.
class RawConnection {
 public:
  explicit RawConnection(int port, const char* from = nullptr) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    if (fd_ < 0) return;
    if (from != nullptr) {
      sockaddr_in local{};
      local.sin_family = AF_INET;
      ::inet_pton(AF_INET, from, &local.sin_addr);
      if (::bind(fd_, address(local), sizeof local) != 0) {
        close();
        return;
      }
    }
    sockaddr_in server{};
    server.sin_family = AF_INET;
    server.sin_port = htons(static_cast<std::uint16_t>(port));
    ::inet_pton(AF_INET, "127.0.0.1", &server.sin_addr);
    if (::connect(fd_, address(server), sizeof server) != 0) close();
  }
  ~RawConnection() { close(); }
  RawConnection(const RawConnection&) = delete;
  RawConnection& operator=(const RawConnection&) = delete;
  RawConnection(RawConnection&& other) noexcept
      : fd_(other.fd_), closed_(other.closed_), received_(std::move(other.received_)) {
    other.fd_ = -1;
  }
  RawConnection& operator=(RawConnection&& other) noexcept {
    if (this != &other) {
      close();
      fd_ = other.fd_;
      closed_ = other.closed_;
      received_ = std::move(other.received_);
      other.fd_ = -1;
    }
    return *this;
  }

  [[nodiscard]] bool open() const { return fd_ >= 0; }
  // False once the server closed it (or it could not connect).
  bool send(const std::string& bytes) {
    if (fd_ < 0) return false;
    return ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL) ==
           static_cast<ssize_t>(bytes.size());
  }
  // Says that nothing more comes (the server then sees the request's end).
  void finish() {
    if (fd_ >= 0) ::shutdown(fd_, SHUT_WR);
  }
  // What arrives until `end` was read, the server closed the connection, or
  // `patience` passed.
  std::string read_until(const std::string& end,
                         std::chrono::milliseconds patience = kPatience) {
    auto until = std::chrono::steady_clock::now() + patience;
    while (fd_ >= 0 && received_.find(end) == std::string::npos) {
      auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          until - std::chrono::steady_clock::now());
      if (left.count() <= 0) break;
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) break;
      char buffer[4096];
      ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
      if (n <= 0) {
        closed_ = true;
        break;
      }
      received_.append(buffer, static_cast<std::size_t>(n));
    }
    return received_;
  }
  // The reply's head ("HTTP/1.1 200 OK\r\n...\r\n\r\n") and what came with it.
  std::string head() { return read_until("\r\n\r\n"); }
  [[nodiscard]] bool closed_by_server() const { return closed_; }
  // Everything, until the server closes the connection or `patience` passed.
  std::string read_to_close(std::chrono::milliseconds patience = kPatience) {
    return read_until(std::string(1, '\0') + "never sent", patience);
  }

 private:
  template <typename Address>
  static const sockaddr* address(const Address& a) {
    return reinterpret_cast<const sockaddr*>(&a);
  }
  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  int fd_ = -1;
  bool closed_ = false;
  std::string received_;
};

// The status of a reply's head, 0 for none.
inline int status_of(const std::string& reply) {
  static const std::regex status("^HTTP/1\\.1 ([0-9]{3}) ");
  std::smatch m;
  return std::regex_search(reply, m, status) ? std::stoi(m[1]) : 0;
}

inline std::string events_request(const std::string& session, const std::string& token) {
  return "GET /api/sessions/" + session + "/events?token=" + token +
         " HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
}

}  // namespace precon::test
