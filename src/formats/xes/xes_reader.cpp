#include "formats/xes/xes_reader.hpp"

#include <expat.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <functional>
#include <optional>
#include <vector>

#include "formats/event_log/iso8601.hpp"
#include "formats/event_log/log_builder.hpp"
#include "precon/util/error.hpp"
#include "util/ascii.hpp"
#include "util/files.hpp"
#include "util/strings.hpp"
#include "util/utf8.hpp"

namespace precon {
namespace {

using detail::Instant;

constexpr std::size_t kChunk = std::size_t{1} << 16;

enum class Kind : std::uint8_t { log, trace, event, global, attribute, other };

bool is_attribute_element(std::string_view name) {
  return name == "string" || name == "date" || name == "int" || name == "float" ||
         name == "boolean" || name == "id" || name == "list" || name == "container";
}

// The local name of an element or attribute: without its prefix, if any
// ("xes:event"). Namespaces are not resolved (expat's namespace processing
// costs a third of the reading): XES has one, as the default or a prefix.
std::string_view local_name(const XML_Char* name) {
  std::string_view full(name);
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

}  // namespace

struct XesReader::State {
  std::string file;
  LogReadOptions options;
  XML_Parser parser = nullptr;
  LoggedTask out;
  detail::LogBuilder builder{out};

  std::vector<Kind> stack;
  bool saw_log = false;
  // The event being read.
  std::string name;
  std::string transition;
  std::string amount;
  std::string time;
  // precon:behavior, the behavior's ID (precon's own exports).
  std::string behavior;
  bool has_name = false, has_amount = false, has_time = false, has_behavior = false;
  Location event_at;
  Location behavior_at;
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
    Location where;
  };
  std::vector<Event> trace;
  int trace_line = 0;
  // The first error, raised once expat has stopped.
  std::optional<InputError> error;

  State(std::string f, const LogReadOptions& o) : file(std::move(f)), options(o) {
    out.header.source = file;
  }

  // The fast path's line of the element being read (when it reads).
  std::function<int()> fast_line;

  [[nodiscard]] Location here() const {
    if (fast_line) return Location{file, fast_line(), 0};
    return Location{file, static_cast<int>(XML_GetCurrentLineNumber(parser)),
                    static_cast<int>(XML_GetCurrentColumnNumber(parser)) + 1};
  }

  void fail(const std::string& message, const Location& where) {
    fail(InputError(message, where));
  }
  void fail(const InputError& e) {
    if (!error) error.emplace(e);
    if (parser != nullptr) XML_StopParser(parser, XML_FALSE);
  }

  void start(const XML_Char* element, const XML_Char** attributes) {
    // Once stopped, expat may still end the element it was in.
    if (error) return;
    std::string_view local = local_name(element);
    Kind parent = stack.empty() ? Kind::other : stack.back();
    Kind kind = Kind::other;
    if (stack.empty()) {
      if (local != "log") {
        fail("expected an XES log: the root element must be <log>, got <" +
                 printable(local) + ">",
             here());
        return;
      }
      kind = Kind::log;
      saw_log = true;
    } else if (local == "trace" && parent == Kind::log) {
      kind = Kind::trace;
      trace.clear();
      trace_line = here().line;
    } else if (local == "event" && parent == Kind::trace) {
      kind = Kind::event;
      has_name = has_amount = has_time = has_behavior = false;
      transition.clear();
      // The fast path leaves errors to expat: no place needed there.
      event_at = fast_line ? Location{file, 0, 0} : here();
    } else if (local == "global" || (local == "event" && parent != Kind::trace)) {
      kind = Kind::global;  // defaults and stray events: not steps
    } else if (is_attribute_element(local)) {
      kind = Kind::attribute;
      if (parent == Kind::event || parent == Kind::log) attribute(parent, attributes);
    }
    stack.push_back(kind);
  }

