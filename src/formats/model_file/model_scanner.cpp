#include "formats/model_file/model_scanner.hpp"

#include <nlohmann/json.hpp>

namespace precon::detail {

using nlohmann::json;

std::optional<std::size_t> DemonstrationSpans::skip_string(std::string_view text,
                                                           std::size_t i, bool& escaped) {
  escaped = false;
  // Most strings have no escape: up to the next quote, without a branch per
  // byte; only one with a backslash or a control character is read again.
  if (std::size_t quote = text.find('"', i + 1); quote != std::string_view::npos) {
    unsigned char special = 0;
    for (std::size_t j = i + 1; j < quote; ++j) {
      auto c = static_cast<unsigned char>(text[j]);
      special |= static_cast<unsigned char>((c < 0x20) | (c == '\\'));
    }
    if (special == 0) return quote + 1;
  }
  for (++i; i < text.size(); ++i) {
    auto c = static_cast<unsigned char>(text[i]);
    if (c == '"') return i + 1;
    if (c == '\\') {
      escaped = true;
      ++i;
    } else if (c < 0x20) {
      escaped = true;
    }
  }
  return std::nullopt;
}

std::optional<std::size_t> DemonstrationSpans::skip_value(std::string_view text,
                                                          std::size_t i) {
  if (i >= text.size()) return std::nullopt;
  bool escaped = false;
  if (text[i] == '"') return skip_string(text, i, escaped);
  if (text[i] != '{' && text[i] != '[') {
    std::size_t end = i;
    while (end < text.size() &&
           std::string_view(",}] \t\r\n").find(text[end]) == std::string_view::npos)
      ++end;
    if (end == i) return std::nullopt;
    return end;
  }
  // Nested: only the brackets outside strings count (the JSON document
  // checks the rest).
  std::size_t depth = 0;
  while (i < text.size()) {
    char c = text[i];
    if (c == '"') {
      auto end = skip_string(text, i, escaped);
      if (!end) return std::nullopt;
      i = *end;
      continue;
    }
    if (c == '{' || c == '[') ++depth;
    if ((c == '}' || c == ']') && --depth == 0) return i + 1;
    ++i;
  }
  return std::nullopt;
}

bool DemonstrationSpans::read_array(std::string_view text, std::size_t& i) {
  array_begin_ = i;
  i = skip_space(text, i + 1);
  if (i < text.size() && text[i] == ']') {
    array_end_ = ++i;
    return true;
  }
  while (i < text.size() && text[i] == '"') {
    bool escaped = false;
    auto end = skip_string(text, i, escaped);
    if (!end) return false;
    if (escaped) {
      json value;
      try {
        value = json::parse(text.substr(i, *end - i));
      } catch (const json::exception&) {
        return false;
      }
      written_of_.push_back(static_cast<std::uint32_t>(written_.size()));
      written_.push_back(value.dump());
      decoded_.push_back(value.get<std::string>());
      texts_.push_back(decoded_.back());
    } else {
      written_of_.push_back(kPlain);
      texts_.push_back(text.substr(i + 1, *end - i - 2));
    }
    i = skip_space(text, *end);
    if (i < text.size() && text[i] == ']') {
      array_end_ = ++i;
      return true;
    }
    if (i >= text.size() || text[i] != ',') return false;
    i = skip_space(text, i + 1);
  }
  return false;
}

std::optional<DemonstrationSpans> DemonstrationSpans::scan(std::string_view text) {
  DemonstrationSpans out;
  bool found = false;
  std::size_t i = skip_space(text, 0);
  if (i >= text.size() || text[i] != '{') return std::nullopt;
  i = skip_space(text, i + 1);
  while (i < text.size() && text[i] == '"') {
    bool escaped = false;
    auto key_end = skip_string(text, i, escaped);
    if (!key_end || escaped) return std::nullopt;
    std::string_view key = text.substr(i + 1, *key_end - i - 2);
    i = skip_space(text, *key_end);
    if (i >= text.size() || text[i] != ':') return std::nullopt;
    i = skip_space(text, i + 1);
    if (key == "demonstrations") {
      if (found || i >= text.size() || text[i] != '[' || !out.read_array(text, i))
        return std::nullopt;
      found = true;
    } else {
      auto end = skip_value(text, i);
      if (!end) return std::nullopt;
      i = *end;
    }
    i = skip_space(text, i);
    if (i < text.size() && text[i] == '}') {
      if (skip_space(text, i + 1) != text.size() || !found) return std::nullopt;
      return out;
    }
    if (i >= text.size() || text[i] != ',') return std::nullopt;
    i = skip_space(text, i + 1);
  }
  return std::nullopt;
}

}  // namespace precon::detail
