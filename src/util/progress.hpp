// Progress of a long computation, reported by the library to whoever shows it
// (the precon program draws a line on a terminal; docs/cli.md#progress). A
// computation calls it with how much is done, at most about once per unit of
// work; an empty one costs a test of a std::function.
#pragma once

#include <cstdint>
#include <functional>

namespace precon {

// done: units finished so far (trials, demonstrations, ...), at most `total`.
using ProgressCallback = std::function<void(std::uint64_t done)>;

}  // namespace precon
