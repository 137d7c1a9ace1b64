// Benchmarks at scale (docs/performance.md): parsing, learning, peak memory,
// next() latency, whole executions, check (and check --file's loop), and the literal
// Section 3.4 procedure against the prefix index, over synthetic tasks from
// precon::TaskGenerator for A in {10, 50, 200} behaviors and N demonstrations.
//
// PRECON_BENCH_SCALE=quick (the default; CI, under two minutes) runs
// N <= 1,000; PRECON_BENCH_SCALE=full (make bench) runs N up to 1,000,000
// while A*N stays at most 10^7 events.
//
// Also a helper mode for the memory figures: `precon_scale_bench
// --learn-peak FILE` learns FILE and prints its peak resident memory, so that
// each size is measured in a fresh process.
#include <benchmark/benchmark.h>
#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "exec/evaluate.hpp"
#include "learn/unit_log.hpp"
#include "precon/exec/check.hpp"
#include "precon/exec/learned_task.hpp"
#include "precon/exec/policy.hpp"
#include "precon/exec/policy_factory.hpp"
#include "precon/exec/run.hpp"
#include "precon/exec/session.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/event_log.hpp"
#include "present/check_output.hpp"
#include "present/report.hpp"
#include "serve/protocol.hpp"
#include "tools/generate.hpp"
#include "tools/kitchen.hpp"
#include "util/files.hpp"

namespace {

using Clock = std::chrono::steady_clock;

bool full_scale() {
  const char* scale = std::getenv("PRECON_BENCH_SCALE");
  return scale != nullptr && std::strcmp(scale, "full") == 0;
}

precon::GenerateOptions generate_options(std::size_t a, std::size_t n) {
  precon::GenerateOptions o;
  o.behaviors = a;
  o.demonstrations = n;
  o.seed = 1;
  return o;
}

// Generated text, cached per size: generating is not what is measured.
const std::string& corpus(std::size_t a, std::size_t n) {
  static std::map<std::pair<std::size_t, std::size_t>, std::string> cache;
  auto key = std::make_pair(a, n);
  auto it = cache.find(key);
  if (it == cache.end()) {
    if (cache.size() > 3) cache.clear();  // keep memory near one large corpus
    it = cache
             .emplace(key, precon::generated_text(
                               precon::TaskGenerator(generate_options(a, n))))
             .first;
  }
  return it->second;
}

std::shared_ptr<const precon::Model> model_for(std::size_t a, std::size_t n) {
  static std::map<std::pair<std::size_t, std::size_t>,
                  std::shared_ptr<const precon::Model>>
      cache;
  auto key = std::make_pair(a, n);
  auto it = cache.find(key);
  if (it == cache.end()) {
    if (cache.size() > 2) cache.clear();
    auto model = std::make_shared<const precon::Model>(
        precon::Model::learn(precon::parse_logged_text(corpus(a, n), "bench.txt")));
    it = cache.emplace(key, std::move(model)).first;
  }
  return it->second;
}

// How the allocator treats large buffers, set by each benchmark for the
// process it stands for. glibc's adaptive default would keep buffers under
// 32 MB on the heap between iterations and map larger ones afresh, so that
// one size is measured warm and the next cold.
enum class Memory {
  // A process that learns a log once: every large buffer is fresh pages
  // from the kernel, in every iteration and at every size.
  fresh,
  // A long-running process (a controller, a checker): freed memory is
  // reused.
  reused,
};

void use_memory(Memory memory) {
  if (memory == Memory::fresh) {
    mallopt(M_MMAP_THRESHOLD, 256 * 1024);
    mallopt(M_TRIM_THRESHOLD, 256 * 1024);
  } else {
    mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
    mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);
  }
}

void BM_Parse(benchmark::State& state) {
  use_memory(Memory::fresh);
  auto a = static_cast<std::size_t>(state.range(0));
  auto n = static_cast<std::size_t>(state.range(1));
  const std::string& text = corpus(a, n);
  std::size_t events = 0;
  for (auto _ : state) {
    precon::LoggedTask task = precon::parse_logged_text(text, "bench.txt");
    events = task.log.step_count();
    benchmark::DoNotOptimize(task);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * events));
  state.counters["events"] = static_cast<double>(events);
}

// Parses and learns `text`, end to end; returns its events.
std::size_t learn_from_text(const std::string& text) {
  auto model = precon::Model::learn(precon::parse_logged_text(text, "bench.txt"));
  benchmark::DoNotOptimize(model);
  return model.event_log().step_count();
}

void BM_LearnFromText(benchmark::State& state) {
  use_memory(Memory::fresh);
  auto a = static_cast<std::size_t>(state.range(0));
  auto n = static_cast<std::size_t>(state.range(1));
  const std::string& text = corpus(a, n);
  std::size_t events = 0;
  for (auto _ : state) events = learn_from_text(text);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * events));
  state.counters["events"] = static_cast<double>(events);
}

