// Segmentation under heavier noise than the round-trip tests allow: the step
// error rate (edit distance between the demonstration and what was segmented
// from its generated track, per demonstrated step) as the `error_rate`
// counter, for each jitter (mm) and dropout (%). docs/sensing.md shows the
// table; run: ./build/bench/precon_segment_bench
#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>
#include <vector>

#include "formats/task_file/scene_file.hpp"
#include "learn/unit_log.hpp"
#include "precon/formats/task_file.hpp"
#include "task/scene.hpp"
#include "task/segment.hpp"
#include "tools/track_gen.hpp"

namespace {

constexpr std::uint64_t kSeeds = 20;

// Levenshtein distance between two step sequences.
std::size_t edit_distance(const std::vector<precon::Step>& a,
                          const std::vector<precon::Step>& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t above = row[j];
      row[j] = std::min(
          {row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

struct Case {
  std::vector<precon::Step> steps;
  std::vector<precon::Frame> frames;
};

// Every demonstration of the thesis's robot scenarios, tracked in the NAO
// kitchen, with kSeeds seeds each.
std::vector<Case> make_cases(const precon::Scene& scene, double noise, double dropout) {
  std::vector<Case> cases;
  for (const char* id :
       {"robot-1", "robot-2a", "robot-2b", "robot-3", "robot-4", "robot-6", "robot-7"}) {
    precon::Task task = precon::load_task(std::string(PRECON_SOURCE_DIR) +
                                          "/examples/thesis/" + id + ".yaml");
    for (const auto& demo : task.demonstrations) {
      for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
        precon::TrackOptions options{noise, dropout, seed};
        cases.push_back(
            Case{demo.steps, precon::generate_track(scene, demo.steps, options)});
      }
    }
  }
  return cases;
}

void BM_SegmentErrorRate(benchmark::State& state) {
  const std::string kitchen =
      std::string(PRECON_SOURCE_DIR) + "/examples/nao-kitchen.yaml";
  const precon::Scene scene =
      precon::load_scene(kitchen, precon::load_task(kitchen).catalogue);
  const double noise = static_cast<double>(state.range(0)) / 1000.0;
  const double dropout = static_cast<double>(state.range(1)) / 100.0;
  const std::vector<Case> cases = make_cases(scene, noise, dropout);
  std::size_t errors = 0, steps = 0, frames = 0;
  for (auto _ : state) {
    errors = steps = frames = 0;
    for (const Case& c : cases) {
      std::vector<precon::Step> got;
      for (const auto& s : precon::segment(scene, c.frames)) got.push_back(s.step);
      errors += edit_distance(c.steps, got);
      steps += c.steps.size();
      frames += c.frames.size();
    }
    benchmark::DoNotOptimize(errors);
  }
  state.counters["error_rate"] = static_cast<double>(errors) / static_cast<double>(steps);
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["frames_per_s"] = benchmark::Counter(
      static_cast<double>(frames), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_SegmentErrorRate)
    ->ArgNames({"noise_mm", "dropout_pct"})
    ->ArgsProduct({{0, 10, 20, 30, 40, 50, 70, 100}, {10, 30}})
    ->Unit(benchmark::kMillisecond);

}  // namespace
