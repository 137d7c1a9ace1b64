#include "precon/random.hpp"

namespace precon {

std::size_t tie_break(std::uint64_t seed, const std::vector<UnitId>& history,
                      std::size_t n) {
  std::uint64_t h = mix64(seed);
  for (UnitId u : history) h = mix64(h ^ (static_cast<std::uint64_t>(u) + 1));
  h = mix64(h ^ (history.size() << 32));
  return scale_to(h, n);
}

}  // namespace precon
