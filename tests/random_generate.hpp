// RapidCheck generators of the task generator's options (tools layer),
// shared by the property tests of generated tasks.
#pragma once

#include <rapidcheck.h>

#include <cstddef>
#include <cstdint>

#include "tools/generate.hpp"

namespace precon::test {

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
