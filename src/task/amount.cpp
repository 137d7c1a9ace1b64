#include "precon/task/amount.hpp"

#include <limits>
#include <numeric>

#include "precon/util/error.hpp"

namespace precon {
namespace {

__extension__ typedef __int128 Wide;  // GNU extension, for overflow-free products
constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();

std::int64_t narrow(Wide value) {
  if (value > kMax || value < -kMax)
    throw InputError("amount too large for exact arithmetic");
  return static_cast<std::int64_t>(value);
}

Amount reduce(Wide num, Wide den) {
  Wide a = num < 0 ? -num : num;
  Wide b = den;
  while (b != 0) {
    Wide t = a % b;
    a = b;
    b = t;
  }
  if (a > 1) {
    num /= a;
    den /= a;
  }
  return Amount(narrow(num), narrow(den));
}

// Accumulates decimal digits into value; false when they no longer fit.
bool push_digit(std::int64_t& value, char digit) {
  if (value > (kMax - (digit - '0')) / 10) return false;
  value = value * 10 + (digit - '0');
  return true;
}

bool all_digits(std::string_view text) {
  if (text.empty()) return false;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
  }
  return true;
}

std::optional<std::int64_t> parse_integer(std::string_view text) {
  if (!all_digits(text)) return std::nullopt;
  std::int64_t value = 0;
  for (char c : text) {
    if (!push_digit(value, c)) return std::nullopt;
  }
  return value;
}

}  // namespace

Amount::Amount(std::int64_t num, std::int64_t den) {
  if (den <= 0 || num < 0) throw InputError("an amount must be a non-negative fraction");
  std::int64_t g = std::gcd(num, den);
  num_ = num / g;
  den_ = den / g;
}

std::optional<Amount> Amount::parse(std::string_view text) {
  // Every amount begins with a digit (its whole part, or its numerator): an
  // object's name, the usual argument, is refused before any search of it.
  if (text.empty() || text.front() < '0' || text.front() > '9') return std::nullopt;
  if (auto slash = text.find('/'); slash != std::string_view::npos) {
    auto num = parse_integer(text.substr(0, slash));
    auto den = parse_integer(text.substr(slash + 1));
    if (!num || !den || *den == 0) return std::nullopt;
    return Amount(*num, *den);
  }
  auto dot = text.find('.');
  std::string_view whole = text.substr(0, dot);
  std::string_view frac =
      dot == std::string_view::npos ? std::string_view{} : text.substr(dot + 1);
  if (!all_digits(whole) || (dot != std::string_view::npos && !all_digits(frac))) {
    return std::nullopt;
  }
  std::int64_t num = 0;
  std::int64_t den = 1;
  for (char c : whole) {
    if (!push_digit(num, c)) return std::nullopt;
  }
  for (char c : frac) {
    if (!push_digit(num, c) || den > kMax / 10) return std::nullopt;
    den *= 10;
  }
  return Amount(num, den);
}

bool Amount::is_decimal() const noexcept {
  std::int64_t d = den_;
  while (d % 2 == 0) d /= 2;
  while (d % 5 == 0) d /= 5;
  return d == 1;
}

double Amount::to_double() const noexcept {
  return static_cast<double>(num_) / static_cast<double>(den_);
}

std::string Amount::to_string() const {
  if (den_ == 1) return std::to_string(num_);
  if (!is_decimal()) return std::to_string(num_) + "/" + std::to_string(den_);
  // Scale to a power of ten, then place the decimal point.
  Wide scaled = num_;
  Wide scale = 1;
  int digits = 0;
  while (scale % den_ != 0) {
    scale *= 10;
    ++digits;
  }
  scaled = scaled * (scale / den_);
  std::string text;
  for (Wide v = scaled; v > 0 || static_cast<int>(text.size()) <= digits; v /= 10) {
    text.insert(text.begin(), static_cast<char>('0' + static_cast<int>(v % 10)));
  }
  text.insert(text.end() - digits, '.');
  while (text.back() == '0') text.pop_back();
  // What is written must read back: a decimal of more digits than parse()
  // holds (922337203685477.5808) is written as the fraction.
  if (parse(text) != *this) return std::to_string(num_) + "/" + std::to_string(den_);
  return text;
}

Amount operator+(const Amount& a, const Amount& b) {
  // Repeats in a log mostly add amounts of one denominator: no 128-bit work.
  std::int64_t sum = 0;
  if (a.den_ == b.den_ && !__builtin_add_overflow(a.num_, b.num_, &sum)) {
    return a.den_ == 1 ? Amount(sum) : Amount(sum, a.den_);
  }
  return reduce(Wide(a.num_) * b.den_ + Wide(b.num_) * a.den_, Wide(a.den_) * b.den_);
}

Amount operator-(const Amount& a, const Amount& b) {
  Wide num = Wide(a.num_) * b.den_ - Wide(b.num_) * a.den_;
  if (num < 0) throw InputError("amount would become negative");
  return reduce(num, Wide(a.den_) * b.den_);
}

Amount operator*(const Amount& a, std::int64_t k) {
  if (k < 0) throw InputError("an amount cannot be scaled by a negative number");
  return reduce(Wide(a.num_) * k, a.den_);
}

std::strong_ordering operator<=>(const Amount& a, const Amount& b) {
  return Wide(a.num_) * b.den_ <=> Wide(b.num_) * a.den_;
}

std::int64_t common_denominator(std::int64_t a, std::int64_t b) {
  return narrow(Wide(a / std::gcd(a, b)) * b);
}

}  // namespace precon
