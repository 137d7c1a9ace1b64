#include "formats/xes/xes_reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <functional>
#include <span>
#include <vector>

#include "formats/event_log/iso8601.hpp"
#include "formats/event_log/log_builder.hpp"
#include "formats/event_log/log_event.hpp"
#include "precon/util/error.hpp"
#include "util/ascii.hpp"
#include "util/files.hpp"
#include "util/strings.hpp"
#include "util/utf8.hpp"

// One reader of XML 1.0 (the W3C Recommendation, fifth edition) as an XES
// file needs it, read as a stream: XmlStream below tokenizes the text and
// checks its well-formedness; XesReader::State turns its elements into
// demonstrations. What XmlStream reads and refuses (docs/formats.md, "XES"):
//   - the text is UTF-8 (a byte-order mark may begin it), of XML's Chars;
//     an XML declaration, only first, of version 1.x, encoding UTF-8 (any
//     other encoding is refused by name) and standalone yes or no;
//   - comments, processing instructions (skipped), CDATA sections and
//     character data in elements (skipped: XES keeps its values in
//     attributes), only white space, comments and PIs outside the root;
//   - element and attribute names of XML's Name production, attribute
//     values in ' or ", unique in an element, without '<', their white space
//     normalized as XML says for attributes without a DTD; the five
//     predefined entities and character references (&#N; &#xN;) to Chars;
//   - one root element, every element ended by a matching end tag;
//   - a DOCTYPE is refused (XES has none; no DTD is read, so no entity
//     other than the five is defined).
// Namespaces are not resolved: a name's prefix is dropped ("xes:event"),
// XES having one namespace, as the default or a prefix. Every error is an
// InputError at FILE:LINE:COL (columns count characters), naming what was
// expected.

namespace precon {
namespace {

using detail::Instant;
using detail::is_space;

constexpr std::size_t kChunk = std::size_t{1} << 16;

enum class Kind : std::uint8_t { log, trace, event, global, attribute, other };

bool is_attribute_element(std::string_view name) {
  return name == "string" || name == "date" || name == "int" || name == "float" ||
         name == "boolean" || name == "id" || name == "list" || name == "container";
}

// The local name of an element or attribute: without its prefix, if any
// ("xes:event"). Namespaces are not resolved: XES has one, as the default
// or a prefix.
std::string_view local_name(std::string_view full) {
  std::size_t colon = full.find(':');
  return colon == std::string_view::npos ? full : full.substr(colon + 1);
}

void assign_lower(std::string& out, std::string_view text) {
  out.assign(text);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
}

// Gzip data (by its magic bytes) inflated as it comes, anything else passed
// through: a .xes.gz and a .xes are read the same way, in chunks.
class Decoder {
 public:
  using Sink = std::function<void(std::string_view)>;
  Decoder(std::string file, Sink sink) : file_(std::move(file)), sink_(std::move(sink)) {}
  ~Decoder() {
    if (inflating_) inflateEnd(&stream_);
  }
  Decoder(const Decoder&) = delete;
  Decoder& operator=(const Decoder&) = delete;

  void feed(std::string_view raw) {
    if (raw.empty()) return;
    if (!decided_) {
      head_.append(raw);
      if (head_.size() < 2) return;
      decided_ = true;
      gzip_ = static_cast<unsigned char>(head_[0]) == 0x1f &&
              static_cast<unsigned char>(head_[1]) == 0x8b;
      if (gzip_) start_inflate();
      std::string head = std::move(head_);
      head_.clear();
      pass(head);
      return;
    }
    pass(raw);
  }

  void finish() {
    if (!decided_) {
      decided_ = true;
      if (!head_.empty()) emit(head_);
      return;
    }
    if (gzip_ && !ended_)
      throw InputError("truncated gzip data: the compressed file ends early",
                       Location{file_, 0, 0});
  }

 private:
  void start_inflate() {
    std::memset(&stream_, 0, sizeof stream_);
    if (inflateInit2(&stream_, 15 + 16) != Z_OK)
      throw SystemError(file_, "cannot start decompressing", ENOMEM);
    inflating_ = true;
    out_.resize(kChunk * 4);
  }

  void pass(std::string_view raw) {
    if (!gzip_) {
      emit(raw);
      return;
    }
    stream_.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(raw.data()));
    stream_.avail_in = static_cast<uInt>(raw.size());
    while (stream_.avail_in > 0) {
      if (ended_) {
        // Another gzip member follows (concatenated files).
        inflateReset(&stream_);
        ended_ = false;
      }
      stream_.next_out = reinterpret_cast<Bytef*>(out_.data());
      stream_.avail_out = static_cast<uInt>(out_.size());
      int status = inflate(&stream_, Z_NO_FLUSH);
      if (status != Z_OK && status != Z_STREAM_END && status != Z_BUF_ERROR) {
        throw InputError(std::string("corrupt gzip data: ") +
                             (stream_.msg != nullptr ? stream_.msg : "inflate failed"),
                         Location{file_, 0, 0});
      }
      std::size_t produced = out_.size() - stream_.avail_out;
      if (produced > 0) emit(std::string_view(out_.data(), produced));
      if (status == Z_STREAM_END) ended_ = true;
      if (status == Z_BUF_ERROR && produced == 0) break;
    }
  }

  void emit(std::string_view text) {
    total_ += text.size();
    if (total_ > input_limit()) throw_input_too_large(file_);
    sink_(text);
  }