  void attribute(Kind parent, const XML_Char** attributes) {
    std::string_view key, value;
    bool has_key = false, has_value = false;
    for (const XML_Char** a = attributes; *a != nullptr; a += 2) {
      std::string_view n = local_name(a[0]);
      if (n == "key") {
        key = a[1];
        has_key = true;
      } else if (n == "value") {
        value = a[1];
        has_value = true;
      }
    }
    if (!has_key) {
      fail("an XES attribute without 'key'", here());
      return;
    }
    if (parent == Kind::log) {
      if (key == "concept:name" && has_value) out.header.name = std::string(value);
      return;
    }
    if (key == "concept:name") {
      name.assign(value);
      has_name = has_value;
    } else if (key == "precon:behavior") {
      behavior.assign(value);  // no value: an empty ID, refused as one
      has_behavior = true;
      behavior_at = here();
    } else if (key == "lifecycle:transition") {
      assign_lower(transition, value);
    } else if (key == "time:timestamp" && options.sort_by_time) {
      time.assign(value);
      has_time = has_value;
    }
    if (!options.amount_key.empty() && key == options.amount_key) {
      amount.assign(value);
      has_amount = has_value;
    }
  }

  void end() {
    if (error || stack.empty()) return;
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
    if (!has_name) {
      fail(
          "an event without concept:name: expected <string key=\"concept:name\" "
          "value=\"...\"/> naming its activity",
          event_at);
      return;
    }
    Event event{};
    event.where = event_at;
    if (has_behavior) {
      // The ID is checked where it is written; so are the names it has.
      try {
        check_behavior_attribute(behavior);
      } catch (const InputError& e) {
        fail(e.message(), behavior_at);
        return;
      }
      event.where = behavior_at;
      event.has_behavior = true;
    }
    try {
      if (!options.amount_key.empty()) {
        if (!has_amount) {
          fail(InputError("an event without the amount attribute '" +
                              printable(options.amount_key) + "' (",
                          field_of(LogOption::amount_key), ")", event_at));
          return;
        }
        auto a = Amount::parse(amount);
        if (!a) {
          fail("attribute '" + printable(options.amount_key) +
                   "': expected an amount (2, 0.5 or 1/4), got '" + printable(amount) +
                   "'",
               event_at);
          return;
        }
        event.amount = *a;
      }
      if (options.sort_by_time) {
        event.name = name;
        if (has_behavior) event.behavior = behavior;
      } else {
        event.symbol =
            symbol_of(name, event.has_behavior, behavior, event.amount, event.where);
      }
    } catch (const InputError& e) {
      fail(e.message(), event.where);
      return;
    }
    if (options.sort_by_time) {
      if (!has_time) {
        fail(InputError("an event without time:timestamp, with ",
                        field_of(LogOption::sort_by_time), "", event_at));
        return;
      }
      auto t = detail::parse_iso8601(time);
      if (!t) {
        fail("time:timestamp: expected an ISO 8601 date-time, got '" + printable(time) +
                 "'",
             event_at);
        return;
      }
      event.time = *t;
    }
    trace.push_back(event);
  }

  std::uint32_t symbol_of(const std::string& activity, bool with_id,
                          const std::string& id, const Amount& done,
                          const Location& where) {
    return with_id ? builder.symbol(activity, id, done, where)
                   : builder.symbol(activity, done, where);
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
          e.symbol = symbol_of(e.name, e.has_behavior, e.behavior, e.amount, e.where);
      }
      for (const Event& e : trace) out.log.push(e.symbol);
      out.log.end_demonstration(trace_line);
    } catch (const InputError& e) {
      fail(e.message(),
           e.where().file.empty() ? Location{file, trace_line, 1} : e.where());
    }
  }

  static void on_start(void* self, const XML_Char* element, const XML_Char** attributes) {
    static_cast<State*>(self)->start(element, attributes);
  }
  static void on_end(void* self, const XML_Char* /*element*/) {
    static_cast<State*>(self)->end();
  }
  static void on_doctype(void* self, const XML_Char*, const XML_Char*, const XML_Char*,
                         int) {
    auto* state = static_cast<State*>(self);
    state->fail("a DOCTYPE in an XES file: XES has none, and precon reads no DTDs",
                state->here());
  }

  void parse(std::string_view chunk, bool last) {
    if (error) throw *error;
    if (XML_Parse(parser, chunk.data(), static_cast<int>(chunk.size()), last ? 1 : 0) ==
        XML_STATUS_ERROR) {
      if (error) throw *error;
      throw InputError(
          std::string("malformed XML: ") + XML_ErrorString(XML_GetErrorCode(parser)),
          Location{file, static_cast<int>(XML_GetErrorLineNumber(parser)),
                   static_cast<int>(XML_GetErrorColumnNumber(parser)) + 1});
    }
    if (error) throw *error;
  }
};

