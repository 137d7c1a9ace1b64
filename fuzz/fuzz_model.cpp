// Fuzzes model files: they load (and save back identically) or throw
// precon::Error.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "precon/model_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    precon::Model model = precon::load_model(text, "fuzz.json");
    std::string saved = precon::save_model(model);
    if (precon::save_model(precon::load_model(saved, "again.json")) != saved) __builtin_trap();
  } catch (const precon::Error&) {
  }
  return 0;
}
