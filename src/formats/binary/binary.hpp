// The compact binary format of tasks, models and the statistics of sharded
// learning's rounds (src/learn/shard.hpp): headers and arrays as raw bytes
// in the machine's byte order, read back without parsing text or
// relearning. It is what the Python module's pickles and precon.dask's
// rounds carry between processes of one machine or cluster
// (docs/python.md); the model file (docs/formats.md) stays the format for
// files. Private: only the Python module and the tests use it.
//
// A buffer is trusted input by Python's own rules, but a corrupt one throws
// InputError "<pickle>: not a precon pickle (...)" and never crashes: every
// size, index, amount and text is checked. The bytes of version 1 are
// fixed: pickles written by earlier builds load (tests/data/binary/).
// Version 2 adds the task header's told facts (issue 31) after the
// catalogue, with where each was told; a header without told facts is
// written as version 1, the same bytes as before. Versions 3 and 4 are 1
// and 2 with the event log's case IDs after its steps (issue 33); a log
// without case IDs is written as before. Version 7 (and 8, with case IDs;
// issue 36) keeps the told objects of parameters (fits, does_not_fit) after
// the other told facts, written only when some are told.
#pragma once

#include <compare>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "learn/shard.hpp"
#include "learn/unit_log.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/amount.hpp"
#include "precon/task/event_log.hpp"
#include "precon/task/task.hpp"

namespace precon::detail {

// Appends values to a buffer. Without a buffer it only counts: a caller
// writes twice, first to learn the size, then into a buffer of that size
// (a 100 MB log is one copy, and each fresh page costs a fault).
class BinaryWriter {
 public:
  explicit BinaryWriter(char* out = nullptr) : out_(out) {}

  template <typename T>
  void pod(T value) {
    put(&value, sizeof value);
  }
  void size(std::size_t n) { pod<std::uint64_t>(n); }
  void text(const std::string& s) {
    size(s.size());
    put(s.data(), s.size());
  }
  void amount(const Amount& a) {
    pod<std::int64_t>(a.num());
    pod<std::int64_t>(a.den());
  }
  template <typename T>
  void array(std::span<const T> values) {
    size(values.size());
    put(values.data(), values.size_bytes());
  }
  void put_bytes(std::string_view bytes) { put(bytes.data(), bytes.size()); }
  [[nodiscard]] std::size_t written() const { return at_; }

 private:
  void put(const void* data, std::size_t n) {
    if (out_ != nullptr && n > 0) std::memcpy(out_ + at_, data, n);
    at_ += n;
  }

  char* out_;
  std::size_t at_ = 0;
};

// The values of type T stored back to back from `at`, in any alignment,
// read one at a time by memcpy: a vector filled from them (by its range
// constructor, or insert) is written once, where a vector of n zeros then a
// copy into it writes every fresh page twice.
template <typename T>
class StoredValues {
 public:
  using iterator_category = std::random_access_iterator_tag;
  using value_type = T;
  using difference_type = std::ptrdiff_t;
  using pointer = const T*;
  using reference = T;

  StoredValues() = default;
  explicit StoredValues(const char* at) : at_(at) {}

  T operator*() const {
    T value;
    std::memcpy(&value, at_, sizeof value);
    return value;
  }
  T operator[](difference_type i) const { return *(*this + i); }
  StoredValues& operator++() {
    at_ += sizeof(T);
    return *this;
  }
  StoredValues operator++(int) {
    StoredValues was = *this;
    ++*this;
    return was;
  }
  StoredValues& operator--() {
    at_ -= sizeof(T);
    return *this;
  }
  StoredValues operator--(int) {
    StoredValues was = *this;
    --*this;
    return was;
  }
  StoredValues& operator+=(difference_type n) {
    at_ += n * static_cast<difference_type>(sizeof(T));
    return *this;
  }
  StoredValues& operator-=(difference_type n) { return *this += -n; }
  friend StoredValues operator+(StoredValues it, difference_type n) { return it += n; }
  friend StoredValues operator+(difference_type n, StoredValues it) { return it += n; }
  friend StoredValues operator-(StoredValues it, difference_type n) { return it -= n; }
  friend difference_type operator-(StoredValues a, StoredValues b) {
    return (a.at_ - b.at_) / static_cast<difference_type>(sizeof(T));
  }
  friend bool operator==(StoredValues a, StoredValues b) { return a.at_ == b.at_; }
  friend auto operator<=>(StoredValues a, StoredValues b) { return a.at_ <=> b.at_; }

 private:
  const char* at_ = nullptr;
};

// Reads what BinaryWriter wrote, checking every read against the buffer's
// end.
class BinaryReader {
 public:
  explicit BinaryReader(std::string_view in) : in_(in) {}

