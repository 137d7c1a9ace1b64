// precon demo --reports DIR: the HTML report of every thesis scenario.
#pragma once

#include <cstdint>
#include <string>

namespace precon::cli {

// Writes DIR/<scenario>.html for every embedded thesis scenario (with the
// scenario's helper events) and DIR/index.html linking them. Returns the
// lines the demo prints about them.
[[nodiscard]] std::string write_demo_reports(const std::string& dir, std::uint64_t seed);

}  // namespace precon::cli