namespace {

// The fast path left the subset it reads: expat reads the text from the start.
struct LeftFastPath {};

bool is_name_start(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_' || c == ':';
}
bool is_name_char(char c) {
  return is_name_start(c) || (c >= '0' && c <= '9') || c == '.' || c == '-';
}
using detail::is_space;

// Whether `text` is UTF-8 (util/utf8.hpp) of characters XML allows beyond
// ASCII: not U+FFFE or U+FFFF (ASCII controls are checked where they occur).
bool valid_xml_utf8(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    if (static_cast<unsigned char>(text[i]) < 0x80) {
      ++i;
      continue;
    }
    detail::Utf8Char c = detail::decode_utf8(text, i);
    if (c.length == 0 || c.code == 0xFFFE || c.code == 0xFFFF) return false;
    i += c.length;
  }
  return true;
}

using detail::append_utf8;

bool allowed_char(std::uint32_t cp) {
  return cp == 0x9 || cp == 0xA || cp == 0xD || (cp >= 0x20 && cp <= 0xD7FF) ||
         (cp >= 0xE000 && cp <= 0xFFFD) || (cp >= 0x10000 && cp <= 0x10FFFF);
}

// XES as tools write it, read without expat (which reads about 150 MB/s):
// elements with attributes, whitespace between them, comments, an XML
// declaration of UTF-8. The same handlers see the same elements and
// attributes expat would give them. Anything else, a malformed text or an
// error of the log itself throws LeftFastPath: expat then reads the text
// from the start, and gives its own result or error (with its location).
class FastXes {
 public:
  explicit FastXes(XesReader::State& state) : state_(state) {
    state_.fast_line = [this] { return line(); };
  }

  void feed(std::string_view chunk) {
    buffer_.append(chunk);
    process(false);
    // Keep only what is not read yet (an element cut by the chunk's end).
    consumed_base_ += pos_;
    count_lines_to(pos_);
    buffer_.erase(0, pos_);
    counted_ -= pos_;
    pos_ = 0;
  }

  void finish() {
    process(true);
    if (pos_ != buffer_.size() || !open_.empty() || !root_seen_) throw LeftFastPath{};
  }

 private:
  enum class Step { done, more, bail };

  void count_lines_to(std::size_t end) {
    if (end <= counted_) return;
    line_ += static_cast<int>(
        std::count(buffer_.begin() + static_cast<std::ptrdiff_t>(counted_),
                   buffer_.begin() + static_cast<std::ptrdiff_t>(end), '\n'));
    counted_ = end;
  }
  int line() {
    count_lines_to(tag_start_);
    return line_;
  }

  void process(bool last) {
    while (true) {
      while (pos_ < buffer_.size() && is_space(buffer_[pos_])) ++pos_;
      if (pos_ >= buffer_.size()) return;
      if (buffer_[pos_] != '<') {
        // A byte-order mark, only first.
        constexpr std::string_view kBom = "\xEF\xBB\xBF";
        if (consumed_base_ + pos_ == 0 && !bom_) {
          std::string_view head = std::string_view(buffer_).substr(0, 3);
          if (head == kBom) {
            pos_ = 3;
            bom_ = true;
            continue;
          }
          if (!last && head.size() < 3 && kBom.starts_with(head)) return;
        }
        throw LeftFastPath{};  // text content: not XES
      }
      tag_start_ = pos_;
      Step step = markup();
      if (step == Step::bail || (step == Step::more && last)) throw LeftFastPath{};
      if (step == Step::more) {
        pos_ = tag_start_;
        return;
      }
      if (state_.error) throw LeftFastPath{};
    }
  }