  template <typename T>
  T pod() {
    if (in_.size() - pos_ < sizeof(T)) corrupt("it ends early");
    T value;
    std::memcpy(&value, in_.data() + pos_, sizeof value);
    pos_ += sizeof value;
    return value;
  }
  // A count of things that take at least `each` bytes each: no larger than
  // what is left can hold (so that a corrupt count allocates nothing).
  std::size_t size(std::size_t each);
  std::string text();  // UTF-8, as Python's decoder demands it
  Amount amount();     // positive denominator, not negative, in lowest terms
  template <typename T>
  std::vector<T> array() {
    auto [first, last] = stored_array<T>();
    return std::vector<T>(first, last);
  }
  // An array's values in place, as a range (no copy).
  template <typename T>
  std::pair<StoredValues<T>, StoredValues<T>> stored_array() {
    const std::size_t n = size(sizeof(T));
    StoredValues<T> first(take(n * sizeof(T)));
    return {first, first + static_cast<std::ptrdiff_t>(n)};
  }
  // The next n bytes, in place (InputError when fewer are left).
  const char* take(std::size_t n);
  // Throws unless the whole buffer was read.
  void finish() const;

  // Throws InputError "<pickle>: not a precon pickle (why)".
  [[noreturn]] static void corrupt(const std::string& why);

 private:
  std::string_view in_;
  std::size_t pos_ = 0;
};

// The bytes `write(BinaryWriter&)` writes, counted first.
template <typename Write>
std::string binary_of(Write write) {
  BinaryWriter counter;
  write(counter);
  std::string out(counter.written(), '\0');
  BinaryWriter writer(out.data());
  write(writer);
  return out;
}

// A task: its header and event log. The header keeps the told objects of
// parameters (version 7), but not the parameters they name: a caller that
// gives the task its parameters afterwards (the Python Task pickle) says
// `objects_checked_later` and checks them then; otherwise told objects are
// refused as naming no parameter.
void write_task_binary(BinaryWriter& w, const LoggedTask& task);
[[nodiscard]] std::string save_task_binary(const LoggedTask& task);
[[nodiscard]] LoggedTask load_task_binary(std::string_view bytes,
                                          bool objects_checked_later = false);

// A model: its task, then what was learned (units, removed behaviors, the
// unit log), assembled without relearning (Model::assemble checks it).
void write_model_binary(BinaryWriter& w, const Model& model);
[[nodiscard]] std::string save_model_binary(const Model& model);
[[nodiscard]] Model load_model_binary(std::string_view bytes);

// The binary model file (docs/formats.md, "Binary model file"): what a
// model file holds, and its prefix index, as one checksummed file that
// loads without parsing text or building the index. `precon learn -o
// m.bin` writes it; load_model reads it wherever a model file is read,
// known by its first bytes.
inline constexpr std::string_view kBinaryModelMagic = "\x89PRECON\n";
// Version 2 (issue 36) adds the parameters section after the event log:
// written only for a task with parameters, objects or states, so that a
// model without them is version 1, byte for byte as before.
inline constexpr std::uint32_t kBinaryModelVersion = 2;
// Version 3 (issue 36): version 2 whose parameters section ends with the
// told objects of parameters (fits, does_not_fit); written only when some
// are told.
inline constexpr std::uint32_t kBinaryModelToldObjectsVersion = 3;
inline constexpr std::uint32_t kBinaryModelPlainVersion = 1;
[[nodiscard]] bool is_binary_model_file(std::string_view bytes);
[[nodiscard]] std::string save_model_file_binary(const Model& model);
// Throws InputError at `file` for a file cut short, of another version or
// byte order, whose checksum does not match, or whose parts do not fit.
[[nodiscard]] Model load_model_file_binary(std::string_view bytes,
                                           const std::string& file);
// XXH64 with seed 0 (Yann Collet's xxHash, 64 bits): the binary model
// file's checksum of its payload, 32 bytes a round in four lanes.
[[nodiscard]] std::uint64_t xxh64(std::string_view bytes);

// The statistics of precon.dask's rounds (src/learn/shard.hpp).
void write_shard_relevance(BinaryWriter& w, const ShardRelevance& relevance);
[[nodiscard]] ShardRelevance load_shard_relevance(std::string_view bytes);
void write_shard_plan(BinaryWriter& w, const ShardPlan& plan);
[[nodiscard]] ShardPlan load_shard_plan(std::string_view bytes);
void write_shard_neighbours(BinaryWriter& w, const ShardNeighbours& table);
[[nodiscard]] ShardNeighbours load_shard_neighbours(std::string_view bytes);
void write_units_binary(BinaryWriter& w, const std::vector<Unit>& units);
[[nodiscard]] std::vector<Unit> load_units_binary(std::string_view bytes);
void write_shard_unit_log(BinaryWriter& w, const ShardUnitLog& log);
// Unit steps are checked against `units`.
[[nodiscard]] ShardUnitLog load_shard_unit_log(std::string_view bytes,
                                               const std::vector<Unit>& units);

}  // namespace precon::detail