  std::string file_;
  Sink sink_;
  bool decided_ = false;
  bool gzip_ = false;
  bool inflating_ = false;
  bool ended_ = false;
  std::string head_;
  std::string out_;
  z_stream stream_{};
  std::uint64_t total_ = 0;
};

// ---------------------------------------------------------------------------
// XML 1.0 as a stream of tokens.

// Byte classes: what a byte may be in a name, and the bytes an attribute
// value's or a text's plain run stops at.
enum : std::uint8_t {
  kNameStart = 1,  // [A-Za-z_:]
  kNameChar = 2,   // NameStartChar, [0-9.-]
  kWide = 4,       // a byte of a multi-byte UTF-8 character: decoded
  kTextStop = 8,   // in text: '<' '&' ']' and controls but tab, LF, CR
};

constexpr std::array<std::uint8_t, 256> make_classes() {
  std::array<std::uint8_t, 256> out{};
  for (int c = 0; c < 256; ++c) {
    std::uint8_t k = 0;
    bool letter = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z');
    if (letter || c == '_' || c == ':') k |= kNameStart | kNameChar;
    if ((c >= '0' && c <= '9') || c == '.' || c == '-') k |= kNameChar;
    if (c >= 0x80) k |= kWide;
    if (c == '<' || c == '&' || c == ']' ||
        (c < 0x20 && c != '\t' && c != '\n' && c != '\r'))
      k |= kTextStop;
    out[static_cast<std::size_t>(c)] = k;
  }
  return out;
}
constexpr std::array<std::uint8_t, 256> kClass = make_classes();

std::uint8_t class_of(char c) { return kClass[static_cast<unsigned char>(c)]; }

// The markup '<' and `c` begin, when a name follows (all but '<!'): how
// many characters come before the name, the error when none does, and what
// the text ends inside when it is cut short.
struct NamedMarkup {
  std::size_t lead;
  const char* expected;
  const char* inside;
};

constexpr NamedMarkup named_markup(char c) {
  if (c == '/') return {2, "expected an element name after '</'", "an end tag"};
  if (c == '?')
    return {2, "expected a processing instruction's target (a name) after '<?'",
            "a processing instruction"};
  return {1, "expected an element name after '<' (write a literal '<' as &lt;)",
          "a start tag"};
}

// XML's NameStartChar and NameChar beyond ASCII (productions [4], [4a]).
bool name_start_code(char32_t c) {
  return (c >= 0xC0 && c <= 0xD6) || (c >= 0xD8 && c <= 0xF6) ||
         (c >= 0xF8 && c <= 0x2FF) || (c >= 0x370 && c <= 0x37D) ||
         (c >= 0x37F && c <= 0x1FFF) || (c >= 0x200C && c <= 0x200D) ||
         (c >= 0x2070 && c <= 0x218F) || (c >= 0x2C00 && c <= 0x2FEF) ||
         (c >= 0x3001 && c <= 0xD7FF) || (c >= 0xF900 && c <= 0xFDCF) ||
         (c >= 0xFDF0 && c <= 0xFFFD) || (c >= 0x10000 && c <= 0xEFFFF);
}
bool name_code(char32_t c) {
  return name_start_code(c) || c == 0xB7 || (c >= 0x300 && c <= 0x36F) ||
         (c >= 0x203F && c <= 0x2040);
}

// XML's Char (production [2]).
bool xml_char(char32_t cp) {
  return cp == 0x9 || cp == 0xA || cp == 0xD || (cp >= 0x20 && cp <= 0xD7FF) ||
         (cp >= 0xE000 && cp <= 0xFFFD) || (cp >= 0x10000 && cp <= 0x10FFFF);
}

std::string code_point(char32_t cp) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "U+%04X", static_cast<unsigned>(cp));
  return buffer;
}

std::string byte_hex(char c) {
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "0x%02X",
                static_cast<unsigned>(static_cast<unsigned char>(c)));
  return buffer;
}

struct XmlAttribute {
  std::string_view name;
  std::string_view value;
};

// The tokenizer, fed the text in chunks of any size. The handler gets
// start_element(name, attributes) and end_element(); here() is the place of
// the tag being handled. A construct cut by a chunk's end is read again
// once more text came (at least twice as much as was left, so that a long
// comment is not scanned over and over).
template <class Handler>
class XmlStream {
 public:
  XmlStream(const std::string& file, Handler& handler) : file_(file), handler_(handler) {}

  void feed(std::string_view chunk) {
    if (chunk.empty()) return;
    if (buffer_.empty()) {
      run(chunk);
      return;
    }
    buffer_.append(chunk);
    if (buffer_.size() < wait_) return;
    run(buffer_);
  }

  // The text ends: everything must be complete.
  void finish() {
    last_ = true;
    run(buffer_);
    if (depth_ > 0) {
      const Open& open = open_[depth_ - 1];
      throw InputError("malformed XML: no element end: the text ends inside <" +
                           printable(open.name) + "> (opened at " + place(open) +
                           "), expected </" + printable(open.name) + ">",
                       Location{file_, line_, column_ + 1});
    }
    if (!root_seen_) {
      throw InputError(markup_seen_
                           ? "no root element: expected a <log> element after the "
                             "comments and processing instructions"
                           : "empty XES file: expected a <log> element",
                       Location{file_, line_, column_ + 1});
    }
  }

  // Where the tag being read begins (its '<').
  [[nodiscard]] Location here() { return location_of(tag_start_); }
  // Its line and column.
  void place_here(int& line, int& column) {
    count_to(tag_start_);
    line = line_;
    column = column_ + 1;
  }

 private:
  enum class Step : std::uint8_t { done, more };
  // An error's message needs text that has not come yet.
  struct NeedMore {};
  struct Open {
    std::string name;
    int line = 0;
    int column = 0;
  };

  static std::string place(const Open& open) {
    return std::to_string(open.line) + ":" + std::to_string(open.column);
  }

  // Reads what `view` holds from its start; keeps what is left for later.
  void run(std::string_view view) {
    view_ = view;
    pos_ = 0;
    counted_ = 0;
    process();
    count_to(pos_);
    base_ += pos_;
    if (view_.data() == buffer_.data()) {
      buffer_.erase(0, pos_);
    } else {
      buffer_.assign(view_.substr(pos_));
    }
    view_ = {};
    wait_ = 2 * buffer_.size();
  }

  // Lines and columns (in characters) counted up to view_[end].
  void count_to(std::size_t end) {
    if (end <= counted_) return;
    const char* from = view_.data() + counted_;
    const char* to = view_.data() + end;
    const void* found = ::memrchr(from, '\n', static_cast<std::size_t>(to - from));
    if (found != nullptr) {
      const char* newline = static_cast<const char*>(found);
      line_ += static_cast<int>(std::count(from, newline + 1, '\n'));
      column_ = 0;
      from = newline + 1;
    }
    for (const char* c = from; c < to; ++c)
      column_ += (static_cast<unsigned char>(*c) & 0xC0) != 0x80 ? 1 : 0;
    counted_ = end;
  }

