// Exact amounts: how much of a behavior a step does (cups, teaspoons, stirs).
//
// Private: include "precon/task/task.hpp", which includes this
// (docs/development.md, "The public API").
#pragma once
// IWYU pragma: private, include "precon/task/task.hpp"

#include <compare>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace precon {

// A non-negative rational number num/den in lowest terms. Amounts are summed
// and compared exactly; arithmetic that would overflow 64 bits throws Error.
class Amount {
 public:
  constexpr Amount() = default;
  // Throws Error if den is 0 or either is negative.
  Amount(std::int64_t num, std::int64_t den = 1);

  // Parses "2", "0.5" or "1/4". Returns nullopt for anything else (signs,
  // exponents, nan, inf, a zero denominator, more digits than fit).
  [[nodiscard]] static std::optional<Amount> parse(std::string_view text);

  [[nodiscard]] std::int64_t num() const noexcept { return num_; }
  [[nodiscard]] std::int64_t den() const noexcept { return den_; }
  [[nodiscard]] bool is_zero() const noexcept { return num_ == 0; }
  [[nodiscard]] bool is_integer() const noexcept { return den_ == 1; }
  // True when it has a finite decimal expansion (den = 2^a 5^b).
  [[nodiscard]] bool is_decimal() const noexcept;
  // Nearest double, for JSON output only; never used in arithmetic.
  [[nodiscard]] double to_double() const noexcept;

  // "2", "0.5", "2.5", or "1/3" when no finite decimal exists.
  [[nodiscard]] std::string to_string() const;

  friend Amount operator+(const Amount& a, const Amount& b);
  // Throws Error when b > a: amounts never go negative.
  friend Amount operator-(const Amount& a, const Amount& b);
  friend Amount operator*(const Amount& a, std::int64_t k);
  Amount& operator+=(const Amount& other) { return *this = *this + other; }
  Amount& operator-=(const Amount& other) { return *this = *this - other; }

  friend bool operator==(const Amount& a, const Amount& b) = default;
  friend std::strong_ordering operator<=>(const Amount& a, const Amount& b);

 private:
  std::int64_t num_ = 0;
  std::int64_t den_ = 1;
};

// Least common multiple of the denominators; throws Error on overflow.
[[nodiscard]] std::int64_t common_denominator(std::int64_t a, std::int64_t b);

}  // namespace precon
