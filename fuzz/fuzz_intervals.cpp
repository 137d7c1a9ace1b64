// Fuzzes interval annotations (CSV or JSON segments): they read, learn and execute, or
// throw precon::Error. Nothing else is allowed: no crash, no other exception, no hang.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "formats/csv/csv_log.hpp"
#include "formats/intervals/intervals.hpp"
#include "formats/xes/xes_reader.hpp"
#include "precon/exec/policy.hpp"
#include "precon/exec/policy_factory.hpp"
#include "precon/exec/run.hpp"
#include "precon/learn/model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  precon::LogReadOptions o;
  std::vector<precon::LogWarning> warnings;
  try {
    auto model = std::make_shared<const precon::Model>(precon::Model::learn(
        precon::parse_intervals(text, "fuzz.intervals", o, &warnings)));
    auto state = precon::execute(model, precon::make_policy("imitate", model), 0);
    if (state.outcome != precon::Outcome::done) __builtin_trap();
  } catch (const precon::Error&) {
  }
  return 0;
}