  Location location_of(std::size_t at) {
    count_to(at);
    return Location{file_, line_, column_ + 1};
  }

  [[noreturn]] void fail_at(std::size_t at, const std::string& message) {
    throw InputError("malformed XML: " + message, location_of(at));
  }

  // What view_[at] is, quoted for a message ("'x'", or "the end").
  // A character cut by the chunk's end is waited for (NeedMore), so that
  // the message is the same however the text came.
  std::string shown(std::size_t at) const {
    if (at >= view_.size()) {
      if (!last_) throw NeedMore{};
      return "the end of the text";
    }
    if (!last_ && view_.size() - at < 4 && detail::decode_utf8(view_, at).length == 0)
      throw NeedMore{};
    return "'" + character_at(view_, at) + "'";
  }

  // The construct begun at tag_start_ needs more text; at the end, an error.
  // One longer than the markup limit is an error as soon as that much of it
  // is here, so that one huge value is never held whole.
  Step incomplete(const std::string& what) {
    if (view_.size() - tag_start_ > markup_limit_) fail_too_long(tag_start_);
    if (!last_) return Step::more;
    fail_at(tag_start_, "the text ends inside " + what);
  }

  [[noreturn]] void fail_too_long(std::size_t at) {
    const MarkupLimit& limit = markup_limit();
    throw InputError(
        "a tag, comment, CDATA section or processing instruction longer than the "
        "markup limit of " +
            byte_size_text(markup_limit_) +
            (limit.raised_with.empty() ? std::string()
                                       : " (raise it with " + limit.raised_with + ")"),
        location_of(at));
  }

  enum class Match : std::uint8_t { no, yes, partial };
  Match match(std::size_t at, std::string_view literal) const {
    std::string_view rest = view_.substr(at);
    if (rest.size() >= literal.size())
      return rest.starts_with(literal) ? Match::yes : Match::no;
    return literal.starts_with(rest) ? Match::partial : Match::no;
  }

  void process() {
    const std::string_view b = view_;
    std::size_t restart = pos_;  // where the construct being read begins
    try {
      while (pos_ < b.size()) {
        restart = pos_;
        const bool is_markup = b[pos_] == '<';
        Step step = is_markup ? markup() : text();
        if (step == Step::more) return;
        // The same limit when the construct came whole in one chunk.
        if (is_markup && pos_ - restart > markup_limit_) fail_too_long(restart);
      }
    } catch (const NeedMore&) {
      pos_ = restart;  // read again once more text came
    }
  }

  // The end of a name at `at` (XML's Name): npos when no name begins there,
  // view_.size() when the text may go on with it.
  std::size_t name_end(std::size_t at) const {
    const std::string_view b = view_;
    std::size_t p = at;
    while (p < b.size()) {
      std::uint8_t k = class_of(b[p]);
      if ((k & kNameChar) != 0 && (p > at || (k & kNameStart) != 0)) {
        ++p;
        continue;
      }
      if ((k & kWide) == 0) break;
      detail::Utf8Char c = detail::decode_utf8(b, p);
      if (c.length == 0) {
        if (b.size() - p < 4 && !last_) return b.size();  // perhaps cut
        break;
      }
      if (!(p > at ? name_code(c.code) : name_start_code(c.code))) break;
      p += c.length;
    }
    if (p == at) return p == b.size() ? b.size() : std::string_view::npos;
    return p;
  }

  // Checks that view_[from, to) are XML Chars (in UTF-8).
  void check_chars(std::size_t from, std::size_t to) {
    const std::string_view b = view_;
    for (std::size_t i = from; i < to;) {
      auto c = static_cast<unsigned char>(b[i]);
      if (c >= 0x20 && c < 0x80) {
        ++i;
        continue;
      }
      if (c < 0x80) {
        if (!is_space(b[i]))
          fail_at(i, "the control character " + code_point(c) +
                         ": XML 1.0 allows only tab, line feed and carriage return");
        ++i;
        continue;
      }
      i += wide_char(i, to);
    }
  }

  // The length of the UTF-8 character at view_[at] (which ends by `to`),
  // an XML Char, or an error.
  std::size_t wide_char(std::size_t at, std::size_t to) {
    detail::Utf8Char c = detail::decode_utf8(view_.substr(0, to), at);
    if (c.length == 0)
      fail_at(at, "invalid UTF-8 (byte " + byte_hex(view_[at]) + "): XES is UTF-8");
    if (!xml_char(c.code))
      fail_at(at, code_point(c.code) + " is not a character XML 1.0 allows");
    return c.length;
  }

  // Text: outside the root only white space; in an element, character data
  // (skipped), checked.
  Step text() {
    const std::string_view b = view_;
    std::size_t p = pos_;
    if (depth_ == 0) {
      if (base_ + p == 0) {
        Match bom = match(p, "\xEF\xBB\xBF");
        if (bom == Match::partial && !last_) return Step::more;
        if (bom == Match::yes) {
          pos_ = 3;
          declaration_at_ = 3;
          return Step::done;
        }
        if (b.size() >= 2 &&
            ((b[0] == '\xFE' && b[1] == '\xFF') || (b[0] == '\xFF' && b[1] == '\xFE')))
          throw InputError(
              "UTF-16 text (its byte-order mark): precon reads XES in UTF-8 only",
              Location{file_, 1, 1});
      }
      while (p < b.size() && is_space(b[p])) ++p;
      pos_ = p;
      if (p < b.size() && b[p] != '<') {
        if (root_seen_)
          fail_at(p,
                  "text after the root element ended: only white space, comments and "
                  "processing instructions may follow it, got " +
                      shown(p));
        fail_at(p,
                "text before the root element: expected '<' (the XML declaration or "
                "<log>), got " +
                    shown(p));
      }
      return Step::done;
    }
    while (p < b.size()) {
      std::uint8_t k = class_of(b[p]);
      if ((k & (kTextStop | kWide)) == 0) {
        ++p;
        continue;
      }
      char c = b[p];
      if (c == '<') break;
      if (c == '&') {
        pos_ = tag_start_ = p;
        if (reference(p, nullptr) == Step::more) return Step::more;
        continue;
      }
      if (c == ']') {
        if (b.size() - p < 3 && !last_) {
          pos_ = p;
          return Step::more;
        }
        if (b.substr(p, 3) == "]]>")
          fail_at(p, "']]>' in text: it may only end a CDATA section (write ]]&gt;)");
        ++p;
        continue;
      }
      if ((k & kWide) != 0) {
        if (b.size() - p < 4 && !last_ && detail::decode_utf8(b, p).length == 0) {
          pos_ = p;
          return Step::more;
        }
        p += wide_char(p, b.size());
        continue;
      }
      fail_at(p, "the control character " + code_point(static_cast<unsigned char>(c)) +
                     ": XML 1.0 allows only tab, line feed and carriage return");
    }
    pos_ = p;
    return Step::done;
  }

