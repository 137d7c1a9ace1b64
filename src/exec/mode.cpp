#include "precon/exec/mode.hpp"

#include "precon/util/error.hpp"
#include "util/choice.hpp"
#include "util/strings.hpp"

namespace precon {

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
  return parse_name(text, {Mode::imitate, Mode::generalize});
}

std::vector<std::string> mode_names() {
  return {std::string(to_string(Mode::imitate)),
          std::string(to_string(Mode::generalize))};
}

Mode mode_from_name(std::string_view text) {
  return parse_choice(text, "mode", mode_names(), parse_mode);
}

}  // namespace precon
