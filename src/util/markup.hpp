// Escaping for the markup languages precon writes: one escaper each.
//
// Both escape the five characters that can end or open markup (& < > " ')
// so that one function serves text and attribute values in either quote
// style. They differ where the languages do:
// - XML (1.0, section 4.6) predefines &apos;, and an attribute value's
//   newlines and tabs become spaces when read (attribute-value
//   normalization, section 3.3.3) unless written as character references;
//   the other C0 controls cannot be written in XML 1.0 at all (U+FFFD).
// - HTML 4 has no &apos; (HTML5 added it), so the HTML escaper writes the
//   character reference &#39;, which every HTML reads; HTML keeps newlines
//   in attribute values as they are.
#pragma once

#include <string>
#include <string_view>

namespace precon {

// Text made safe for an XML attribute value (either quote) or text node.
[[nodiscard]] std::string xml_escape(std::string_view text);

// Text made safe for HTML element content and attribute values.
[[nodiscard]] std::string html_escape(std::string_view text);

}  // namespace precon
