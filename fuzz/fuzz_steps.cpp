// Fuzzes the step notation: any text either parses or throws precon::Error.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "precon/exec/run.hpp"
#include "precon/task/demonstration.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    auto steps = precon::parse_steps(text, precon::Location{"fuzz", 1, 1});
    // What is printed must read back as the same steps.
    if (precon::parse_steps(precon::format_steps(steps)) != steps) __builtin_trap();
  } catch (const precon::Error&) {
  }
  try {
    (void)precon::parse_helper_event(text);
  } catch (const precon::Error&) {
  }
  return 0;
}
