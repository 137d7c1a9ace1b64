// `precon web`'s server side on a model of 100,000 demonstrations
// (docs/performance.md, "precon web"): what the page asks for when it opens
// (/api/task, /api/variants, a session and its view), over HTTP on
// 127.0.0.1 with the server in this process. The page must open in under
// 2 s; the browser's own share is measured by the page's tests (docs/web.md).
//
//   build/bench/precon_web_bench [--benchmark_filter=...]
//   PRECON_WEB_BENCH_N=100000 (default) demonstrations of A=10 behaviors
#include <benchmark/benchmark.h>
#include <httplib.h>

#include <chrono>
#include <cstdlib>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "precon/learn/model.hpp"
#include "precon/task/event_log.hpp"
#include "serve/web.hpp"
#include "tools/generate.hpp"

namespace {

std::size_t demonstrations() {
  const char* n = std::getenv("PRECON_WEB_BENCH_N");
  return n != nullptr ? std::strtoull(n, nullptr, 10) : 100'000;
}

std::shared_ptr<const precon::Model> model() {
  static const auto m = [] {
    precon::GenerateOptions o;
    o.behaviors = 10;
    o.demonstrations = demonstrations();
    o.seed = 1;
    std::string text = precon::generated_text(precon::TaskGenerator(o));
    return std::make_shared<const precon::Model>(
        precon::Model::learn(precon::parse_logged_text(text, "bench.txt")));
  }();
  return m;
}

precon::WebOptions options() {
  precon::WebOptions o;
  o.task = std::make_shared<precon::LearnedTask>(model());
  o.port = 0;
  return o;
}

// One server for the whole run, serving on a thread of its own.
class Server {
 public:
  Server() : server_(options()) {
    port_ = server_.listen();
    thread_ = std::thread([this] { server_.serve(); });
  }
  ~Server() {
    server_.stop();
    thread_.join();
  }
  [[nodiscard]] httplib::Client client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(60);
    return c;
  }
  [[nodiscard]] std::string with_token(const std::string& path) const {
    return path + (path.find('?') == std::string::npos ? "?" : "&") +
           "token=" + server_.token();
  }

 private:
  precon::WebServer server_;
  int port_ = 0;
  std::thread thread_;
};

Server& server() {
  static Server s;
  return s;
}

// Builds the server's views of the task: what `precon web` does at start-up,
// after learning.
void BM_WebStartUp(benchmark::State& state) {
  auto m = model();
  for (auto _ : state) {
    precon::WebServer s(options());
    benchmark::DoNotOptimize(s.token());
  }
  state.counters["demonstrations"] = static_cast<double>(m->demonstration_count());
}
BENCHMARK(BM_WebStartUp)->Unit(benchmark::kMillisecond)->Iterations(3);

void get(benchmark::State& state, const std::string& path) {
  Server& s = server();
  httplib::Client c = s.client();
  std::size_t bytes = 0;
  for (auto _ : state) {
    auto r = c.Get(s.with_token(path));
    if (!r || r->status != 200) {
      state.SkipWithError(("GET " + path + " failed").c_str());
      return;
    }
    bytes = r->body.size();
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}

void BM_WebTask(benchmark::State& state) { get(state, "/api/task"); }
BENCHMARK(BM_WebTask)->Unit(benchmark::kMillisecond);

void BM_WebVariants(benchmark::State& state) { get(state, "/api/variants?limit=50"); }
BENCHMARK(BM_WebVariants)->Unit(benchmark::kMillisecond);

void BM_WebVariantsLastPage(benchmark::State& state) {
  get(state, "/api/variants?offset=86000&limit=50");  // the last page: 86,065 variants
}
BENCHMARK(BM_WebVariantsLastPage)->Unit(benchmark::kMillisecond);

void BM_WebVariantsFiltered(benchmark::State& state) {
  get(state, "/api/variants?limit=50&filter=b3(1)%20b4");
}
BENCHMARK(BM_WebVariantsFiltered)->Unit(benchmark::kMillisecond);

// What the page asks when it opens: the task, the first variants, a new
// session and its view.
void BM_WebPageOpen(benchmark::State& state) {
  Server& s = server();
  httplib::Client c = s.client();
  for (auto _ : state) {
    auto task = c.Get(s.with_token("/api/task"));
    auto variants = c.Get(s.with_token("/api/variants?limit=50"));
    auto created = c.Post(s.with_token("/api/sessions"), "{}", "application/json");
    if (!task || !variants || !created || created->status != 200) {
      state.SkipWithError("a request failed");
      return;
    }
    std::string id = nlohmann::json::parse(created->body)["id"];
    auto view = c.Get(s.with_token("/api/sessions/" + id + "/view"));
    if (!view || view->status != 200) {
      state.SkipWithError("the view failed");
      return;
    }
  }
}
BENCHMARK(BM_WebPageOpen)->Unit(benchmark::kMillisecond)->Iterations(20);

// One step recorded and the view that every open page is sent after it.
void BM_WebRecordAndView(benchmark::State& state) {
  Server& s = server();
  httplib::Client c = s.client();
  auto created = c.Post(s.with_token("/api/sessions"), "{}", "application/json");
  std::string id = nlohmann::json::parse(created->body)["id"];
  std::string base = "/api/sessions/" + id;
  for (auto _ : state) {
    auto next = c.Post(s.with_token(base + "/next"), "{}", "application/json");
    auto step = nlohmann::json::parse(next->body)["step"];
    if (step.is_null()) {
      c.Post(s.with_token(base + "/reset"), "{}", "application/json");
      continue;
    }
    nlohmann::json body = {{"step", step}, {"actor", "robot"}};
    c.Post(s.with_token(base + "/record"), body.dump(), "application/json");
    auto view = c.Get(s.with_token(base + "/view"));
    benchmark::DoNotOptimize(view->body.size());
  }
}
BENCHMARK(BM_WebRecordAndView)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
