#include "precon/util/strings.hpp"

namespace precon {

std::string join(const std::vector<std::string>& parts, std::string_view separator) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i > 0) out += separator;
    out += parts[i];
  }
  return out;
}

std::string ordinal(std::size_t n) {
  std::string suffix = "th";
  if (n % 100 < 11 || n % 100 > 13) {
    if (n % 10 == 1) suffix = "st";
    if (n % 10 == 2) suffix = "nd";
    if (n % 10 == 3) suffix = "rd";
  }
  return std::to_string(n) + suffix;
}

std::string times_word(std::size_t n) {
  if (n == 1) return "once";
  if (n == 2) return "twice";
  return std::to_string(n) + " times";
}

std::string plural(std::size_t n, std::string_view word) {
  std::string out(word);
  if (n != 1) out += 's';
  return out;
}

std::string percent(std::int64_t k, std::int64_t n) {
  if (n == 0) return "0%";
  return std::to_string((200 * k + n) / (2 * n)) + "%";
}

}  // namespace precon