  // A reference at view_[p] ('&'): its character appended to `out` (when
  // given), p moved past it.
  Step reference(std::size_t& p, std::string* out) {
    const std::string_view b = view_;
    std::size_t q = p + 1;
    if (q >= b.size()) return incomplete("a reference");
    if (b[q] == '#') {
      ++q;
      if (q >= b.size()) return incomplete("a character reference");
      bool hex = b[q] == 'x';
      if (hex) ++q;
      std::uint32_t cp = 0;
      std::size_t digits = 0;
      while (true) {
        if (q >= b.size()) return incomplete("a character reference");
        char d = b[q];
        int x = d >= '0' && d <= '9'          ? d - '0'
                : hex && d >= 'a' && d <= 'f' ? d - 'a' + 10
                : hex && d >= 'A' && d <= 'F' ? d - 'A' + 10
                                              : -1;
        if (x < 0) break;
        if (cp <= 0x10FFFF) cp = cp * (hex ? 16 : 10) + static_cast<std::uint32_t>(x);
        ++digits;
        ++q;
      }
      if (digits == 0 || b[q] != ';')
        fail_at(p, std::string("a character reference is ") +
                       (hex ? "&#x, hexadecimal digits, ';'"
                            : "&#, decimal digits, ';' (or &#x and hexadecimal digits)") +
                       ": got " + shown(q));
      if (!xml_char(cp))
        fail_at(p, "a character reference to " +
                       (cp > 0x10FFFF ? std::string("a number past U+10FFFF")
                                      : code_point(cp)) +
                       ", which is not a character XML 1.0 allows");
      if (out != nullptr) detail::append_utf8(*out, cp);
      p = q + 1;
      return Step::done;
    }
    std::size_t e = name_end(q);
    if (e == std::string_view::npos)
      fail_at(
          p,
          "'&' begins a reference (&amp; &lt; &gt; &quot; &apos; &#N; &#xN;): write a "
          "literal '&' as &amp;, got " +
              shown(q));
    if (e >= b.size()) return incomplete("a reference");
    std::string_view name = b.substr(q, e - q);
    if (b[e] != ';')
      fail_at(p, "expected ';' to end the reference &" + printable(name) + ", got " +
                     shown(e));
    char c = name == "amp"    ? '&'
             : name == "lt"   ? '<'
             : name == "gt"   ? '>'
             : name == "quot" ? '"'
             : name == "apos" ? '\''
                              : '\0';
    if (c == '\0')
      fail_at(p, "the entity &" + printable(name) +
                     "; is not defined: XML defines &amp; &lt; &gt; &quot; &apos; (and "
                     "precon reads "
                     "no DTD)");
    if (out != nullptr) out->push_back(c);
    p = e + 1;
    return Step::done;
  }

  Step markup() {
    const std::string_view b = view_;
    tag_start_ = pos_;
    markup_seen_ = true;
    if (pos_ + 1 >= b.size()) return incomplete("markup ('<' at the end)");
    char c = b[pos_ + 1];
    if (c == '!') return declaration();
    const NamedMarkup named = named_markup(c);
    const std::size_t p = pos_ + named.lead;
    const std::size_t e = name_end(p);
    if (e == std::string_view::npos)
      fail_at(p, std::string(named.expected) + ", got " + shown(p));
    if (e >= b.size()) return incomplete(named.inside);
    if (c == '/') return end_tag(p, e);
    if (c == '?') return instruction(p, e);
    return start_tag(p, e);
  }

  // <!-- -->, <![CDATA[ ]]>, or a DOCTYPE (refused).
  Step declaration() {
    const std::string_view b = view_;
    Match m = match(pos_, "<!--");
    if (m == Match::partial) return incomplete("markup");
    if (m == Match::yes) {
      std::size_t from = pos_ + 4;
      std::size_t end = b.find("--", from);
      if (end == std::string_view::npos || end + 2 >= b.size())
        return incomplete("a comment");
      if (b[end + 2] != '>')
        fail_at(end,
                "'--' inside a comment: a comment ends at its first '--', which must be "
                "followed by '>'");
      check_chars(from, end);
      pos_ = end + 3;
      return Step::done;
    }
    m = match(pos_, "<![CDATA[");
    if (m == Match::partial) return incomplete("markup");
    if (m == Match::yes) {
      if (depth_ == 0) fail_at(pos_, "a CDATA section outside the root element");
      std::size_t from = pos_ + 9;
      std::size_t end = b.find("]]>", from);
      if (end == std::string_view::npos) return incomplete("a CDATA section");
      check_chars(from, end);
      pos_ = end + 3;
      return Step::done;
    }
    m = match(pos_, "<!DOCTYPE");
    if (m == Match::partial) return incomplete("markup");
    if (m == Match::yes)
      throw InputError("a DOCTYPE in an XES file: XES has none, and precon reads no DTDs",
                       location_of(pos_));
    fail_at(pos_, "expected '<!--' (a comment) or '<![CDATA[' after '<!', got " +
                      shown(pos_ + 2));
  }

