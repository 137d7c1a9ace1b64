// The output of `precon check` (docs/constraints.md): a CheckReport as JSON
// and in words.
#include "present/check_output.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "formats/json/json.hpp"
#include "formats/json/json_reader.hpp"
#include "precon/util/error.hpp"
#include "util/choice.hpp"
#include "util/strings.hpp"

namespace precon {

namespace {

// The forms both JSON sinks build from their primitives (open, element,
// string, integer, number, null, close): one definition, so the text and the
// value of a report cannot differ in how a list, an optional count or an
// amount is written.
template <class Sink>
class JsonForms {
 public:
  void strings(const std::vector<std::string>& values) {
    Sink& sink = self();
    sink.open('[');
    for (const auto& v : values) {
      sink.element();
      sink.string(v);
    }
    sink.close(']');
  }
  void optional(const std::optional<std::size_t>& value) {
    if (value) {
      self().integer(*value);
    } else {
      self().null();
    }
  }
  // amount_json's forms: an integer, a decimal number, else "1/3".
  void amount(const Amount& a) {
    if (a.is_integer()) {
      self().integer(a.num());
    } else if (a.is_decimal()) {
      self().number(a.to_double());
    } else {
      self().string(a.to_string());
    }
  }

 private:
  Sink& self() { return static_cast<Sink&>(*this); }
};

// nlohmann's shortest round-trip form of a finite `value`, remembered for
// the last values by their bits: a report of many sequences writes the same
// few hundred strengths hundreds of thousands of times, and each was a
// grisu2.
std::string_view number_text(double value) {
  struct Entry {
    std::uint64_t bits = 0;
    std::size_t size = 0;  // 0: nothing remembered
    std::array<char, 32> text{};
  };
  thread_local std::array<Entry, 256> memo{};
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  Entry& entry = memo[(bits * 0x9E3779B97F4A7C15ULL) >> 56];
  if (entry.size == 0 || entry.bits != bits) {
    char* end = nlohmann::detail::to_chars(entry.text.data(),
                                           entry.text.data() + entry.text.size(), value);
    entry.size = static_cast<std::size_t>(end - entry.text.data());
    entry.bits = bits;
  }
  return {entry.text.data(), entry.size};
}

// A JSON writer that writes what nlohmann's dump(2) writes for the same
// value: objects' keys are given in its (sorted) order, strings escaped as
// it escapes them, numbers as it prints them. It writes through a cursor
// into `out`, grown ahead in large steps and cut to what was written by
// finish(): a report is some forty short pieces, and an append each (a
// capacity check, a size update, often a strlen) was most of the cost.
class JsonWriter : public JsonForms<JsonWriter> {
 public:
  // The value starts `depth` levels deep (see append_check_json).
  JsonWriter(std::string& out, std::size_t depth)
      : out_(out), size_(out.size()), depth_(depth) {}

  // '{' (or '['): the members follow at one more indent.
  void open(char bracket) {
    *room(1) = bracket;
    ++depth_;
    first_ = true;
  }
  // '}' (or ']'): "{}" when it had no members, else on a line of its own.
  void close(char bracket) {
    --depth_;
    if (first_) {
      *room(1) = bracket;
    } else {
      std::size_t spaces = 2 * depth_;
      char* at = room(spaces + 2);
      *at++ = '\n';
      std::memset(at, ' ', spaces);
      at[spaces] = bracket;
    }
    first_ = false;
  }
  // Before a member of an object: its key, which needs no escape.
  template <std::size_t N>
  void key(const char (&name)[N]) {
    char* at = separator(N - 1 + 4);
    *at++ = '"';
    std::memcpy(at, name, N - 1);
    at += N - 1;
    std::memcpy(at, "\": ", 3);
  }
  // Before an element of an array.
  void element() { (void)separator(0); }
  void null() { write("null"); }
  void boolean(bool value) {
    if (value) {
      write("true");
    } else {
      write("false");
    }
  }
  template <typename Integer>
  void integer(Integer value) {
    char* at = room(24);  // any 64-bit integer
    char* end = std::to_chars(at, at + 24, value).ptr;
    size_ -= static_cast<std::size_t>(at + 24 - end);
  }
  // nlohmann's own shortest round-trip form (serializer::dump_float).
  void number(double value) {
    if (!std::isfinite(value)) {
      write("null");
      return;
    }
    write(number_text(value));
  }
  void string(std::string_view value) {
    // Text nlohmann writes unchanged (UTF-8 without a control byte, quote
    // or backslash) is copied; anything else is dumped by nlohmann itself,
    // which escapes it and rejects invalid UTF-8 as check_json(...).dump(2)
    // does.
    if (!detail::json_as_is(value)) {
      write(nlohmann::json(std::string(value)).dump());
      return;
    }
    char* at = room(value.size() + 2);
    *at++ = '"';
    std::memcpy(at, value.data(), value.size());
    at[value.size()] = '"';
  }
  // Cuts `out` to what was written.
  void finish() { out_.resize(size_); }

