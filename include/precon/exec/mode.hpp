// The modes of execution and of checking (--mode, and "mode" in the serve
// protocol): one enum, one parse, one name each.
//
// Private: include "precon/exec/learned_task.hpp", which includes this
// (docs/development.md, "The public API").
#pragma once
// IWYU pragma: private, include "precon/exec/learned_task.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace precon {

enum class Mode {
  imitate,     // Section 3.4: follow a demonstrated history
  generalize,  // obey the learned constraints in any order they allow
};

[[nodiscard]] std::string_view to_string(Mode mode);
// nullopt for anything but a name mode_names() lists.
[[nodiscard]] std::optional<Mode> parse_mode(std::string_view text);
// "imitate", "generalize": in the order of the enum.
[[nodiscard]] std::vector<std::string> mode_names();
// The mode named `text`, for a front end that takes it as text (Python's
// mode=, the serve protocol); otherwise InputError "mode: expected one of
// imitate, generalize, got 'TEXT'" about the field "mode" (field()).
[[nodiscard]] Mode mode_from_name(std::string_view text);

}  // namespace precon