  // <?target ...?>, or the XML declaration.
  // The target is view_[p, e).
  Step instruction(std::size_t p, std::size_t e) {
    const std::string_view b = view_;
    std::string_view target = b.substr(p, e - p);
    if (target == "xml") {
      if (base_ + pos_ != declaration_at_)
        fail_at(pos_,
                "an XML declaration here: it may only begin the file (before it not even "
                "white space)");
      return xml_declaration(e);
    }
    std::string lower;
    assign_lower(lower, target);
    if (lower == "xml")
      fail_at(
          p, "the processing instruction target '" + printable(target) + "' is reserved");
    if (e + 1 >= b.size()) return incomplete("a processing instruction");
    if (b[e] == '?' && b[e + 1] == '>') {
      pos_ = e + 2;
      return Step::done;
    }
    if (!is_space(b[e]))
      fail_at(e,
              "expected white space or '?>' after the processing instruction's target '" +
                  printable(target) + "', got " + shown(e));
    std::size_t end = b.find("?>", e);
    if (end == std::string_view::npos) return incomplete("a processing instruction");
    check_chars(e, end);
    pos_ = end + 2;
    return Step::done;
  }

  // <?xml version="1.x" encoding="UTF-8" standalone="yes|no"?>, the last
  // two optional, in that order.
  Step xml_declaration(std::size_t from) {
    const std::string_view b = view_;
    std::size_t end = b.find("?>", from);
    if (end == std::string_view::npos) return incomplete("the XML declaration");
    std::size_t p = from;
    auto spaces = [&] {
      std::size_t start = p;
      while (p < end && is_space(b[p])) ++p;
      return p > start;
    };
    auto next_is = [&](std::string_view name) {
      return b.substr(p, std::min(name.size(), end - p)) == name;
    };
    // `name = "value"` at p: the value's text.
    auto value = [&](std::string_view name) -> std::string_view {
      p += name.size();
      spaces();
      if (p >= end || b[p] != '=')
        fail_at(p, "expected '=' after " + std::string(name) +
                       " in the XML declaration, got " + shown(p));
      ++p;
      spaces();
      if (p >= end || (b[p] != '"' && b[p] != '\''))
        fail_at(p, "expected the value of " + std::string(name) +
                       " in quotes in the XML declaration, got " + shown(p));
      char quote = b[p++];
      std::size_t close = b.find(quote, p);
      if (close == std::string_view::npos || close > end)
        fail_at(p, "expected the closing quote of " + std::string(name) +
                       " in the XML declaration");
      std::string_view v = b.substr(p, close - p);
      p = close + 1;
      return v;
    };
    bool spaced = spaces();
    if (!spaced || !next_is("version"))
      fail_at(p,
              "the XML declaration begins with the version: expected <?xml "
              "version=\"1.0\", got " +
                  shown(p));
    std::size_t at = p;
    std::string_view version = value("version");
    bool numbered = version.size() > 2 && version.starts_with("1.") &&
                    std::all_of(version.begin() + 2, version.end(),
                                [](char d) { return d >= '0' && d <= '9'; });
    if (!numbered)
      fail_at(at, "XML version '" + printable(version) +
                      "': precon reads XML 1.0 (version=\"1.0\")");
    spaced = spaces();
    if (spaced && next_is("encoding")) {
      at = p;
      std::string_view encoding = value("encoding");
      std::string lower;
      assign_lower(lower, encoding);
      if (lower != "utf-8") {
        bool named = !encoding.empty() && detail::is_ascii_letter(encoding[0]) &&
                     std::all_of(encoding.begin(), encoding.end(), [](char d) {
                       return detail::is_ascii_letter(d) || detail::is_ascii_digit(d) ||
                              d == '.' || d == '_' || d == '-';
                     });
        if (!named)
          fail_at(at, "'" + printable(encoding) + "' is not an encoding's name");
        fail_at(at, "encoding '" + printable(encoding) +
                        "': precon reads XES in UTF-8 only (convert the file first, e.g. "
                        "iconv -f " +
                        printable(encoding) + " -t UTF-8)");
      }
      spaced = spaces();
    }
    if (spaced && next_is("standalone")) {
      at = p;
      std::string_view standalone = value("standalone");
      if (standalone != "yes" && standalone != "no")
        fail_at(at, "standalone is 'yes' or 'no', got '" + printable(standalone) + "'");
      spaces();
    }
    if (p != end)
      fail_at(p,
              "expected encoding, standalone (in that order, after white space) or '?>' "
              "in the "
              "XML declaration, got " +
                  shown(p));
    pos_ = end + 2;
    return Step::done;
  }

  // The name is view_[p, e).
  Step end_tag(std::size_t p, std::size_t e) {
    const std::string_view b = view_;
    std::size_t q = e;
    while (q < b.size() && is_space(b[q])) ++q;
    if (q >= b.size()) return incomplete("an end tag");
    std::string_view name = b.substr(p, e - p);
    if (b[q] != '>')
      fail_at(q, "expected '>' to end </" + printable(name) + ">, got " + shown(q));
    if (depth_ == 0)
      fail_at(p, "</" + printable(name) + "> ends no element" +
                     (root_seen_ ? ": the root element ended before it" : ""));
    const Open& open = open_[depth_ - 1];
    if (open.name != name)
      fail_at(p, "mismatched tag: expected </" + printable(open.name) + "> (opened at " +
                     place(open) + "), got </" + printable(name) + ">");
    --depth_;
    pos_ = q + 1;
    handler_.end_element();
    return Step::done;
  }

