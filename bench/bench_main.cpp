// Benchmarks of learning and execution (make bench).
#include <benchmark/benchmark.h>

#include <string>

#include "precon/exec/policy.hpp"
#include "precon/exec/policy_factory.hpp"
#include "precon/exec/run.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/hash.hpp"

namespace {

// N random demonstrations, each a random order of `behaviors` behaviors.
std::string random_demonstrations(int behaviors, int count, std::uint64_t seed) {
  std::string text;
  std::uint64_t state = seed;
  for (int d = 0; d < count; ++d) {
    std::vector<int> order(behaviors);
    for (int i = 0; i < behaviors; ++i) order[i] = i;
    for (int i = behaviors - 1; i > 0; --i) {
      state = precon::mix64(state);
      std::swap(order[i],
                order[precon::scale_to(state, static_cast<std::size_t>(i + 1))]);
    }
    for (int b : order) text += "b" + std::to_string(b) + " ";
    text += "\n";
  }
  return text;
}

void BM_LearnFromText(benchmark::State& state) {
  std::string text = random_demonstrations(static_cast<int>(state.range(0)),
                                           static_cast<int>(state.range(1)), 1);
  for (auto _ : state) {
    auto model = precon::Model::learn(precon::parse_task_text(text, "bench.txt"));
    benchmark::DoNotOptimize(model);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0) * state.range(1));
}
BENCHMARK(BM_LearnFromText)->Args({10, 10})->Args({10, 1000})->Args({50, 100});

void BM_Execute(benchmark::State& state) {
  auto model = std::make_shared<const precon::Model>(precon::Model::learn(
      precon::parse_task_text(random_demonstrations(static_cast<int>(state.range(0)),
                                                    static_cast<int>(state.range(1)), 2),
                              "bench.txt")));
  std::shared_ptr<const precon::Policy> policy =
      state.range(2) == 0
          ? std::shared_ptr<const precon::Policy>(precon::make_policy("imitate", model))
          : std::make_shared<precon::LiteralImitatePolicy>(model);
  std::uint64_t seed = 0;
  for (auto _ : state) benchmark::DoNotOptimize(precon::execute(model, policy, seed++));
  state.SetLabel(std::string(policy->name()));
}
BENCHMARK(BM_Execute)
    ->Args({10, 100, 0})
    ->Args({10, 100, 1})
    ->Args({20, 1000, 0})
    ->Args({20, 1000, 1});

}  // namespace
