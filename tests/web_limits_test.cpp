// `precon web` under slow, many and hostile clients (issue 35, items 3, 4,
// 11 and 17; docs/robustness.md, "The web server"): a request read under a
// deadline, event streams capped per client and in all, connections past a
// cap refused at once, deep JSON refused before it is parsed, a stop that
// no client holds up, and the URL of an IPv6 address. The program runs on a
// free port of 127.0.0.1 (or a server in this process, with small limits);
// every wait is bounded.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <signal.h>
#include <sys/stat.h>

#include <atomic>
#include <nlohmann/json.hpp>

#include "tests/web_support.hpp"

namespace precon {
namespace {

using nlohmann::json;
using test::RawConnection;
using test::WebChild;

httplib::Client client_of(int port) {
  httplib::Client c("127.0.0.1", port);
  c.set_connection_timeout(60);
  c.set_read_timeout(60);
  c.set_write_timeout(60);
  return c;
}

// A normal request, answered: its status (0 for none).
int list_sessions(int port, const std::string& token) {
  auto c = client_of(port);
  auto r = c.Get("/api/sessions", {{"X-Precon-Token", token}});
  return r ? r->status : 0;
}

int create_session(int port, const std::string& token) {
  auto c = client_of(port);
  auto r = c.Post("/api/sessions", {{"X-Precon-Token", token}}, "{}", "application/json");
  return r ? r->status : 0;
}

// Connections that each sent a request line and go on sending a header
// line every 200 ms (a client that never finishes its request), until the
// test ends. Each connection sends on its own schedule: none waits for the
// server.
class Tricklers {
 public:
  Tricklers(int port, std::size_t count) {
    for (std::size_t i = 0; i < count; ++i) {
      connections_.emplace_back(port);
      connections_.back().send("GET /api/task HTTP/1.1\r\nHost: 127.0.0.1\r\n");
    }
    thread_ = std::thread([this] {
      while (!done_.load()) {
        for (auto& c : connections_) c.send("X-Slow: still here\r\n");
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
      }
    });
  }
  ~Tricklers() {
    done_ = true;
    thread_.join();
  }
  Tricklers(const Tricklers&) = delete;
  Tricklers& operator=(const Tricklers&) = delete;
  [[nodiscard]] std::size_t opened() const {
    std::size_t n = 0;
    for (const auto& c : connections_) n += c.open() ? 1 : 0;
    return n;
  }

 private:
  std::vector<RawConnection> connections_;
  std::atomic<bool> done_{false};
  std::thread thread_;
};

class WebLimitsSim1 : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(web_.start()) << web_.url_line();
    ASSERT_EQ(create_session(web_.port(), web_.token()), 200);
  }
  void TearDown() override {
    web_.signal(SIGTERM);
    EXPECT_TRUE(web_.ended_within(test::kPatience));
    EXPECT_EQ(web_.exit_code(), 0);
  }
  WebChild web_{{test::example_path("sim-1")}};
};

// Before: the library's 32 threads, each waiting up to 10 s for the next
// byte, were all held by 32 such clients, and nobody else was answered.
TEST_F(WebLimitsSim1, SixtyFourSlowConnectionsDoNotStopItAnsweringOthers) {
  Tricklers slow(web_.port(), 64);
  ASSERT_EQ(slow.opened(), 64u);
  // Every one of them has a thread by now (the server reads from each).
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_EQ(list_sessions(web_.port(), web_.token()), 200);
  EXPECT_EQ(create_session(web_.port(), web_.token()), 200);
}

