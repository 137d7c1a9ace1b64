// The value of an enumerated field given as text ("generalize" for the
// mode): one parse for every front end, whose error lists what is accepted.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "precon/util/error.hpp"
#include "util/strings.hpp"

namespace precon {

// The value named `text` among `names`, by `parse` (an enum's own parse,
// nullopt for any other text); otherwise InputError "FIELD: expected one of
// a, b, got 'TEXT'", FIELD kept as data (InputError::field()) for each front
// end to spell as its own (the CLI's --mode, Python's mode).
template <typename Parse>
[[nodiscard]] auto parse_choice(std::string_view text, const std::string& field,
                                const std::vector<std::string>& names, Parse parse) {
  auto parsed = parse(text);
  if (!parsed) {
    throw InputError(
        "", FieldName{field},
        ": expected one of " + join(names, ", ") + ", got '" + printable(text) + "'");
  }
  return *parsed;
}

}  // namespace precon
