// The binary model file (docs/formats.md, "Binary model file"; issue 32): a
// model loaded from it is the model its JSON gives, output for output (run,
// check and explain, as text and JSON), without relearning or building the
// prefix index; any file cut short or changed is an InputError that names
// the file, never a crash; and load_model knows the form by its first bytes.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>

#include "formats/binary/binary.hpp"
#include "formats/json/json.hpp"
#include "formats/model_file/model_file_detail.hpp"
#include "learn/prefix_index.hpp"
#include "learn/unit_log.hpp"
#include "precon/exec/check.hpp"
#include "precon/exec/learned_task.hpp"
#include "precon/exec/run.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/formats/source.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/present/explain.hpp"
#include "precon/util/error.hpp"
#include "present/check_output.hpp"
#include "tests/cli_support.hpp"
#include "tests/corpus_support.hpp"
#include "util/xxh64.hpp"

namespace precon {
namespace {

using detail::is_binary_model_file;
using detail::xxh64;
using test::CliResult;
using test::Corpus;
using test::random_corpus;

// What a user sees of a model: a run in each mode (text and JSON), the
// check of every demonstration (text and JSON), and explain (text and
// JSON), the constraint model learned from the model's own statistics.
std::string outputs(const std::shared_ptr<const Model>& model) {
  LearnedTask learned(model);
  std::string out;
  for (Mode mode : {Mode::imitate, Mode::generalize}) {
    SessionState run = execute(model, learned.policy(mode), 7);
    out += format_execution(run.steps, true) + "\n" + execution_json(run).dump() + "\n";
    Checker checker = learned.checker(mode);
    for (const auto& demonstration : model->build_task().demonstrations) {
      CheckReport report = checker.check(demonstration.steps);
      out += check_text(report) + "\n" + check_json(report).dump() + "\n";
    }
  }
  out += explain_text(*model, *learned.constraints());
  out += explain_json(*model, *learned.constraints()).dump();
  return out;
}

// The error load_model gives for `bytes`, or "" when they load.
std::string load_error(std::string_view bytes) {
  try {
    (void)load_model(bytes, "m.bin");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

RC_GTEST_PROP(BinaryModelFile, LoadingItIsLoadingItsJson, ()) {
  Corpus corpus = random_corpus(1, 30, true);
  const std::size_t n = corpus.generator.options().demonstrations;
  const Model learned = Model::learn(corpus.slice(0, n));
  const std::string json = save_model(learned);
  const std::string binary = save_model_binary_file(learned);
  RC_ASSERT(is_binary_model_file(binary));
  const std::size_t relearned = detail::models_relearned_on_load();
  auto from_json = std::make_shared<const Model>(load_model(json, "m"));
  auto from_binary = std::make_shared<const Model>(load_model(binary, "m"));
  RC_ASSERT(detail::models_relearned_on_load() == relearned);
  // The same model: the same files of either form, the same index and
  // statistics, the same outputs.
  RC_ASSERT(save_model(*from_binary) == json);
  RC_ASSERT(save_model_binary_file(*from_binary) == binary);
  RC_ASSERT(from_binary->prefix_index().node_count() ==
            from_json->prefix_index().node_count());
  RC_ASSERT(from_binary->constraint_statistics() != nullptr);
  RC_ASSERT(*from_binary->constraint_statistics() == Constraints::count(learned));
  RC_ASSERT(outputs(from_binary) == outputs(from_json));
  RC_ASSERT(outputs(from_binary) ==
            outputs(std::make_shared<const Model>(load_model(json, "m"))));
}

// Cut anywhere, the file is refused as cut short; a byte changed anywhere
// after the magic is refused (by its header's checks or its checksum).
RC_GTEST_PROP(BinaryModelFile, ACutOrChangedFileIsAnInputError, ()) {
  Corpus corpus = random_corpus(1, 12, false);
  const std::string binary = save_model_binary_file(
      Model::learn(corpus.slice(0, corpus.generator.options().demonstrations)));
  const auto cut = *rc::gen::inRange<std::size_t>(8, binary.size());
  RC_ASSERT(load_error(binary.substr(0, cut)).starts_with("m.bin: "));
  std::string changed = binary;
  const auto at = *rc::gen::inRange<std::size_t>(8, binary.size());
  changed[at] = static_cast<char>(changed[at] ^ *rc::gen::inRange(1, 256));
  RC_ASSERT(load_error(changed).starts_with("m.bin: "));
}

// A file whose checksum was made to match what was changed reaches the
// structure's checks: still an InputError, never a crash, whatever byte.
RC_GTEST_PROP(BinaryModelFile, AChangeWithItsChecksumIsStillChecked, ()) {
  Corpus corpus = random_corpus(1, 12, false);
  std::string binary = save_model_binary_file(
      Model::learn(corpus.slice(0, corpus.generator.options().demonstrations)));
  const auto at = *rc::gen::inRange<std::size_t>(32, binary.size());
  binary[at] = static_cast<char>(binary[at] ^ *rc::gen::inRange(1, 256));
  const std::uint64_t checksum = xxh64(std::string_view(binary).substr(32));
  std::memcpy(binary.data() + 24, &checksum, sizeof checksum);
  try {
    (void)load_model(binary, "m.bin");
  } catch (const InputError& e) {
    RC_ASSERT(
        std::string(e.what()).starts_with("m.bin: binary model file is inconsistent ("));
  }
}

Model thesis_model() {
  return Model::learn(parse_logged_text("a b c\na c b\na b c d\n", "t.txt"));
}

TEST(BinaryModelFile, TheChecksumIsXxh64) {
  // The reference implementation's values (xxhsum -H64).
  EXPECT_EQ(xxh64(""), 0xEF46DB3751D8E999ULL);
  EXPECT_EQ(xxh64("abc"), 0x44BC2CF5AD770999ULL);
  // Past a 32-byte round, and with every tail (libxxhash 0.8.1's XXH64).
  EXPECT_EQ(xxh64("0123456789abcdef0123456789abcdef0123456789"), 0xA76190C3ACF08A1CULL);
  std::string bytes;
  for (int i = 0; i < 512; ++i) bytes += static_cast<char>(i & 0xFF);
  EXPECT_EQ(xxh64(bytes + "xyz"), 0x4B52CA150D7D875FULL);
}

// Fed in pieces (the JSON model file's checksum), the same value as at once.
RC_GTEST_PROP(BinaryModelFile, Xxh64InPiecesIsXxh64AtOnce, ()) {
  const std::string bytes = *rc::gen::container<std::string>(rc::gen::arbitrary<char>());
  detail::Xxh64 pieces;
  for (std::size_t at = 0; at < bytes.size();) {
    const std::size_t n = *rc::gen::inRange<std::size_t>(0, 70);
    if (n == 0) {
      pieces += bytes[at++];
      continue;
    }
    pieces += std::string_view(bytes).substr(at, n);
    at += std::min(n, bytes.size() - at);
  }
  RC_ASSERT(pieces.value() == xxh64(bytes));
}

TEST(BinaryModelFile, TheHeaderIsChecked) {
  const std::string binary = save_model_binary_file(thesis_model());
  EXPECT_EQ(binary.substr(0, 8), "\x89PRECON\n");
  EXPECT_EQ(load_error(binary.substr(0, 20)),
            "m.bin: the binary model file ends within its header: it was cut short; save "
            "it again with 'precon learn'");
  std::string newer = binary;
  newer[8] = 4;
  EXPECT_EQ(load_error(newer),
            "m.bin: binary model format version 4 is newer than this precon reads (3); "
            "upgrade precon");
  std::string swapped = binary;
  std::swap(swapped[12], swapped[15]);
  EXPECT_NE(load_error(swapped).find("another byte order"), std::string::npos);
  EXPECT_NE(load_error(binary + "x").find("it was cut short or added to"),
            std::string::npos);
  std::string changed = binary;
  changed.back() = static_cast<char>(changed.back() ^ 1);
  EXPECT_EQ(
      load_error(changed),
      "m.bin: model file checksum does not match its content: the file was modified "
      "or corrupted; relearn it with 'precon learn'");
}

TEST(BinaryModelFile, AnyNameLoadsEitherForm) {
  const Model model = thesis_model();
  const std::string json = save_model(model);
  EXPECT_EQ(save_model_as(model, "m.bin"), save_model_binary_file(model));
  EXPECT_EQ(save_model_as(model, "m.json"), json);
  EXPECT_EQ(save_model_as(model, "model"), json);
  // As a command's TASK: by its bytes, whatever the name says.
  for (const char* name : {"m.bin", "m.json", "model.txt"}) {
    auto loaded = load_source_text(save_model_binary_file(model), name);
    EXPECT_EQ(save_model(*loaded), save_model(*load_source_text(json, name))) << name;
  }
}

// The event log's steps and lengths as the file stores them (docs/formats.md:
// the lengths' count and lengths, the steps' count and steps), changed and
// the checksum made to match: each refused by the check that names it,
// though the steps are now checked after they are copied.
TEST(BinaryModelFile, StoredStepsAndLengthsAreChecked) {
  const Model model = thesis_model();
  const std::string binary = save_model_binary_file(model);
  const EventLog& log = model.event_log();
  std::string steps;
  for (std::size_t d = 0; d < log.demonstration_count(); ++d)
    for (std::uint32_t s : log.demonstration(d))
      steps.append(reinterpret_cast<const char*>(&s), sizeof s);
  const std::size_t at = binary.find(steps);
  ASSERT_NE(at, std::string::npos);
  const std::uint64_t count = log.step_count();
  ASSERT_EQ(binary.compare(at - 8, 8, reinterpret_cast<const char*>(&count), 8), 0);
  const std::size_t first_length = at - 8 - 8 * log.demonstration_count();
  auto changed = [&](std::size_t where, auto value) {
    std::string out = binary;
    std::memcpy(out.data() + where, &value, sizeof value);
    const std::uint64_t checksum = xxh64(std::string_view(out).substr(32));
    std::memcpy(out.data() + 24, &checksum, sizeof checksum);
    return load_error(out);
  };
  const std::string inconsistent = "m.bin: binary model file is inconsistent (";
  const auto symbols = static_cast<std::uint32_t>(log.symbol_count());
  EXPECT_EQ(changed(at + 4 * (count - 1), symbols),
            inconsistent + "a step's symbol); relearn it with 'precon learn'");
  EXPECT_EQ(changed(at, std::uint32_t{0xFFFFFFFFu}),
            inconsistent + "a step's symbol); relearn it with 'precon learn'");
  const std::uint64_t length = log.demonstration(0).size();
  EXPECT_EQ(changed(first_length, length + 1),
            inconsistent + "a demonstration's length); relearn it with 'precon learn'");
  EXPECT_EQ(changed(first_length, length - 1),
            inconsistent +
                "steps after the last demonstration); relearn it with 'precon learn'");
  EXPECT_EQ(changed(first_length, std::uint64_t{1} << 62),
            inconsistent + "a demonstration's length); relearn it with 'precon learn'");
}

// A prefix index that is not a tree over the demonstrations is refused
// before anything walks it.
TEST(BinaryModelFile, AStoredPrefixIndexIsCheckedForStructure) {
  const Model model = thesis_model();
  auto log = std::make_shared<const UnitLog>(model.unit_log());
  const PrefixIndex::Stored good = model.prefix_index().stored();
  EXPECT_EQ(PrefixIndex::from_stored(log, good).node_count(),
            model.prefix_index().node_count());
  auto refused = [&](auto change) {
    PrefixIndex::Stored bad = good;
    change(bad);
    try {
      (void)PrefixIndex::from_stored(log, bad);
    } catch (const InputError& e) {
      return std::string(e.what()).starts_with("the prefix index");
    }
    return false;
  };
  EXPECT_TRUE(refused([](auto& s) { s.edges.pop_back(); }));
  EXPECT_TRUE(refused([](auto& s) { s.depth.clear(); }));
  EXPECT_TRUE(refused([](auto& s) { s.first_edge.back() += 1; }));
  EXPECT_TRUE(refused([](auto& s) { s.edges[3] = 1000; }));  // the first edge's target
  EXPECT_TRUE(refused([](auto& s) { s.edges[2] = 1000; }));  // its step
  EXPECT_TRUE(refused([](auto& s) { s.edges[1] += 1; }));    // its count
  EXPECT_TRUE(refused([](auto& s) {
    s.ending.push_back(0);
    s.first_end.back() += 1;
  }));
}

// The commands: `learn -o m.bin` writes the binary form, every command
// reads it as the JSON, whatever its name, and a file cut short is exit 2.
class BinaryModelFileCli : public test::CliTest {};

TEST_F(BinaryModelFileCli, CommandsReadItAsTheJson) {
  const std::string log = write("log.txt", "F(1) St(2)\nSt(1) F(1)\nF(1) F(1) St(2)\n");
  ASSERT_EQ(run("learn " + log + " -o " + path("m.json") + " --quiet").exit_code, 0);
  ASSERT_EQ(run("learn " + log + " -o " + path("m.bin") + " --quiet").exit_code, 0);
  const std::string binary = test::read_text(path("m.bin"));
  ASSERT_TRUE(is_binary_model_file(binary));
  write("model", binary);  // no extension: known by its bytes
  for (const char* command : {"run", "explain", "explain --format json", "graph"}) {
    CliResult json = run(std::string(command) + " " + path("m.json"));
    EXPECT_EQ(json.exit_code, 0) << command;
    for (const char* name : {"m.bin", "model"}) {
      CliResult bin = run(std::string(command) + " " + path(name));
      EXPECT_EQ(bin.exit_code, 0) << command << " " << name;
      EXPECT_EQ(bin.out, json.out) << command << " " << name;
    }
  }
  // merge writes the binary form for .bin, the same model.
  ASSERT_EQ(run("merge " + path("m.bin") + " " + path("m.json") + " -o " + path("mm.bin"))
                .exit_code,
            0);
  ASSERT_EQ(
      run("merge " + path("m.json") + " " + path("m.json") + " -o " + path("mm.json"))
          .exit_code,
      0);
  EXPECT_EQ(save_model(load_model(test::read_text(path("mm.bin")), "mm")),
            save_model(load_model(test::read_text(path("mm.json")), "mm")));
  write("cut.bin", binary.substr(0, binary.size() / 2));
  CliResult cut = run("run " + path("cut.bin"));
  EXPECT_EQ(cut.exit_code, 2);
  EXPECT_NE(cut.err.find("cut.bin: the binary model file has"), std::string::npos)
      << cut.err;
}

}  // namespace
}  // namespace precon
