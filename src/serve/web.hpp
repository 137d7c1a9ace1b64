// `precon web`: the serve protocol over HTTP, with one page for the people
// beside the robot, several sessions, server-sent events and an append-only
// session log (docs/protocol.md, "Over HTTP: precon web"; docs/web.md).
//
// Tools layer (precon_tools): for the precon program and the tests. The HTTP
// library (cpp-httplib) is private to src/serve/web_server.cpp.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "precon/exec/learned_task.hpp"
#include "precon/exec/mode.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/fwd.hpp"

namespace precon {

// The options' names as errors name them (InputError::field()), each front
// end spelling them its own way (the CLI's --log, --resume).
inline constexpr const char* kSessionLogField = "session log";
inline constexpr const char* kResumeLogField = "resume log";

// What the HTTP side of the server allows, so that slow or many clients
// cannot stop it answering the others (docs/robustness.md, "The web
// server"). Each connection has a thread of its own while it is open.
struct WebLimits {
  // A request (its head and its body) is read whole within this time of its
  // first byte, however slowly it trickles in: 408, and the connection closed.
  std::chrono::milliseconds request_timeout{10000};
  // How long an open connection may wait for a request's first byte.
  std::chrono::milliseconds idle_timeout{2000};
  // How long one write of a reply may wait for a client that does not read.
  std::chrono::milliseconds write_timeout{10000};
  // How long replies still being written get once the server stops.
  std::chrono::milliseconds stop_grace{1000};
  // The request line and headers together; past it, 431 and closed.
  std::size_t max_head_bytes = 64 * 1024;
  // Connections open at once; past it, 503 at once and closed.
  std::size_t max_connections = 256;
  // Event streams (open pages) at once, from all clients and from one
  // address; past them, 503 and 429.
  std::size_t max_event_streams = 128;
  std::size_t max_event_streams_per_client = 64;
};

struct WebOptions {
  // What every session and the page are served from: its constraint model
  // is learned once per option set, not per session.
  std::shared_ptr<LearnedTask> task;
  Mode mode = Mode::imitate;      // of new sessions, unless they ask for another
  std::uint64_t seed = 0;         // of new sessions, unless they ask for another
  ConstraintOptions constraints;  // the generalize policy's and the check op's
  std::string bind = "127.0.0.1";
  int port = 8080;     // 0: a free port
  std::string log;     // the session log to append to; empty: none
  std::string resume;  // a session log to replay first, then append to
  WebLimits limits;
};

// The server: made (and the log replayed) by the constructor, bound by
// listen(), serving in serve() until stop().
class WebServer {
 public:
  // Replays options.resume; throws InputError for a log that cannot be
  // replayed, SystemError when it cannot be read or opened for appending.
  explicit WebServer(WebOptions options);
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;
  ~WebServer();

  // Binds the address and port: SystemError (with the system's reason)
  // when they are in use or cannot be bound. Returns the port.
  int listen();
  // "http://127.0.0.1:PORT/?token=TOKEN", once listening; an IPv6 address
  // in brackets ("http://[::1]:PORT/...").
  [[nodiscard]] std::string url() const;
  [[nodiscard]] const std::string& token() const;
  // What replaying the log found to warn about: torn entries, left out
  // ("PATH:LINE:1: ..."), for the program to print.
  [[nodiscard]] const std::vector<std::string>& warnings() const;
  // Serves until stop(); the requests in progress are finished (their
  // replies get WebLimits::stop_grace to be written), a request not yet
  // read whole is dropped. Returns at once when stop() came first.
  void serve();
  // Thread-safe, at any time (before serve() too); also ends every open
  // event stream.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The page, embedded in the program at build time (web/page/index.html).
[[nodiscard]] const std::string& web_page_html();

}  // namespace precon
