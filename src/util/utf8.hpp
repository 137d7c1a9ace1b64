// UTF-8 (RFC 3629, Unicode Table 3-7): the one decoder and validator that
// every reader and message uses. Formats with rules of their own (XML's
// allowed characters, a message's control characters) add them on top.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace precon::detail {

// One character of a UTF-8 text: its code point and how many bytes it takes;
// `length` is 0 when the bytes there are not UTF-8 (a stray continuation
// byte, a truncated sequence, an overlong form, a surrogate, past U+10FFFF).
struct Utf8Char {
  char32_t code = 0;
  std::size_t length = 0;
};

// The character starting at text[i] (i < text.size()). Inline: the text
// checks and the XES reader call it once a character on large inputs.
[[nodiscard]] inline Utf8Char decode_utf8(std::string_view text, std::size_t i) {
  auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  unsigned char lead = byte(i);
  if (lead < 0x80) return {lead, 1};
  std::size_t length = 0;
  char32_t min = 0;
  if ((lead & 0xE0) == 0xC0) {
    length = 2;
    min = 0x80;
  } else if ((lead & 0xF0) == 0xE0) {
    length = 3;
    min = 0x800;
  } else if ((lead & 0xF8) == 0xF0) {
    length = 4;
    min = 0x10000;
  } else {
    return {};
  }
  if (length > text.size() - i) return {};
  char32_t code = lead & (0x7F >> length);
  for (std::size_t k = 1; k < length; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80) return {};
    code = (code << 6) | (byte(i + k) & 0x3F);
  }
  if (code < min || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return {};
  return {code, length};
}

// Whether all of `text` is UTF-8.
[[nodiscard]] bool valid_utf8(std::string_view text);

// Appends the UTF-8 form of `code` (a Unicode scalar value).
void append_utf8(std::string& out, char32_t code);

}  // namespace precon::detail
