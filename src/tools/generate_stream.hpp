// The generators' random numbers (`precon generate`, with and without
// --parameters): a small deterministic stream over mix64, so that the same
// seed gives the same bytes on every machine (no std::uniform_int_distribution,
// whose results differ between standard libraries; util/hash.hpp).
#pragma once

#include <cstddef>
#include <cstdint>

#include "precon/util/hash.hpp"

namespace precon::detail {

// The n-th value of stream `key`.
class GenerateStream {
 public:
  explicit GenerateStream(std::uint64_t key) : state_(mix64(key)) {}
  std::uint64_t next() { return state_ = mix64(state_); }
  std::size_t below(std::size_t n) { return scale_to(next(), n); }
  bool percent(std::size_t p) { return below(100) < p; }

 private:
  std::uint64_t state_;
};

}  // namespace precon::detail
