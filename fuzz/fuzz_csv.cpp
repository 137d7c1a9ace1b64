// Fuzzes CSV event logs (RFC 4180, ISO 8601 times, the amount column on or off by the
// input size): they read, learn and execute, or throw precon::Error. Nothing else is
// allowed: no crash, no other exception, no hang. Read in small chunks (from a
// source that can be read again or not), a log gives exactly what it gives whole:
// the same steps and catalogue, or the same error.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "formats/csv/csv_log.hpp"
#include "formats/intervals/intervals.hpp"
#include "formats/xes/xes_reader.hpp"
#include "precon/exec/policy.hpp"
#include "precon/exec/policy_factory.hpp"
#include "precon/exec/run.hpp"
#include "precon/learn/model.hpp"

namespace {

// What a read gives, as text: its steps and catalogue, or its error.
std::string outcome(const std::function<precon::LoggedTask()>& read) {
  try {
    precon::LoggedTask logged = read();
    std::string out;
    for (const auto& spec : logged.header.catalogue.behaviors())
      out += spec.id + "=" + spec.name + "\n";
    for (std::size_t d = 0; d < logged.log.demonstration_count(); ++d) {
      out += std::to_string(logged.log.line(d)) + ":";
      for (std::uint32_t s : logged.log.demonstration(d)) {
        const precon::Symbol& symbol = logged.log.symbol(s);
        out += " " + std::to_string(symbol.behavior) + "/" + symbol.amount.to_string();
      }
      out += "\n";
    }
    return out;
  } catch (const precon::Error& e) {
    return std::string("error: ") + e.what();
  }
}

void check_chunked(std::string_view text, const precon::LogReadOptions& o) {
  std::string whole = outcome([&] { return precon::parse_csv_log(text, "fuzz.csv", o); });
  std::size_t chunk = text.empty() ? 1 : static_cast<unsigned char>(text[0]) % 13 + 1;
  for (bool seekable : {false, true}) {
    std::size_t pos = 0;
    precon::detail::ByteSource source;
    source.read = [&](char* data, std::size_t size) {
      std::size_t n = std::min(size, text.size() - pos);
      std::memcpy(data, text.data() + pos, n);
      pos += n;
      return n;
    };
    if (seekable) source.rewind = [&] { pos = 0; };
    std::string parts = outcome(
        [&] { return precon::detail::read_csv_log(source, "fuzz.csv", o, chunk); });
    if (parts != whole) __builtin_trap();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  precon::LogReadOptions o;
  if (size % 2 == 0) o.amount_column = "cups";
  if (size % 3 == 0) o.timestamp_column.clear();
  std::vector<precon::LogWarning> warnings;
  check_chunked(text, o);
  try {
    auto model = std::make_shared<const precon::Model>(
        precon::Model::learn(precon::parse_csv_log(text, "fuzz.csv", o)));
    auto state = precon::execute(model, precon::make_policy("imitate", model), 0);
    if (state.outcome != precon::Outcome::done) __builtin_trap();
  } catch (const precon::Error&) {
  }
  return 0;
}