// The order statistics that bound the median of n samples with at least 95%
// confidence, whatever their distribution: [sorted[k], sorted[n - 1 - k]]
// misses the median only when k or fewer samples fall on one side of it,
// which has probability 2 P(Binomial(n, 1/2) <= k). Returns the largest
// such k, or 0 (the whole range) when there is none: under 6 samples the
// range has less than 95%.
std::size_t median_interval_rank(std::size_t n) {
  std::size_t k = 0;
  double term = std::ldexp(1.0, -static_cast<int>(n));  // P(Binomial = k)
  double tail = term;                                   // P(Binomial <= k)
  while (2 * (k + 1) < n) {
    double next = term * static_cast<double>(n - k) / static_cast<double>(k + 1);
    if (2 * (tail + next) > 0.05) break;
    term = next;
    tail += next;
    ++k;
  }
  return k;
}

// The linearity target: learning the logs of N / 8, N / 4, N / 2 and N
// demonstrations, all four timed in each iteration so that a neighbour's load
// on the machine weighs on every size alike, in alternating order (the first
// finds the memory its predecessor freed).
//   time_ratio            median over iterations of t(N) / t(N / 2);
//   time_ratio_low/_high  a 95% confidence interval of that median;
//   event_ratio           events(N) / events(N / 2), a little off 2;
//   per_event(_high)      time_ratio (its interval's top) over event_ratio;
//   fastest_ratio         the fastest t(N) over the fastest t(N / 2): a
//                         neighbour's load only adds time;
//   ns_per_event_N8, _N4, _N2, _N   each size's median time per event: a
//                         linear cost keeps them level across the sizes.
// Times run(i) for the sizes N / 8, N / 4, N / 2, N (i = 0..3; run returns
// the events it covered) and sets the counters above.
template <typename Run>
void measure_doubling(benchmark::State& state, Run run) {
  constexpr std::size_t kSizes = 4;  // N / 8, N / 4, N / 2, N
  const char* names[kSizes] = {"ns_per_event_N8", "ns_per_event_N4", "ns_per_event_N2",
                               "ns_per_event_N"};
  std::vector<std::vector<double>> times(kSizes);
  std::vector<std::size_t> events(kSizes, 0);
  std::vector<double> ratios;
  for (auto _ : state) {
    for (std::size_t j = 0; j < kSizes; ++j) {
      std::size_t i = ratios.size() % 2 == 0 ? j : kSizes - 1 - j;
      auto start = Clock::now();
      events[i] = run(i);
      times[i].push_back(std::chrono::duration<double>(Clock::now() - start).count());
    }
    ratios.push_back(times[kSizes - 1].back() / times[kSizes - 2].back());
  }
  std::sort(ratios.begin(), ratios.end());
  std::size_t k = median_interval_rank(ratios.size());
  double event_ratio =
      static_cast<double>(events[kSizes - 1]) / static_cast<double>(events[kSizes - 2]);
  double median = ratios[ratios.size() / 2];
  double high = ratios[ratios.size() - 1 - k];
  state.counters["time_ratio"] = median;
  state.counters["time_ratio_low"] = ratios[k];
  state.counters["time_ratio_high"] = high;
  state.counters["event_ratio"] = event_ratio;
  state.counters["per_event"] = median / event_ratio;
  state.counters["per_event_high"] = high / event_ratio;
  for (auto& t : times) std::sort(t.begin(), t.end());
  state.counters["fastest_ratio"] = times[kSizes - 1].front() / times[kSizes - 2].front();
  for (std::size_t i = 0; i < kSizes; ++i) {
    state.counters[names[i]] =
        times[i][times[i].size() / 2] * 1e9 / static_cast<double>(events[i]);
  }
}

// The generated logs of N / 8, N / 4, N / 2 and N demonstrations, all held
// (corpus() may drop one to make room for another).
std::vector<std::string> doubling_texts(std::size_t a, std::size_t n) {
  std::vector<std::string> texts;
  for (std::size_t i = 0; i < 4; ++i) {
    texts.push_back(
        precon::generated_text(precon::TaskGenerator(generate_options(a, n >> (3 - i)))));
  }
  return texts;
}

void BM_LearnDoubling(benchmark::State& state) {
  use_memory(Memory::fresh);
  auto texts = doubling_texts(static_cast<std::size_t>(state.range(0)),
                              static_cast<std::size_t>(state.range(1)));
  measure_doubling(state, [&](std::size_t i) { return learn_from_text(texts[i]); });
}

// One behavior done `steps` times in a row between two others: the repeat
// that `run` used to take quadratic time for (issue 20, item 8).
std::string repeat_line(std::size_t steps) {
  std::string line = "a";
  line.reserve(2 * steps + 8);
  for (std::size_t i = 0; i < steps; ++i) line += " b";
  line += " c\n";
  return line;
}

