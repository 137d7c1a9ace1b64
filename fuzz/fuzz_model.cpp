// Fuzzes model files: they load (and save back identically) or throw
// precon::Error; and reading the demonstrations straight from the text gives
// what reading the whole file as one JSON document gives, the same model or
// the same error.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "formats/model_file/model_file_detail.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"

namespace {

std::string outcome(std::string_view text, bool whole_document) {
  try {
    precon::Model model = whole_document
                              ? precon::detail::load_model_document(text, "fuzz.json")
                              : precon::load_model(text, "fuzz.json");
    return precon::save_model(model);
  } catch (const precon::Error& e) {
    return std::string("error: ") + e.what();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  std::string saved = outcome(text, false);
  if (saved != outcome(text, true)) __builtin_trap();
  if (saved.rfind("error: ", 0) == 0) return 0;
  if (outcome(saved, false) != saved) __builtin_trap();
  return 0;
}
