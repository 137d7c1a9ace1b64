#include "apps/precon/ask_terminal.hpp"

#include "precon/util/error.hpp"

namespace precon::cli {

void ask_in_terminal(const AskOptions&, std::shared_ptr<const Model>) {
  throw InputError(
      "precon ask: asking in the terminal is being built; use --format json or --list");
}

}  // namespace precon::cli
