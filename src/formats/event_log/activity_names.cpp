#include "formats/event_log/activity_names.hpp"

#include "precon/task/demonstration.hpp"
#include "precon/util/error.hpp"
#include "util/ascii.hpp"
#include "util/strings.hpp"

namespace precon {
namespace {

constexpr std::string_view kPrefix = "x__";
constexpr char kHex[] = "0123456789ABCDEF";

using detail::is_ascii_digit;
using detail::is_ascii_letter;
bool is_alnum(char c) { return is_ascii_letter(c) || is_ascii_digit(c); }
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
  if (!is_ascii_letter(name.front())) id += kPrefix;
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

const std::string& activity_of(const BehaviorSpec& spec) {
  return !spec.name.empty() && spec.name != spec.id ? spec.name : spec.id;
}

bool activity_needs_id(const BehaviorSpec& spec) {
  const std::string& activity = activity_of(spec);
  return activity != spec.id && activity_id(activity) != spec.id;
}

void check_behavior_attribute(std::string_view id) {
  if (is_valid_behavior_id(id)) return;
  throw InputError(
      "precon:behavior: expected a behavior ID (a letter, then letters, "
      "digits or '_'), got '" +
      printable(std::string(id)) + "'");
}

ActivityTable::ActivityTable(Catalogue& catalogue) : catalogue_(catalogue) {
  for (const BehaviorSpec& spec : catalogue.behaviors())
    if (!spec.name.empty() && spec.name != spec.id)
      id_of_name_.emplace(spec.name, spec.id);
}

std::size_t ActivityTable::allow(std::string_view name, const Amount& amount) {
  std::string id = activity_id(name);
  return allow_kept(id, id == name ? std::string_view() : name, name, amount);
}

std::size_t ActivityTable::allow(std::string_view name, std::string_view id,
                                 const Amount& amount) {
  check_behavior_attribute(id);
  if (name.empty()) (void)activity_id(name);  // the error of an empty name
  std::string key(id);
  return allow_kept(key, id == name ? std::string_view() : name, name, amount);
}

std::size_t ActivityTable::allow_kept(const std::string& id, std::string_view kept,
                                      std::string_view name, const Amount& amount) {
  if (auto index = catalogue_.index_of(id)) {
    const BehaviorSpec& spec = catalogue_.behaviors()[*index];
    std::string_view has = spec.name == spec.id ? std::string_view() : spec.name;
    if (has != kept) {
      // What the log showed for it before: its name, or its ID.
      std::string before(has.empty() ? std::string_view(spec.id) : has);
      std::string now(name);
      if (activity_id(before) == id && activity_id(now) == id) {
        throw InputError("activity names '" + printable(now) + "' and '" +
                         printable(before) + "' both map to the behavior ID '" + id +
                         "' (docs/formats.md, \"Activity names\"): rename one");
      }
      throw InputError("behavior '" + id + "' has two names in one log, '" +
                       printable(before) + "' and '" + printable(now) +
                       "' (precon:behavior; docs/formats.md, \"Activity names\")");
    }
    catalogue_.allow(id, amount);
    return *index;
  }
  if (!kept.empty()) {
    auto other = id_of_name_.find(kept);
    if (other != id_of_name_.end()) {
      throw InputError("activity name '" + printable(std::string(kept)) +
                       "' names two behaviors, '" + other->second + "' and '" + id +
                       "' (precon:behavior; docs/formats.md, \"Activity names\")");
    }
  }
  catalogue_.add(BehaviorSpec{id, std::string(kept), {amount}, ""});
  if (!kept.empty()) id_of_name_.emplace(std::string(kept), id);
  return catalogue_.behaviors().size() - 1;
}

}  // namespace precon