  // The name is view_[p, e).
  Step start_tag(std::size_t p, std::size_t e) {
    const std::string_view b = view_;
    std::string_view name = b.substr(p, e - p);
    if (depth_ == 0 && root_seen_)
      fail_at(pos_, "a second root element <" + printable(name) +
                        ">: an XML document has one, and <" + printable(root_) +
                        "> ended");
    std::size_t count = 0;
    bool self_closing = false;
    p = e;
    while (true) {
      bool spaced = false;
      while (p < b.size() && is_space(b[p])) {
        ++p;
        spaced = true;
      }
      if (p >= b.size()) return incomplete("the start tag <" + printable(name) + ">");
      if (b[p] == '>') {
        ++p;
        break;
      }
      if (b[p] == '/') {
        if (p + 1 >= b.size())
          return incomplete("the start tag <" + printable(name) + ">");
        if (b[p + 1] != '>')
          fail_at(p + 1, "expected '>' after '/' in <" + printable(name) + ">, got " +
                             shown(p + 1));
        p += 2;
        self_closing = true;
        break;
      }
      std::size_t ne = name_end(p);
      if (!spaced || ne == std::string_view::npos)
        fail_at(p, std::string(spaced ? "expected an attribute name"
                                      : "expected white space") +
                       ", '>' or '/>' in <" + printable(name) + ">, got " + shown(p));
      if (ne >= b.size()) return incomplete("the start tag <" + printable(name) + ">");
      std::string_view attribute = b.substr(p, ne - p);
      for (std::size_t k = 0; k < count; ++k)
        if (attributes_[k].name == attribute)
          fail_at(p, "the attribute '" + printable(attribute) + "' twice in <" +
                         printable(name) + ">: an element's attributes are unique");
      p = ne;
      while (p < b.size() && is_space(b[p])) ++p;
      if (p >= b.size()) return incomplete("the start tag <" + printable(name) + ">");
      if (b[p] != '=')
        fail_at(p, "expected '=' after the attribute name '" + printable(attribute) +
                       "', got " + shown(p));
      ++p;
      while (p < b.size() && is_space(b[p])) ++p;
      if (p >= b.size()) return incomplete("the start tag <" + printable(name) + ">");
      char quote = b[p];
      if (quote != '"' && quote != '\'')
        fail_at(p, "expected the value of attribute '" + printable(attribute) +
                       "' in quotes (\"...\" or '...'), got " + shown(p));
      ++p;
      std::size_t from = p;
      std::string* out = nullptr;  // the value when it differs from its text
      bool wide = false;
      while (true) {
        if (p >= b.size()) return incomplete("the start tag <" + printable(name) + ">");
        char v = b[p];
        if (v == quote) break;
        auto u = static_cast<unsigned char>(v);
        if (v == '&' || u < 0x20) {
          if (out == nullptr) {
            if (decoded_.size() <= count) decoded_.resize(count + 1);
            out = &decoded_[count];
            out->assign(b.data() + from, p - from);
          }
          if (v == '&') {
            tag_start_ = p;
            Step step = reference(p, out);
            tag_start_ = pos_;
            if (step == Step::more) return step;
            continue;
          }
          if (!is_space(v))
            fail_at(p, "the control character " + code_point(u) +
                           " in the value of attribute '" + printable(attribute) + "'" +
                           ": XML 1.0 allows only tab, line feed and carriage return");
          // White space is normalized to a space, a CR LF (one line end) to one.
          if (v == '\r') {
            if (p + 1 >= b.size())
              return incomplete("the start tag <" + printable(name) + ">");
            if (b[p + 1] == '\n') ++p;
          }
          out->push_back(' ');
          ++p;
          continue;
        }
        if (v == '<')
          fail_at(p, "'<' in the value of attribute '" + printable(attribute) +
                         "' (write it &lt;)");
        // The plain run up to the next quote, reference or odd byte at once.
        std::size_t run = p;
        while (run < b.size()) {
          auto r = static_cast<unsigned char>(b[run]);
          if (r == static_cast<unsigned char>(quote) || r == '&' || r == '<' || r < 0x20)
            break;
          wide |= r >= 0x80;
          ++run;
        }
        if (out != nullptr) out->append(b.data() + p, run - p);
        p = run;
      }
      if (wide) check_chars(from, p);
      if (attributes_.size() <= count) {
        attributes_.emplace_back();
        slots_.emplace_back();
      }
      attributes_[count].name = attribute;
      attributes_[count].value = b.substr(from, p - from);
      slots_[count] = out != nullptr;
      ++p;
      ++count;
    }
    for (std::size_t k = 0; k < count; ++k)
      if (slots_[k]) attributes_[k].value = decoded_[k];
    if (!root_seen_) {
      root_seen_ = true;
      root_.assign(name);
    }
    pos_ = p;
    handler_.start_element(name,
                           std::span<const XmlAttribute>(attributes_.data(), count));
    if (self_closing) {
      handler_.end_element();
    } else {
      if (depth_ == open_.size()) open_.emplace_back();
      Open& open = open_[depth_];
      open.name.assign(name);
      place_here(open.line, open.column);
      ++depth_;
    }
    return Step::done;
  }

  const std::string& file_;
  Handler& handler_;
  const std::uint64_t markup_limit_ = markup_limit().bytes;
  std::string buffer_;         // what was not read yet, when the text came in parts
  std::string_view view_;      // the text being read: buffer_, or a chunk as it came
  std::size_t pos_ = 0;        // in view_
  std::size_t tag_start_ = 0;  // in view_: the construct being read
  std::size_t counted_ = 0;    // in view_: lines and columns counted up to here
  std::uint64_t base_ = 0;     // the offset of view_ in the text
  std::size_t wait_ = 0;       // read buffer_ again once it is this long
  std::uint64_t declaration_at_ = 0;
  bool last_ = false;
  int line_ = 1;
  int column_ = 0;  // characters before counted_ on its line
  bool markup_seen_ = false;
  bool root_seen_ = false;
  std::string root_;
  std::vector<Open> open_;
  std::size_t depth_ = 0;
  std::vector<XmlAttribute> attributes_;
  std::vector<char> slots_;  // whether attributes_[k]'s value is decoded_[k]
  std::vector<std::string> decoded_;
};

}  // namespace

struct XesReader::State {
  std::string file;
  LogReadOptions options;
  LoggedTask out;
  detail::LogBuilder builder{out};
  XmlStream<State> xml{file, *this};

