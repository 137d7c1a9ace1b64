// The structure of a YAML text, checked before a node tree is built from it.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace precon::detail {

// Checks a YAML text's structure with the event parser, before a node tree
// is built from it: exactly one document; no key twice in one mapping; and
// aliases that expand to a bounded size (a "billion laughs" file of a few
// KB would otherwise cost gigabytes once its aliases are walked). Aliases
// may add at most kMaxAliasNodes nodes and kMaxAliasBytes bytes of scalars
// beyond what the text itself holds. Errors name the line and column.
inline constexpr std::size_t kMaxAliasNodes = 100'000;
inline constexpr std::size_t kMaxAliasBytes = std::size_t{16} << 20;
void check_yaml_structure(std::string_view text, const std::string& file);

// The largest YAML task file read through yaml-cpp's node tree (about 0.8 MB
// a second, 40 bytes of memory a byte of text): a larger one must write its
// demonstrations as the plain list that is read without it
// (plain_demonstrations.hpp), or be a text file or an event log.
inline constexpr std::size_t kMaxYamlTreeBytes = std::size_t{4} << 20;

}  // namespace precon::detail
