// `precon web` as a child process on a free port of 127.0.0.1, talked to
// with cpp-httplib's client, every read with a timeout (the session log
// tests, the API tests).
#pragma once

#include <httplib.h>
#include <signal.h>
#include <unistd.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <utility>
#include <vector>

#include "tests/child_process.hpp"

namespace precon::test {

inline std::string web_temp_path(const std::string& name) {
  return ::testing::TempDir() + "/precon-web-" + std::to_string(::getpid()) + "-" + name;
}

// `precon web ARGS --port 0` until the test ends (SIGKILL if it did not stop
// it), with `environment` ("NAME=VALUE") set besides the test's own.
class WebProcess {
 public:
  explicit WebProcess(std::vector<std::string> args,
                      const std::string& stderr_path = "/dev/null",
                      const std::vector<std::string>& environment = {}) {
    args.insert(args.begin(), "web");
    args.push_back("--port");
    args.push_back("0");
    child_ = std::make_unique<ChildProcess>(args, stderr_path, environment);
    std::string line;
    if (!child_->read_line(line)) return;  // it failed: started() is false
    std::smatch m;
    static const std::regex url(
        "^precon web: (http://127\\.0\\.0\\.1:([0-9]+)/\\?token=([0-9a-f]{32}))$");
    if (std::regex_match(line, m, url)) {
      url_ = m[1];
      port_ = std::stoi(m[2]);
      token_ = m[3];
    }
  }
  [[nodiscard]] bool started() const { return port_ > 0; }
  [[nodiscard]] int port() const { return port_; }
  [[nodiscard]] const std::string& token() const { return token_; }
  [[nodiscard]] const std::string& url() const { return url_; }

  // Stops it with `signal`; its exit code. One that did not start is only
  // waited for.
  int stop(int signal = SIGTERM) {
    if (started()) ::kill(child_->pid(), signal);
    return child_->wait();
  }

  [[nodiscard]] httplib::Client client() const {
    httplib::Client c("127.0.0.1", port_);
    // Generous: a hang fails the request, a busy machine does not.
    c.set_connection_timeout(60);
    c.set_read_timeout(60);
    c.set_write_timeout(60);
    return c;
  }
  [[nodiscard]] httplib::Headers headers() const { return {{"X-Precon-Token", token_}}; }

  // A JSON request with the token; {status, body} ({0, null} without a reply).
  std::pair<int, nlohmann::json> call(const std::string& method, const std::string& path,
                                      const std::string& body = "") const {
    httplib::Client c = client();
    httplib::Result r = method == "GET"
                            ? c.Get(path, headers())
                            : c.Post(path, headers(), body, "application/json");
    if (!r) return {0, nullptr};
    return {r->status, nlohmann::json::parse(r->body, nullptr, false)};
  }
  std::pair<int, nlohmann::json> request(
      const std::string& path,
      const nlohmann::json& body = nlohmann::json::object()) const {
    return call("POST", path, body.dump());
  }
  // The reply's body alone.
  nlohmann::json post(const std::string& path,
                      const nlohmann::json& body = nlohmann::json::object()) const {
    return request(path, body).second;
  }
  [[nodiscard]] nlohmann::json get(const std::string& path) const {
    return call("GET", path).second;
  }
  [[nodiscard]] nlohmann::json state(const std::string& id) const {
    return post("/api/sessions/" + id + "/state");
  }

 private:
  std::unique_ptr<ChildProcess> child_;
  std::string url_;
  std::string token_;
  int port_ = 0;
};

}  // namespace precon::test
