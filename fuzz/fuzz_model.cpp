// Fuzzes model files: they load (and save back identically) or throw an
// InputError that says where, file:line:column; nothing else escapes.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "formats/binary/binary.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"

namespace {

std::string outcome(std::string_view text) {
  try {
    return precon::save_model(precon::load_model(text, "fuzz.json"));
  } catch (const precon::InputError& e) {
    // A binary model file's errors name the file only: it has no lines.
    const bool located = e.where().line > 0 && e.where().column > 0;
    if (!located && !(precon::detail::is_binary_model_file(text) && e.where().file == "fuzz.json"))
      __builtin_trap();
    return std::string("error: ") + e.what();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  std::string saved = outcome(text);
  if (saved.rfind("error: ", 0) == 0) return 0;
  if (outcome(saved) != saved) __builtin_trap();
  return 0;
}