// `precon run` on a repeat line of N / 8 ... N steps, in process: parse,
// learn, execute, format the output. Per step of the repeat.
void BM_RunRepeatDoubling(benchmark::State& state) {
  use_memory(Memory::fresh);
  auto n = static_cast<std::size_t>(state.range(0));
  std::vector<std::string> texts;
  for (std::size_t i = 0; i < 4; ++i) texts.push_back(repeat_line(n >> (3 - i)));
  measure_doubling(state, [&](std::size_t i) {
    auto model = std::make_shared<const precon::Model>(
        precon::Model::learn(precon::parse_logged_text(texts[i], "bench.txt")));
    precon::SessionState run =
        precon::execute(model, precon::make_policy(precon::Mode::imitate, model), 0, {});
    std::string out = precon::format_execution(run.steps, true);
    benchmark::DoNotOptimize(out);
    return run.steps.size();
  });
}

// A `serve` session of N / 8 ... N records, each request line handled as
// serve does (parse, record with its rollback checkpoint, reply): a flat
// per-request latency keeps ns_per_event_N8 ... _N level and time_ratio
// near 2 (issue 20, item 9: the copy for rollback made it quadratic).
void BM_ServeRecordsDoubling(benchmark::State& state) {
  use_memory(Memory::reused);
  auto n = static_cast<std::size_t>(state.range(0));
  // One demonstration a b...b c (n steps of b): built as a task, its line
  // being longer than a text line may be.
  precon::Task task;
  task.demonstrations.emplace_back();
  auto& steps = task.demonstrations.back().steps;
  steps.push_back(precon::Step{"a", precon::Amount(1), {}});
  for (std::size_t i = 0; i < n; ++i)
    steps.push_back(precon::Step{"b", precon::Amount(1), {}});
  steps.push_back(precon::Step{"c", precon::Amount(1), {}});
  precon::validate(task);
  auto model =
      std::make_shared<const precon::Model>(precon::Model::learn(std::move(task)));
  const std::string first =
      "{\"op\": \"record\", \"step\": \"a(1)\", \"actor\": \"robot\"}";
  const std::string record =
      "{\"op\": \"record\", \"step\": \"b(1)\", \"actor\": \"helper\"}";
  measure_doubling(state, [&](std::size_t i) {
    std::size_t records = n >> (3 - i);
    precon::ServeSession serve(model, precon::Mode::imitate, 0);
    std::string reply = serve.handle_line(first);
    for (std::size_t r = 1; r < records; ++r) reply = serve.handle_line(record);
    benchmark::DoNotOptimize(reply);
    return records;
  });
}

// The constraint model (Constraints::learn) from learned models: the
// counting pass and the evidence, per event of the log.
void BM_ConstraintsDoubling(benchmark::State& state) {
  use_memory(Memory::fresh);
  auto texts = doubling_texts(static_cast<std::size_t>(state.range(0)),
                              static_cast<std::size_t>(state.range(1)));
  std::vector<precon::Model> models;
  for (const auto& text : texts)
    models.push_back(precon::Model::learn(precon::parse_logged_text(text, "bench.txt")));
  texts.clear();
  measure_doubling(state, [&](std::size_t i) {
    auto c = precon::Constraints::learn(models[i]);
    benchmark::DoNotOptimize(c);
    return models[i].event_log().step_count();
  });
}

