// The words shared by the two sayings of parameters: what was learned
// (learn/parameters.cpp, describe_parameters) and what a run found of its
// arguments (exec/parameters.cpp, check's messages). One place, so that a
// category reads the same in both (docs/parameters.md, "In words").
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace precon::detail {

// `phrase` with its indefinite article: "a yellow toy", "an empty bowl".
[[nodiscard]] std::string with_article(const std::string& phrase);

// "blue", "blue or yellow", "blue, red or yellow" (`word`: "or", "and").
[[nodiscard]] std::string either(const std::vector<std::string>& values,
                                 std::string_view word);

}  // namespace precon::detail