 private:
  // `n` bytes to write at the end: where they go.
  char* room(std::size_t n) {
    // Zeros then written over: a few hundred bytes more than the piece,
    // so that a report takes one or two of these (the string's capacity
    // still grows by doubling).
    if (size_ + n > out_.size()) out_.resize(size_ + n + kAhead);
    char* at = out_.data() + size_;
    size_ += n;
    return at;
  }
  void write(std::string_view text) {
    std::memcpy(room(text.size()), text.data(), text.size());
  }

  // ",\n" (or "\n" first) and the indent, with room for `more` bytes after
  // them: where those go.
  char* separator(std::size_t more) {
    std::size_t comma = first_ ? 0 : 1;
    first_ = false;
    std::size_t spaces = 2 * depth_;
    char* at = room(comma + 1 + spaces + more);
    if (comma != 0) *at++ = ',';
    *at++ = '\n';
    std::memset(at, ' ', spaces);
    return at + spaces;
  }

  static constexpr std::size_t kAhead = 1024;

  std::string& out_;
  std::size_t size_;  // what was written: out_ beyond it is room
  std::size_t depth_ = 0;
  bool first_ = true;  // nothing written yet in the open object or array
};

// The same calls, building the JSON value itself: what check_json gives
// (serve's replies and Python's dicts embed it) without writing text to
// parse back. Numbers and strings are held as nlohmann's parse of the text
// writer's output would hold them, so both sinks give the same value.
class JsonValueWriter : public JsonForms<JsonValueWriter> {
 public:
  void open(char bracket) {
    stack_.push_back(
        &place(bracket == '{' ? nlohmann::json::object() : nlohmann::json::array()));
  }
  void close(char /*bracket*/) { stack_.pop_back(); }
  template <std::size_t N>
  void key(const char (&name)[N]) {
    key_ = name;
  }
  void element() {}
  void null() { place(nullptr); }
  void boolean(bool value) { place(value); }
  template <typename Integer>
  void integer(Integer value) {
    // A parsed non-negative integer is unsigned, a negative one signed.
    if constexpr (std::is_unsigned_v<Integer>) {
      place(static_cast<std::uint64_t>(value));
    } else if (value >= 0) {
      place(static_cast<std::uint64_t>(value));
    } else {
      place(static_cast<std::int64_t>(value));
    }
  }
  void number(double value) {
    if (std::isfinite(value)) {
      place(value);
    } else {
      null();
    }
  }
  void string(std::string_view value) {
    // Dumped once when it is not plain: text that is not UTF-8 throws here,
    // as it does in the text writer, not later in whoever dumps the value.
    if (!detail::json_as_is(value)) (void)nlohmann::json(std::string(value)).dump();
    place(std::string(value));
  }
  [[nodiscard]] nlohmann::json take() { return std::move(root_); }

 private:
  // The value as the next member (under the last key) or element of the
  // innermost open object or array, or as the root: where it now is.
  nlohmann::json& place(nlohmann::json value) {
    if (stack_.empty()) {
      root_ = std::move(value);
      return root_;
    }
    nlohmann::json& into = *stack_.back();
    if (into.is_object()) return into[key_] = std::move(value);
    into.push_back(std::move(value));
    return into.back();
  }

