// Told facts written into a YAML text (precon ask): the top-level
// preconditions, required, optional, alternatives, not_alternatives, fits and
// does_not_fit entries are replaced where they are,
// or appended after the last entry; every other line stays byte for byte.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "formats/task_file/yaml_checks.hpp"
#include "formats/task_file/yaml_support.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/task/told.hpp"
#include "precon/util/error.hpp"
#include "util/text_checks.hpp"

namespace precon {
namespace {

constexpr std::array<std::string_view, 7> kToldWriterKeys = {
    "preconditions", "required",     "optional", "alternatives", "not_alternatives",
    "fits",          "does_not_fit"};

// A behavior ID as YAML reads it back: plain unless YAML would read it as
// something else (null, a boolean word) or it is not a plain identifier.
std::string told_yaml_name(const std::string& id) {
  static const std::array<std::string_view, 22> special = {
      "null",  "Null", "NULL", "true", "True", "TRUE", "false", "False",
      "FALSE", "yes",  "Yes",  "YES",  "no",   "No",   "NO",    "on",
      "On",    "ON",   "off",  "Off",  "OFF",  "none"};
  bool plain = !id.empty() && std::all_of(id.begin(), id.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           c == '_';
  });
  plain = plain && !(id[0] >= '0' && id[0] <= '9');
  if (plain && std::find(special.begin(), special.end(), id) == special.end()) return id;
  std::string out = "\"";
  for (char c : id) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// "Clean.toy" as a YAML key: plain when both halves are plain names.
std::string told_yaml_key(const std::string& key) {
  const std::size_t dot = key.find('.');
  if (dot != std::string::npos && key.find('.', dot + 1) == std::string::npos) {
    const std::string behavior = told_yaml_name(key.substr(0, dot));
    const std::string parameter = told_yaml_name(key.substr(dot + 1));
    if (behavior.front() != '"' && parameter.front() != '"') return key;
  }
  return told_yaml_name(key);  // quoted (a dot is not plain)
}

std::string told_flow_list(const std::vector<ToldName>& names) {
  std::string out = "[";
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += ", ";
    out += told_yaml_name(names[i].id);
  }
  return out + "]";
}

// The lines of one told key (empty when there is nothing to tell).
std::string told_key_block(std::string_view key, const ToldFacts& told,
                           const std::string& indent, const std::string& eol) {
  std::string out;
  if (key == "preconditions") {
    if (told.preconditions.empty()) return out;
    out = indent + "preconditions:" + eol;
    for (const auto& p : told.preconditions)
      out += indent + "  " + told_yaml_name(p.behavior.id) + ": " +
             told_flow_list(p.needs) + eol;
  } else if (key == "fits" || key == "does_not_fit") {
    const auto& lists = key == "fits" ? told.fits : told.does_not_fit;
    if (lists.empty()) return out;
    out = indent + std::string(key) + ":" + eol;
    for (const auto& entry : lists)
      out += indent + "  " + told_yaml_key(entry.parameter.id) + ": " +
             told_flow_list(entry.objects) + eol;
  } else if (key == "alternatives" || key == "not_alternatives") {
    const auto& groups = key == "alternatives" ? told.alternatives : told.not_alternatives;
    if (groups.empty()) return out;
    out = indent + std::string(key) + ": [";
    for (std::size_t g = 0; g < groups.size(); ++g)
      out += (g == 0 ? "" : ", ") + told_flow_list(groups[g].behaviors);
    out += "]" + eol;
  } else {
    const auto& names = key == "required" ? told.required : told.optional;
    if (names.empty()) return out;
    out = indent + std::string(key) + ": " + told_flow_list(names) + eol;
  }
  return out;
}

struct ToldTextLine {
  std::size_t begin = 0;  // offset of its first byte
  std::size_t end = 0;    // offset past its line end
  std::string_view text;  // without the line end
};

std::vector<ToldTextLine> told_text_lines(std::string_view text) {
  std::vector<ToldTextLine> lines;
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t nl = text.find('\n', at);
    std::size_t end = nl == std::string_view::npos ? text.size() : nl + 1;
    std::string_view body =
        text.substr(at, (nl == std::string_view::npos ? end : nl) - at);
    if (!body.empty() && body.back() == '\r') body.remove_suffix(1);
    lines.push_back(ToldTextLine{at, end, body});
    at = end;
  }
  return lines;
}

