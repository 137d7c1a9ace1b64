// The compact binary format (src/formats/binary/binary.hpp): what the Python
// module's pickles and precon.dask's rounds carry. A task or model read back
// is the one written (the same model file, the same executions), pickles of
// earlier builds still load, and every truncated or corrupted buffer is an
// InputError, never a crash.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

#include "formats/binary/binary.hpp"
#include "formats/json/json.hpp"
#include "learn/shard.hpp"
#include "precon/exec/learned_task.hpp"
#include "precon/exec/run.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/event_log.hpp"
#include "precon/task/told.hpp"
#include "precon/util/error.hpp"
#include "tests/corpus_support.hpp"
#include "tests/parameters_support.hpp"
#include "util/files.hpp"

namespace precon {
namespace {

using detail::load_model_binary;
using detail::load_task_binary;
using detail::save_model_binary;
using detail::save_task_binary;
using test::random_corpus;
using test::random_split;

constexpr std::string_view kCorrupt = "<pickle>: not a precon pickle (";

LoggedTask logged(const Task& task) {
  return LoggedTask{header_of(task), event_log_of(task)};
}

std::string fixture(const std::string& name) {
  return read_file(std::string(PRECON_SOURCE_DIR) + "/tests/data/binary/" + name);
}

// The demonstrations as step notation, one a line: what a task is, besides
// its header.
std::string demonstrations_text(const LoggedTask& task) {
  std::string out;
  for (const auto& demo : task_of(task.header, task.log).demonstrations) {
    for (const auto& step : demo.steps)
      out += format_step(step.behavior, step.amount) + " ";
    out += "@" + std::to_string(demo.where.line) + "\n";
  }
  return out;
}

bool same_header(const Task& a, const Task& b) {
  auto same_behavior = [](const BehaviorSpec& x, const BehaviorSpec& y) {
    return x.id == y.id && x.name == y.name && x.unit == y.unit && x.amounts == y.amounts;
  };
  // Told facts compare by ID; where each was told must come back too.
  auto places = [](const ToldFacts& t) {
    std::string out;
    auto add = [&](const ToldName& n) { out += n.id + "@" + n.where.to_string() + " "; };
    for (const auto& p : t.preconditions) {
      add(p.behavior);
      for (const auto& x : p.needs) add(x);
      out += "; ";
    }
    for (const auto& x : t.required) add(x);
    out += "; ";
    for (const auto& x : t.optional) add(x);
    return out;
  };
  return a.name == b.name && a.source == b.source && a.threshold == b.threshold &&
         a.catalogue_given == b.catalogue_given && a.told == b.told &&
         places(a.told) == places(b.told) &&
         std::equal(a.catalogue.behaviors().begin(), a.catalogue.behaviors().end(),
                    b.catalogue.behaviors().begin(), b.catalogue.behaviors().end(),
                    same_behavior);
}

// Random told facts about the catalogue's behaviors (issue 31), valid:
// a behavior needs only behaviors before it in the catalogue (no cycle),
// and none is told both required and optional. Often none at all.
ToldFacts random_told(const Catalogue& catalogue) {
  ToldFacts told;
  if (*rc::gen::inRange(0, 3) == 0) return told;
  const auto& behaviors = catalogue.behaviors();
  int line = 0;
  auto name = [&](std::size_t i) {
    return ToldName{behaviors[i].id, Location{"told.yaml", ++line, 3}};
  };
  for (std::size_t i = 0; i < behaviors.size(); ++i) {
    if (*rc::gen::inRange(0, 3) == 0) {
      ToldPreconditions p{name(i), {}};
      for (std::size_t j = 0; j < i; ++j)
        if (*rc::gen::inRange(0, 3) == 0) p.needs.push_back(name(j));
      told.preconditions.push_back(std::move(p));
    }
    int kind = *rc::gen::inRange(0, 4);
    if (kind == 0) told.required.push_back(name(i));
    if (kind == 1) told.optional.push_back(name(i));
  }
  validate_told(told, catalogue);
  return told;
}

// What `precon run --format json` prints for the model, per mode and seed:
// the oracle of "the same model" besides its file.
std::string executions(std::shared_ptr<const Model> model) {
  LearnedTask learned(model);
  std::string out;
  for (Mode mode : {Mode::imitate, Mode::generalize}) {
    for (std::uint64_t seed : {0U, 1U, 7U}) {
      out += execution_json(execute(model, learned.policy(mode), seed)).dump() + "\n";
    }
  }
  return out;
}

// Loads `bytes` with `load`: "" when it loads, else the InputError's text.
// Any other exception fails the test (it escapes).
template <typename Load>
std::string load_error(Load load, std::string_view bytes) {
  try {
    (void)load(bytes);
    return "";
  } catch (const InputError& e) {
    return e.what();
  }
}

// --- Pickles of the current format, written by the module before the
// format moved into the library (python: task.__getstate__()).

TEST(BinaryFormat, TaskPickleOfAnEarlierBuildLoads) {
  std::string bytes = fixture("task.bin");
  LoggedTask task = load_task_binary(bytes);
  EXPECT_EQ(task.header.name, "fixture");
  EXPECT_TRUE(task.header.catalogue_given);
  EXPECT_EQ(demonstrations_text(task), fixture("task_demonstrations.txt"));
  EXPECT_EQ(save_model(Model::learn(task)), fixture("model.json"));
  EXPECT_EQ(save_task_binary(task), bytes);  // the bytes are the same too
}

TEST(BinaryFormat, ModelPickleOfAnEarlierBuildLoadsWithoutRelearning) {
  std::string bytes = fixture("model.bin");
  auto model = std::make_shared<const Model>(load_model_binary(bytes));
  EXPECT_EQ(save_model(*model), fixture("model.json"));
  EXPECT_EQ(save_model_binary(*model), bytes);
  auto learned =
      std::make_shared<const Model>(load_model(fixture("model.json"), "m.json"));
  EXPECT_EQ(executions(model), executions(learned));
}

// The same model as a version 3 file, written by precon before version 6
// (its checksum FNV-1a): it still loads, to the model learned, and the file
// written now differs from it only in its version and its checksum.
TEST(BinaryFormat, AModelFileOfVersionThreeStillLoads) {
  const std::string v3 = fixture("model-v3.json");
  const std::string v6 = fixture("model.json");
  EXPECT_EQ(save_model(load_model(v3, "m.json")), v6);
  std::string back = v6;
  back.replace(back.find("\"version\": 6"), 12, "\"version\": 3");
  const std::string key = "\"checksum\": \"";
  const std::size_t at = back.find(key) + key.size();
  const std::size_t v3_at = v3.find(key) + key.size();
  back.replace(at, back.find('"', at) - at,
               v3.substr(v3_at, v3.find('"', v3_at) - v3_at));
  EXPECT_EQ(back, v3);
}

TEST(BinaryFormat, CorruptBuffersNameWhatIsWrong) {
  std::string bytes = fixture("task.bin");
  auto task = [](std::string_view b) { return load_task_binary(b); };
  EXPECT_EQ(load_error(task, bytes.substr(0, 3)),
            "<pickle>: not a precon pickle (it ends early)");
  EXPECT_EQ(load_error(task, bytes + "x"),
            "<pickle>: not a precon pickle (bytes after its end)");
  std::string other = bytes;
  other[0] = 9;  // the version (2: 1 with told facts, 3 with told alternatives; 4-6 with
                 // case IDs; 7 with told objects, 8 that with case IDs)
  EXPECT_EQ(load_error(task, other), "<pickle>: not a precon pickle (another version)");
  other[0] = 4;  // version 1 with case IDs after the steps, and no bytes of them
  EXPECT_EQ(load_error(task, other), "<pickle>: not a precon pickle (it ends early)");
  EXPECT_EQ(load_error(task, ""), "<pickle>: not a precon pickle (it ends early)");
}

// The byte that says whether the catalogue was given is 0 or 1: any other
// value once loaded as "given" and wrote back as 1, so that a buffer that
// loads was not the bytes of what it loads to.
TEST(BinaryFormat, TheCatalogueFlagIsZeroOrOne) {
  std::string bytes = fixture("task.bin");
  LoggedTask task = load_task_binary(bytes);
  // version, name, source (each a 64-bit length and the text), threshold.
  std::size_t flag = 4 + 8 + task.header.name.size() + 8 + task.header.source.size() + 16;
  ASSERT_EQ(bytes[flag], 1);
  bytes[flag] = 0;
  EXPECT_FALSE(load_task_binary(bytes).header.catalogue_given);
  bytes[flag] = 2;
  EXPECT_EQ(load_error([](std::string_view b) { return load_task_binary(b); }, bytes),
            "<pickle>: not a precon pickle (a bad flag)");
}

// Told facts (issue 31) make version 2; without them the bytes are version
// 1's, and version 2 without told facts is not what the writer writes.
TEST(BinaryFormat, ToldFactsAreVersionTwo) {
  std::string bytes = fixture("task.bin");
  LoggedTask task = load_task_binary(bytes);
  const auto& behaviors = task.header.catalogue.behaviors();
  ASSERT_GE(behaviors.size(), 2U);
  Location where{"told.yaml", 2, 5};
  task.header.told.preconditions.push_back(ToldPreconditions{
      ToldName{behaviors[1].id, where}, {ToldName{behaviors[0].id, where}}});
  task.header.told.required.push_back(ToldName{behaviors[0].id, where});
  std::string told = save_task_binary(task);
  EXPECT_EQ(told[0], 2);
  LoggedTask back = load_task_binary(told);
  EXPECT_EQ(back.header.told, task.header.told);
  EXPECT_EQ(back.header.told.required[0].where.to_string(), "told.yaml:2:5");
  EXPECT_EQ(save_task_binary(back), told);
  std::string other = bytes;
  other[0] = 2;
  EXPECT_NE(load_error([](std::string_view b) { return load_task_binary(b); }, other),
            "");
}

// Told objects of parameters (issue 36) make version 7: a task's bytes keep
// them with where each was told, for a caller that gives the parameters
// afterwards (the Python Task pickle) to check; without that caller they
// name no parameter of the bytes' catalogue and are refused, never dropped.
TEST(BinaryFormat, ToldObjectsAreVersionSeven) {
  for (const std::string told : {"fits: {Clean.toy: [red_small]}\n",
                                 "does_not_fit: {Clean.toy: [blue_medium]}\n"
                                 "alternatives: []\nrequired: [Clean]\n"}) {
    Task task = parse_task_yaml(test::kToysOfAnUndeterminedCategory + told, "toys.yaml");
    ASSERT_TRUE(task.told.has_objects());
    const LoggedTask given{header_of(task), event_log_of(task), parameters_of(task)};
    const std::string bytes = save_task_binary(given);
    EXPECT_EQ(bytes[0], 7);
    LoggedTask back = load_task_binary(bytes, true);
    EXPECT_EQ(back.header.told, task.told);
    const ToldObjects& first =
        task.told.fits.empty() ? task.told.does_not_fit[0] : task.told.fits[0];
    const ToldObjects& read = task.told.fits.empty() ? back.header.told.does_not_fit[0]
                                                     : back.header.told.fits[0];
    EXPECT_EQ(read.objects[0].where.to_string(), first.objects[0].where.to_string());
    EXPECT_EQ(save_task_binary(back), bytes);
    EXPECT_EQ(load_error([](std::string_view b) { return load_task_binary(b); }, bytes),
              std::string(kCorrupt) + "told facts the task refuses: toys.yaml:11:" +
                  std::to_string(first.parameter.where.column) + ": " +
                  (task.told.fits.empty() ? "does_not_fit" : "fits") +
                  ": 'Clean' has no parameter 'toy')");
    // Cut anywhere, the bytes are an InputError.
    for (std::size_t n = 0; n < bytes.size(); ++n)
      EXPECT_NE(load_error([](std::string_view b) { return load_task_binary(b, true); },
                           bytes.substr(0, n)),
                "");
  }
}

// --- Round trips over random tasks.

RC_GTEST_PROP(BinaryFormat, TaskRoundTripIsTheSameTask, ()) {
  auto corpus = random_corpus(1, 20, true);
  const auto n =
      *rc::gen::inRange<std::size_t>(1, corpus.generator.options().demonstrations + 1);
  LoggedTask task = logged(corpus.slice(0, n));
  task.header.told = random_told(task.header.catalogue);
  RC_TAG(task.header.told.empty() ? "version 1" : "version 2 (told facts)");
  std::string bytes = save_task_binary(task);
  LoggedTask back = load_task_binary(bytes);
  RC_ASSERT(same_header(back.header, task.header));
  RC_ASSERT(demonstrations_text(back) == demonstrations_text(task));
  RC_ASSERT(save_task_binary(back) == bytes);
}

RC_GTEST_PROP(BinaryFormat, ModelRoundTripSavesAndRunsAsTheModel, ()) {
  auto corpus = random_corpus(1, 20, true);
  Task task = corpus.slice(0, corpus.generator.options().demonstrations);
  task.told = random_told(task.catalogue);
  RC_TAG(task.told.empty() ? "version 1" : "version 2 (told facts)");
  auto model = std::make_shared<const Model>(Model::learn(logged(task)));
  std::string bytes = save_model_binary(*model);
  auto back = std::make_shared<const Model>(load_model_binary(bytes));
  RC_ASSERT(same_header(back->header(), model->header()));
  RC_ASSERT(save_model(*back) == save_model(*model));
  RC_ASSERT(executions(back) == executions(model));
  RC_ASSERT(save_model_binary(*back) == bytes);
}

// precon.dask's rounds with every statistic through the bytes: the model
// of learning all demonstrations at once.
RC_GTEST_PROP(BinaryFormat, ShardRoundsThroughBytesLearnTheModelAtOnce, ()) {
  using namespace detail;
  auto corpus = random_corpus(1, 20, true);
  const std::size_t n = corpus.generator.options().demonstrations;
  std::vector<std::size_t> cuts = random_split(n);
  std::vector<LoggedTask> shards;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i)
    shards.push_back(
        load_task_binary(save_task_binary(logged(corpus.slice(cuts[i], cuts[i + 1])))));
  std::vector<ShardRelevance> relevance;
  for (const auto& s : shards) {
    relevance.push_back(load_shard_relevance(
        binary_of([&](BinaryWriter& w) { write_shard_relevance(w, relevance_of(s)); })));
  }
  ShardPlan plan = load_shard_plan(
      binary_of([&](BinaryWriter& w) { write_shard_plan(w, plan_shards(relevance)); }));
  auto table_bytes = [&](const ShardNeighbours& t) {
    return binary_of([&](BinaryWriter& w) { write_shard_neighbours(w, t); });
  };
  ShardNeighbours merged =
      load_shard_neighbours(table_bytes(neighbours_of(shards[0], plan)));
  for (std::size_t i = 1; i < shards.size(); ++i)
    merge_neighbours(merged,
                     load_shard_neighbours(table_bytes(neighbours_of(shards[i], plan))));
  std::vector<Unit> units = load_units_binary(
      binary_of([&](BinaryWriter& w) { write_units_binary(w, units_of(merged, plan)); }));
  std::vector<ShardUnitLog> logs;
  for (const auto& s : shards) {
    logs.push_back(load_shard_unit_log(binary_of([&](BinaryWriter& w) {
                                         write_shard_unit_log(
                                             w, unit_log_of(s, plan, units));
                                       }),
                                       units));
  }
  std::vector<const LoggedTask*> shard_ptrs;
  for (const auto& s : shards) shard_ptrs.push_back(&s);
  std::vector<const ShardUnitLog*> log_ptrs;
  for (const auto& l : logs) log_ptrs.push_back(&l);
  Model sharded = assemble_shards(plan, units, shard_ptrs, log_ptrs);
  RC_ASSERT(save_model(sharded) == save_model(Model::learn(corpus.slice(0, n))));
}

// --- Truncations and corruptions of valid buffers.

struct Buffer {
  std::string bytes;
  bool model = false;
};

Buffer random_buffer() {
  auto corpus = random_corpus(1, 8, true);
  Task task = corpus.slice(0, corpus.generator.options().demonstrations);
  task.told = random_told(task.catalogue);
  if (*rc::gen::arbitrary<bool>()) return {save_task_binary(logged(task)), false};
  return {save_model_binary(Model::learn(task)), true};
}

// Loads `bytes` as the buffer's kind: "" and the loaded thing's bytes when
// it loads, else the InputError's text.
std::pair<std::string, std::string> load_buffer(const Buffer& buffer,
                                                std::string_view bytes) {
  try {
    if (buffer.model) return {"", save_model_binary(load_model_binary(bytes))};
    return {"", save_task_binary(load_task_binary(bytes))};
  } catch (const InputError& e) {
    return {e.what(), ""};
  }
}

RC_GTEST_PROP(BinaryFormat, EveryTruncationIsAnInputError, ()) {
  Buffer buffer = random_buffer();
  RC_TAG(buffer.model ? "model" : "task");
  auto cut = *rc::gen::inRange<std::size_t>(0, buffer.bytes.size());
  auto [error, saved] =
      load_buffer(buffer, std::string_view(buffer.bytes).substr(0, cut));
  RC_ASSERT(error.rfind(kCorrupt, 0) == 0);
}

RC_GTEST_PROP(BinaryFormat, EveryByteFlipLoadsOrIsAnInputError, ()) {
  Buffer buffer = random_buffer();
  // One to three flips: enough to reach every field, few enough that a
  // flip in a name or an amount often still loads.
  const auto count = *rc::gen::inRange<std::size_t>(1, 4);
  auto flips = *rc::gen::container<std::vector<std::pair<std::size_t, int>>>(
      count, rc::gen::pair(rc::gen::inRange<std::size_t>(0, buffer.bytes.size()),
                           rc::gen::inRange(1, 256)));
  std::string bytes = buffer.bytes;
  for (auto [at, mask] : flips) bytes[at] = static_cast<char>(bytes[at] ^ mask);
  // An InputError, or it loads (a flip can give another valid buffer: another
  // name, amount or line) and what it loads is written back as these very
  // bytes: the reader accepts only what the writer writes. Any other
  // exception escapes and fails the property; a crash fails the program.
  auto [error, saved] = load_buffer(buffer, bytes);
  RC_TAG(error.empty() ? "loads" : "InputError");
  if (error.empty()) RC_ASSERT(saved == bytes);
}

}  // namespace
}  // namespace precon
