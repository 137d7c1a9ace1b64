#include "formats/task_file/yaml_checks.hpp"

#include <yaml-cpp/anchor.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "precon/util/error.hpp"
#include "util/strings.hpp"

namespace precon::detail {

namespace {

// The size of a node as a reader walking it sees it: aliases counted as
// copies of what they name. Saturates instead of wrapping: nested aliases
// grow it exponentially.
struct Extent {
  std::size_t nodes = 0;
  std::size_t bytes = 0;

  void add(const Extent& other) {
    constexpr std::size_t kMax = std::numeric_limits<std::size_t>::max();
    nodes = other.nodes > kMax - nodes ? kMax : nodes + other.nodes;
    bytes = other.bytes > kMax - bytes ? kMax : bytes + other.bytes;
  }
};

class StructureCheck : public YAML::EventHandler {
 public:
  StructureCheck(const std::string& file, std::size_t text_bytes)
      : file_(file), max_bytes_(kMaxAliasBytes + text_bytes) {}

  void OnDocumentStart(const YAML::Mark& /*mark*/) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    leaf(mark, anchor, Extent{1, 0}, nullptr);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    auto it = anchors_.find(anchor);
    Extent extent = it == anchors_.end() ? Extent{1, 0} : it->second;
    // What the alias adds beyond the one node it is in the text.
    aliased_.add(extent);
    if (aliased_.nodes > kMaxAliasNodes + literal_nodes_ || aliased_.bytes > max_bytes_) {
      fail(mark, "YAML aliases expand to more than " + std::to_string(kMaxAliasNodes) +
                     " nodes or " + std::to_string(kMaxAliasBytes >> 20) +
                     " MiB beyond the file itself; write the content out instead of "
                     "repeating it with aliases");
    }
    key_or_value(mark, nullptr);
    add_to_parent(extent);
  }
  void OnScalar(const YAML::Mark& mark, const std::string& /*tag*/, YAML::anchor_t anchor,
                const std::string& value) override {
    leaf(mark, anchor, Extent{1, value.size()}, &value);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string& /*tag*/,
                       YAML::anchor_t anchor,
                       YAML::EmitterStyle::value /*style*/) override {
    open(mark, anchor, false);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string& /*tag*/,
                  YAML::anchor_t anchor, YAML::EmitterStyle::value /*style*/) override {
    open(mark, anchor, true);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Open {
    YAML::anchor_t anchor = 0;
    bool is_map = false;
    std::size_t children = 0;
    Extent extent{1, 0};
    std::set<std::string> keys;
    std::string last_key;  // of a mapping: its latest scalar key
  };

  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& message) const {
    throw InputError(message, Location{file_, mark.line + 1, mark.column + 1});
  }

  // A mapping's children alternate key, value: a scalar key seen before in
  // the same mapping is an error (yaml-cpp keeps one of them silently).
  void key_or_value(const YAML::Mark& mark, const std::string* scalar) {
    if (open_.empty()) return;
    Open& top = open_.back();
    bool is_key = top.is_map && top.children % 2 == 0;
    ++top.children;
    if (is_key && scalar != nullptr && !top.keys.insert(*scalar).second) {
      // The catalogue's own words for its keys, the behavior IDs.
      if (open_.size() == 2 && open_.front().last_key == "behaviors")
        fail(mark, "behavior '" + printable(*scalar) + "' is declared twice");
      fail(mark, "duplicate key '" + printable(*scalar) + "' in this mapping");
    }
    if (is_key) top.last_key = scalar != nullptr ? *scalar : std::string();
  }

  void add_to_parent(const Extent& extent) {
    if (!open_.empty()) open_.back().extent.add(extent);
  }

  void leaf(const YAML::Mark& mark, YAML::anchor_t anchor, const Extent& extent,
            const std::string* scalar) {
    ++literal_nodes_;
    key_or_value(mark, scalar);
    if (anchor != 0) anchors_[anchor] = extent;
    add_to_parent(extent);
  }

  void open(const YAML::Mark& mark, YAML::anchor_t anchor, bool is_map) {
    ++literal_nodes_;
    key_or_value(mark, nullptr);
    open_.push_back(Open{anchor, is_map, 0, Extent{1, 0}, {}, {}});
  }

  void close() {
    Open done = std::move(open_.back());
    open_.pop_back();
    if (done.anchor != 0) anchors_[done.anchor] = done.extent;
    add_to_parent(done.extent);
  }

  const std::string& file_;
  std::size_t max_bytes_;
  std::size_t literal_nodes_ = 0;
  Extent aliased_;
  std::map<YAML::anchor_t, Extent> anchors_;
  std::vector<Open> open_;
};

}  // namespace

