// Checks on raw input text, done before any parser sees it.
#pragma once

#include <string>
#include <string_view>

namespace precon::detail {

// Rejects binary data (NUL bytes) and invalid UTF-8, naming the line and column.
void check_text(std::string_view text, const std::string& file);

// Rejects YAML nested deeper than the parser can safely recurse.
void check_nesting(std::string_view text, const std::string& file);

}  // namespace precon::detail
