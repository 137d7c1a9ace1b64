// The one order of a log's cases (docs/formats.md, "Case order"): every
// reader of rows (CSV, pandas DataFrames, Dask DataFrames) puts its
// demonstrations in it, so that the same rows in any order, and any split of
// them into partitions, give the same model.
#pragma once

#include <algorithm>
#include <string_view>

namespace precon::detail {

inline bool is_case_number(std::string_view id) {
  return !id.empty() &&
         std::all_of(id.begin(), id.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// Case IDs in order, numbers first: an ID of digits only by its number
// ("2" before "10"; "01" and "1", equal numbers, by bytes), then the others
// byte by byte (UTF-8: by code point). A strict total order over distinct
// IDs; it is the order a log's case IDs have whatever order its rows have
// (a first appearance changes with every shuffle).
inline bool case_before(std::string_view a, std::string_view b) {
  bool da = is_case_number(a);
  bool db = is_case_number(b);
  if (da != db) return da;
  if (da) {
    std::string_view na = a.substr(std::min(a.find_first_not_of('0'), a.size()));
    std::string_view nb = b.substr(std::min(b.find_first_not_of('0'), b.size()));
    if (na.size() != nb.size()) return na.size() < nb.size();
    if (na != nb) return na < nb;
  }
  return a < b;
}

}  // namespace precon::detail