  nlohmann::json root_;
  // The open objects and arrays, innermost last: only the innermost grows,
  // so the pointers to the outer ones stay valid.
  std::vector<nlohmann::json*> stack_;
  const char* key_ = "";
};

// The one description of a report's JSON (docs/constraints.md), into either
// writer: the text of check --file, or check_json's value.
template <typename Writer>
void describe_check_json(Writer& w, const CheckReport& r, std::optional<std::size_t> line,
                         const LoggedCase* logged = nullptr) {
  // The keys in nlohmann's order (std::map: byte order).
  w.open('{');
  // "case", of an event log's sequence: between "broken" and "complete".
  auto case_name = [&] {
    if (logged == nullptr || logged->name.empty()) return;
    w.key("case");
    w.string(logged->name);
  };
  if (const auto* found = std::get_if<ImitateFindings>(&r.findings)) {
    case_name();
    w.key("complete");
    w.boolean(r.complete);
    w.key("consistent");
    w.boolean(r.consistent);
    w.key("demonstrations");
    w.open('{');
    w.key("count");
    w.integer(found->demonstrations);
    w.key("first");
    w.open('[');
    for (std::size_t d : found->first_demonstrations) {
      w.element();
      w.integer(d);
    }
    w.close(']');
    w.close('}');
    w.key("first_error");
    w.optional(r.first_error);
    w.key("followed");
    w.integer(found->followed);
    w.key("leaves");
    if (found->leaves.empty()) {
      w.null();
    } else {
      w.string(found->leaves);
    }
  } else {
    const GeneralizeFindings& g = r.generalize();
    w.key("amounts");
    w.open('[');
    for (const auto& a : g.amounts) {
      w.element();
      w.open('{');
      w.key("actual");
      w.amount(a.actual);
      w.key("behavior");
      w.string(a.behavior);
      w.key("instance");
      w.string(a.instance);
      w.key("name");
      w.string(a.name);
      w.key("pending");
      w.boolean(a.pending);
      w.key("step");
      w.integer(a.step);
      w.key("target");
      w.amount(a.target);
      w.close('}');
    }
    w.close(']');
    w.key("broken");
    w.open('[');
    for (const auto& b : g.broken) {
      w.element();
      w.open('{');
      w.key("constraint");
      w.string(b.constraint);
      w.key("kind");
      w.string(to_string(b.kind));
      w.key("message");
      w.string(b.message);
      w.key("step");
      w.integer(b.step);
      w.key("strength");
      w.number(rounded_strength(b.strength));
      w.close('}');
    }
    w.close(']');
    case_name();
    w.key("complete");
    w.boolean(r.complete);
    w.key("consistent");
    w.boolean(r.consistent);
    w.key("extra");
    w.open('[');
    for (const auto& [what, step] : g.extra) {
      w.element();
      w.open('{');
      w.key("instance");
      w.string(what);
      w.key("step");
      w.integer(step);
      w.close('}');
    }
    w.close(']');
    w.key("first_error");
    w.optional(r.first_error);
  }
  if (line) {
    w.key("line");
    w.integer(*line);
  }
  if (r.mode() != Mode::imitate) {
    w.key("missing");
    w.strings(r.generalize().missing);
  }
  w.key("mode");
  w.string(to_string(r.mode()));
  w.key("notes");
  w.strings(r.notes);
  w.key("ok");
  w.boolean(r.consistent && r.complete);
  if (!r.parameters.empty()) {
    w.key("parameters");
    w.strings(r.parameters);
  }
  w.key("steps");
  w.integer(r.steps);
  if (logged != nullptr && logged->trace != 0) {
    w.key("trace");
    w.integer(logged->trace);
  }
  w.close('}');
}

void write_check_json(std::string& out, const CheckReport& r,
                      std::optional<std::size_t> line, std::size_t depth,
                      const LoggedCase* logged) {
  JsonWriter w(out, depth);
  describe_check_json(w, r, line, logged);
  w.finish();
}

}  // namespace

nlohmann::json check_json(const CheckReport& report) {
  JsonValueWriter w;
  describe_check_json(w, report, std::nullopt);
  return w.take();
}

void append_check_json(std::string& out, const CheckReport& r,
                       std::optional<std::size_t> line, std::size_t depth) {
  append_check_json(out, r, line, depth, nullptr);
}

void append_check_json(std::string& out, const CheckReport& r,
                       std::optional<std::size_t> line, std::size_t depth,
                       const LoggedCase* logged) {
  std::size_t before = out.size();
  try {
    write_check_json(out, r, line, depth, logged);
  } catch (...) {
    out.resize(before);  // not the room written ahead (invalid UTF-8 throws)
    throw;
  }
}

std::string check_text(const CheckReport& r) {
  std::string out;
  append_check_text(out, r);
  return out;
}

namespace {
void append_generalize_findings(std::string& out, const GeneralizeFindings& r,
                                bool consistent);
}  // namespace

void append_check_text(std::string& out, const CheckReport& r) {
  // Appended to one string, piece by piece (check --file writes one of
  // these per line).
  std::string_view verdict = !r.consistent ? "inconsistent"
                             : r.complete  ? "consistent and complete"
                                           : "consistent so far (a prefix: not complete)";
  out += to_string(r.mode());
  out += " check of ";
  append_decimal(out, r.steps);
  out += r.steps == 1 ? " step: " : " steps: ";
  out += verdict;
  out += '\n';
  if (r.first_error) {
    out += "first error at step ";
    append_decimal(out, *r.first_error);
    out += '\n';
  }
  if (const auto* found = std::get_if<ImitateFindings>(&r.findings)) {
    // "follows demonstrations 1, 2, 4 for 5 steps"; past the first few,
    // "follows demonstrations 1, 3, 6, 7, 9 and 41867 more for 5 steps".
    out += "follows ";
    out += plural(found->demonstrations, "demonstration");
    out += ' ';
    if (found->demonstrations == 0) {
      out += "none";
    } else {
      for (std::size_t i = 0; i < found->first_demonstrations.size(); ++i) {
        if (i != 0) out += ", ";
        append_decimal(out, found->first_demonstrations[i]);
      }
      if (found->demonstrations > found->first_demonstrations.size()) {
        out += " and ";
        append_decimal(out, found->demonstrations - found->first_demonstrations.size());
        out += " more";
      }
    }
    out += " for ";
    append_decimal(out, found->followed);
    out += found->followed == 1 ? " step\n" : " steps\n";
    if (!found->leaves.empty()) {
      out += "leaves them at ";
      out += found->leaves;
      out += '\n';
    }
  } else {
    append_generalize_findings(out, r.generalize(), r.consistent);
  }
  for (const auto& p : r.parameters) {
    out += "broken: ";
    out += p;
    out += '\n';
  }
  for (const auto& n : r.notes) {
    out += "note: ";
    out += n;
    out += '\n';
  }
}

namespace {

void append_generalize_findings(std::string& out, const GeneralizeFindings& r,
                                bool consistent) {
  for (const auto& b : r.broken) {
    out += "broken: ";
    out += b.constraint;
    out += " at step ";
    append_decimal(out, b.step);
    out += ": ";
    out += b.message;
    out += '\n';
  }
  for (const auto& [what, step] : r.extra) {
    out += "extra: ";
    out += what;
    out += " at step ";
    append_decimal(out, step);
    out += '\n';
  }
  for (const auto& a : r.amounts) {
    out += "amount: ";
    out += a.instance;
    if (a.instance != a.behavior) {
      out += " (";
      out += a.behavior;
      out += ')';
    }
    out += " is ";
    out += a.actual.to_string();
    out += ", target ";
    out += a.target.to_string();
    out += " (step ";
    append_decimal(out, a.step);
    out += ')';
    if (a.pending) out += ", may still be in progress";
    out += '\n';
  }
  if (!r.missing.empty()) {
    out += consistent ? "still to do:" : "missing:";
    // An object left out of "every ..." is a sentence with a colon of its
    // own ("b was left out: Put is done for every toy"): "; " sets it apart
    // from its neighbours; instances and choices stay a list of words.
    auto sentence = [](const std::string& m) {
      return m.find(": ") != std::string::npos;
    };
    for (std::size_t i = 0; i < r.missing.size(); ++i) {
      const bool apart = i > 0 && (sentence(r.missing[i]) || sentence(r.missing[i - 1]));
      out += apart ? "; " : " ";
      out += r.missing[i];
    }
    out += '\n';
  }
}

}  // namespace

std::string_view check_format_name(CheckFormat format) {
  switch (format) {
    case CheckFormat::text:
      return "text";
    case CheckFormat::json:
      return "json";
  }
  throw InternalError("unknown check format");
}

const std::vector<std::string>& check_format_names() {
  static const std::vector<std::string> names{
      std::string(check_format_name(CheckFormat::text)),
      std::string(check_format_name(CheckFormat::json))};
  return names;
}

std::optional<CheckFormat> parse_check_format(std::string_view name) {
  for (CheckFormat f : {CheckFormat::text, CheckFormat::json})
    if (check_format_name(f) == name) return f;
  return std::nullopt;
}

CheckFormat check_format_from_name(std::string_view name) {
  return parse_choice(name, "format", check_format_names(), parse_check_format);
}

}  // namespace precon
