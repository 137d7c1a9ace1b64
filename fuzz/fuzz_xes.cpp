// Fuzzes XES event logs (plain or gzipped, the options varied by the input
// size): they read, learn and execute, or throw precon::Error; and the fast
// path of parse_xes gives exactly what the expat reader (XesReader) gives,
// the same log or the same error. Nothing else is allowed: no crash, no
// other exception, no hang.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "formats/xes/xes_reader.hpp"
#include "precon/exec/policy.hpp"
#include "precon/exec/policy_factory.hpp"
#include "precon/exec/run.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/learn/model.hpp"

namespace {

// The log as its model file, or the error.
std::string outcome(const precon::LoggedTask& logged) {
  try {
    return precon::save_model(precon::Model::learn(precon::LoggedTask(logged)));
  } catch (const precon::Error& e) {
    return std::string("learn error ") + e.what();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  precon::LogReadOptions o;
  o.amount_key = size % 2 == 0 ? "cups" : "";
  o.sort_by_time = size % 3 == 0;
  o.lifecycle = static_cast<precon::Lifecycle>(size % 3);
  std::string fast, expat;
  try {
    precon::LoggedTask logged = precon::parse_xes(text, "fuzz.xes", o);
    fast = outcome(logged);
    auto model =
        std::make_shared<const precon::Model>(precon::Model::learn(std::move(logged)));
    auto state = precon::execute(model, precon::make_policy("imitate", model), 0);
    if (state.outcome != precon::Outcome::done) __builtin_trap();
  } catch (const precon::Error& e) {
    if (fast.empty()) fast = std::string("error ") + e.what();
  }
  // Plain text only: the expat reader is fed it as it is.
  if (size >= 2 && data[0] == 0x1f && data[1] == 0x8b) return 0;
  try {
    precon::XesReader reader("fuzz.xes", o);
    reader.feed(text);
    expat = outcome(reader.finish());
  } catch (const precon::Error& e) {
    expat = std::string("error ") + e.what();
  }
  if (fast != expat) __builtin_trap();
  return 0;
}
