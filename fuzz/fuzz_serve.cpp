// Fuzzes the `serve` protocol: every line gets exactly one reply that is a
// JSON object with "ok", and nothing a client sends crashes the session.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string_view>

#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "serve/protocol.hpp"

namespace {

std::shared_ptr<const precon::Model> task_model() {
  static const auto model = std::make_shared<const precon::Model>(
      precon::Model::learn(precon::parse_task_text("F(1) Su(1) St(1) St(3) CC(1)\n"
                                                   "Su(1) St(2) CC(1) F(1)\n"
                                                   "Su(1) F(1) St(4) CC(1) N(1)\n",
                                                   "fuzz.txt")));
  return model;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view input(reinterpret_cast<const char*>(data), size);
  const precon::Mode mode =
      size % 2 == 0 ? precon::Mode::imitate : precon::Mode::generalize;
  precon::ServeSession serve(task_model(), mode, size);
  while (!input.empty()) {
    std::size_t end = input.find('\n');
    std::string_view line = input.substr(0, end);
    std::string reply = serve.handle_line(line);
    auto parsed = nlohmann::json::parse(reply, nullptr, /*allow_exceptions=*/false);
    if (!parsed.is_object() || !parsed.contains("ok")) __builtin_trap();
    if (end == std::string_view::npos) break;
    input.remove_prefix(end + 1);
  }
  return 0;
}