// A line that belongs to no entry: blank, a comment at or left of the
// entries' column, or the document's end marker.
bool told_between_entries(std::string_view line, std::size_t column) {
  std::size_t first = line.find_first_not_of(" \t");
  if (first == std::string_view::npos) return true;
  if (line[first] == '#') return first <= column;
  return first == 0 && (line.substr(0, 3) == "..." || line.substr(0, 3) == "---");
}

}  // namespace

std::string with_told_facts(std::string_view yaml_text, const ToldFacts& told,
                            const std::string& file) {
  detail::check_text(yaml_text, file);
  detail::check_nesting(yaml_text, file);
  detail::check_yaml_structure(yaml_text, file);
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::Exception& e) {
    throw InputError("invalid YAML: " + e.msg,
                     Location{file, e.mark.line + 1, e.mark.column + 1});
  }
  const bool empty_root = !root.IsDefined() || root.IsNull();
  if (!empty_root && !root.IsMap())
    throw InputError("cannot write told facts: expected a mapping at the top level",
                     detail::location_of(root, file));
  if (!empty_root && root.Style() == YAML::EmitterStyle::Flow)
    throw InputError(
        "cannot write told facts into a top-level flow mapping ({...}); write it as "
        "one key a line",
        detail::location_of(root, file));

  const std::vector<ToldTextLine> lines = told_text_lines(yaml_text);
  const std::string eol =
      yaml_text.find("\r\n") != std::string_view::npos ? "\r\n" : "\n";

  // The top-level entries: their key's line and name, in the text's order.
  struct Entry {
    std::size_t line = 0;
    std::string key;
  };
  std::vector<Entry> entries;
  std::size_t column = 0;
  if (!empty_root) {
    for (const auto& entry : root) {
      const YAML::Mark mark = entry.first.Mark();
      std::string key = entry.first.IsScalar() ? entry.first.Scalar() : std::string();
      if (mark.line < 0)
        throw InputError("cannot write told facts: a top-level key has no position",
                         Location{file, 1, 1});
      entries.push_back(Entry{static_cast<std::size_t>(mark.line), key});
      column = static_cast<std::size_t>(std::max(mark.column, 0));
    }
  }
  const std::string indent(column, ' ');

  // Each entry runs from its key's line to the next key's, without the
  // blank lines and comments before the next key (they stay).
  struct Span {
    std::size_t first = 0;  // line index
    std::size_t last = 0;   // one past
  };
  std::vector<Span> spans;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    std::size_t first = entries[i].line;
    std::size_t last = i + 1 < entries.size() ? entries[i + 1].line : lines.size();
    while (last > first + 1 && told_between_entries(lines[last - 1].text, column)) --last;
    spans.push_back(Span{first, last});
  }

  auto block_of = [&](std::string_view key) {
    return told_key_block(key, told, indent, eol);
  };
  std::string out;
  std::size_t at = 0;  // bytes of yaml_text copied so far
  std::vector<bool> written(kToldWriterKeys.size(), false);
  auto told_index = [](const std::string& key) -> std::size_t {
    for (std::size_t k = 0; k < kToldWriterKeys.size(); ++k)
      if (kToldWriterKeys[k] == key) return k;
    return kToldWriterKeys.size();
  };
  for (std::size_t i = 0; i < entries.size(); ++i) {
    std::size_t k = told_index(entries[i].key);
    if (k == kToldWriterKeys.size()) continue;
    const std::size_t begin = lines[spans[i].first].begin;
    const std::size_t end = lines[spans[i].last - 1].end;
    out.append(yaml_text.substr(at, begin - at));
    out += block_of(kToldWriterKeys[k]);
    written[k] = true;
    at = end;
  }
  // What was not there goes after the last entry (or at the end of a text
  // with none, such as a new --told file).
  std::string appended;
  for (std::size_t k = 0; k < kToldWriterKeys.size(); ++k)
    if (!written[k]) appended += block_of(kToldWriterKeys[k]);
  if (appended.empty()) {
    out.append(yaml_text.substr(at));
    return out;
  }
  std::size_t insert = yaml_text.size();
  if (!spans.empty()) {
    insert = lines[spans.back().last - 1].end;
  } else {
    // Before a trailing document end marker, if any.
    for (std::size_t l = 0; l < lines.size(); ++l)
      if (lines[l].text.substr(0, 3) == "...") {
        insert = lines[l].begin;
        break;
      }
  }
  if (insert < at) insert = at;
  out.append(yaml_text.substr(at, insert - at));
  if (!out.empty() && out.back() != '\n') out += eol;
  out += appended;
  out.append(yaml_text.substr(insert));
  return out;
}

}  // namespace precon
