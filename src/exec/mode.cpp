#include "precon/exec/mode.hpp"

#include "precon/util/error.hpp"

namespace precon {

namespace {
constexpr Mode kModes[] = {Mode::imitate, Mode::generalize};
}  // namespace

std::string_view to_string(Mode mode) {
  switch (mode) {
    case Mode::imitate:
      return "imitate";
    case Mode::generalize:
      return "generalize";
  }
  throw InternalError("unknown mode");
}

std::optional<Mode> parse_mode(std::string_view text) {
  for (Mode mode : kModes) {
    if (text == to_string(mode)) return mode;
  }
  return std::nullopt;
}

std::vector<std::string> mode_names() {
  std::vector<std::string> out;
  for (Mode mode : kModes) out.emplace_back(to_string(mode));
  return out;
}

}  // namespace precon
