// The structure of a YAML text, checked before a node tree is built from it.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "precon/util/error.hpp"

namespace YAML {
class Exception;
struct Mark;
}  // namespace YAML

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

// yaml-cpp's syntax error in `text` as an InputError "invalid YAML: ..." at
// its place, with what an indentation mistake (the commonest) looks like:
// a key indented more than the line before it reads as the rest of that
// line's value ("illegal map value" at its ':'), which is reported at the
// key; a line that leaves the column of its mapping or list ("end of map
// not found") says so.
[[nodiscard]] InputError yaml_syntax_error(const YAML::Exception& e, std::string_view text,
                                           const std::string& file);

// Where the byte `offset` of a plain (unquoted) scalar's value is in `text`,
// the scalar starting at `start`: a plain scalar may go on over several
// lines, which YAML folds into one (each line break and the indentation
// after it become one space, a blank line a line break), so that an offset
// in the value is a line and column of its own in the file.
[[nodiscard]] Location plain_scalar_place(std::string_view text, const YAML::Mark& start,
                                          std::size_t offset, const std::string& file);

}  // namespace precon::detail
