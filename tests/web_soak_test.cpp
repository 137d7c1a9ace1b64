// `precon web` under load (issue 35, the soak; docs/robustness.md, "The web
// server"): 64 connections that never finish their request, 64 open event
// streams and 2,000 malformed requests (mutations of good ones) at once,
// with a normal request after every 20 of them: every normal request is
// answered, every event stream sees every change, memory stays flat, and a
// SIGTERM still stops it with exit 0. On 127.0.0.1, the counts fixed, each
// wait bounded.
#include <gtest/gtest.h>
#include <signal.h>

#include <atomic>
#include <fstream>
#include <random>

#include "tests/web_support.hpp"

namespace precon {
namespace {

using test::RawConnection;

constexpr int kSlowConnections = 64;
constexpr int kEventStreams = 64;
constexpr int kMalformed = 2000;
constexpr int kNormalEvery = 20;

// The program's resident memory in KiB.
long resident_kib(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

// A good request, as bytes.
std::string request(const std::string& method, const std::string& path,
                    const std::string& token, const std::string& body = "") {
  std::string r = method + " " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Precon-Token: " +
                  token + "\r\n";
  if (method == "POST") {
    r += "Content-Type: application/json\r\nContent-Length: " +
         std::to_string(body.size()) + "\r\n";
  }
  return r + "\r\n" + body;
}

// One of the good requests changed at random: bytes flipped, cut, repeated,
// inserted, a header or a length made up.
std::string mutated(std::mt19937_64& random, const std::vector<std::string>& good) {
  std::string r = good[random() % good.size()];
  auto at = [&] { return static_cast<std::size_t>(random() % (r.size() + 1)); };
  int changes = 1 + static_cast<int>(random() % 4);
  for (int i = 0; i < changes; ++i) {
    switch (random() % 8) {
      case 0:
        if (!r.empty()) r[random() % r.size()] = static_cast<char>(random() % 256);
        break;
      case 1:
        r.resize(at());
        break;
      case 2: {
        std::size_t from = at();
        r.insert(from, r.substr(from, random() % 64));
        break;
      }
      case 3:
        r.insert(at(), std::string(1 + random() % 16, static_cast<char>(random() % 256)));
        break;
      case 4:
        r.insert(at(), "\r\nContent-Length: " + std::to_string(random() % 100000) + "\r\n");
        break;
      case 5:
        r.insert(at(), "\r\nTransfer-Encoding: chunked\r\n\r\n" +
                           std::to_string(random() % 1000) + "\r\nxyz");
        break;
      case 6:
        r.insert(at(), std::string(random() % 9000, '['));
        break;
      default:
        r.insert(at(), "\r\nX-Long: " + std::string(random() % 20000, 'a') + "\r\n");
        break;
    }
  }
  return r;
}

TEST(WebSoak, SlowConnectionsEventStreamsAndMalformedRequestsLeaveEveryNormalOneAnswered) {
  test::WebChild web({test::example_path("sim-1")});
  ASSERT_TRUE(web.start());
  const std::string token = web.token();
  {
    RawConnection create(web.port());
    create.send(request("POST", "/api/sessions", token, "{}"));
    create.finish();
    ASSERT_EQ(test::status_of(create.read_to_close()), 200);
  }
  std::vector<RawConnection> streams;
  for (int i = 0; i < kEventStreams; ++i) {
    streams.emplace_back(web.port());
    streams.back().send(test::events_request("s1", token));
    ASSERT_EQ(test::status_of(streams.back().head()), 200) << "stream " << i + 1;
  }
  // Slow connections, each replaced by a new one when the server closes it
  // (its request's deadline), so that there are always 64.
  auto slow_connection = [&] {
    RawConnection c(web.port());
    c.send("POST /api/sessions/s1/record HTTP/1.1\r\n");
    return c;
  };
  std::vector<RawConnection> slow;
  for (int i = 0; i < kSlowConnections; ++i) slow.push_back(slow_connection());
  std::atomic<bool> done{false};
  std::thread trickler([&] {
    while (!done.load()) {
      for (auto& c : slow) {
        if (!c.send("X-Slow: still here\r\n")) c = slow_connection();
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
    }
  });

  const std::vector<std::string> good = {
      request("GET", "/api/sessions", token),
      request("GET", "/api/sessions/s1/view", token),
      request("POST", "/api/sessions/s1/state", token, "{}"),
      request("POST", "/api/sessions/s1/next", token, ""),
      request("GET", "/api/variants?offset=0&limit=5", token),
      request("POST", "/api/sessions/s1/check", token, R"j({"mode": "imitate"})j"),
  };
  std::mt19937_64 random(35);
  int answered = 0;
  int normal = 0;
  int unended = 0;
  long rss_warm = 0;
  // Records and undoes in turn: each a change every stream must see.
  auto normal_request = [&] {
    bool record = normal % 2 == 0;
    ++normal;
    RawConnection c(web.port());
    c.send(record ? request("POST", "/api/sessions/s1/record", token,
                            R"j({"step": "F(2)", "actor": "robot"})j")
                  : request("POST", "/api/sessions/s1/undo", token, "{}"));
    c.finish();
    if (test::status_of(c.read_to_close()) == 200) ++answered;
  };
  for (int i = 0; i < kMalformed; ++i) {
    RawConnection c(web.port());
    c.send(mutated(random, good));
    c.finish();
    c.read_to_close(std::chrono::seconds(30));
    if (!c.closed_by_server()) ++unended;
    if (i % kNormalEvery == kNormalEvery - 1) normal_request();
    if (i == kMalformed / 4) rss_warm = resident_kib(web.pid());
  }
  long rss_end = resident_kib(web.pid());
  EXPECT_EQ(answered, normal) << "normal requests not answered";
  EXPECT_EQ(unended, 0) << "malformed requests whose connection the server left open";
  // Growth between a quarter of the flood and its end: no thread, buffer or
  // event stream slot kept per request. Threads made for the connections
  // stay (they are reused).
  // (An 8,000-byte path once took 7 MB of stack per thread: 40 MB here.)
  EXPECT_LT(rss_end - rss_warm, 4 * 1024) << rss_warm << " KiB, then " << rss_end << " KiB";

  // Every stream saw the last change: as many records as undos, so no step.
  for (auto& s : streams) {
    std::string events = s.read_until("\"steps\":[],", std::chrono::seconds(30));
    EXPECT_NE(events.rfind("\"steps\":[],"), std::string::npos);
  }
  web.signal(SIGTERM);
  bool ended = web.ended_within(test::kPatience);
  done = true;
  trickler.join();
  EXPECT_TRUE(ended);
  if (!ended) web.signal(SIGKILL);
  EXPECT_EQ(web.exit_code(), 0);
}

}  // namespace
}  // namespace precon
