#include "util/strings.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "util/utf8.hpp"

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

namespace {

bool is_vowel(char c) {
  return c == 'a' || c == 'e' || c == 'i' || c == 'o' || c == 'u' || c == 'A' ||
         c == 'E' || c == 'I' || c == 'O' || c == 'U';
}

// Nouns in -f and -fe that keep the f in the plural ("roofs", "chefs").
bool keeps_f(std::string_view noun) {
  for (std::string_view word : {"roof", "proof", "chef", "chief", "belief", "brief",
                                "reef", "safe", "cafe", "giraffe"}) {
    if (noun.size() >= word.size() && noun.substr(noun.size() - word.size()) == word)
      return true;
  }
  return false;
}

}  // namespace

std::string plural_noun(std::string_view noun) {
  std::string out(noun);
  if (out.empty()) return out;
  auto ends_with = [&](std::string_view tail) { return out.ends_with(tail); };
  if (ends_with("ss") || ends_with("sh") || ends_with("ch") || ends_with("x") ||
      ends_with("z"))
    return out + "es";
  if (ends_with("s")) return out;  // a plural already, or a unit like "grams"
  std::size_t n = out.size();
  if (out[n - 1] == 'y' && n >= 2 && !is_vowel(out[n - 2]))
    return out.substr(0, n - 1) + "ies";  // berry: berries
  if (!keeps_f(out)) {
    if (ends_with("fe")) return out.substr(0, n - 2) + "ves";  // knife: knives
    if (ends_with("f") && !ends_with("ff"))
      return out.substr(0, n - 1) + "ves";  // leaf: leaves
  }
  return out + "s";
}

std::string plural(std::size_t n, std::string_view word) {
  return n == 1 ? std::string(word) : plural_noun(word);
}

std::string count_noun(std::size_t n, std::string_view noun) {
  return std::to_string(n) + " " + plural(n, noun);
}

namespace {

// Bytes in the valid UTF-8 sequence at text[i] that is not a control
// character; 0 when it is not one.
std::size_t printable_length(std::string_view text, std::size_t i) {
  detail::Utf8Char c = detail::decode_utf8(text, i);
  if (c.code < 0x20 || c.code == 0x7F) return 0;  // C0 controls and DEL (or invalid)
  if (c.code >= 0x80 && c.code < 0xA0) return 0;  // C1 controls
  return c.length;
}

void append_escaped(std::string& out, unsigned char c) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  out += "\\x";
  out += kHex[c >> 4];
  out += kHex[c & 0xF];
}

}  // namespace

std::string printable(std::string_view text) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    std::size_t length = printable_length(text, i);
    if (length == 0) {
      append_escaped(out, static_cast<unsigned char>(text[i]));
      ++i;
    } else {
      out.append(text.substr(i, length));
      i += length;
    }
  }
  return out;
}

std::string character_at(std::string_view text, std::size_t pos) {
  if (pos >= text.size()) return "";
  std::size_t length = printable_length(text, pos);
  return printable(text.substr(pos, length == 0 ? 1 : length));
}

std::string percent(std::int64_t k, std::int64_t n) {
  if (n == 0) return "0%";
  return std::to_string((200 * k + n) / (2 * n)) + "%";
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1,
                                          std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[a.size()][b.size()];
}

double rounded_strength(double strength) { return std::round(strength * 10000) / 10000; }

std::string strength_text(double strength) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", strength);
  return text;
}

}  // namespace precon
