// The connections of `precon web`: cpp-httplib's Server, with each request
// read under a deadline (not a timeout per byte), each write under a
// timeout, each connection on a thread of its own up to a cap, and the event
// streams counted per client and in all (WebLimits; docs/robustness.md,
// "The web server"). Private to src/serve: web_server.cpp and web_http.cpp,
// both built with the options the HTTP library was built with.
#pragma once

#include <httplib.h>

#include <atomic>
#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "serve/web.hpp"

namespace precon::detail {

class HttpServer : public httplib::Server {
 public:
  explicit HttpServer(const WebLimits& limits);

  // Stops accepting connections and ends every wait for a request;
  // replies being written get WebLimits::stop_grace. Thread-safe, and may
  // come before listen_after_bind(), which then returns at once.
  void shut_down();
  [[nodiscard]] bool stopping() const { return stopping_.load(); }
  // After binding: room for a burst of connections not yet accepted. The
  // library listens with a backlog of 5, and past it the system drops a
  // new connection's first packet, which the client sends again a second
  // later: 64 pages opened at once took seconds.
  void widen_backlog();
  [[nodiscard]] const WebLimits& limits() const { return limits_; }

  // Whether the request this thread is reading ran past
  // WebLimits::request_timeout: the error handler's 400 is then a 408.
  [[nodiscard]] static bool request_timed_out();
  // Whether it sent more than WebLimits::max_head_bytes before its body
  // (a 431): the library bounds each header line, not how many there are.
  [[nodiscard]] static bool request_too_large();

 private:
  // Replaces the library's: the same keep-alive loop over a stream of ours.
  bool process_and_close_socket(socket_t sock) override;
  bool serve_connection(socket_t sock);

  WebLimits limits_;
  std::atomic<bool> stopping_{false};
  std::atomic<std::size_t> connections_{0};
};

// "the request was not read whole within 10 s of its first byte" (408).
[[nodiscard]] std::string request_timeout_message(const WebLimits& limits);

// The event streams open, per client address and in all.
class StreamSlots {
 public:
  StreamSlots(std::size_t max_total, std::size_t max_per_client)
      : max_total_(max_total), max_per_client_(max_per_client) {}
  StreamSlots(const StreamSlots&) = delete;
  StreamSlots& operator=(const StreamSlots&) = delete;

  struct Taken {
    std::shared_ptr<void> slot;  // held while the stream is open; null: refused
    int status = 0;              // when refused: 429 (this client) or 503 (all)
    std::string refusal;
  };
  // A slot for `client`, given back when the last copy of Taken::slot goes.
  [[nodiscard]] Taken take(const std::string& client);

 private:
  void give_back(const std::string& client);

  const std::size_t max_total_;
  const std::size_t max_per_client_;
  std::mutex mutex_;
  std::size_t total_ = 0;
  std::map<std::string, std::size_t> per_client_;
};

}  // namespace precon::detail
