// Fuzzes task files (YAML and plain text): they parse, learn and execute, or
// throw precon::Error. Nothing else is allowed: no crash, no other exception.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string_view>

#include "precon/exec/policy.hpp"
#include "precon/exec/policy_factory.hpp"
#include "precon/exec/run.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"

namespace {
void learn_and_run(precon::Task task) {
  auto model =
      std::make_shared<const precon::Model>(precon::Model::learn(std::move(task)));
  auto state = precon::execute(model, precon::make_policy("imitate", model), 0);
  if (state.outcome != precon::Outcome::done) __builtin_trap();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    learn_and_run(precon::parse_task_yaml(text, "fuzz.yaml"));
  } catch (const precon::Error&) {
  }
  try {
    learn_and_run(precon::parse_task_text(text, "fuzz.txt"));
  } catch (const precon::Error&) {
  }
  return 0;
}
