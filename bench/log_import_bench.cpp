// Reading event logs (docs/performance.md, "Event logs"): CSV and XES reader
// throughput in events per second on one core, over generated logs of
// 1,000,000 events (10,000 cases of 100 events over 20 activities whose
// names need mapping), CSV rows sorted or shuffled, XES plain or gzipped.
//
// Also helper modes for the memory figures, each size in a fresh process:
//   precon_log_import_bench --write-log FILE KIND EVENTS   writes a log: KIND
//       xes, csv (rows sorted by case and time) or csv-shuffled
//   precon_log_import_bench --read-peak FILE               reads it, prints
//                                                          events and peak RSS
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "formats/csv/csv_log.hpp"
#include "formats/xes/xes_reader.hpp"
#include "precon/formats/event_log.hpp"
#include "tests/gzip_support.hpp"

namespace {

constexpr std::size_t kEvents = 1'000'000;
constexpr std::size_t kPerCase = 100;
constexpr int kActivities = 20;

std::string activity(std::size_t i) {
  return "Activity " + std::to_string(i % kActivities);
}

std::string timestamp(std::size_t second) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "2024-01-%02zuT%02zu:%02zu:%02zu.000+01:00",
                1 + second / 86400 % 28, second / 3600 % 24, second / 60 % 60,
                second % 60);
  return buffer;
}

// Event e of the log: case e / kPerCase, an activity, increasing times.
std::string csv_log(std::size_t events, bool shuffled) {
  std::vector<std::size_t> order(events);
  for (std::size_t i = 0; i < events; ++i) order[i] = i;
  if (shuffled) std::shuffle(order.begin(), order.end(), std::mt19937_64(7));
  std::string out = "case:concept:name,concept:name,time:timestamp\n";
  out.reserve(events * 48);
  for (std::size_t e : order) {
    out += std::to_string(e / kPerCase);
    out += ',';
    out += activity(e * 7 + e / kPerCase);
    out += ',';
    out += timestamp(e % kPerCase * 60);
    out += '\n';
  }
  return out;
}

void write_xes(std::size_t events, const std::function<void(const std::string&)>& write) {
  write(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<log xes.version=\"1849-2016\" "
      "xmlns=\"http://www.xes-standard.org/\">\n");
  std::string chunk;
  for (std::size_t e = 0; e < events; ++e) {
    if (e % kPerCase == 0) {
      chunk += "<trace><string key=\"concept:name\" value=\"" +
               std::to_string(e / kPerCase) + "\"/>\n";
    }
    chunk += "<event><string key=\"concept:name\" value=\"" +
             activity(e * 7 + e / kPerCase) +
             "\"/><string key=\"lifecycle:transition\" value=\"complete\"/>"
             "<date key=\"time:timestamp\" value=\"" +
             timestamp(e % kPerCase * 60) + "\"/></event>\n";
    if (e % kPerCase == kPerCase - 1 || e + 1 == events) chunk += "</trace>\n";
    if (chunk.size() > (1u << 20)) {
      write(chunk);
      chunk.clear();
    }
  }
  write(chunk + "</log>\n");
}

std::string xes_log(std::size_t events) {
  std::string out;
  write_xes(events, [&](const std::string& s) { out += s; });
  return out;
}

void read_csv(benchmark::State& state, bool shuffled) {
  const std::string text = csv_log(kEvents, shuffled);
  for (auto _ : state) {
    auto logged = precon::parse_csv_log(text, "bench.csv", precon::LogReadOptions{});
    benchmark::DoNotOptimize(logged.log.step_count());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kEvents));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
}

void BM_CsvReadSorted(benchmark::State& state) { read_csv(state, false); }
void BM_CsvReadShuffled(benchmark::State& state) { read_csv(state, true); }

void read_xes(benchmark::State& state, bool gz, bool sort_by_time) {
  std::string text = xes_log(kEvents);
  std::size_t plain = text.size();
  if (gz) text = precon::test::gzipped(text);
  precon::LogReadOptions options;
  options.sort_by_time = sort_by_time;
  for (auto _ : state) {
    auto logged = precon::parse_xes(text, "bench.xes", options);
    benchmark::DoNotOptimize(logged.log.step_count());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kEvents));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * plain));
}

void BM_XesRead(benchmark::State& state) { read_xes(state, false, false); }
void BM_XesReadSortByTime(benchmark::State& state) { read_xes(state, false, true); }
void BM_XesReadGzipped(benchmark::State& state) { read_xes(state, true, false); }

BENCHMARK(BM_CsvReadSorted)->Unit(benchmark::kMillisecond)->MinTime(2);
BENCHMARK(BM_CsvReadShuffled)->Unit(benchmark::kMillisecond)->MinTime(2);
BENCHMARK(BM_XesRead)->Unit(benchmark::kMillisecond)->MinTime(2);
BENCHMARK(BM_XesReadSortByTime)->Unit(benchmark::kMillisecond)->MinTime(2);
BENCHMARK(BM_XesReadGzipped)->Unit(benchmark::kMillisecond)->MinTime(2);

int write_log(const char* path, const std::string& kind, std::size_t events) {
  if (kind != "xes" && kind != "csv" && kind != "csv-shuffled") {
    std::fprintf(stderr, "--write-log: KIND is xes, csv or csv-shuffled\n");
    return 2;
  }
  std::ofstream out(path, std::ios::binary);
  if (kind == "xes") {
    write_xes(events, [&](const std::string& s) { out << s; });
  } else {
    out << csv_log(events, kind == "csv-shuffled");
  }
  out.close();
  return out ? 0 : 1;
}

int read_peak(const char* path) {
  auto logged = precon::read_event_log(path, precon::LogReadOptions{});
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf("%zu events, peak RSS %ld KiB\n", logged.log.step_count(), usage.ru_maxrss);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 5 && std::strcmp(argv[1], "--write-log") == 0)
    return write_log(argv[2], argv[3], std::stoull(argv[4]));
  if (argc == 3 && std::strcmp(argv[1], "--read-peak") == 0) return read_peak(argv[2]);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