  Step markup() {
    std::string_view b = buffer_;
    std::size_t p = pos_;
    if (p + 1 >= b.size()) return Step::more;
    char c = b[p + 1];
    if (c == '?') {
      std::size_t end = b.find("?>", p + 2);
      if (end == std::string_view::npos) return Step::more;
      std::string_view decl = b.substr(p, end + 2 - p);
      // Only the declaration, first, of UTF-8, written as XML says.
      if (consumed_base_ + p != (bom_ ? 3u : 0u) || !plain_declaration(decl))
        return Step::bail;
      pos_ = end + 2;
      return Step::done;
    }
    if (c == '!') {
      if (b.size() - p < 4) return Step::more;
      if (b.compare(p, 4, "<!--") != 0) return Step::bail;
      std::size_t end = b.find("--", p + 4);
      if (end == std::string_view::npos) return Step::more;
      if (end + 2 >= b.size()) return Step::more;
      if (b[end + 2] != '>') return Step::bail;  // "--" inside a comment
      std::string_view body = b.substr(p + 4, end - p - 4);
      for (char d : body)
        if (static_cast<unsigned char>(d) < 0x20 && !is_space(d)) return Step::bail;
      if (!valid_xml_utf8(body)) return Step::bail;
      pos_ = end + 3;
      return Step::done;
    }
    if (c == '/') return end_tag();
    return start_tag();
  }

  // Whether `decl` is `<?xml version="1.0"` with at most `encoding` UTF-8 and
  // `standalone` after it, in that order, as XML's grammar writes them (any
  // other declaration, well-formed or not, is expat's).
  static bool plain_declaration(std::string_view decl) {
    std::size_t p = 5;  // after "<?xml"
    if (!decl.starts_with("<?xml")) return false;
    auto spaces = [&] {
      std::size_t start = p;
      while (p < decl.size() && is_space(decl[p])) ++p;
      return p > start;
    };
    // ` name = "value"`, the value returned; nullopt if not so.
    auto pair = [&](std::string_view name) -> std::optional<std::string> {
      std::size_t back = p;
      if (!spaces() || decl.substr(p, name.size()) != name) {
        p = back;
        return std::nullopt;
      }
      p += name.size();
      spaces();
      if (p >= decl.size() || decl[p] != '=') return std::nullopt;
      ++p;
      spaces();
      if (p >= decl.size() || (decl[p] != '"' && decl[p] != '\'')) return std::nullopt;
      char quote = decl[p++];
      std::size_t close = decl.find(quote, p);
      if (close == std::string_view::npos) return std::nullopt;
      std::string value(decl.substr(p, close - p));
      p = close + 1;
      return value;
    };
    if (pair("version") != std::optional<std::string>("1.0")) return false;
    std::size_t back = p;
    if (auto encoding = pair("encoding")) {
      for (char& d : *encoding)
        if (d >= 'A' && d <= 'Z') d = static_cast<char>(d - 'A' + 'a');
      if (*encoding != "utf-8") return false;
    } else if (p != back) {
      return false;
    }
    back = p;
    if (auto standalone = pair("standalone")) {
      if (*standalone != "yes" && *standalone != "no") return false;
    } else if (p != back) {
      return false;
    }
    spaces();
    return decl.substr(p) == "?>";
  }

  // A name at p (ASCII only; anything else goes to expat).
  static std::size_t name_end(std::string_view b, std::size_t p) {
    if (p >= b.size() || !is_name_start(b[p])) return std::string_view::npos;
    while (p < b.size() && is_name_char(b[p])) ++p;
    return p;
  }

  Step end_tag() {
    std::string_view b = buffer_;
    std::size_t p = pos_ + 2;
    std::size_t e = name_end(b, p);
    if (p >= b.size()) return Step::more;
    if (e == std::string_view::npos) return Step::bail;
    if (e >= b.size()) return Step::more;
    std::size_t q = e;
    while (q < b.size() && is_space(b[q])) ++q;
    if (q >= b.size()) return Step::more;
    if (b[q] != '>' || open_.empty() || open_.back() != b.substr(p, e - p))
      return Step::bail;
    pos_ = q + 1;
    open_.pop_back();
    if (open_.empty()) root_closed_ = true;
    XesReader::State::on_end(&state_, nullptr);
    return Step::done;
  }