  std::vector<Kind> stack;
  // The event being read.
  std::string name;
  std::string transition;
  std::string amount;
  // precon:amount, the exact text of an amount whose float is not exact
  // (the writer's 1/3): read in its place.
  std::string exact_amount;
  std::string time;
  // precon:behavior, the behavior's ID (precon's own exports).
  std::string behavior;
  bool has_name = false, has_amount = false, has_time = false, has_behavior = false;
  bool has_exact_amount = false;
  int event_line = 0, event_column = 0;
  Location behavior_at;
  // precon:arguments and precon:state (docs/formats.md), read at the event's end.
  std::string arguments_text, state_text;
  Location arguments_at, state_at;
  // The trace being read.
  // With --sort-by-time an event's symbol is made once its trace is sorted
  // (the catalogue in the order of the sorted events, as for a file written
  // sorted): until then its name and amount are kept.
  struct Event {
    Instant time;
    std::uint32_t symbol = 0;
    std::string name;
    std::string behavior;
    bool has_behavior = false;
    Amount amount{1};
    int line = 0, column = 0;
    std::vector<Argument> arguments{};
    std::vector<ObjectState> state{};
    Location state_at{};
  };
  std::vector<Event> trace;
  std::string trace_name;  // its concept:name, the demonstration's case ID
  int trace_line = 0;
  // Its number in the file (with its name, kept with keep_cases).
  std::uint32_t trace_number = 0;
  // The place of an event being made a step (its line and column set).
  Location where;

  State(std::string f, const LogReadOptions& o) : file(std::move(f)), options(o) {
    out.header.source = file;
    where.file = file;
  }

  [[nodiscard]] Location here() { return xml.here(); }
  const Location& at(int line, int column) {
    where.line = line;
    where.column = column;
    return where;
  }

  [[noreturn]] static void fail(const std::string& message, const Location& place) {
    throw InputError(message, place);
  }

  // XmlStream's handler.
  void start_element(std::string_view element, std::span<const XmlAttribute> attributes) {
    std::string_view local = local_name(element);
    Kind parent = stack.empty() ? Kind::other : stack.back();
    Kind kind = Kind::other;
    if (stack.empty()) {
      if (local != "log") {
        fail("expected an XES log: the root element must be <log>, got <" +
                 printable(local) + ">",
             here());
      }
      kind = Kind::log;
    } else if (local == "trace" && parent == Kind::log) {
      kind = Kind::trace;
      trace.clear();
      ++trace_number;
      trace_name.clear();
      int column = 0;
      xml.place_here(trace_line, column);
    } else if (local == "event" && parent == Kind::trace) {
      kind = Kind::event;
      has_name = has_amount = has_time = has_behavior = has_exact_amount = false;
      transition.clear();
      arguments_text.clear();
      state_text.clear();
      xml.place_here(event_line, event_column);
    } else if (local == "global" || (local == "event" && parent != Kind::trace)) {
      kind = Kind::global;  // defaults and stray events: not steps
    } else if (is_attribute_element(local)) {
      kind = Kind::attribute;
      if (parent == Kind::event || parent == Kind::log || parent == Kind::trace)
        attribute(parent, attributes);
    }
    stack.push_back(kind);
  }

  void attribute(Kind parent, std::span<const XmlAttribute> attributes) {
    std::string_view key, value;
    bool has_key = false, has_value = false;
    for (const XmlAttribute& a : attributes) {
      std::string_view n = local_name(a.name);
      if (n == "key") {
        key = a.value;
        has_key = true;
      } else if (n == "value") {
        value = a.value;
        has_value = true;
      }
    }
    if (!has_key) {
      if (parent == Kind::trace) return;  // a trace's attributes are not read but this one
      fail("an XES attribute without 'key'", here());
    }
    if (parent == Kind::log) {
      if (key == "concept:name" && has_value) out.header.name = std::string(value);
      return;
    }
    if (parent == Kind::trace) {  // the trace's concept:name is its case ID
      if (key == "concept:name" && has_value) trace_name.assign(value);
      return;
    }
    if (key == "concept:name") {
      name.assign(value);
      has_name = has_value;
    } else if (key == "precon:behavior") {
      behavior.assign(value);  // no value: an empty ID, refused as one
      has_behavior = true;
      behavior_at = here();
    } else if (key == detail::kArgumentsKey) {
      arguments_text.assign(value);
      arguments_at = here();
    } else if (key == detail::kStateKey) {
      state_text.assign(value);
      state_at = here();
    } else if (key == "lifecycle:transition") {
      assign_lower(transition, value);
    } else if (key == "time:timestamp" && options.sort_by_time) {
      time.assign(value);
      has_time = has_value;
    }
    if (!options.amount_key.empty() && key == options.amount_key) {
      amount.assign(value);
      has_amount = has_value;
    } else if (key == detail::kExactAmountKey && has_value) {
      exact_amount.assign(value);
      has_exact_amount = true;
    }
  }

  void end_element() {
    Kind kind = stack.back();
    stack.pop_back();
    if (kind == Kind::event) end_event();
    if (kind == Kind::trace) end_trace();
  }

  [[nodiscard]] bool wanted() const {
    if (options.lifecycle == Lifecycle::all) return true;
    std::string_view t = transition.empty() ? std::string_view("complete") : transition;
    return options.lifecycle == Lifecycle::start ? t == "start" : t == "complete";
  }

