// A sequence of 32-bit symbols (a demonstration's steps, viewed in its event
// log) as the key of a hash map: the report's and the web page's variants
// group demonstrations done step for step alike without copying them.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>

#include "precon/util/hash.hpp"

namespace precon::detail {

struct SymbolsHash {
  std::size_t operator()(std::span<const std::uint32_t> symbols) const noexcept {
    std::uint64_t h = mix64(symbols.size());
    for (std::uint32_t s : symbols) h = mix64(h ^ s);
    return static_cast<std::size_t>(h);
  }
};

struct SymbolsEqual {
  bool operator()(std::span<const std::uint32_t> a,
                  std::span<const std::uint32_t> b) const noexcept {
    return std::equal(a.begin(), a.end(), b.begin(), b.end());
  }
};

}  // namespace precon::detail