// The time of `precon learn LOG -o m.json` in process, the median of `runs`:
// parse, learn, and the model file's text (save_model, with the constraint
// statistics): what issue 32's targets compare a command with.
double learn_command_seconds(const std::string& text, std::size_t runs) {
  std::vector<double> times;
  for (std::size_t r = 0; r < runs; ++r) {
    const auto start = Clock::now();
    const precon::Model model =
        precon::Model::learn(precon::parse_logged_text(text, "bench.txt"));
    const std::string saved = precon::save_model(model);
    benchmark::DoNotOptimize(saved);
    times.push_back(std::chrono::duration<double>(Clock::now() - start).count());
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

// `name`: a command's median time at N (as measure_doubling took it) over
// the learn command's on that log.
void set_over_learn(benchmark::State& state, const char* name,
                    const std::string& largest) {
  const double events = static_cast<double>(
      precon::parse_logged_text(largest, "bench.txt").log.step_count());
  const double time = state.counters["ns_per_event_N"] * events / 1e9;
  state.counters[name] = time / learn_command_seconds(largest, 5);
}

std::shared_ptr<const precon::Model> learned_model(const std::string& text) {
  return std::make_shared<const precon::Model>(
      precon::Model::learn(precon::parse_logged_text(text, "bench.txt")));
}

// A command in process on the logs of N / 8 ... N demonstrations (A =
// range(0), N = range(1)): each log parsed and learned, then `command(model,
// largest)`, per event; `over_learn` its median time at N over the learn
// command's (set_over_learn).
template <typename Command>
void measure_command_doubling(benchmark::State& state, const char* over_learn,
                              Command command) {
  use_memory(Memory::fresh);
  auto texts = doubling_texts(static_cast<std::size_t>(state.range(0)),
                              static_cast<std::size_t>(state.range(1)));
  measure_doubling(state, [&](std::size_t i) {
    auto model = learned_model(texts[i]);
    command(model, i == texts.size() - 1);
    return model->event_log().step_count();
  });
  set_over_learn(state, over_learn, texts.back());
}

// `precon eval` (leave-one-out and the learning curve with the default
// limits: 50 held out, 20 points); eval_over_learn: issue 32's target 2.
void BM_EvalDoubling(benchmark::State& state) {
  measure_command_doubling(state, "eval_over_learn", [](const auto& model, bool) {
    precon::LearnedTask learned(model);
    precon::EvaluationReport report = precon::evaluate(learned, {});
    benchmark::DoNotOptimize(report);
  });
}

// The median time of T trials of `precon simulate` on `model` (the
// policy and the simulation set up once, outside the time), and their steps.
std::pair<double, std::size_t> trials_seconds(
    const std::shared_ptr<const precon::Model>& model,
    const precon::SimulationOptions& options, std::size_t runs) {
  precon::LearnedTask learned(model);
  const precon::Simulation simulation(model, learned.policy(precon::Mode::imitate));
  std::vector<double> times;
  std::size_t steps = 0;
  for (std::size_t r = 0; r < runs; ++r) {
    const auto start = Clock::now();
    precon::SimulationReport report = simulation.run(options);
    times.push_back(std::chrono::duration<double>(Clock::now() - start).count());
    steps = report.robot_steps + report.helper_steps;
    benchmark::DoNotOptimize(report);
  }
  std::sort(times.begin(), times.end());
  return {times[times.size() / 2], steps};
}

// `precon simulate --trials T` (T = range(2): the imitate policy and the
// demonstrated bowls once, T trials of the simulated kitchen);
// simulate_over_learn: the command (parse, learn, simulate) over the learn
// command at N (trial_steps_N: the robot's and the helper's steps at N).
// Issue 32's target is 10,000 trials at N = 100,000 "within 2 times one
// `learn`, plus the steps": the steps' own cost is T trials of the same
// generator's task learned from 1,000 demonstrations (its log costs little),
// scaled to the steps at N (steps_over_learn, over the learn command at N),
// and simulate_minus_steps_over_learn the rest, for the target's 2.
void BM_SimulateDoubling(benchmark::State& state) {
  precon::SimulationOptions options;
  options.trials = static_cast<std::size_t>(state.range(2));
  std::size_t steps = 0;
  measure_command_doubling(
      state, "simulate_over_learn", [&](const auto& model, bool largest) {
        precon::LearnedTask learned(model);
        const precon::Simulation simulation(model, learned.policy(precon::Mode::imitate));
        precon::SimulationReport report = simulation.run(options);
        if (largest) steps = report.robot_steps + report.helper_steps;
        benchmark::DoNotOptimize(report);
      });
  state.counters["trial_steps_N"] = static_cast<double>(steps);
  const auto a = static_cast<std::size_t>(state.range(0));
  const std::string largest =
      doubling_texts(a, static_cast<std::size_t>(state.range(1))).back();
  const auto [small_seconds, small_steps] =
      trials_seconds(learned_model(doubling_texts(a, 1000).back()), options, 5);
  const double steps_seconds =
      small_steps == 0
          ? 0.0
          : small_seconds * static_cast<double>(steps) / static_cast<double>(small_steps);
  const double steps_over_learn = steps_seconds / learn_command_seconds(largest, 5);
  state.counters["steps_over_learn"] = steps_over_learn;
  state.counters["simulate_minus_steps_over_learn"] =
      state.counters["simulate_over_learn"] - steps_over_learn;
}

// `precon report` (the page; Graphviz draws the graphs small enough to
// draw); report_over_learn and page_bytes_N, the page's size at N: issue
// 32's targets at most 2 MB and 2 times one `learn` at N = 100,000.
void BM_ReportDoubling(benchmark::State& state) {
  precon::ReportOptions options;
  options.source = "bench.txt";
  std::size_t bytes = 0;
  measure_command_doubling(state, "report_over_learn",
                           [&](const auto& model, bool largest) {
                             const std::string page = precon::report_html(model, options);
                             if (largest) bytes = page.size();
                           });
  state.counters["page_bytes_N"] = static_cast<double>(bytes);
}

// Constraints::learn on a learned model, per event of the log.
void BM_LearnConstraints(benchmark::State& state) {
  use_memory(Memory::fresh);
  auto model = model_for(static_cast<std::size_t>(state.range(0)),
                         static_cast<std::size_t>(state.range(1)));
  std::size_t events = model->event_log().step_count();
  for (auto _ : state) {
    auto c = precon::Constraints::learn(*model);
    benchmark::DoNotOptimize(c);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * events));
  state.counters["events"] = static_cast<double>(events);
}

// VmHWM (peak resident set) of this process, in bytes.
std::size_t peak_resident() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stoul(line.substr(6)) * 1024;
  }
  return 0;
}
std::size_t current_resident() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stoul(line.substr(6)) * 1024;
  }
  return 0;
}

