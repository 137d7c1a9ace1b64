#include "precon/task/activity_names.hpp"

#include "precon/task/demonstration.hpp"
#include "precon/util/error.hpp"
#include "precon/util/strings.hpp"

namespace precon {
namespace {

constexpr std::string_view kPrefix = "x__";
constexpr char kHex[] = "0123456789ABCDEF";

bool is_letter(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); }
bool is_alnum(char c) { return is_letter(c) || (c >= '0' && c <= '9'); }
int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// The bytes of an escaped text ("Caf_C3_A9" -> "Café"); nullopt when it is
// not one (a '_' without two uppercase hex digits after it).
std::optional<std::string> unescape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    char c = text[i];
    if (is_alnum(c)) {
      out += c;
      continue;
    }
    if (c != '_' || i + 2 >= text.size()) return std::nullopt;
    int high = hex_value(text[i + 1]);
    int low = hex_value(text[i + 2]);
    if (high < 0 || low < 0) return std::nullopt;
    out += static_cast<char>(high * 16 + low);
    i += 2;
  }
  return out;
}

}  // namespace

std::string activity_id(std::string_view name) {
  if (name.empty())
    throw InputError("empty activity name: expected a name for each event");
  if (is_valid_behavior_id(name)) return std::string(name);
  std::string id;
  id.reserve(name.size() * 3 + kPrefix.size());
  if (!is_letter(name.front())) id += kPrefix;
  for (char c : name) {
    if (is_alnum(c)) {
      id += c;
      continue;
    }
    auto byte = static_cast<unsigned char>(c);
    id += '_';
    id += kHex[byte >> 4];
    id += kHex[byte & 15];
  }
  return id;
}

std::optional<std::string> activity_name_of(std::string_view id) {
  if (!is_valid_behavior_id(id)) return std::nullopt;
  std::string_view body = id;
  bool prefixed = id.starts_with(kPrefix);
  if (prefixed) body.remove_prefix(kPrefix.size());
  auto name = unescape(body);
  // Only what activity_id makes is mapped; any other ID is its own name.
  if (!name || name->empty() || activity_id(*name) != id) return std::string(id);
  return name;
}

bool is_mapped_activity_id(std::string_view id) {
  auto name = activity_name_of(id);
  return name && *name != id;
}

std::size_t allow_activity(Catalogue& catalogue, std::string_view name,
                           const Amount& amount) {
  std::string id = activity_id(name);
  if (auto index = catalogue.index_of(id)) {
    // The activity the behavior was made from: its name when that maps to
    // its ID, else the ID (a name a task file gave it, "Add Flour" for F).
    const BehaviorSpec& spec = catalogue.behaviors()[*index];
    bool named =
        !spec.name.empty() && spec.name != spec.id && activity_id(spec.name) == id;
    std::string other = named ? spec.name : spec.id;
    if (other != name) {
      throw InputError("activity names '" + printable(std::string(name)) + "' and '" +
                       printable(other) + "' both map to the behavior ID '" + id +
                       "' (docs/formats.md, \"Activity names\"): rename one");
    }
    catalogue.allow(id, amount);
    return *index;
  }
  std::string kept = id == name ? std::string() : std::string(name);
  catalogue.add(BehaviorSpec{id, kept, {amount}, ""});
  return catalogue.behaviors().size() - 1;
}

}  // namespace precon
