// The thesis scenarios (examples/thesis/), compiled into the program.
#pragma once

#include <string_view>
#include <vector>

namespace precon::cli {

struct EmbeddedFile {
  std::string_view name;
  std::string_view content;
};

const std::vector<EmbeddedFile>& embedded_examples();

}  // namespace precon::cli
