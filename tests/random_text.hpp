// RapidCheck generators of demonstration text shared by the property tests
// (header-only: only the programs that link RapidCheck include it).
#pragma once

#include <rapidcheck.h>

#include <cstddef>
#include <cstdint>
#include <string>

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

}  // namespace precon::test
