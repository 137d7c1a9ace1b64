#include "precon/exec/tie_break.hpp"

namespace precon {

std::size_t tie_break(std::uint64_t seed, const std::vector<UnitId>& history,
                      std::size_t n) {
  TieBreak tie(seed);
  for (UnitId u : history) tie.advance(u);
  return tie.pick(n);
}

}  // namespace precon