// The helper process: "BASELINE PEAK FILE_BYTES EVENTS" on stdout. With
// `constraints`, it also learns the constraint model.
int learn_peak(const char* path, bool constraints) {
  std::size_t baseline = current_resident();
  std::string text = precon::read_file(path);
  std::size_t bytes = text.size();
  auto model = precon::Model::learn(precon::parse_logged_text(text, path));
  std::size_t events = model.event_log().step_count();
  benchmark::DoNotOptimize(model);
  if (constraints) {
    auto c = precon::Constraints::learn(model);
    benchmark::DoNotOptimize(c);
  }
  std::printf("%zu %zu %zu %zu\n", baseline, peak_resident(), bytes, events);
  return 0;
}

// Peak memory of learning one file, in a fresh process per size; with a
// third argument 1, of learning it and its constraint model.
void BM_PeakMemory(benchmark::State& state) {
  auto a = static_cast<std::size_t>(state.range(0));
  auto n = static_cast<std::size_t>(state.range(1));
  const bool constraints = state.range(2) != 0;
  std::string file = "/tmp/precon_bench_" + std::to_string(::getpid()) + "_" +
                     std::to_string(a) + "_" + std::to_string(n) + ".txt";
  {
    std::ofstream out(file, std::ios::binary);
    precon::write_generated_text(precon::TaskGenerator(generate_options(a, n)), out);
  }
  std::size_t baseline = 0, peak = 0, bytes = 0, events = 0;
  for (auto _ : state) {
    std::string command = "/proc/" + std::to_string(::getpid()) + "/exe " +
                          (constraints ? "--constraints-peak " : "--learn-peak ") + file;
    FILE* pipe = ::popen(command.c_str(), "r");
    if (pipe == nullptr ||
        std::fscanf(pipe, "%zu %zu %zu %zu", &baseline, &peak, &bytes, &events) != 4) {
      state.SkipWithError("the --learn-peak process failed");
    }
    if (pipe != nullptr) ::pclose(pipe);
  }
  std::remove(file.c_str());
  double above = static_cast<double>(peak) - static_cast<double>(baseline) -
                 static_cast<double>(bytes);
  state.counters["events"] = static_cast<double>(events);
  state.counters["peak_MB"] = static_cast<double>(peak - baseline) / 1e6;
  state.counters["file_MB"] = static_cast<double>(bytes) / 1e6;
  state.counters["bytes_per_event_above_file"] = above / static_cast<double>(events);
}

std::shared_ptr<const precon::Policy> policy_for(
    const std::shared_ptr<const precon::Model>& model, int mode) {
  if (mode == 2) return std::make_shared<precon::LiteralImitatePolicy>(model);
  return precon::make_policy(mode == 0 ? precon::Mode::imitate : precon::Mode::generalize,
                             model);
}

// Latency of each next() of whole executions (robot only), median and p99.
void BM_NextLatency(benchmark::State& state) {
  use_memory(Memory::reused);
  auto model = model_for(static_cast<std::size_t>(state.range(0)),
                         static_cast<std::size_t>(state.range(1)));
  auto policy = policy_for(model, static_cast<int>(state.range(2)));
  std::vector<double> samples;
  std::uint64_t seed = 0;
  for (auto _ : state) {
    precon::Session session(model, policy, seed++);
    while (true) {
      auto start = Clock::now();
      auto proposal = session.next();
      auto stop = Clock::now();
      samples.push_back(std::chrono::duration<double, std::nano>(stop - start).count());
      if (!proposal) break;
      session.record(proposal->step, precon::Actor::robot);
    }
  }
  std::sort(samples.begin(), samples.end());
  state.counters["median_ns"] = samples[samples.size() / 2];
  state.counters["p99_ns"] = samples[samples.size() * 99 / 100];
  state.counters["next_calls"] = static_cast<double>(samples.size());
  state.SetLabel(std::string(policy->name()));
}

