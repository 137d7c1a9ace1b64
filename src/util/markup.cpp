#include "util/markup.hpp"

namespace precon {

namespace {

// What both languages write the same way: the characters that open markup
// or end an attribute value, apostrophe aside (its entity is each
// language's own). True when `ch` was one of them.
bool append_markup_entity(std::string& out, char ch, std::string_view apostrophe) {
  switch (ch) {
    case '&':
      out += "&amp;";
      return true;
    case '<':
      out += "&lt;";
      return true;
    case '>':
      out += "&gt;";
      return true;
    case '"':
      out += "&quot;";
      return true;
    case '\'':
      out += apostrophe;
      return true;
    default:
      return false;
  }
}

}  // namespace

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char ch : text) {
    if (append_markup_entity(out, ch, "&apos;")) continue;
    switch (ch) {
      case '\n':
        out += "&#10;";
        break;
      case '\r':
        out += "&#13;";
        break;
      case '\t':
        out += "&#9;";
        break;
      default:
        // XML 1.0 has no way to write the other control characters.
        if (static_cast<unsigned char>(ch) < 0x20) {
          out += "\xEF\xBF\xBD";
        } else {
          out += ch;
        }
    }
  }
  return out;
}

std::string html_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char ch : text) {
    // HTML 4 has no &apos;: a numeric reference.
    if (!append_markup_entity(out, ch, "&#39;")) out += ch;
  }
  return out;
}

}  // namespace precon
