// The connections of `precon web` (web_http.hpp). The library's own
// connection handling waits up to its read timeout for every byte, so a
// client sending a header line every few seconds held a thread for ever, and
// its 32 threads were all that 32 such clients (or 32 open pages) needed to
// stop the server answering anyone.
#include "serve/web_http.hpp"

#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>
#include <vector>

namespace precon::detail {
namespace {

using Clock = std::chrono::steady_clock;

// A wait is cut into slices this long, so that it sees the server stop.
constexpr auto kPollSlice = std::chrono::milliseconds(100);
// Threads beyond WebLimits::max_connections: they only refuse connections
// past the cap (503), which takes them a moment each.
constexpr std::size_t kSpareThreads = 16;
// Connections the system keeps for the server before it accepts them.
constexpr int kListenBacklog = 256;

// A thread per connection, made when no thread is free, up to `max`; past
// it a connection waits for one. The library's pool has a fixed number of
// threads, each held by a connection for as long as it is open.
class GrowingPool final : public httplib::TaskQueue {
 public:
  explicit GrowingPool(std::size_t max) : max_(max) {}
  ~GrowingPool() override { shutdown(); }
  GrowingPool(const GrowingPool&) = delete;
  GrowingPool& operator=(const GrowingPool&) = delete;

  void enqueue(std::function<void()> fn) override {
    std::lock_guard lock(mutex_);
    jobs_.push_back(std::move(fn));
    if (jobs_.size() > idle_ && threads_.size() < max_) {
      threads_.emplace_back([this] { work(); });
    } else {
      ready_.notify_one();
    }
  }

  // Runs what is queued, then ends every thread.
  void shutdown() override {
    std::vector<std::thread> threads;
    {
      std::lock_guard lock(mutex_);
      done_ = true;
      threads.swap(threads_);
    }
    ready_.notify_all();
    for (auto& t : threads) t.join();
  }

 private:
  void work() {
    for (;;) {
      std::function<void()> job;
      {
        std::unique_lock lock(mutex_);
        ++idle_;
        ready_.wait(lock, [this] { return done_ || !jobs_.empty(); });
        --idle_;
        if (jobs_.empty()) return;
        job = std::move(jobs_.front());
        jobs_.pop_front();
      }
      job();
    }
  }

  const std::size_t max_;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::function<void()>> jobs_;
  std::vector<std::thread> threads_;
  std::size_t idle_ = 0;
  bool done_ = false;
};

// One connection's socket: reads buffered and bounded by the deadline of
// the request being read, writes bounded by the write timeout (and by the
// stop grace once the server stops).
class ConnectionStream final : public httplib::Stream {
 public:
  // A request is a head of at most max_head_bytes, then at most
  // max_body_bytes more.
  ConnectionStream(socket_t sock, const WebLimits& limits, std::size_t max_body_bytes,
                   const std::atomic<bool>& stopping)
      : sock_(sock),
        limits_(limits),
        max_request_bytes_(max_body_bytes > SIZE_MAX - limits.max_head_bytes
                               ? SIZE_MAX
                               : limits.max_head_bytes + max_body_bytes),
        stopping_(stopping) {}

  // Waits for the first byte of the next request; false when the client
  // closed, stayed idle past WebLimits::idle_timeout, or the server stops.
  bool wait_for_request() {
    if (begin_ < end_) return true;
    return wait(POLLIN, Clock::now() + limits_.idle_timeout) == Wait::ready;
  }
  // The next request is read whole by WebLimits::request_timeout from now.
  void start_request() {
    read_deadline_ = Clock::now() + limits_.request_timeout;
    timed_out_ = false;
    too_large_ = false;
    written_ = 0;
    read_ = 0;
    head_done_ = false;
    lines_ = 0;
    line_length_ = 0;
  }
  [[nodiscard]] bool timed_out() const { return timed_out_; }
  [[nodiscard]] bool too_large() const { return too_large_; }
  // Bytes written since start_request().
  [[nodiscard]] std::size_t written() const { return written_; }

  bool is_readable() const override {
    return begin_ < end_ || wait(POLLIN, read_deadline_) == Wait::ready;
  }
  bool is_writable() const override {
    return wait(POLLOUT, Clock::now() + limits_.write_timeout) == Wait::ready;
  }

  ssize_t read(char* ptr, size_t size) override {
    std::size_t limit = head_done_ ? max_request_bytes_ : limits_.max_head_bytes;
    if (read_ >= limit) {
      too_large_ = true;
      return -1;
    }
    if (begin_ == end_ && !fill()) return end_of_input_ ? 0 : -1;
    std::size_t n = std::min({size, end_ - begin_, limit - read_});
    read_ += n;
    std::memcpy(ptr, buffer_ + begin_, n);
    if (!head_done_) see_head(ptr, n);
    begin_ += n;
    return static_cast<ssize_t>(n);
  }