  void end_event() {
    if (!wanted()) return;
    const Location& event_at = at(event_line, event_column);
    if (!has_name) {
      fail(
          "an event without concept:name: expected <string key=\"concept:name\" "
          "value=\"...\"/> naming its activity",
          event_at);
    }
    Event event{};
    event.line = event_line;
    event.column = event_column;
    if (has_behavior) {
      // The ID is checked where it is written; so are the names it has.
      try {
        check_behavior_attribute(behavior);
      } catch (const InputError& e) {
        fail(e.message(), behavior_at);
      }
      event.line = behavior_at.line;
      event.column = behavior_at.column;
      event.has_behavior = true;
    }
    if (!options.amount_key.empty()) {
      if (!has_amount) {
        throw InputError("an event without the amount attribute '" +
                             printable(options.amount_key) + "' (",
                         field_of(LogOption::amount_key), ")", event_at);
      }
      auto a = Amount::parse(has_exact_amount ? exact_amount : amount);
      if (!a) {
        fail("attribute '" + printable(options.amount_key) +
                 "': expected an amount (2, 0.5 or 1/4), got '" + printable(amount) + "'",
             event_at);
      }
      event.amount = *a;
    }
    read_parameters(event);
    if (options.sort_by_time) {
      event.name = name;
      if (has_behavior) event.behavior = behavior;
    } else {
      const Location& place = at(event.line, event.column);
      try {
        event.symbol = symbol_of(name, event.has_behavior, behavior, event.amount, place);
      } catch (const InputError& e) {
        fail(e.message(), place);
      }
    }
    if (options.sort_by_time) {
      if (!has_time) {
        throw InputError("an event without time:timestamp, with ",
                         field_of(LogOption::sort_by_time), "",
                         at(event_line, event_column));
      }
      auto t = detail::parse_iso8601(time);
      if (!t) {
        fail("time:timestamp: expected an ISO 8601 date-time, got '" + printable(time) +
                 "'",
             at(event_line, event_column));
      }
      event.time = *t;
    }
    trace.push_back(std::move(event));
  }

  // The event's precon:arguments and precon:state, errors at their attributes.
  void read_parameters(Event& event) {
    // Each one placed at its attribute's element: a column inside an XML
    // attribute's value, after its escapes, would mislead.
    try {
      if (!arguments_text.empty()) event.arguments = parse_arguments(arguments_text);
    } catch (const InputError& e) {
      fail(std::string(detail::kArgumentsKey) + ": " + e.message(), arguments_at);
    }
    for (Argument& argument : event.arguments) argument.where = arguments_at;
    try {
      if (!state_text.empty()) event.state = parse_state(state_text);
    } catch (const InputError& e) {
      fail(std::string(detail::kStateKey) + ": " + e.message(), state_at);
    }
    for (ObjectState& object : event.state) object.where = state_at;
    event.state_at = state_at;
  }

  std::uint32_t symbol_of(const std::string& activity, bool with_id,
                          const std::string& id, const Amount& done,
                          const Location& place) {
    return with_id ? builder.symbol(activity, id, done, place)
                   : builder.symbol(activity, done, place);
  }

  // The trace's arguments and states into the task's parameters (nothing
  // for a log without them).
  void keep_parameters() {
    const std::size_t d = out.log.demonstration_count();
    LogParameters::DemonstrationStates states{d, {}};
    for (std::size_t i = 0; i < trace.size(); ++i) {
      Event& e = trace[i];
      if (!e.arguments.empty())
        out.parameters.arguments.push_back({d, i, std::move(e.arguments)});
      if (!e.state.empty())
        states.states.push_back(StepState{i, std::move(e.state), e.state_at});
    }
    if (!states.states.empty()) out.parameters.states.push_back(std::move(states));
  }

  void end_trace() {
    if (options.sort_by_time) {
      std::stable_sort(trace.begin(), trace.end(),
                       [](const Event& a, const Event& b) { return a.time < b.time; });
    }
    if (trace.empty()) return;  // a trace with no steps is no demonstration
    try {
      for (Event& e : trace) {
        if (options.sort_by_time)
          e.symbol = symbol_of(e.name, e.has_behavior, e.behavior, e.amount,
                               at(e.line, e.column));
      }
      for (const Event& e : trace) out.log.push(e.symbol);
      keep_parameters();
      out.log.end_demonstration(trace_line, trace_name);
      if (options.keep_cases) out.log.add_case(LoggedCase{trace_number, trace_name});
    } catch (const InputError& e) {
      fail(e.message(),
           e.where().file.empty() ? Location{file, trace_line, 1} : e.where());
    }
  }
};

XesReader::XesReader(std::string file, const LogReadOptions& options)
    : state_(std::make_unique<State>(std::move(file), options)) {}

XesReader::~XesReader() = default;

void XesReader::feed(std::string_view chunk) { state_->xml.feed(chunk); }

LoggedTask XesReader::finish() {
  state_->xml.finish();
  if (state_->out.log.demonstration_count() == 0) {
    throw InputError(
        "no demonstrations: expected <trace> elements with <event>s whose lifecycle is "
        "'" +
            std::string(lifecycle_name(state_->options.lifecycle)) + "' (",
        field_of(LogOption::lifecycle), ")", Location{state_->file, 0, 0});
  }
  validate_parameters(state_->out);
  return std::move(state_->out);
}

LoggedTask parse_xes(std::string_view text, const std::string& file,
                     const LogReadOptions& options) {
  XesReader reader(file, options);
  Decoder decoder(file, [&](std::string_view chunk) { reader.feed(chunk); });
  while (!text.empty()) {
    std::size_t n = std::min(text.size(), kChunk);
    decoder.feed(text.substr(0, n));
    text.remove_prefix(n);
  }
  decoder.finish();
  return reader.finish();
}

LoggedTask read_xes_file(const std::string& path, const LogReadOptions& options) {
  std::string name = path == "-" ? "<stdin>" : path;
  int fd = path == "-" ? STDIN_FILENO : ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw SystemError(path, "cannot open", errno);
  struct Closer {
    int fd;
    ~Closer() {
      if (fd != STDIN_FILENO) ::close(fd);
    }
  } closer{fd};
  struct stat info {};
  if (::fstat(fd, &info) == 0 && S_ISDIR(info.st_mode))
    throw InputError(name + " is a directory; expected a file");
  XesReader reader(name, options);
  Decoder decoder(name, [&](std::string_view chunk) { reader.feed(chunk); });
  std::vector<char> buffer(kChunk);
  while (true) {
    ssize_t n = ::read(fd, buffer.data(), buffer.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      throw SystemError(name, "cannot read", errno);
    }
    if (n == 0) break;
    decoder.feed(std::string_view(buffer.data(), static_cast<std::size_t>(n)));
  }
  decoder.finish();
  return reader.finish();
}

}  // namespace precon