  Step start_tag() {
    std::string_view b = buffer_;
    std::size_t p = pos_ + 1;
    if (p >= b.size()) return Step::more;
    std::size_t e = name_end(b, p);
    if (e == std::string_view::npos) return Step::bail;
    if (e >= b.size()) return Step::more;
    if (root_closed_ || (open_.empty() && root_seen_)) return Step::bail;
    name_.assign(b.substr(p, e - p));
    std::size_t count = 0;
    bool self_closing = false;
    p = e;
    while (true) {
      bool spaced = false;
      while (p < b.size() && is_space(b[p])) {
        ++p;
        spaced = true;
      }
      if (p >= b.size()) return Step::more;
      if (b[p] == '>') {
        ++p;
        break;
      }
      if (b[p] == '/') {
        if (p + 1 >= b.size()) return Step::more;
        if (b[p + 1] != '>') return Step::bail;
        p += 2;
        self_closing = true;
        break;
      }
      if (!spaced) return Step::bail;
      std::size_t ne = name_end(b, p);
      if (ne == std::string_view::npos) return Step::bail;
      if (ne >= b.size()) return Step::more;
      if (count == names_.size()) {
        names_.emplace_back();
        values_.emplace_back();
      }
      names_[count].assign(b.substr(p, ne - p));
      for (std::size_t k = 0; k < count; ++k)
        if (names_[k] == names_[count]) return Step::bail;  // expat: duplicate attribute
      p = ne;
      while (p < b.size() && is_space(b[p])) ++p;
      if (p >= b.size()) return Step::more;
      if (b[p] != '=') return Step::bail;
      ++p;
      while (p < b.size() && is_space(b[p])) ++p;
      if (p >= b.size()) return Step::more;
      char quote = b[p];
      if (quote != '"' && quote != '\'') return Step::bail;
      ++p;
      std::string& value = values_[count];
      value.clear();
      bool wide = false;
      while (true) {
        if (p >= b.size()) return Step::more;
        char v = b[p];
        if (v == quote) {
          ++p;
          break;
        }
        auto u = static_cast<unsigned char>(v);
        if (v == '<' || u < 0x20) return Step::bail;  // literal tabs and newlines too
        if (v != '&') {
          // The plain run up to the next quote, reference or odd byte at once.
          std::size_t run = p;
          while (run < b.size()) {
            auto r = static_cast<unsigned char>(b[run]);
            if (r == static_cast<unsigned char>(quote) || r == '&' || r == '<' ||
                r < 0x20)
              break;
            wide |= r >= 0x80;
            ++run;
          }
          value.append(b.data() + p, run - p);
          p = run;
          continue;
        }
        std::size_t semi = b.find(';', p);
        if (semi == std::string_view::npos)
          return b.size() - p > 12 ? Step::bail : Step::more;
        std::string_view ref = b.substr(p + 1, semi - p - 1);
        if (ref == "amp")
          value += '&';
        else if (ref == "lt")
          value += '<';
        else if (ref == "gt")
          value += '>';
        else if (ref == "quot")
          value += '"';
        else if (ref == "apos")
          value += '\'';
        else if (ref.size() >= 2 && ref.size() <= 8 && ref[0] == '#') {
          std::uint32_t cp = 0;
          bool hex = ref[1] == 'x';
          std::string_view digits = ref.substr(hex ? 2 : 1);
          if (digits.empty()) return Step::bail;
          for (char d : digits) {
            int x = d >= '0' && d <= '9'          ? d - '0'
                    : hex && d >= 'a' && d <= 'f' ? d - 'a' + 10
                    : hex && d >= 'A' && d <= 'F' ? d - 'A' + 10
                                                  : -1;
            if (x < 0) return Step::bail;
            cp = cp * (hex ? 16 : 10) + static_cast<std::uint32_t>(x);
          }
          if (!allowed_char(cp)) return Step::bail;
          append_utf8(value, cp);
        } else {
          return Step::bail;
        }
        p = semi + 1;
      }
      if (wide && !valid_xml_utf8(value)) return Step::bail;
      ++count;
    }
    pointers_.clear();
    for (std::size_t k = 0; k < count; ++k) {
      pointers_.push_back(names_[k].c_str());
      pointers_.push_back(values_[k].c_str());
    }
    pointers_.push_back(nullptr);
    root_seen_ = true;
    XesReader::State::on_start(&state_, name_.c_str(), pointers_.data());
    if (self_closing) {
      if (!state_.error) XesReader::State::on_end(&state_, nullptr);
      if (open_.empty()) root_closed_ = true;
    } else {
      open_.push_back(name_);
    }
    pos_ = p;
    return Step::done;
  }

  XesReader::State& state_;
  std::string buffer_;
  std::size_t pos_ = 0;
  std::size_t tag_start_ = 0;
  std::size_t counted_ = 0;
  std::uint64_t consumed_base_ = 0;
  int line_ = 1;
  bool bom_ = false;
  bool root_seen_ = false;
  bool root_closed_ = false;
  std::vector<std::string> open_;
  std::string name_;
  std::vector<std::string> names_;
  std::vector<std::string> values_;
  std::vector<const XML_Char*> pointers_;
};

}  // namespace