void BM_Execute(benchmark::State& state) {
  use_memory(Memory::reused);
  auto model = model_for(static_cast<std::size_t>(state.range(0)),
                         static_cast<std::size_t>(state.range(1)));
  auto policy = policy_for(model, static_cast<int>(state.range(2)));
  std::uint64_t seed = 0;
  std::size_t steps = 0;
  for (auto _ : state) {
    auto result = precon::execute(model, policy, seed++);
    steps += result.steps.size();
    benchmark::DoNotOptimize(result);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(steps));
  state.SetLabel(std::string(policy->name()));
}

// check_imitate over the demonstrations of another log of the same task.
void BM_CheckImitate(benchmark::State& state) {
  use_memory(Memory::reused);
  auto a = static_cast<std::size_t>(state.range(0));
  auto n = static_cast<std::size_t>(state.range(1));
  auto model = model_for(a, n);
  precon::GenerateOptions o = generate_options(a, 100);
  precon::Task log = precon::parse_task_text(
      precon::generated_text(precon::TaskGenerator(o)), "log.txt");
  std::size_t events = 0;
  for (auto _ : state) {
    for (const auto& demo : log.demonstrations) {
      auto report = precon::check_imitate(model, demo.steps);
      benchmark::DoNotOptimize(report);
      events += demo.steps.size();
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(events));
}

// Each demonstration's steps located in the checker's model as check
// --file's parser locates them: each distinct step once.
std::vector<std::vector<precon::LocatedStep>> located_steps(
    const precon::Checker& checker, const precon::Task& log) {
  std::map<std::string, std::optional<precon::MemberRef>, std::less<>> places;
  std::vector<std::vector<precon::LocatedStep>> located;
  for (const auto& demo : log.demonstrations) {
    located.emplace_back();
    for (const auto& step : demo.steps) {
      auto it = places.find(step.behavior);
      if (it == places.end())
        it = places.emplace(step.behavior, checker.locate(step.behavior)).first;
      located.back().push_back(precon::LocatedStep{&step, it->second});
    }
  }
  return located;
}

// What check --file does with each sequence: checks it, writes its report
// into the reused `out` (JSON or text) and gives the report back.
void check_each(precon::Checker& checker,
                const std::vector<std::vector<precon::LocatedStep>>& located, bool json,
                std::string& out) {
  for (std::size_t i = 0; i < located.size(); ++i) {
    precon::CheckReport report =
        checker.check(std::span<const precon::LocatedStep>(located[i]));
    out.clear();
    if (json) {
      precon::append_check_json(out, report, i + 1, 1);
    } else {
      precon::append_check_text(out, report);
    }
    benchmark::DoNotOptimize(out.data());
    checker.recycle(std::move(report));
  }
}

std::size_t step_count(const std::vector<std::vector<precon::LocatedStep>>& located) {
  std::size_t steps = 0;
  for (const auto& demo : located) steps += demo.size();
  return steps;
}

// check --file without its file: a Checker over the demonstrations of
// another log of the same task (the generator's demonstrations after the
// model's N, which it never saw), each distinct step located once as the
// command's parser locates it, and each report written as its JSON into a
// reused buffer (what --format json adds) and given back to the checker:
// events/s. Mode 0 imitate, 1
// generalize (the constraint model learned before the timing).
void BM_CheckFile(benchmark::State& state) {
  use_memory(Memory::reused);
  auto a = static_cast<std::size_t>(state.range(0));
  auto n = static_cast<std::size_t>(state.range(1));
  const bool generalize = state.range(2) != 0;
  auto model = model_for(a, n);
  const std::size_t sequences = full_scale() ? 10000 : 1000;
  precon::TaskGenerator generator(generate_options(a, n));
  std::string text;
  for (std::size_t i = n; i < n + sequences; ++i) {
    generator.append_demonstration(i, text);
    text += '\n';
  }
  precon::Task log = precon::parse_task_text(text, "log.txt");
  precon::LearnedTask task(model);
  precon::Checker checker =
      task.checker(generalize ? precon::Mode::generalize : precon::Mode::imitate);
  const std::vector<std::vector<precon::LocatedStep>> located =
      located_steps(checker, log);
  const std::size_t per_pass = step_count(located);
  std::string out;
  for (auto _ : state) check_each(checker, located, /*json=*/true, out);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * per_pass));
  state.counters["events"] = static_cast<double>(per_pass);
  state.SetLabel(generalize ? "generalize" : "imitate");
}