// Before: 32 open pages held all 32 threads.
TEST_F(WebLimitsSim1, SixtyFourEventStreamsAndTheSixtyFifthIsRefused) {
  std::vector<RawConnection> streams;
  for (int i = 0; i < 64; ++i) {
    streams.emplace_back(web_.port());
    streams.back().send(test::events_request("s1", web_.token()));
    ASSERT_EQ(test::status_of(streams.back().head()), 200) << "stream " << i + 1;
  }
  RawConnection one_more(web_.port());
  one_more.send(test::events_request("s1", web_.token()));
  std::string refused = one_more.read_until("}");
  EXPECT_EQ(test::status_of(refused), 429) << refused;
  EXPECT_NE(refused.find("too many event streams from 127.0.0.1 (at most 64 open at "
                         "once from one address)"),
            std::string::npos)
      << refused;
  EXPECT_EQ(list_sessions(web_.port(), web_.token()), 200);
  // And every open stream still gets the change.
  auto c = client_of(web_.port());
  auto r = c.Post("/api/sessions/s1/record", {{"X-Precon-Token", web_.token()}},
                  R"j({"step": "F(2)", "actor": "robot"})j", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  for (auto& s : streams)
    EXPECT_NE(s.read_until("\"steps\":[{").find("\"steps\":[{"), std::string::npos);
}

// Before: exit 139, every session lost (copying the parsed value recursed
// once per level).
TEST_F(WebLimitsSim1, DeeplyNestedJsonIsRefusedBeforeItIsParsed) {
  std::string body = "{\"x\":" + std::string(200000, '[') + std::string(200000, ']') + "}";
  auto c = client_of(web_.port());
  auto r = c.Post("/api/sessions/s1/state", {{"X-Precon-Token", web_.token()}}, body,
                  "application/json");
  ASSERT_TRUE(r) << "no reply: the server died";
  EXPECT_EQ(r->status, 400);
  json reply = json::parse(r->body, nullptr, false);
  EXPECT_EQ(reply["error"],
            "not JSON: request body:1:205: nested too deeply (more than 200 levels of "
            "brackets)");
  // 200 levels (the object and 199 arrays) are still JSON.
  std::string deep = "{\"x\":" + std::string(199, '[') + std::string(199, ']') + "}";
  r = c.Post("/api/sessions/s1/state", {{"X-Precon-Token", web_.token()}}, deep,
             "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(list_sessions(web_.port(), web_.token()), 200);
}

// Before: "request body larger than 1 MiB" for a body of 9 KB.
TEST_F(WebLimitsSim1, AFormEncodedBodyPastItsLimitSaysThatLimit) {
  auto c = client_of(web_.port());
  auto r = c.Post("/api/sessions/s1/state", {{"X-Precon-Token", web_.token()}},
                  "a=" + std::string(9000, 'x'), "application/x-www-form-urlencoded");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413);
  EXPECT_EQ(json::parse(r->body, nullptr, false)["error"],
            "form-encoded request body larger than 8 KiB (the API takes JSON: "
            "Content-Type application/json, up to 1 MiB)");
  r = c.Post("/api/sessions/s1/state", {{"X-Precon-Token", web_.token()}},
             std::string(2 << 20, ' '), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413);
  EXPECT_EQ(json::parse(r->body, nullptr, false)["error"], "request body larger than 1 MiB");
}

// Before: a path of 8,000 bytes took 7 MB of the stack of the thread that
// matched it against the routes (std::regex recurses per byte), and the
// thread kept it; and any number of header lines was read.
TEST_F(WebLimitsSim1, ALongPathAndAHugeHeadAreRefusedBeforeRouting) {
  auto c = client_of(web_.port());
  auto r = c.Get("/api/" + std::string(4000, 'a'), {{"X-Precon-Token", web_.token()}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 414);
  EXPECT_EQ(json::parse(r->body, nullptr, false)["error"],
            "path longer than 256 bytes: no path of this API is");
  RawConnection huge(web_.port());
  huge.send("GET /api/task?token=" + web_.token() + " HTTP/1.1\r\n");
  for (int i = 0; i < 2000 && huge.send("X-Many: " + std::string(100, 'a') + "\r\n"); ++i) {
  }
  std::string reply = huge.read_until("}");
  EXPECT_EQ(test::status_of(reply), 431) << reply;
  EXPECT_NE(reply.find("request line and headers larger than 64 KiB"), std::string::npos)
      << reply;
  EXPECT_EQ(list_sessions(web_.port(), web_.token()), 200);
}

WebLimits quick_limits() {
  WebLimits limits;
  limits.request_timeout = std::chrono::milliseconds(500);
  limits.idle_timeout = std::chrono::milliseconds(30000);
  return limits;
}

// The deadline is the request's, not each byte's: a header line every
// 100 ms does not keep the connection.
TEST(WebLimits, ARequestNotReadWholeByItsDeadlineGets408AndItsConnectionCloses) {
  test::InProcessWeb web("sim-1", quick_limits());
  RawConnection slow(web.port());
  ASSERT_TRUE(slow.send("GET /api/task HTTP/1.1\r\nHost: 127.0.0.1\r\n"));
  std::string reply;
  for (int i = 0; i < 600 && !slow.closed_by_server(); ++i) {
    slow.send("X-Slow: " + std::to_string(i) + "\r\n");
    reply = slow.read_until("}", std::chrono::milliseconds(100));
    if (test::status_of(reply) != 0) break;
  }
  EXPECT_EQ(test::status_of(reply), 408) << reply;
  EXPECT_NE(reply.find("the request was not read whole within 500 ms of its first byte"),
            std::string::npos)
      << reply;
  reply = slow.read_to_close();
  EXPECT_TRUE(slow.closed_by_server()) << reply;
  // A request line that never ends gets the same answer.
  RawConnection half(web.port());
  ASSERT_TRUE(half.send("GET /api/ta"));
  reply = half.read_until("}");
  EXPECT_EQ(test::status_of(reply), 408) << reply;
  // And a body that stops short of its Content-Length.
  RawConnection short_body(web.port());
  ASSERT_TRUE(short_body.send("POST /api/sessions?token=" + web.token() +
                              " HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: "
                              "application/json\r\nContent-Length: 10\r\n\r\n{"));
  reply = short_body.read_until("}");
  EXPECT_EQ(test::status_of(reply), 408) << reply;
  EXPECT_EQ(list_sessions(web.port(), web.token()), 200);
}

TEST(WebLimits, EventStreamsAreCappedPerClientAndInAllAndTheirSlotsComeBack) {
  WebLimits limits;
  limits.max_event_streams = 3;
  limits.max_event_streams_per_client = 2;
  test::InProcessWeb web("sim-1", limits);
  ASSERT_EQ(create_session(web.port(), web.token()), 200);
  auto open_stream = [&](const char* from) {
    auto c = std::make_unique<RawConnection>(web.port(), from);
    c->send(test::events_request("s1", web.token()));
    return c;
  };
  auto a1 = open_stream("127.0.0.1");
  auto a2 = open_stream("127.0.0.1");
  ASSERT_EQ(test::status_of(a1->head()), 200);
  ASSERT_EQ(test::status_of(a2->head()), 200);
  auto a3 = open_stream("127.0.0.1");
  EXPECT_EQ(test::status_of(a3->head()), 429);
  auto b1 = open_stream("127.0.0.2");
  ASSERT_TRUE(b1->open()) << "127.0.0.2 cannot be bound here";
  ASSERT_EQ(test::status_of(b1->head()), 200);
  auto b2 = open_stream("127.0.0.2");
  std::string all = b2->read_until("}");
  EXPECT_EQ(test::status_of(all), 503);
  EXPECT_NE(all.find("too many event streams (at most 3 open at once)"), std::string::npos)
      << all;
  // A page that went away gives its slot back when its stream next fails
  // to write (a change, or the ping): the first write after the close
  // still succeeds, the one after it does not.
  a1.reset();
  auto c = client_of(web.port());
  ASSERT_TRUE(c.Post("/api/sessions/s1/record", {{"X-Precon-Token", web.token()}},
                     R"j({"step": "F(2)", "actor": "robot"})j", "application/json"));
  ASSERT_TRUE(c.Post("/api/sessions/s1/undo", {{"X-Precon-Token", web.token()}}, "{}",
                     "application/json"));
  int status = 0;
  auto until = std::chrono::steady_clock::now() + test::kPatience;
  while (status != 200 && std::chrono::steady_clock::now() < until) {
    auto again = open_stream("127.0.0.2");
    status = test::status_of(again->head());
    if (status == 200) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_EQ(status, 200);
}

TEST(WebLimits, ConnectionsPastTheCapAreRefusedAtOnceWith503) {
  WebLimits limits = quick_limits();
  limits.request_timeout = std::chrono::milliseconds(60000);
  limits.max_connections = 4;
  test::InProcessWeb web("sim-1", limits);
  std::vector<RawConnection> held;
  for (int i = 0; i < 4; ++i) {
    held.emplace_back(web.port());
    held.back().send("GET /api/task HTTP/1.1\r\n");
  }
  // The server counts a connection once a thread takes it: until all four
  // are counted, a fifth may still be taken.
  std::string refused;
  auto until = std::chrono::steady_clock::now() + test::kPatience;
  while (test::status_of(refused) != 503 && std::chrono::steady_clock::now() < until) {
    RawConnection fifth(web.port());
    fifth.send("GET /api/task?token=" + web.token() + " HTTP/1.1\r\n\r\n");
    refused = fifth.read_until("}");
  }
  EXPECT_EQ(test::status_of(refused), 503) << refused;
  EXPECT_NE(refused.find("too many connections (at most 4 at once)"), std::string::npos)
      << refused;
  held.clear();
  int status = 0;
  until = std::chrono::steady_clock::now() + test::kPatience;
  while (status != 200 && std::chrono::steady_clock::now() < until)
    status = list_sessions(web.port(), web.token());
  EXPECT_EQ(status, 200);
}

// Before: a second SIGTERM while the server stopped ended it with the
// signal (exit 143), and a slow client held the stop for as long as it
// trickled.
TEST(WebSignals, ASlowClientDoesNotHoldTheStopAndASecondSignalStillExitsZero) {
  for (bool second : {false, true}) {
    SCOPED_TRACE(second ? "two signals" : "one signal");
    WebChild web({test::example_path("sim-1")});
    ASSERT_TRUE(web.start());
    RawConnection slow(web.port());
    slow.send("GET /api/task HTTP/1.1\r\n");
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    web.signal(SIGTERM);
    if (second) web.signal(SIGTERM);
    bool ended = web.ended_within(test::kPatience, [&] { slow.send("X-Slow: yes\r\n"); });
    EXPECT_TRUE(ended) << "the slow client held the stop";
    if (!ended) web.signal(SIGKILL);
    EXPECT_EQ(web.exit_code(), 0);
  }
}

// Before: `web --resume FIFO` waited on the FIFO and ignored SIGTERM. A
// session log is a regular file (it is cut back and appended to): a FIFO,
// as --resume or --log, ends at once with exit 2, never waiting on it.
TEST(WebSignals, AFifoAsTheSessionLogIsRefusedAtOnce) {
  std::string fifo = ::testing::TempDir() + "/precon-web-limits-" +
                     std::to_string(::getpid()) + ".fifo";
  std::string err = fifo + ".err";
  ::unlink(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const char* flag : {"--resume", "--log"}) {
    WebChild web({test::example_path("sim-1"), flag, fifo}, err);
    bool ended = web.ended_within(test::kPatience);
    EXPECT_TRUE(ended) << flag << ": it waited on the FIFO";
    if (!ended) web.signal(SIGKILL);
    EXPECT_EQ(web.exit_code(), 2) << flag;
    EXPECT_NE(test::read_text(err).find(fifo + ": a session log must be a regular file"),
              std::string::npos)
        << flag << ": " << test::read_text(err);
  }
  ::unlink(fifo.c_str());
  std::remove(err.c_str());
}

// Before: "http://::1:8080/...", which no browser opens.
TEST(WebUrl, AnIpv6AddressIsPrintedInBrackets) {
  std::string err = ::testing::TempDir() + "/precon-web-ipv6-" +
                    std::to_string(::getpid()) + ".err";
  WebChild web({test::example_path("sim-1"), "--bind", "::1"}, err);
  if (!web.start("\\[::1\\]")) {
    std::string line = web.url_line();
    if (!line.empty()) web.signal(SIGKILL);  // it serves, under another URL
    int code = web.exit_code();
    if (line.empty() && code == 2 &&
        test::read_text(err).find("cannot listen") != std::string::npos) {
      std::remove(err.c_str());
      GTEST_SKIP() << "no IPv6 loopback here: " << test::read_text(err);
    }
    FAIL() << "URL line: '" << line << "', exit " << code;
  }
  httplib::Client c("::1", web.port());
  c.set_connection_timeout(60);
  c.set_read_timeout(60);
  auto r = c.Get("/api/task?token=" + web.token());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  web.signal(SIGTERM);
  EXPECT_TRUE(web.ended_within(test::kPatience));
  EXPECT_EQ(web.exit_code(), 0);
  std::remove(err.c_str());
}

}  // namespace
}  // namespace precon