XesReader::XesReader(std::string file, const LogReadOptions& options)
    : state_(std::make_unique<State>(std::move(file), options)) {
  state_->parser = XML_ParserCreate(nullptr);
  if (state_->parser == nullptr) throw SystemError(state_->file, "cannot parse", ENOMEM);
  XML_SetUserData(state_->parser, state_.get());
  XML_SetElementHandler(state_->parser, &State::on_start, &State::on_end);
  XML_SetStartDoctypeDeclHandler(state_->parser, &State::on_doctype);
}

XesReader::~XesReader() { XML_ParserFree(state_->parser); }

void XesReader::feed(std::string_view chunk) {
  // XML_Parse takes an int length.
  while (!chunk.empty()) {
    std::size_t n = std::min(chunk.size(), std::size_t{1} << 30);
    state_->parse(chunk.substr(0, n), false);
    chunk.remove_prefix(n);
  }
}

LoggedTask XesReader::finish() {
  state_->parse({}, true);
  if (!state_->saw_log)
    throw InputError("empty XES file: expected a <log> element",
                     Location{state_->file, 1, 1});
  if (state_->out.log.demonstration_count() == 0) {
    throw InputError(
        "no demonstrations: expected <trace> elements with <event>s whose lifecycle is "
        "'" +
            std::string(lifecycle_name(state_->options.lifecycle)) + "' (",
        field_of(LogOption::lifecycle), ")", Location{state_->file, 0, 0});
  }
  return std::move(state_->out);
}

namespace {

// The log read by the fast path from chunks `read` gives (false at the end),
// or nullopt when the text leaves it (then expat must read it).
std::optional<LoggedTask> read_fast(const std::string& file,
                                    const LogReadOptions& options,
                                    const std::function<bool(Decoder&)>& read) {
  XesReader::State state(file, options);
  FastXes fast(state);
  try {
    Decoder decoder(file, [&](std::string_view chunk) { fast.feed(chunk); });
    while (read(decoder)) {
    }
    decoder.finish();
    fast.finish();
  } catch (const LeftFastPath&) {
    return std::nullopt;
  } catch (const InputError&) {
    return std::nullopt;  // gzip or size errors: expat's path gives them too
  }
  if (state.error || !state.saw_log || state.out.log.demonstration_count() == 0)
    return std::nullopt;
  return std::move(state.out);
}

}  // namespace

LoggedTask parse_xes(std::string_view text, const std::string& file,
                     const LogReadOptions& options) {
  {
    std::string_view rest = text;
    auto fast = read_fast(file, options, [&](Decoder& decoder) {
      if (rest.empty()) return false;
      std::size_t n = std::min(rest.size(), kChunk);
      decoder.feed(rest.substr(0, n));
      rest.remove_prefix(n);
      return true;
    });
    if (fast) return std::move(*fast);
  }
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
  bool regular = false;
  if (::fstat(fd, &info) == 0) {
    if (S_ISDIR(info.st_mode))
      throw InputError(name + " is a directory; expected a file");
    regular = S_ISREG(info.st_mode);
  }
  std::vector<char> buffer(kChunk);
  auto read_chunk = [&](Decoder& decoder) {
    while (true) {
      ssize_t n = ::read(fd, buffer.data(), buffer.size());
      if (n < 0) {
        if (errno == EINTR) continue;
        throw SystemError(name, "cannot read", errno);
      }
      if (n == 0) return false;
      decoder.feed(std::string_view(buffer.data(), static_cast<std::size_t>(n)));
      return true;
    }
  };
  // A regular file can be read again: the fast path first, and expat from
  // the start if it must. Anything else is read once, by expat.
  if (regular) {
    if (auto fast = read_fast(name, options, read_chunk)) return std::move(*fast);
    if (::lseek(fd, 0, SEEK_SET) != 0) throw SystemError(name, "cannot read", errno);
  }
  XesReader reader(name, options);
  Decoder decoder(name, [&](std::string_view chunk) { reader.feed(chunk); });
  while (read_chunk(decoder)) {
  }
  decoder.finish();
  return reader.finish();
}

}  // namespace precon