void check_yaml_structure(std::string_view text, const std::string& file) {
  std::istringstream in{std::string(text)};
  try {
    YAML::Parser parser(in);
    StructureCheck check(file, text.size());
    if (!parser.HandleNextDocument(check)) return;
    // A second document would be ignored by the reader without a word.
    struct Start : YAML::EventHandler {
      std::optional<YAML::Mark> at;
      void OnDocumentStart(const YAML::Mark& mark) override {
        if (!at) at = mark;
      }
      void OnDocumentEnd() override {}
      void OnNull(const YAML::Mark& mark, YAML::anchor_t) override {
        OnDocumentStart(mark);
      }
      void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
        OnDocumentStart(mark);
      }
      void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                    const std::string&) override {
        OnDocumentStart(mark);
      }
      void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                           YAML::EmitterStyle::value) override {
        OnDocumentStart(mark);
      }
      void OnSequenceEnd() override {}
      void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                      YAML::EmitterStyle::value) override {
        OnDocumentStart(mark);
      }
      void OnMapEnd() override {}
    };
    Start second;
    if (parser.HandleNextDocument(second)) {
      YAML::Mark at = second.at.value_or(YAML::Mark());
      throw InputError("a second YAML document: expected one task per file",
                       Location{file, at.line + 1, at.column + 1});
    }
  } catch (const YAML::Exception& e) {
    throw yaml_syntax_error(e, text, file);
  }
}

namespace {

bool is_yaml_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// The line of `text` that starts at `begin`, without its line break.
std::string_view line_at(std::string_view text, std::size_t begin) {
  std::size_t end = text.find('\n', begin);
  return text.substr(begin, end == std::string_view::npos ? text.size() - begin
                                                          : end - begin);
}

// The start of line `line` (0-based) of `text`; npos past the end.
std::size_t line_start(std::string_view text, int line) {
  std::size_t at = 0;
  for (int l = 0; l < line; ++l) {
    at = text.find('\n', at);
    if (at == std::string_view::npos) return at;
    ++at;
  }
  return at;
}

std::size_t indentation(std::string_view line) {
  std::size_t n = 0;
  while (n < line.size() && line[n] == ' ') ++n;
  return n;
}

bool is_content(std::string_view line) {
  std::size_t n = indentation(line);
  return n < line.size() && line[n] != '#' && line[n] != '\r';
}

// "illegal map value" at the ':' of `key:` on a line indented more than the
// line with content before it: YAML read the key as more of that line's
// value. The key's place and a message, or nullopt for another cause.
std::optional<InputError> over_indented_key(const YAML::Mark& mark, std::string_view text,
                                            const std::string& file) {
  if (mark.line <= 0) return std::nullopt;
  std::size_t begin = line_start(text, mark.line);
  if (begin == std::string_view::npos) return std::nullopt;
  std::string_view line = line_at(text, begin);
  std::size_t indent = indentation(line);
  const auto colon = static_cast<std::size_t>(mark.column);
  if (colon <= indent || colon >= line.size() || line[colon] != ':') return std::nullopt;
  std::string_view key = line.substr(indent, colon - indent);
  if (key.find(':') != std::string_view::npos || key.front() == '-') return std::nullopt;
  for (int l = mark.line - 1; l >= 0; --l) {
    std::string_view before = line_at(text, line_start(text, l));
    if (!is_content(before)) continue;
    if (indentation(before) >= indent) return std::nullopt;
    return InputError("invalid YAML: '" + printable(std::string(key)) +
                          ":' is indented more than line " + std::to_string(l + 1) +
                          ", so YAML reads it as more of that line's value; start it in "
                          "the column of the keys it belongs with",
                      Location{file, mark.line + 1, static_cast<int>(indent) + 1});
  }
  return std::nullopt;
}

}  // namespace

InputError yaml_syntax_error(const YAML::Exception& e, std::string_view text,
                             const std::string& file) {
  const Location at{file, e.mark.line + 1, e.mark.column + 1};
  if (e.msg == "illegal map value") {
    if (auto key = over_indented_key(e.mark, text, file)) return *key;
    return InputError("invalid YAML: illegal map value (a value with ': ' in it needs "
                      "quotes, and the keys of one mapping start in one column)",
                      at);
  }
  if (e.msg == "end of map not found" || e.msg == "end of sequence not found") {
    return InputError("invalid YAML: " + e.msg + ": this line is not in the column of " +
                          "the entries before it (the keys of one mapping, and the '- ' " +
                          "of one list, start in one column)",
                      at);
  }
  return InputError("invalid YAML: " + e.msg, at);
}

Location plain_scalar_place(std::string_view text, const YAML::Mark& start,
                            std::size_t offset, const std::string& file) {
  auto p = static_cast<std::size_t>(std::max(start.pos, 0));
  int line = start.line;
  int column = start.column;
  auto place = [&] { return Location{file, line + 1, column + 1}; };
  std::size_t i = 0;  // the offset in the value that text[p] gives
  while (p < text.size()) {
    const char c = text[p];
    if (c == '\n') {
      // A fold: the line break, blank lines and the indentation after them
      // are one space, or a line break per blank line.
      std::size_t breaks = 0;
      while (p < text.size() && (text[p] == '\n' || is_yaml_blank(text[p]))) {
        if (text[p] == '\n') {
          ++breaks;
          ++line;
          column = 0;
        } else {
          ++column;
        }
        ++p;
      }
      const std::size_t folded = breaks <= 1 ? 1 : breaks - 1;
      if (offset < i + folded) return place();
      i += folded;
      continue;
    }
    if (is_yaml_blank(c)) {
      // Blanks at the end of a line are not in the value.
      std::size_t q = p;
      while (q < text.size() && is_yaml_blank(text[q])) ++q;
      if (q == text.size() || text[q] == '\n') {
        column += static_cast<int>(q - p);
        p = q;
        continue;
      }
    }
    if (i == offset) return place();
    ++i;
    ++p;
    ++column;
  }
  return place();
}

}  // namespace precon::detail