  ssize_t write(const char* ptr, size_t size) override {
    for (;;) {
      ssize_t n = ::send(sock_, ptr, size, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n >= 0) {
        written_ += static_cast<std::size_t>(n);
        return n;
      }
      if (errno == EINTR) continue;
      if (errno != EAGAIN && errno != EWOULDBLOCK) return -1;
      if (wait(POLLOUT, Clock::now() + limits_.write_timeout) != Wait::ready) return -1;
    }
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    address_of(::getpeername, ip, port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    address_of(::getsockname, ip, port);
  }
  socket_t socket() const override { return sock_; }

 private:
  enum class Wait { ready, timeout, stopped };

  // Polls for `events` until `deadline`, in slices that look at the
  // server's state: a read stops waiting when the server stops (the request
  // not yet read is dropped), a write gets the stop grace.
  Wait wait(short events, Clock::time_point deadline) const {
    for (;;) {
      auto now = Clock::now();
      if (stopping_.load()) {
        if (events == POLLIN) return Wait::stopped;
        if (!stop_deadline_) stop_deadline_ = now + limits_.stop_grace;
        deadline = std::min(deadline, *stop_deadline_);
      }
      if (now >= deadline) return Wait::timeout;
      auto slice = std::min<Clock::duration>(kPollSlice, deadline - now);
      pollfd fd{sock_, events, 0};
      int ms = static_cast<int>(
          std::chrono::ceil<std::chrono::milliseconds>(slice).count());
      int got = ::poll(&fd, 1, ms);
      if (got > 0) return Wait::ready;  // an error or a hang-up too: the call says it
      if (got < 0 && errno != EINTR) return Wait::ready;
    }
  }

  // Follows the head as it is read, to its empty line (CR LF or LF alone):
  // the head has a limit of its own, its body the library's.
  void see_head(const char* bytes, std::size_t n) {
    for (std::size_t i = 0; i < n && !head_done_; ++i) {
      if (bytes[i] == '\n') {
        head_done_ = line_length_ == 0 && lines_ > 0;
        ++lines_;
        line_length_ = 0;
      } else if (bytes[i] != '\r') {
        ++line_length_;
      }
    }
  }

  // Reads what the client sent into the buffer: false at its end
  // (end_of_input_), on an error, past the request's deadline (timed_out_)
  // or when the server stops.
  bool fill() {
    for (;;) {
      ssize_t n = ::recv(sock_, buffer_, sizeof buffer_, MSG_DONTWAIT);
      if (n > 0) {
        begin_ = 0;
        end_ = static_cast<std::size_t>(n);
        return true;
      }
      if (n == 0) {
        end_of_input_ = true;
        return false;
      }
      if (errno == EINTR) continue;
      if (errno != EAGAIN && errno != EWOULDBLOCK) return false;
      Wait waited = wait(POLLIN, read_deadline_);
      if (waited == Wait::timeout) timed_out_ = true;
      if (waited != Wait::ready) return false;
    }
  }

  template <typename Call>
  void address_of(Call call, std::string& ip, int& port) const {
    sockaddr_storage address{};
    socklen_t length = sizeof address;
    // The library's own stream does the same: sockaddr_storage is what
    // these calls take, through the common sockaddr.
    auto* common = reinterpret_cast<sockaddr*>(&address);
    if (call(sock_, common, &length) != 0) return;
    char host[NI_MAXHOST];
    char service[NI_MAXSERV];
    if (::getnameinfo(common, length, host, sizeof host, service, sizeof service,
                      NI_NUMERICHOST | NI_NUMERICSERV) != 0)
      return;
    ip = host;
    port = std::atoi(service);
  }

  socket_t sock_;
  const WebLimits& limits_;
  const std::size_t max_request_bytes_;
  const std::atomic<bool>& stopping_;
  Clock::time_point read_deadline_ = Clock::now();
  mutable std::optional<Clock::time_point> stop_deadline_;
  bool timed_out_ = false;
  bool too_large_ = false;
  bool end_of_input_ = false;
  std::size_t written_ = 0;
  // Of the request being read: its bytes, whether its head ended, its lines.
  std::size_t read_ = 0;
  bool head_done_ = false;
  std::size_t lines_ = 0;
  std::size_t line_length_ = 0;
  char buffer_[16384];
  std::size_t begin_ = 0;
  std::size_t end_ = 0;
};

// The stream of the request this thread serves, for request_timed_out().
thread_local const ConnectionStream* t_stream = nullptr;

// A reply written straight to the socket, for a connection that gets no
// request read: past the connection cap, or a request line past its deadline.
void write_refusal(socket_t sock, int status, const char* reason,
                   const std::string& message) {
  std::string body = nlohmann::json{{"ok", false}, {"error", message}}.dump();
  std::string reply = "HTTP/1.1 " + std::to_string(status) + " " + reason +
                      "\r\nContent-Type: application/json; charset=utf-8\r\n"
                      "Content-Length: " +
                      std::to_string(body.size()) + "\r\nConnection: close\r\n\r\n" + body;
  // Small enough for the socket's buffer: one try, never a wait.
  (void)::send(sock, reply.data(), reply.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
}

}  // namespace

std::string request_timeout_message(const WebLimits& limits) {
  auto ms = limits.request_timeout.count();
  std::string within =
      ms % 1000 == 0 ? std::to_string(ms / 1000) + " s" : std::to_string(ms) + " ms";
  return "the request was not read whole within " + within + " of its first byte";
}

HttpServer::HttpServer(const WebLimits& limits) : limits_(limits) {
  std::size_t threads = limits_.max_connections + kSpareThreads;
  new_task_queue = [threads] { return new GrowingPool(threads); };
}

void HttpServer::shut_down() {
  stopping_ = true;
  // What Server::stop() does, but also before listen_after_bind(): its
  // accept loop ends on an invalid socket, and stop() does nothing then.
  socket_t sock = svr_sock_.exchange(INVALID_SOCKET);
  if (sock != INVALID_SOCKET) {
    ::shutdown(sock, SHUT_RDWR);
    ::close(sock);
  }
}

void HttpServer::widen_backlog() {
  socket_t sock = svr_sock_.load();
  // listen() again on a listening socket changes its backlog (Linux).
  if (sock != INVALID_SOCKET) (void)::listen(sock, kListenBacklog);
}

bool HttpServer::request_timed_out() { return t_stream != nullptr && t_stream->timed_out(); }

bool HttpServer::request_too_large() { return t_stream != nullptr && t_stream->too_large(); }

bool HttpServer::process_and_close_socket(socket_t sock) {
  struct Counted {
    std::atomic<std::size_t>& count;
    std::size_t open = ++count;
    ~Counted() { --count; }
  } counted{connections_};
  bool ok = false;
  if (counted.open > limits_.max_connections) {
    write_refusal(sock, 503, "Service Unavailable",
                  "too many connections (at most " +
                      std::to_string(limits_.max_connections) +
                      " at once): try again in a moment");
  } else {
    ok = serve_connection(sock);
  }
  ::shutdown(sock, SHUT_RDWR);
  ::close(sock);
  return ok;
}

namespace {

// After refusing a request whose body is too large, read (and drop) what the
// client is still sending before closing: closing with unread bytes makes
// the kernel reset the connection, and a client still writing its body then
// loses the 413 it was sent ("lingering close", as web servers do). Bounded:
// at most kLingerBytes, for at most kLingerTime, a short wait per read.
void linger_before_close(socket_t sock) {
  constexpr std::size_t kLingerBytes = std::size_t{8} << 20;
  constexpr auto kLingerTime = std::chrono::seconds(2);
  ::shutdown(sock, SHUT_WR);  // the reply is complete: the client sees its end
  const auto deadline = std::chrono::steady_clock::now() + kLingerTime;
  std::vector<char> buffer(std::size_t{64} << 10);
  std::size_t drained = 0;
  while (drained < kLingerBytes && std::chrono::steady_clock::now() < deadline) {
    pollfd fd{sock, POLLIN, 0};
    if (::poll(&fd, 1, 100) <= 0) break;  // nothing more within 100 ms, or an error
    const ssize_t got = ::recv(sock, buffer.data(), buffer.size(), 0);
    if (got <= 0) break;  // the client is done, or gone
    drained += static_cast<std::size_t>(got);
  }
}

}  // namespace

bool HttpServer::serve_connection(socket_t sock) {
  ConnectionStream stream(sock, limits_, payload_max_length_, stopping_);
  struct Current {
    explicit Current(const ConnectionStream* s) { t_stream = s; }
    ~Current() { t_stream = nullptr; }
  } current(&stream);
  bool ok = false;
  for (std::size_t left = keep_alive_max_count_; left > 0 && !stopping(); --left) {
    if (!stream.wait_for_request()) break;
    stream.start_request();
    bool closed = false;
    ok = process_request(stream, left == 1 || stopping(), closed, nullptr);
    if (stream.too_large()) {
      linger_before_close(sock);
      break;
    }
    if (stream.timed_out()) {
      // Past the request line the library answered (400, made 408 by the
      // error handler); before it, nothing was.
      if (stream.written() == 0) {
        write_refusal(sock, 408, "Request Timeout", request_timeout_message(limits_));
      }
      break;
    }
    if (!ok || closed) break;
  }
  return ok;
}

StreamSlots::Taken StreamSlots::take(const std::string& client) {
  std::lock_guard lock(mutex_);
  std::size_t& mine = per_client_[client];
  Taken taken;
  if (mine >= max_per_client_) {
    taken.status = 429;
    taken.refusal = "too many event streams from " + client + " (at most " +
                    std::to_string(max_per_client_) +
                    " open at once from one address): close a page first";
  } else if (total_ >= max_total_) {
    taken.status = 503;
    taken.refusal = "too many event streams (at most " + std::to_string(max_total_) +
                    " open at once): close a page first";
  }
  if (taken.status != 0) {
    if (mine == 0) per_client_.erase(client);
    return taken;
  }
  ++mine;
  ++total_;
  // Not null, so that the slot tests true; nothing is deleted.
  taken.slot = std::shared_ptr<void>(this, [this, client](void*) { give_back(client); });
  return taken;
}

void StreamSlots::give_back(const std::string& client) {
  std::lock_guard lock(mutex_);
  --total_;
  auto it = per_client_.find(client);
  if (it != per_client_.end() && --it->second == 0) per_client_.erase(it);
}

}  // namespace precon::detail
