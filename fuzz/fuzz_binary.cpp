// Fuzzes the compact binary format of pickles and precon.dask's rounds
// (src/formats/binary/binary.hpp). The first byte picks what the rest is
// read as: a task or a model loads and is written back as the same bytes,
// or throws InputError; so do the rounds' statistics. Kind 6 is the binary
// model file's payload, given the header and checksum that fit it so that
// the structure's checks are what is fuzzed: it loads or throws InputError.
// Any other exception or a crash is a finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include <cstring>

#include "formats/binary/binary.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"

namespace {

using namespace precon::detail;

// What `bytes` reads back as, written again ("" for the pieces that have no
// canonical writer check here).
// A binary model file of `payload`: its header, with the payload's size and
// checksum.
std::string model_file_of(std::string_view payload) {
  std::string file(kBinaryModelMagic);
  auto put = [&](auto value) {
    file.append(reinterpret_cast<const char*>(&value), sizeof value);
  };
  put(kBinaryModelVersion);
  put(std::uint32_t{0x01020304u});
  put(std::uint64_t{payload.size()});
  put(xxh64(payload));
  file += payload;
  return file;
}

std::string reread(std::uint8_t kind, std::string_view bytes) {
  if (kind % 7 == 6) {
    const std::string file = model_file_of(bytes);
    // Loaded, it writes a file that loads again.
    (void)load_model_file_binary(
        save_model_file_binary(load_model_file_binary(file, "fuzz.bin")), "again.bin");
    return std::string(bytes);
  }
  switch (kind % 7) {
    case 0:
      return save_task_binary(load_task_binary(bytes));
    case 1:
      return save_model_binary(load_model_binary(bytes));
    case 2:
      return binary_of(
          [&](BinaryWriter& w) { write_shard_plan(w, load_shard_plan(bytes)); });
    case 3:
      return binary_of([&](BinaryWriter& w) {
        write_shard_neighbours(w, load_shard_neighbours(bytes));
      });
    case 4:
      return binary_of(
          [&](BinaryWriter& w) { write_units_binary(w, load_units_binary(bytes)); });
    default:
      return binary_of([&](BinaryWriter& w) {
        write_shard_relevance(w, load_shard_relevance(bytes));
      });
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    if (reread(data[0], bytes) != bytes) __builtin_trap();
  } catch (const precon::InputError&) {
  }
  return 0;
}