// Sequences that break many orders: the demonstrations of another log of
// the same generator (seed 2), each reversed, as issue 32's table checks
// them (scripts/issue32_table.sh, bad50.txt). The text of a log.
std::string reversed_demonstrations(std::size_t a, std::size_t sequences) {
  precon::GenerateOptions options = generate_options(a, sequences);
  options.seed = 2;
  const std::string text = precon::generated_text(precon::TaskGenerator(options));
  std::string out;
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    const std::string_view line(text.data() + begin, end - begin);
    begin = end + 1;
    if (line.empty() || line.front() == '#') continue;
    std::vector<std::string_view> steps;
    for (std::size_t at = 0; at < line.size();) {
      std::size_t space = line.find(' ', at);
      if (space == std::string_view::npos) space = line.size();
      if (space > at) steps.push_back(line.substr(at, space - at));
      at = space + 1;
    }
    for (std::size_t i = steps.size(); i-- > 0;) {
      out += steps[i];
      out += i == 0 ? '\n' : ' ';
    }
  }
  return out;
}

// `precon check m.json --file bad.txt --mode generalize` without its file
// (issue 32: "check of sequences that break many orders <= 4 x learning as
// many events"): a Checker over the reversed demonstrations (20,000 in the
// full set, 1,000 quick) against the model of N = range(1) demonstrations
// (A = range(0)), each report written as text (range(2) 0) or JSON (1) into
// a reused buffer and given back, as check --file does. check_over_learn:
// the time over the learn command's on the same sequences (parse, learn,
// save_model), the target's 4.
void BM_CheckBrokenOrders(benchmark::State& state) {
  use_memory(Memory::reused);
  const auto a = static_cast<std::size_t>(state.range(0));
  const bool json = state.range(2) != 0;
  const std::string bad = reversed_demonstrations(a, full_scale() ? 20000 : 1000);
  precon::Task log = precon::parse_task_text(bad, "bad.txt");
  precon::LearnedTask task(model_for(a, static_cast<std::size_t>(state.range(1))));
  precon::Checker checker = task.checker(precon::Mode::generalize);
  const std::vector<std::vector<precon::LocatedStep>> located =
      located_steps(checker, log);
  const std::size_t events = step_count(located);
  std::string out;
  std::vector<double> times;
  for (auto _ : state) {
    const auto start = Clock::now();
    check_each(checker, located, json, out);
    times.push_back(std::chrono::duration<double>(Clock::now() - start).count());
  }
  std::sort(times.begin(), times.end());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * events));
  state.counters["events"] = static_cast<double>(events);
  state.counters["check_over_learn"] =
      times[times.size() / 2] / learn_command_seconds(bad, 5);
  state.SetLabel(json ? "json" : "text");
}

// The literal Section 3.4 procedure against the prefix index, on the same
// histories (the first steps of an execution, walked by a cursor as a
// session walks them): literal_ns / real_ns.
void BM_LiteralVsReal(benchmark::State& state) {
  use_memory(Memory::reused);
  auto model = model_for(static_cast<std::size_t>(state.range(0)),
                         static_cast<std::size_t>(state.range(1)));
  auto real = policy_for(model, 0);
  auto literal = policy_for(model, 2);
  auto run = precon::execute(model, real, 0);
  std::vector<precon::UnitId> path(
      run.history.begin(), run.history.begin() + static_cast<long>(std::min<std::size_t>(
                                                     run.history.size(), 4)));
  // options() after each prefix of `path`, the cursor moving on one unit at a time.
  auto walk = [&](const precon::Policy& policy) {
    precon::PolicyCursor cursor = policy.start();
    for (std::size_t i = 0;; ++i) {
      benchmark::DoNotOptimize(cursor.options());
      if (i == path.size()) break;
      cursor.advance(path[i]);
    }
  };
  double literal_ns = 0;
  double real_ns = 0;
  std::size_t real_calls = 0;
  for (auto _ : state) {
    auto start = Clock::now();
    walk(*literal);
    literal_ns += std::chrono::duration<double, std::nano>(Clock::now() - start).count();
    start = Clock::now();
    // Enough repetitions of the fast one to time it well.
    for (int r = 0; r < 1000; ++r) walk(*real);
    real_ns += std::chrono::duration<double, std::nano>(Clock::now() - start).count();
    real_calls += 1000;
  }
  double literal_per = literal_ns / static_cast<double>(state.iterations());
  double real_per = real_ns / static_cast<double>(real_calls);
  const auto histories = static_cast<double>(path.size() + 1);
  state.counters["literal_us"] = literal_per / 1e3 / histories;
  state.counters["real_ns"] = real_per / histories;
  state.counters["ratio"] = literal_per / real_per;
}

