// RapidCheck generators of demonstration text shared by the property tests
// (header-only: only the programs that link RapidCheck include it).
#pragma once

#include <rapidcheck.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "precon/generate.hpp"

namespace precon::test {

// Bounds of random_demonstrations (each exclusive, as rc::gen::inRange).
struct RandomTextBounds {
  int behaviors = 6;  // b0, b1, ...
  int demonstrations = 6;
  int length = 8;  // steps per demonstration
  int amount = 3;
};

// Random steps over a few behaviors, one demonstration per line, not
// covering anything: repeats, optional steps, accidental fixed positions and
// chains all occur.
inline rc::Gen<std::string> random_demonstrations(RandomTextBounds bounds = {}) {
  return rc::gen::exec([bounds] {
    int behaviors = *rc::gen::inRange(1, bounds.behaviors);
    int count = *rc::gen::inRange(1, bounds.demonstrations);
    std::string text;
    for (int d = 0; d < count; ++d) {
      int length = *rc::gen::inRange(1, bounds.length);
      for (int s = 0; s < length; ++s) {
        int b = *rc::gen::inRange(0, behaviors);
        int amount = *rc::gen::inRange(1, bounds.amount);
        text += "b" + std::to_string(b) + "(" + std::to_string(amount) + ") ";
      }
      text += "\n";
    }
    return text;
  });
}

// Random options of precon generate: fewer than `behaviors` behaviors and
// `demonstrations` demonstrations, any seed, percentages and predecessors.
inline rc::Gen<GenerateOptions> random_generate_options(std::size_t behaviors,
                                                        std::size_t demonstrations) {
  return rc::gen::exec([behaviors, demonstrations] {
    GenerateOptions o;
    o.behaviors = *rc::gen::inRange<std::size_t>(1, behaviors);
    o.demonstrations = *rc::gen::inRange<std::size_t>(1, demonstrations);
    o.seed = *rc::gen::arbitrary<std::uint64_t>();
    o.chain_percent = *rc::gen::inRange<std::size_t>(0, 101);
    o.optional_percent = *rc::gen::inRange<std::size_t>(0, 101);
    o.repeat_percent = *rc::gen::inRange<std::size_t>(0, 101);
    o.max_predecessors = *rc::gen::inRange<std::size_t>(0, 5);
    return o;
  });
}

}  // namespace precon::test
