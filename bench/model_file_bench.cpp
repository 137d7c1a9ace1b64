// Reading a model file (docs/formats.md, "Model file"): load_model on what
// `precon learn` writes for a generated log of A = 20 behaviors and N
// demonstrations, beside learning the same log from its text, so that what
// reading the JSON costs on top of learning shows as the difference.
#include <benchmark/benchmark.h>

#include <cstddef>
#include <map>
#include <string>

#include "formats/binary/binary.hpp"
#include "learn/merge.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "tools/generate.hpp"

namespace {

const std::string& log_text(std::size_t n) {
  static std::map<std::size_t, std::string> cache;
  auto it = cache.find(n);
  if (it == cache.end()) {
    precon::GenerateOptions options;
    options.behaviors = 20;
    options.demonstrations = n;
    options.seed = 1;
    it = cache.emplace(n, precon::generated_text(precon::TaskGenerator(options))).first;
  }
  return it->second;
}

const std::string& model_text(std::size_t n) {
  static std::map<std::size_t, std::string> cache;
  auto it = cache.find(n);
  if (it == cache.end()) {
    precon::Model model =
        precon::Model::learn(precon::parse_logged_text(log_text(n), "b.txt"));
    it = cache.emplace(n, precon::save_model(model)).first;
  }
  return it->second;
}

void BM_LoadModelFile(benchmark::State& state) {
  const std::string& text = model_text(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(precon::load_model(text, "bench.json"));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(text.size()));
}

// The binary form of the same model (formats/binary: Python's pickles),
// for the decision in docs/formats.md on a binary model file.
void BM_LoadModelBinary(benchmark::State& state) {
  const std::string bytes = precon::detail::save_model_binary(precon::load_model(
      model_text(static_cast<std::size_t>(state.range(0))), "bench.json"));
  for (auto _ : state) benchmark::DoNotOptimize(precon::detail::load_model_binary(bytes));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(bytes.size()));
}

// The binary model file (docs/formats.md, "Binary model file": `precon
// learn -o m.bin`), read by load_model as any model file is: checksum,
// arrays, the prefix index as stored, the constraint statistics.
void BM_LoadModelBinaryFile(benchmark::State& state) {
  const std::string bytes = precon::save_model_binary_file(precon::load_model(
      model_text(static_cast<std::size_t>(state.range(0))), "bench.json"));
  for (auto _ : state) benchmark::DoNotOptimize(precon::load_model(bytes, "bench.bin"));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(bytes.size()));
}

// `precon merge` of the two halves' model files (docs/performance.md,
// "Loading a model file and merging"): merge_models and the file written,
// the models already loaded.
void BM_MergeModelFiles(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const std::string& text = log_text(n);
  std::size_t half = 0;  // past the generator's comment and n / 2 lines
  for (std::size_t line = 0; line < n / 2 + 1; ++line) half = text.find('\n', half) + 1;
  precon::Model first = precon::load_model(
      precon::save_model(
          precon::Model::learn(precon::parse_logged_text(text.substr(0, half), "a.txt"))),
      "a.json");
  precon::Model second = precon::load_model(
      precon::save_model(
          precon::Model::learn(precon::parse_logged_text(text.substr(half), "b.txt"))),
      "b.json");
  for (auto _ : state)
    benchmark::DoNotOptimize(precon::save_model(precon::merge_models(first, second)));
}

void BM_LearnLogText(benchmark::State& state) {
  const std::string& text = log_text(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state)
    benchmark::DoNotOptimize(
        precon::Model::learn(precon::parse_logged_text(text, "bench.txt")));
}

void BM_SaveModelFile(benchmark::State& state) {
  precon::Model model = precon::load_model(
      model_text(static_cast<std::size_t>(state.range(0))), "bench.json");
  for (auto _ : state) benchmark::DoNotOptimize(precon::save_model(model));
}

}  // namespace

BENCHMARK(BM_LoadModelFile)
    ->Arg(1000)
    ->Arg(12500)
    ->Arg(25000)
    ->Arg(50000)
    ->Arg(100000)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LoadModelBinary)->Arg(1000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LoadModelBinaryFile)
    ->Arg(1000)
    ->Arg(12500)
    ->Arg(25000)
    ->Arg(50000)
    ->Arg(100000)
    ->Arg(125000)
    ->Arg(250000)
    ->Arg(500000)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LearnLogText)
    ->Arg(1000)
    ->Arg(12500)
    ->Arg(25000)
    ->Arg(50000)
    ->Arg(100000)
    ->Arg(125000)
    ->Arg(250000)
    ->Arg(500000)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MergeModelFiles)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SaveModelFile)->Arg(100000)->Unit(benchmark::kMillisecond);