void register_all() {
  const bool full = full_scale();
  const std::vector<std::int64_t> sizes_a = {10, 50, 200};
  std::vector<std::int64_t> sizes_n = {10, 100, 1000};
  // Each A's largest N also comes halved: doubling N at the top is the
  // linearity target.
  if (full) sizes_n = {10, 100, 1000, 5000, 10000, 50000, 100000, 500000, 1000000};
  const std::int64_t max_events = full ? 10000000 : 200000;
  auto fits = [&](std::int64_t a, std::int64_t n) { return a * n <= max_events; };
  for (auto a : sizes_a) {
    for (auto n : sizes_n) {
      if (!fits(a, n)) continue;
      benchmark::RegisterBenchmark("BM_Parse", BM_Parse)
          ->Args({a, n})
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark("BM_LearnFromText", BM_LearnFromText)
          ->Args({a, n})
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark("BM_PeakMemory", BM_PeakMemory)
          ->Args({a, n, 0})
          ->Iterations(1)
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark("BM_LearnConstraints", BM_LearnConstraints)
          ->Args({a, n})
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark("BM_PeakMemory", BM_PeakMemory)
          ->Args({a, n, 1})
          ->Iterations(1)
          ->Unit(benchmark::kMillisecond);
    }
  }
  // Each A's largest log against its half (quick: N = 1,000 against 500).
  for (auto a : sizes_a) {
    std::int64_t top = full ? std::min<std::int64_t>(max_events / a, 1000000) : 1000;
    benchmark::RegisterBenchmark("BM_LearnDoubling", BM_LearnDoubling)
        ->Args({a, top})
        ->Iterations(full ? 21 : 3)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("BM_ConstraintsDoubling", BM_ConstraintsDoubling)
        ->Args({a, top})
        ->Iterations(full ? 21 : 3)
        ->Unit(benchmark::kMillisecond);
  }
  // Issue 32: eval, simulate (10,000 trials; quick: 100) and report at
  // A = 20, N = 100,000 (quick: 1,000).
  const std::int64_t command_n = full ? 100000 : 1000;
  const std::tuple<const char*, void (*)(benchmark::State&), std::vector<std::int64_t>>
      commands[] = {
          {"BM_EvalDoubling", BM_EvalDoubling, {20, command_n}},
          {"BM_SimulateDoubling", BM_SimulateDoubling, {20, command_n, full ? 10000 : 100}},
          {"BM_ReportDoubling", BM_ReportDoubling, {20, command_n}},
      };
  for (const auto& [name, run, args] : commands) {
    benchmark::RegisterBenchmark(name, run)
        ->Args(args)
        ->Iterations(full ? 5 : 3)
        ->Unit(benchmark::kMillisecond);
  }
  // ... and check of sequences that break many orders, at A = 50.
  for (std::int64_t format : {0, 1}) {
    benchmark::RegisterBenchmark("BM_CheckBrokenOrders", BM_CheckBrokenOrders)
        ->Args({50, command_n, format})
        ->Iterations(full ? 5 : 3)
        ->Unit(benchmark::kMillisecond);
  }
  // next(): imitate over every size; generalize up to A = 200 instances.
  for (auto a : sizes_a) {
    for (auto n : sizes_n) {
      if (!fits(a, n)) continue;
      benchmark::RegisterBenchmark("BM_NextLatency", BM_NextLatency)->Args({a, n, 0});
      benchmark::RegisterBenchmark("BM_Execute", BM_Execute)
          ->Args({a, n, 0})
          ->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark("BM_CheckImitate", BM_CheckImitate)
          ->Args({a, n})
          ->Unit(benchmark::kMillisecond);
      for (std::int64_t mode : {0, 1}) {
        benchmark::RegisterBenchmark("BM_CheckFile", BM_CheckFile)
            ->Args({a, n, mode})
            ->Unit(benchmark::kMillisecond);
      }
    }
    for (std::int64_t n : {10, 100, 1000}) {
      benchmark::RegisterBenchmark("BM_NextLatency", BM_NextLatency)->Args({a, n, 1});
      benchmark::RegisterBenchmark("BM_Execute", BM_Execute)
          ->Args({a, n, 1})
          ->Unit(benchmark::kMicrosecond);
    }
  }
  // Issue 20: a 500,000-step repeat line in `run`, a 1,000,000-record serve
  // session (quick: the same sizes, fewer iterations).
  benchmark::RegisterBenchmark("BM_RunRepeatDoubling", BM_RunRepeatDoubling)
      ->Args({500000})
      ->Iterations(full ? 11 : 3)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_ServeRecordsDoubling", BM_ServeRecordsDoubling)
      ->Args({1000000})
      ->Iterations(full ? 11 : 3)
      ->Unit(benchmark::kMillisecond);
  for (std::int64_t n : {100, 1000}) {
    benchmark::RegisterBenchmark("BM_LiteralVsReal", BM_LiteralVsReal)
        ->Args({10, n})
        ->Iterations(3);
  }
  if (full) {
    benchmark::RegisterBenchmark("BM_LiteralVsReal", BM_LiteralVsReal)
        ->Args({10, 10000})
        ->Iterations(1);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "--learn-peak") == 0)
    return learn_peak(argv[2], false);
  if (argc == 3 && std::strcmp(argv[1], "--constraints-peak") == 0)
    return learn_peak(argv[2], true);
  register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
