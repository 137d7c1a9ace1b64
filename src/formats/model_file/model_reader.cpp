// Reading a model file (docs/formats.md, "Model file") with the one JSON
// reader (formats/json/json_reader.hpp). The text is read once: the
// demonstrations (most of a model's bytes) are kept as views of their
// strings, every other top-level member as its canonical text (what
// nlohmann::json's compact dump writes for it, which the checksum covers).
// The members are then read key by key, each from its place in the text,
// into the Model, in the order the checks have always been made: format,
// version, checksum, then the content. Every error names file:line:column.
#include <algorithm>
#include <atomic>
#include <charconv>
#include <cstdint>
#include <cstdlib>
#include <deque>
#include <exception>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <thread>
#include <vector>

#include "formats/binary/binary.hpp"
#include "formats/json/json.hpp"
#include "formats/json/json_reader.hpp"
#include "formats/model_file/model_file_detail.hpp"
#include "formats/model_file/step_cache.hpp"
#include "learn/normalize.hpp"
#include "learn/shard.hpp"
#include "learn/unit_log.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/event_log.hpp"
#include "precon/task/told.hpp"
#include "precon/util/error.hpp"
#include "precon/util/hash.hpp"
#include "task/log_reader.hpp"
#include "util/strings.hpp"
#include "util/xxh64.hpp"

namespace precon {
namespace model_reading {
namespace {

using detail::JsonPosition;
using detail::JsonReader;
using detail::JsonToken;

// A JSON string as nlohmann::json writes it (ensure_ascii off): quotes,
// backslashes and control characters escaped, everything else as it is.
template <class Out>
void write_escaped(Out& out, std::string_view text) {
  constexpr std::string_view kHex = "0123456789abcdef";
  out += '"';
  std::size_t plain = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c != '"' && c != '\\') continue;
    out += text.substr(plain, i - plain);
    plain = i + 1;
    switch (c) {
      case '"':
        out += std::string_view("\\\"");
        break;
      case '\\':
        out += std::string_view("\\\\");
        break;
      case '\b':
        out += std::string_view("\\b");
        break;
      case '\f':
        out += std::string_view("\\f");
        break;
      case '\n':
        out += std::string_view("\\n");
        break;
      case '\r':
        out += std::string_view("\\r");
        break;
      case '\t':
        out += std::string_view("\\t");
        break;
      default:
        out += std::string_view("\\u00");
        out += kHex[c >> 4];
        out += kHex[c & 0xF];
    }
  }
  out += text.substr(plain);
  out += '"';
}

bool is_integer_form(std::string_view number) {
  return number.find_first_of(".eE") == std::string_view::npos;
}

// A number as nlohmann::json reads and writes it: an integer that fits 64
// bits as itself (-0 as 0), anything else as the shortest double.
std::string canonical_number(std::string_view number) {
  if (is_integer_form(number)) {
    if (number == "-0") return "0";
    const char* end = number.data() + number.size();
    if (number.front() == '-') {
      std::int64_t value = 0;
      if (std::from_chars(number.data(), end, value).ec == std::errc())
        return std::string(number);
    } else {
      std::uint64_t value = 0;
      if (std::from_chars(number.data(), end, value).ec == std::errc())
        return std::string(number);
    }
  }
  std::string copy(number);
  return nlohmann::json(std::strtod(copy.c_str(), nullptr)).dump();
}

// The canonical text of the value `reader` is at: compact, members sorted
// by key, as nlohmann::json dumps what it parsed. A key given twice is an
// error (nlohmann would keep the last silently).
void write_canonical(JsonReader& reader, std::string& out) {
  std::string scratch;
  switch (reader.next()) {
    case JsonToken::begin_object: {
      struct Member {
        std::string key;
        JsonPosition at;
        std::string value;
      };
      std::vector<Member> members;
      while (reader.next() == JsonToken::key) {
        Member member{std::string(reader.text(scratch)), reader.position(), {}};
        write_canonical(reader, member.value);
        members.push_back(std::move(member));
      }
      std::stable_sort(members.begin(), members.end(),
                       [](const Member& a, const Member& b) { return a.key < b.key; });
      out += '{';
      for (std::size_t m = 0; m < members.size(); ++m) {
        if (m > 0 && members[m].key == members[m - 1].key) {
          const Member& later = members[m].at.offset > members[m - 1].at.offset
                                    ? members[m]
                                    : members[m - 1];
          throw InputError("invalid JSON: the key '" + printable(later.key) +
                               "' is given twice in one object",
                           reader.location(later.at));
        }
        if (m > 0) out += ',';
        write_escaped(out, members[m].key);
        out += ':';
        out += members[m].value;
      }
      out += '}';
      return;
    }
    case JsonToken::begin_array:
      out += '[';
      for (bool first = true; reader.peek() != JsonToken::end_array; first = false) {
        if (!first) out += ',';
        write_canonical(reader, out);
      }
      reader.next();
      out += ']';
      return;
    case JsonToken::string:
      write_escaped(out, reader.text(scratch));
      return;
    case JsonToken::number:
      out += canonical_number(reader.raw());
      return;
    case JsonToken::true_value:
      out += "true";
      return;
    case JsonToken::false_value:
      out += "false";
      return;
    case JsonToken::null_value:
      out += "null";
      return;
    default:
      reader.fail("expected a value");
  }
}

// A top-level member of the file, as the first reading left it.
struct Member {
  std::string key;
  JsonPosition key_at;
  JsonPosition value_at;
  std::string canonical;  // but for "demonstrations"
};

// What a model file's text holds after one reading.
class ModelText {
 public:
  ModelText(std::string_view text, const std::string& file) : text_(text), file_(file) {
    JsonReader reader(text, file);
    if (reader.peek() != JsonToken::begin_object) {
      JsonPosition at = reader.position();
      reader.skip_value();
      reader.next();  // and the end of the text: the syntax is checked first
      throw InputError(
          "not a precon model file (expected an object with \"format\": "
          "\"precon-model\")",
          reader.location(at));
    }
    object_at_ = reader.position();
    reader.next();
    std::string scratch;
    while (reader.next() == JsonToken::key) {
      Member member{std::string(reader.text(scratch)), reader.position(), {}, {}};
      reader.peek();
      member.value_at = reader.position();
      if (member.key == "demonstrations" && !demonstrations_read_) {
        demonstrations_read_ = true;
        read_demonstrations(reader);
      } else {
        write_canonical(reader, member.canonical);
      }
      members_.push_back(std::move(member));
    }
    reader.next();  // the end of the text
    check_keys_once(reader);
    for (const Member& m : members_)
      if (m.key == "demonstrations") demonstrations_ = &m;
  }

  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] std::string_view text() const { return text_; }
  [[nodiscard]] Location location(JsonPosition at) const {
    return detail::json_location(file_, at);
  }
  [[nodiscard]] Location object_location() const { return location(object_at_); }
  [[nodiscard]] const Member* find(std::string_view key) const {
    for (const Member& m : members_)
      if (m.key == key) return &m;
    return nullptr;
  }
  // A reader of member `m`'s value.
  [[nodiscard]] JsonReader read(const Member& m) const {
    return JsonReader(text_, file_, m.value_at);
  }
  [[nodiscard]] const Member* demonstrations_member() const { return demonstrations_; }
  // The demonstrations' texts in step notation (decoded when escaped).
  [[nodiscard]] const std::vector<std::string_view>& demonstrations() const {
    return texts_;
  }
  [[nodiscard]] bool escaped(std::size_t d) const {
    return std::binary_search(escaped_.begin(), escaped_.end(), Escaped{d, 0});
  }
  // Where demonstration d's bytes start in the file, just past its quote.
  [[nodiscard]] std::size_t offset(std::size_t d) const {
    auto it = std::lower_bound(escaped_.begin(), escaped_.end(), Escaped{d, 0});
    if (it != escaped_.end() && it->index == d) return it->offset;
    return static_cast<std::size_t>(texts_[d].data() - text_.data());
  }
  // The line and column of a byte of the file: counted from the start,
  // which only an error needs (the demonstrations keep no position each).
  [[nodiscard]] Location location_of_offset(std::size_t at) const {
    JsonPosition position{at, 1, 0};
    for (std::size_t i = 0; i < at; ++i) {
      if (text_[i] == '\n') {
        ++position.line;
        position.line_start = i + 1;
      }
    }
    return location(position);
  }
  [[nodiscard]] const std::optional<InputError>& demonstrations_error() const {
    return demonstrations_error_;
  }

  // The checksum over the compact, key-sorted JSON of every member but
  // "checksum", what save_model computes over what it writes: FNV-1a in
  // versions 1 to 5, XXH64 from version 6 (a byte at a time against 32 a
  // round: a tenth of loading, against about 1%).
  [[nodiscard]] std::string checksum(int version) const {
    if (version >= kModelFormatVersionXxh64) return checksum_by<detail::Xxh64>();
    return checksum_by<Fnv1a>();
  }

 private:
  template <class Hash>
  [[nodiscard]] std::string checksum_by() const {
    std::vector<const Member*> sorted;
    for (const Member& m : members_)
      if (m.key != "checksum") sorted.push_back(&m);
    std::sort(sorted.begin(), sorted.end(),
              [](const Member* a, const Member* b) { return a->key < b->key; });
    Hash hash;
    hash += '{';
    for (std::size_t i = 0; i < sorted.size(); ++i) {
      if (i > 0) hash += ',';
      write_escaped(hash, sorted[i]->key);
      hash += ':';
      if (sorted[i] == demonstrations_) {
        write_demonstrations(hash);
      } else {
        hash += std::string_view(sorted[i]->canonical);
      }
    }
    hash += '}';
    return hash.hex();
  }

  // The array of strings of "demonstrations", kept as views; anything else
  // there is an error kept for its turn (after format and version).
  void read_demonstrations(JsonReader& reader) {
    if (reader.peek() != JsonToken::begin_array) {
      demonstrations_error_ = InputError(
          "malformed model file: \"demonstrations\": expected a list of strings, got " +
              JsonReader::describe(reader.peek()),
          reader.location());
      reader.skip_value();
      return;
    }
    reader.next();
    while (true) {
      reader.read_plain_strings(texts_);
      if (reader.peek() == JsonToken::end_array) break;
      if (JsonToken got = reader.peek(); got != JsonToken::string) {
        if (!demonstrations_error_)
          demonstrations_error_ = InputError(
              "malformed model file: \"demonstrations\": expected a string (a "
              "demonstration in step notation), got " +
                  JsonReader::describe(got),
              reader.location());
        reader.skip_value();
        continue;
      }
      reader.next();
      if (reader.escaped()) {
        decoded_.emplace_back();
        JsonReader::decode(reader.raw(), decoded_.back());
        escaped_.push_back(Escaped{texts_.size(), reader.position().offset + 1});
        texts_.push_back(decoded_.back());
      } else {
        texts_.push_back(reader.raw());
      }
    }
    reader.next();
  }

  template <class Out>
  void write_demonstrations(Out& out) const {
    out += '[';
    auto next_escaped = escaped_.begin();
    for (std::size_t d = 0; d < texts_.size(); ++d) {
      if (d > 0) out += ',';
      if (next_escaped != escaped_.end() && next_escaped->index == d) {
        write_escaped(out, texts_[d]);
        ++next_escaped;
      } else {
        out += '"';
        out += texts_[d];
        out += '"';
      }
    }
    out += ']';
  }

  void check_keys_once(const JsonReader& reader) const {
    std::vector<const Member*> sorted;
    for (const Member& m : members_) sorted.push_back(&m);
    std::stable_sort(sorted.begin(), sorted.end(),
                     [](const Member* a, const Member* b) { return a->key < b->key; });
    for (std::size_t i = 1; i < sorted.size(); ++i) {
      if (sorted[i]->key == sorted[i - 1]->key)
        throw InputError("invalid JSON: the key '" + printable(sorted[i]->key) +
                             "' is given twice in one object",
                         reader.location(sorted[i]->key_at));
    }
  }

  std::string_view text_;
  std::string file_;
  JsonPosition object_at_;
  std::vector<Member> members_;
  const Member* demonstrations_ = nullptr;
  bool demonstrations_read_ = false;
  // Per demonstration a view of its text: into the file, or, for the few
  // with escapes, into decoded_ (escaped_ says which, by index).
  std::vector<std::string_view> texts_;
  struct Escaped {
    std::size_t index;
    std::size_t offset;  // of its bytes in the file
    friend bool operator<(const Escaped& a, const Escaped& b) {
      return a.index < b.index;
    }
  };
  std::vector<Escaped> escaped_;
  std::deque<std::string> decoded_;
  std::optional<InputError> demonstrations_error_;
};

// Typed reading of one value, each failure at its place: "malformed model
// file: WHAT: expected X, got Y".
class Fields {
 public:
  Fields(JsonReader& reader, std::string what)
      : reader_(reader), what_(std::move(what)) {}

  [[noreturn]] void fail(const std::string& message) const {
    reader_.fail("malformed model file: " + what_ + ": " + message);
  }
  [[noreturn]] void expected(const std::string& what, JsonToken got) const {
    fail("expected " + what + ", got " + JsonReader::describe(got));
  }
  void take(JsonToken token, const std::string& what) const {
    if (JsonToken got = reader_.next(); got != token) expected(what, got);
  }
  std::string string() const {
    take(JsonToken::string, "a string");
    std::string scratch;
    return std::string(reader_.text(scratch));
  }
  bool boolean() const {
    JsonToken got = reader_.next();
    if (got != JsonToken::true_value && got != JsonToken::false_value)
      expected("true or false", got);
    return got == JsonToken::true_value;
  }
  std::uint64_t count() const {
    JsonToken got = reader_.next();
    std::uint64_t value = 0;
    std::string_view raw = reader_.raw();
    if (got != JsonToken::number || !is_integer_form(raw) ||
        std::from_chars(raw.data(), raw.data() + raw.size(), value).ec != std::errc())
      fail("expected a whole number of 0 or more, got " +
           (got == JsonToken::number ? printable(raw) : JsonReader::describe(got)));
    return value;
  }
  std::uint32_t count32() const {
    std::uint64_t value = count();
    if (value > 0xFFFFFFFFu)
      fail("expected a count below 2^32, got " + std::to_string(value));
    return static_cast<std::uint32_t>(value);
  }
  Amount amount() const {
    JsonToken got = reader_.next();
    std::string text;
    if (got == JsonToken::string) {
      std::string scratch;
      text = std::string(reader_.text(scratch));
    } else if (got == JsonToken::number) {
      text = canonical_number(reader_.raw());
      if (text.front() == '-') fail("an amount cannot be negative");
    } else {
      expected("an amount (a number or a string such as \"1/3\")", got);
    }
    auto amount = Amount::parse(text);
    if (!amount) fail("invalid amount '" + printable(text) + "'");
    return *amount;
  }
  // Calls `member(key)` for each member of an object, which reads the value.
  template <class F>
  void object(F member) const {
    take(JsonToken::begin_object, "an object");
    std::string scratch;
    while (reader_.next() == JsonToken::key) member(std::string(reader_.text(scratch)));
  }
  // Calls `element()` for each element of a list, which reads it.
  template <class F>
  void list(F element) const {
    take(JsonToken::begin_array, "a list");
    while (reader_.peek() != JsonToken::end_array) element();
    reader_.next();
  }
  [[nodiscard]] JsonReader& reader() const { return reader_; }

 private:
  JsonReader& reader_;
  std::string what_;
};

std::vector<BehaviorSpec> read_behaviors(JsonReader& reader) {
  std::vector<BehaviorSpec> out;
  Fields behaviors(reader, "\"behaviors\"");
  behaviors.list([&] {
    reader.peek();
    JsonPosition at = reader.position();
    BehaviorSpec spec;
    bool has_id = false;
    bool has_amounts = false;
    std::optional<JsonPosition> zero_at;  // named once the ID is known
    std::optional<JsonPosition> empty_at;
    behaviors.object([&](const std::string& key) {
      Fields value(reader, "\"behaviors\": \"" + printable(key) + "\"");
      if (key == "id") {
        spec.id = value.string();
        has_id = true;
      } else if (key == "name") {
        spec.name = value.string();
      } else if (key == "unit") {
        spec.unit = value.string();
      } else if (key == "amounts") {
        has_amounts = true;
        reader.peek();
        JsonPosition list_at = reader.position();
        value.list([&] {
          reader.peek();
          JsonPosition amount_at = reader.position();
          Amount amount = value.amount();
          if (amount.is_zero() && !zero_at) zero_at = amount_at;
          spec.amounts.push_back(amount);
        });
        // A task file's catalogue refuses it too: a behavior with no
        // allowed amount could never be a step.
        if (spec.amounts.empty()) empty_at = list_at;
      } else {
        reader.skip_value();  // covered by the checksum, read by no one
      }
    });
    if (!has_id || !has_amounts)
      throw InputError(
          std::string("malformed model file: \"behaviors\": a behavior without ") +
              (has_id ? "\"amounts\"" : "\"id\""),
          reader.location(at));
    if (empty_at)
      throw InputError(
          "behavior '" + printable(spec.id) +
              "': \"amounts\" is empty: expected at least one allowed amount",
          reader.location(*empty_at));
    if (zero_at)
      throw InputError("behavior '" + printable(spec.id) +
                           "': an allowed amount must be greater than 0, got 0",
                       reader.location(*zero_at));
    out.push_back(std::move(spec));
  });
  return out;
}

ToldFacts read_told(JsonReader& reader) {
  ToldFacts told;
  Fields facts(reader, "\"told\"");
  auto names = [&](const std::string& key) {
    std::vector<ToldName> out;
    Fields list(reader, "\"told\": " + key);
    list.list([&] {
      reader.peek();
      Location where = reader.location();
      if (reader.peek() != JsonToken::string)
        list.expected("a behavior ID", reader.next());
      out.push_back(ToldName{list.string(), where});
    });
    return out;
  };
  facts.object([&](const std::string& key) {
    if (key == "preconditions") {
      Fields list(reader, "\"told\": preconditions");
      list.list([&] {
        reader.peek();
        JsonPosition at = reader.position();
        std::optional<ToldName> behavior;
        std::optional<std::vector<ToldName>> needs;
        list.object([&](const std::string& field) {
          if (field == "behavior") {
            reader.peek();
            Location where = reader.location();
            behavior = ToldName{
                Fields(reader, "\"told\": preconditions: behavior").string(), where};
          } else if (field == "needs") {
            needs = names("needs");
          } else {
            reader.skip_value();
          }
        });
        if (!behavior || !needs)
          throw InputError(
              "malformed model file: \"told\": preconditions: expected {\"behavior\": "
              "..., \"needs\": [...]}",
              reader.location(at));
        told.preconditions.push_back(ToldPreconditions{*behavior, std::move(*needs)});
      });
    } else if (key == "required") {
      told.required = names("required");
    } else if (key == "optional") {
      told.optional = names("optional");
    } else if (key == "alternatives" || key == "not_alternatives") {
      std::vector<ToldGroup> groups;
      Fields list(reader, "\"told\": " + key);
      list.list([&] {
        reader.peek();
        ToldGroup group;
        group.where = reader.location();
        group.behaviors = names(key);
        groups.push_back(std::move(group));
      });
      (key == "alternatives" ? told.alternatives : told.not_alternatives) =
          std::move(groups);
    } else if (key == "fits" || key == "does_not_fit") {
      std::vector<ToldObjects> entries;
      Fields list(reader, "\"told\": " + key);
      list.list([&] {
        reader.peek();
        JsonPosition at = reader.position();
        std::optional<ToldName> parameter;
        std::optional<std::vector<ToldName>> objects;
        list.object([&](const std::string& field) {
          if (field == "parameter") {
            reader.peek();
            Location where = reader.location();
            parameter = ToldName{
                Fields(reader, "\"told\": " + key + ": parameter").string(), where};
          } else if (field == "objects") {
            objects = names("objects");
          } else {
            reader.skip_value();
          }
        });
        if (!parameter || !objects)
          throw InputError("malformed model file: \"told\": " + key +
                               ": expected {\"parameter\": ..., \"objects\": [...]}",
                           reader.location(at));
        entries.push_back(ToldObjects{*parameter, std::move(*objects)});
      });
      (key == "fits" ? told.fits : told.does_not_fit) = std::move(entries);
    } else {
      facts.fail("unknown key '" + printable(key) + "'");
    }
  });
  return told;
}

// How many instances the model's units have: per unit, the most times one
// demonstration does it.
std::size_t instance_count(const Model& model) {
  const UnitLog& log = model.unit_log();
  std::vector<std::size_t> most(model.units().size(), 0);
  std::vector<std::size_t> here(model.units().size(), 0);
  for (std::size_t d = 0; d < log.demonstration_count(); ++d) {
    for (std::uint32_t s : log.demonstration(d)) {
      std::size_t& count = here[log.unit_of(s)];
      most[log.unit_of(s)] = std::max(most[log.unit_of(s)], ++count);
    }
    for (std::uint32_t s : log.demonstration(d)) here[log.unit_of(s)] = 0;
  }
  std::size_t total = 0;
  for (std::size_t m : most) total += m;
  return total;
}

// What the model file keeps as "constraint_statistics" (statistics_json),
// checked against `model`: its counts within its demonstrations, its shape
// that of the model's (docs/formats.md).
ConstraintStatistics read_statistics(JsonReader& reader, const Model& model) {
  const std::string kWhat = "constraint_statistics";
  Fields stats(reader, kWhat);
  reader.peek();
  const Location where = reader.location();
  auto fail_at = [&](const std::string& what, const Location& at) {
    throw InputError("model file: constraint_statistics: " + what, at);
  };
  // No member's total can be more than every step of the demonstrations
  // at the largest amount: one that is (a planner would be asked for a
  // billion steps) is not of these demonstrations.
  std::optional<Amount> reachable;
  try {
    Amount largest{0};
    for (const BehaviorSpec& spec : model.catalogue().behaviors())
      if (!spec.amounts.empty()) largest = std::max(largest, spec.amounts.back());
    reachable = largest * static_cast<std::int64_t>(model.event_log().step_count());
  } catch (const InputError&) {
    // Too large to add up exactly: then no total of a vote is beyond it.
  }
  ConstraintStatistics st;
  struct Pair {
    std::uint64_t before = 0, after = 0;
    std::uint32_t holds = 0, adjacent = 0;
    Location at;
  };
  std::vector<Pair> pairs;
  std::vector<Location> instance_at;
  std::vector<std::string> seen;
  stats.object([&](const std::string& key) {
    Fields value(reader, kWhat + ": " + printable(key));
    seen.push_back(key);
    if (key == "demonstrations") {
      st.demonstrations = value.count();
    } else if (key == "count_votes") {
      st.count_votes.clear();
      value.list([&] {
        st.count_votes.emplace_back();
        value.list([&] { st.count_votes.back().push_back(value.count()); });
      });
    } else if (key == "instances") {
      value.list([&] {
        reader.peek();
        instance_at.push_back(reader.location());
        ConstraintStatistics::InstanceCounts counts;
        value.object([&](const std::string& field) {
          Fields item(reader, kWhat + ": instances: " + printable(field));
          if (field == "support") {
            counts.support = item.count();
          } else if (field == "same_position") {
            counts.same_position = item.count();
          } else if (field == "position") {
            if (reader.peek() == JsonToken::null_value) {
              reader.next();
            } else {
              counts.position = item.count();
            }
          } else if (field == "amounts") {
            item.list([&] {
              ConstraintStatistics::AmountVote vote;
              item.object([&](const std::string& part) {
                Fields vote_field(reader,
                                  kWhat + ": instances: amounts: " + printable(part));
                if (part == "amounts") {
                  vote_field.list([&] {
                    reader.peek();
                    const Location at = reader.location();
                    vote.amounts.push_back(vote_field.amount());
                    if (reachable && vote.amounts.back() > *reachable)
                      fail_at("an amount more than the demonstrations can add up to (" +
                                  vote.amounts.back().to_string() + ")",
                              at);
                  });
                } else if (part == "count") {
                  vote.count = vote_field.count();
                } else if (part == "first") {
                  vote.first = vote_field.count();
                } else {
                  reader.skip_value();
                }
              });
              counts.amounts.push_back(std::move(vote));
            });
          } else {
            reader.skip_value();
          }
        });
        st.instances.push_back(std::move(counts));
      });
    } else if (key == "pairs") {
      value.list([&] {
        reader.peek();
        Pair pair{.at = reader.location()};
        value.take(JsonToken::begin_array, "a pair [before, after, holds, adjacent]");
        std::size_t n = 0;
        while (reader.peek() != JsonToken::end_array) {
          if (n == 4) fail_at("a pair is [before, after, holds, adjacent]", pair.at);
          if (n == 0) pair.before = value.count();
          if (n == 1) pair.after = value.count();
          if (n == 2) pair.holds = value.count32();
          if (n == 3) pair.adjacent = value.count32();
          ++n;
        }
        reader.next();
        if (n != 4) fail_at("a pair is [before, after, holds, adjacent]", pair.at);
        pairs.push_back(pair);
      });
    } else {
      reader.skip_value();
    }
  });
  for (const char* key : {"count_votes", "demonstrations", "instances", "pairs"})
    if (std::find(seen.begin(), seen.end(), key) == seen.end())
      fail_at(std::string("expected a key '") + key + "'", where);
  for (std::size_t i = 0; i < st.instances.size(); ++i) {
    const auto& counts = st.instances[i];
    if (counts.support > st.demonstrations || counts.same_position > counts.support)
      fail_at("an instance counted in more demonstrations than there are",
              instance_at[i]);
    // Every instance is some demonstration's: one of none has no amounts to
    // say what it does (explain and the planner read its commonest).
    if (counts.support == 0)
      fail_at("an instance counted in no demonstration", instance_at[i]);
  }
  const std::size_t n = st.instances.size();
  // n instances make an n-by-n table: more than the model has is refused
  // before the table is made, so that a small file cannot ask for a huge one.
  constexpr std::size_t kFewInstances = 1024;
  if (n > kFewInstances && n != instance_count(model))
    fail_at(
        "the constraint statistics do not fit the model: one entry per instance expected",
        where);
  st.holds.assign(n * n, 0);
  st.adjacent.assign(n * n, 0);
  for (const Pair& pair : pairs) {
    if (pair.before >= n || pair.after >= n || pair.before == pair.after)
      fail_at("a pair of unknown instances", pair.at);
    if (pair.holds > st.demonstrations || pair.adjacent > pair.holds)
      fail_at("a pair counted in more demonstrations than there are", pair.at);
    st.holds[pair.after * n + pair.before] = pair.holds;
    st.adjacent[pair.after * n + pair.before] = pair.adjacent;
  }
  try {
    Constraints::check_fits(model, st);
  } catch (const InputError& e) {
    fail_at(e.message(), where);
  }
  return st;
}

// The version as the file writes it (not its canonical form, which writes
// a whole number past 2^64 as a double), as strictly as a task file reads
// one: 2.9 is not version 2, and a whole number past any int (4294967298)
// is newer than this precon reads, never the int it would wrap to.
int read_version(const ModelText& file, const Member& field) {
  JsonReader reader = file.read(field);
  bool number = reader.next() == JsonToken::number;
  std::string text(number ? reader.raw() : std::string_view(field.canonical));
  Location at = file.location(field.value_at);
  if (!number || !is_integer_form(text))
    throw InputError(
        "model format version must be a whole number, got " + printable(text), at);
  int version = 0;
  if (std::from_chars(text.data(), text.data() + text.size(), version).ec != std::errc())
    version = text.front() == '-' ? 0 : kModelFormatVersion + 1;
  if (version > kModelFormatVersion)
    throw InputError("model format version " + text +
                         " is newer than this precon reads (" +
                         std::to_string(kModelFormatVersion) + "); upgrade precon",
                     at);
  if (version < 1) throw InputError("invalid model format version", at);
  return version;
}

// The checks before the content: a precon model file, of a version this
// precon reads (its checksum next: checksum_matches). Returns the version.
int check_header(const ModelText& file) {
  const Member* format = file.find("format");
  if (format == nullptr || format->canonical != "\"precon-model\"")
    throw InputError(
        "not a precon model file (expected \"format\": \"precon-model\")",
        format != nullptr ? file.location(format->value_at) : file.object_location());
  const Member* version_field = file.find("version");
  if (version_field == nullptr)
    throw InputError("model file has no 'version'", file.object_location());
  const int version = read_version(file, *version_field);
  if (const auto& error = file.demonstrations_error()) throw *error;
  return version;
}

bool checksum_matches(const ModelText& file, int version) {
  const Member* checksum = file.find("checksum");
  return checksum != nullptr &&
         checksum->canonical == "\"" + file.checksum(version) + "\"";
}

[[noreturn]] void checksum_mismatch(const ModelText& file) {
  const Member* checksum = file.find("checksum");
  throw InputError(
      "model file checksum does not match its content: the file was modified or "
      "corrupted; relearn it with 'precon learn'",
      checksum != nullptr ? file.location(checksum->value_at) : file.object_location());
}

// The member `key` of `file`, read by `read(reader)`; a missing one is an
// error when `required`.
template <class F>
void read_member(const ModelText& file, const char* key, bool required, F read) {
  const Member* member = file.find(key);
  if (member == nullptr) {
    if (required)
      throw InputError(std::string("model file has no '") + key + "'",
                       file.object_location());
    return;
  }
  JsonReader reader = file.read(*member);
  read(reader);
}

// The bytes of demonstrations [first, last): what reading them takes room for.
std::size_t text_bytes(const ModelText& file, std::size_t first, std::size_t last) {
  std::size_t bytes = 0;
  for (std::size_t d = first; d < last; ++d) bytes += file.demonstrations()[d].size();
  return bytes;
}

// Demonstrations [first, last) of the file read into `logged`'s event log.
void read_demonstrations(const ModelText& file, LoggedTask& logged, std::size_t first,
                         std::size_t last) {
  // LogReader's reading, a cache of the steps in front of it.
  detail::CachedStepReader reader(logged);
  // Read at line 0, as a model's demonstrations have always been (the log
  // keeps the line, and outputs show it), and column 1: an error's column
  // is then 1 + its offset in the text, which gives its place in the file.
  const Location start{file.file(), 0, 1};
  const auto& texts = file.demonstrations();
  const char* const file_end = file.text().data() + file.text().size();
  for (std::size_t d = first; d < last; ++d) {
    bool read = false;
    try {
      // A text that is a view of the file may be read up to the file's end.
      const char* readable = file.escaped(d) ? nullptr : file_end;
      read = reader.read(texts[d], start, readable);
    } catch (const InputError& e) {
      // An escaped text's offsets are not the file's: its start, then.
      std::size_t within =
          file.escaped(d) ? 0
                          : static_cast<std::size_t>(std::max(e.where().column - 1, 0));
      throw InputError(e.message(), file.location_of_offset(file.offset(d) + within));
    }
    if (!read)
      throw InputError("empty demonstration",
                       file.location_of_offset(file.offset(d) - 1));
  }
}

void read_demonstrations(const ModelText& file, LoggedTask& logged) {
  const Member* member = file.demonstrations_member();
  if (member == nullptr)
    throw InputError("model file has no 'demonstrations'", file.object_location());
  const std::size_t n = file.demonstrations().size();
  // Reserved as parse_logged_text does (a step takes at least two bytes):
  // growing the log copies it at every doubling; pages never written cost
  // nothing.
  logged.log.reserve_steps(text_bytes(file, 0, n) / 2 + 1, n);
  read_demonstrations(file, logged, 0, n);
  if (n == 0)
    throw InputError("the task has no demonstrations", file.location(member->value_at));
}

// "cases": the demonstrations' case IDs, a string each, in their order, one
// for each of the `demonstrations`.
std::vector<std::string> read_cases(JsonReader& reader, std::size_t demonstrations) {
  reader.peek();
  Location at = reader.location();
  std::vector<std::string> cases;
  Fields list(reader, "\"cases\"");
  list.list([&] { cases.push_back(list.string()); });
  if (cases.size() != demonstrations)
    throw InputError(
        "malformed model file: \"cases\": expected one case ID per "
        "demonstration (" +
            std::to_string(demonstrations) + "), got " + std::to_string(cases.size()),
        at);
  return cases;
}

// Model::learn over the file's demonstrations. What learning finds wrong
// with them (a repeat whose total overflows) names the demonstration but no
// file, since a model's demonstrations have no line of their own: the
// error is put at the file's demonstrations.
Model learn_located(const ModelText& file, LoggedTask logged) {
  try {
    return Model::learn(std::move(logged));
  } catch (const InputError& e) {
    if (!e.where().file.empty()) throw;
    throw InputError(e.message(), file.location(file.demonstrations_member()->value_at));
  }
}

[[noreturn]] void inconsistent_learned(const ModelText& file, const Member& learned) {
  throw InputError(
      "model file is inconsistent: what it says was learned does not match its "
      "demonstrations (was it edited by hand?); relearn it with 'precon learn'",
      file.location(learned.value_at));
}

// What "learned" keeps (version 2 and later): the units, with how many
// demonstrations contain each, and the removed behaviors. With the
// demonstrations that is the whole model; the unit log and the prefix index
// are rebuilt from them in one pass each.
struct StoredLearned {
  std::vector<Unit> units;
  std::vector<Removal> removed;
};

Unit read_unit(JsonReader& reader) {
  Unit unit;
  Fields(reader, "\"learned\": units").object([&](const std::string& key) {
    Fields value(reader, "\"learned\": units: " + printable(key));
    if (key == "id") {
      unit.id = value.string();
    } else if (key == "members") {
      value.list([&] { unit.members.push_back(value.string()); });
    } else if (key == "demonstrations") {
      unit.demonstrations = value.count();
    } else {
      reader.skip_value();  // "support": compared with the rest below
    }
  });
  return unit;
}

Removal read_removal(JsonReader& reader) {
  Removal removal;
  Fields(reader, "\"learned\": removed_details").object([&](const std::string& key) {
    Fields value(reader, "\"learned\": removed_details: " + printable(key));
    if (key == "behavior") {
      removal.behavior = value.string();
    } else if (key == "demonstrations") {
      removal.demonstrations = value.count();
    } else if (key == "of") {
      removal.of = value.count();
    } else {
      reader.skip_value();
    }
  });
  return removal;
}

StoredLearned read_learned(JsonReader& reader) {
  StoredLearned out;
  Fields(reader, "\"learned\"").object([&](const std::string& key) {
    Fields value(reader, "\"learned\": " + printable(key));
    if (key == "units") {
      value.list([&] { out.units.push_back(read_unit(reader)); });
    } else if (key == "removed_details") {
      value.list([&] { out.removed.push_back(read_removal(reader)); });
    } else {
      reader.skip_value();  // "removed": compared with the rest below
    }
  });
  return out;
}

// What learning would have said of the stored units and removals, as far as
// their structure and counts show without learning again: units in
// catalogue order of their first member, each named by its members,
// removals in catalogue order, and every count of demonstrations the one
// the demonstrations give.
bool counts_fit(const StoredLearned& learned, const LoggedTask& logged,
                const ShardUnitLog& rebuilt,
                const std::vector<std::size_t>& removed_containing) {
  const Catalogue& catalogue = logged.header.catalogue;
  const std::size_t demonstrations = logged.log.demonstration_count();
  // The catalogue index of the entry before, plus one (0: none yet): a
  // plain count, where an optional's "may be used uninitialized" false
  // alarm of g++ 12 fails the -Werror builds.
  std::size_t after = 0;
  for (std::size_t u = 0; u < learned.units.size(); ++u) {
    const Unit& unit = learned.units[u];
    if (unit.members.empty() || unit.id != join(unit.members, "+") ||
        unit.demonstrations == 0 || unit.demonstrations != rebuilt.containing[u])
      return false;
    auto first = catalogue.index_of(unit.members.front());
    if (!first || *first < after) return false;
    after = *first + 1;
  }
  after = 0;
  for (const Removal& removal : learned.removed) {
    auto at = catalogue.index_of(removal.behavior);
    if (!at || removal.of != demonstrations ||
        removal.demonstrations != removed_containing[*at])
      return false;
    // In catalogue order, as relevance lists them: each once.
    if (*at < after) return false;
    after = *at + 1;
  }
  return true;
}

// The model the file says was learned, put together from its parts without
// learning again (docs/formats.md, "Loading without relearning"): nullopt
// when the parts do not fit the demonstrations, for the caller to learn
// them and report what differs, as loading always has.
std::optional<Model> assemble_stored(const ModelText& file, const Member& learned_member,
                                     LoggedTask& logged) {
  bool handed_over = false;
  try {
    JsonReader reader = file.read(learned_member);
    StoredLearned learned = read_learned(reader);
    ShardPlan plan{logged.header, learned.removed, logged.log.demonstration_count()};
    std::vector<std::size_t> removed_containing;
    ShardUnitLog rebuilt = unit_log_of(logged, plan, learned.units, &removed_containing);
    if (!counts_fit(learned, logged, rebuilt, removed_containing)) return std::nullopt;
    auto unit_log = std::make_shared<UnitLog>(std::move(rebuilt.log));
    handed_over = true;
    return Model::assemble(
        std::move(logged),
        CompactNormalized{std::move(learned.units), std::move(unit_log),
                          std::move(learned.removed)});
  } catch (const Error&) {
    // A unit cut short or split in a demonstration, a behavior in no unit
    // or in two, a malformed member: not what learning gave.
    if (handed_over) inconsistent_learned(file, learned_member);
    return std::nullopt;
  }
}

// "parameters" (version 5, docs/parameters.md): the behaviors' declared
// parameters and the objects go into the header; each listed
// demonstration's text must have the steps of its event-log demonstration,
// and gives it its arguments and states. Then checked as a task's are.
void read_parameters(const ModelText& file, const Member& member, LoggedTask& logged) {
  const Location at = file.location(member.value_at);
  auto malformed = [&](const std::string& what) -> InputError {
    return InputError("malformed model file: \"parameters\": " + what, at);
  };
  nlohmann::json value;
  try {
    value = nlohmann::json::parse(member.canonical);
  } catch (const nlohmann::json::exception&) {
    throw malformed("not JSON");
  }
  if (!value.is_object()) throw malformed("expected an object");
  Task& task = logged.header;
  try {
    // The catalogue again, each behavior with its parameters.
    const nlohmann::json& behaviors = value.at("behaviors");
    Catalogue catalogue;
    for (BehaviorSpec spec : task.catalogue.behaviors()) {
      if (behaviors.contains(spec.id)) {
        for (const auto& p : behaviors.at(spec.id)) {
          ParameterSpec parameter;
          parameter.name = p.at("name").get<std::string>();
          const std::string kind = p.at("kind").get<std::string>();
          if (kind != "object" && kind != "number")
            throw malformed("unknown kind '" + kind + "'");
          parameter.kind =
              kind == "object" ? ParameterKind::object : ParameterKind::number;
          if (p.contains("category")) {
            for (const auto& [key, v] : p.at("category").items())
              parameter.category[key] = v.get<std::string>();
          }
          if (p.contains("unit")) parameter.unit = p.at("unit").get<std::string>();
          parameter.where = at;
          spec.parameters.push_back(std::move(parameter));
        }
      }
      catalogue.add(std::move(spec));
    }
    for (const auto& [id, list] : behaviors.items()) {
      if (catalogue.find(id) == nullptr) throw malformed("unknown behavior '" + id + "'");
    }
    task.catalogue = std::move(catalogue);
    for (const auto& o : value.at("objects")) {
      WorldObject object;
      object.name = o.at("name").get<std::string>();
      for (const auto& [key, v] : o.at("attributes").items())
        object.attributes[key] = v.get<std::string>();
      object.where = at;
      task.objects.push_back(std::move(object));
    }
    const EventLog& log = logged.log;
    const auto& specs = task.catalogue.behaviors();
    for (const auto& entry : value.at("demonstrations")) {
      const std::size_t d = entry.at(0).get<std::size_t>();
      if (d >= log.demonstration_count())
        throw malformed("no demonstration " + std::to_string(d));
      Demonstration demo = parse_demonstration(entry.at(1).get<std::string>(), at);
      auto steps = log.demonstration(d);
      bool same = steps.size() == demo.steps.size();
      for (std::size_t i = 0; same && i < steps.size(); ++i) {
        const Symbol& symbol = log.symbol(steps[i]);
        same = specs[symbol.behavior].id == demo.steps[i].behavior &&
               symbol.amount == demo.steps[i].amount;
      }
      if (!same)
        throw malformed("demonstration " + std::to_string(d) +
                        " does not have the steps of the file's demonstration");
      for (std::size_t i = 0; i < demo.steps.size(); ++i) {
        if (!demo.steps[i].arguments.empty())
          logged.parameters.arguments.push_back(
              {d, i, std::move(demo.steps[i].arguments)});
      }
      if (!demo.states.empty())
        logged.parameters.states.push_back({d, std::move(demo.states)});
    }
  } catch (const nlohmann::json::exception& e) {
    throw malformed(std::string("expected behaviors, objects and demonstrations (") +
                    e.what() + ")");
  }
  validate_parameters(logged);
}

std::atomic<std::size_t> relearned_on_load{0};
std::atomic<std::size_t> read_in_parts{0};

// The task as the file's members before the demonstrations give it: name,
// threshold, catalogue and told facts (told objects are checked after
// "parameters", which declares what they name).
void read_header(const ModelText& file, Task& task) {
  task.source = file.file();
  read_member(file, "name", false,
              [&](JsonReader& r) { task.name = Fields(r, "\"name\"").string(); });
  read_member(file, "threshold", true, [&](JsonReader& r) {
    r.peek();
    Location at = r.location();
    auto threshold = Amount::parse(Fields(r, "\"threshold\"").string());
    if (!threshold || *threshold > Amount(1))
      throw InputError("invalid threshold in model file", at);
    task.threshold = *threshold;
  });
  read_member(file, "catalogue_given", true, [&](JsonReader& r) {
    task.catalogue_given = Fields(r, "\"catalogue_given\"").boolean();
  });
  read_member(file, "behaviors", true, [&](JsonReader& r) {
    for (BehaviorSpec& spec : read_behaviors(r)) {
      try {
        task.catalogue.add(std::move(spec));
      } catch (const InputError& e) {
        throw InputError(e.message(), file.location(file.find("behaviors")->value_at));
      }
    }
  });
  read_member(file, "told", false, [&](JsonReader& r) {
    task.told = read_told(r);
    if (!task.told.has_objects()) validate_told(task.told, task.catalogue);
  });
}

// What follows the model's assembly: "learned" must be what the model says
// it learned, and the constraint statistics fit it.
Model checked_and_counted(const ModelText& file, int version, Model model) {
  if (const Member* learned = file.find("learned"); learned != nullptr) {
    nlohmann::json expected = version == 1 ? graph_json(model) : learned_json(model);
    if (learned->canonical != expected.dump()) inconsistent_learned(file, *learned);
  }
  // Version 3 keeps what the constraint model is learned from; older
  // files count it again when a command needs it.
  std::optional<ConstraintStatistics> statistics;
  read_member(file, "constraint_statistics", false,
              [&](JsonReader& r) { statistics = read_statistics(r, model); });
  if (statistics) return model.with_constraint_statistics(std::move(*statistics));
  return model;
}

// Reading in two parts (docs/formats.md, "Reading a large file in two
// parts"). The demonstrations' steps and their unit log are most of
// loading, and a demonstration's are its own: the first part's are read
// here while a thread checks the checksum and reads the second's, each
// under a copy of the header as a shard of the file's plan; the second is
// then appended to the first (symbols re-interned in order of first
// appearance, as reading them in one piece numbers them) and the prefix
// index is built over the whole.
struct Part {
  LoggedTask logged;
  ShardUnitLog units;
  std::vector<std::size_t> removed_containing;
};

// Whether reading left the catalogue as the file gives it: reading adds a
// behavior or amount that a catalogue not given lacks, and the parts would
// then number them apart.
bool same_catalogue(const Catalogue& read, const Catalogue& file) {
  const auto& a = read.behaviors();
  const auto& b = file.behaviors();
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].amounts.size() != b[i].amounts.size()) return false;
  return true;
}

// Demonstrations [first, last) read into `part` and normalized as a shard
// of `plan`, with room for `room_for` demonstrations: false when anything
// is not as a valid file has it (an error, an addition to the catalogue,
// an argument or a state), for the reading in one piece to say what.
bool read_part(const ModelText& file, const ShardPlan& plan,
               const std::vector<Unit>& units, std::size_t first, std::size_t last,
               std::size_t room_for, Part& part) noexcept {
  try {
    part.logged.header = plan.header;
    // A step takes two bytes or more (as read_demonstrations reserves).
    const LogRoom room{text_bytes(file, first, first + room_for) / 2 + 1, room_for};
    part.logged.log.reserve_steps(room.steps, room.demonstrations);
    read_demonstrations(file, part.logged, first, last);
    const LogParameters& parameters = part.logged.parameters;
    if (!same_catalogue(part.logged.header.catalogue, plan.header.catalogue) ||
        !parameters.arguments.empty() || !parameters.states.empty())
      return false;
    part.units = unit_log_of(part.logged, plan, units, &part.removed_containing, room);
    return true;
  } catch (...) {
    return false;
  }
}

// Where the second part starts: the first takes this share of the
// demonstrations' bytes, as the second also computes the checksum (about a
// tenth of what reading a part costs: callgrind, `precon run m.json` at
// N = 100 k).
constexpr std::size_t kFirstPartPercent = 54;

std::size_t second_part_start(const ModelText& file) {
  const std::size_t n = file.demonstrations().size();
  const std::size_t goal = text_bytes(file, 0, n) / 100 * kFirstPartPercent;
  std::size_t bytes = 0;
  std::size_t d = 0;
  while (d + 1 < n && bytes < goal) bytes += file.demonstrations()[d++].size();
  return std::max<std::size_t>(d, 1);
}

// The model read in two parts at once: for a file of version 2 or later
// without parameters and with `parts_from` demonstrations or more. nullopt
// when that does not apply, or when anything but the checksum is amiss, for
// read_model to read the file in one piece and say what; the checksum's
// error is its first, and is thrown here as it throws it.
std::optional<Model> read_in_two_parts(const ModelText& file, int version,
                                       std::size_t parts_from) {
  const std::size_t n = file.demonstrations().size();
  const Member* learned_member = file.find("learned");
  if (version < 2 || learned_member == nullptr || file.find("parameters") != nullptr ||
      file.demonstrations_member() == nullptr || n < std::max<std::size_t>(parts_from, 2))
    return std::nullopt;
  Task header;
  StoredLearned learned;
  std::vector<std::string> cases;
  try {
    read_header(file, header);
    if (header.told.has_objects()) return std::nullopt;
    JsonReader reader = file.read(*learned_member);
    learned = read_learned(reader);
    read_member(file, "cases", false, [&](JsonReader& r) { cases = read_cases(r, n); });
  } catch (const Error&) {
    return std::nullopt;
  }
  const ShardPlan plan{std::move(header), learned.removed, n};
  const std::size_t split = second_part_start(file);
  Part first;
  Part second;
  bool first_read = false;
  bool second_read = false;
  bool checksum_ok = false;
  std::exception_ptr checksum_failure;
  auto read_second = [&] {
    try {
      checksum_ok = checksum_matches(file, version);
    } catch (...) {
      checksum_failure = std::current_exception();
    }
    second_read = read_part(file, plan, learned.units, split, n, n - split, second);
  };
  {
    std::jthread other;
    try {
      other = std::jthread(read_second);
    } catch (const std::system_error&) {
      return std::nullopt;  // no thread to be had: in one piece
    }
    // Room for all: the second part is appended to the first.
    first_read = read_part(file, plan, learned.units, 0, split, n, first);
  }
  if (checksum_failure) std::rethrow_exception(checksum_failure);
  if (!checksum_ok) checksum_mismatch(file);
  if (!first_read || !second_read) return std::nullopt;
  try {
    append_shard_units(first.units, second.units);
    for (std::size_t b = 0; b < first.removed_containing.size(); ++b)
      first.removed_containing[b] += second.removed_containing.at(b);
    auto unit_log = std::make_shared<UnitLog>(std::move(first.units.log));
    // The event logs are appended while the prefix index is built over the
    // unit log.
    std::exception_ptr append_failure;
    auto append_events = [&] {
      try {
        append_shard_events(first.logged, second.logged);
        if (!cases.empty()) first.logged.log.set_case_ids(cases);
      } catch (...) {
        append_failure = std::current_exception();
      }
    };
    std::optional<PrefixIndex> index;
    {
      std::jthread appending;
      try {
        appending = std::jthread(append_events);
      } catch (const std::system_error&) {
        append_events();
      }
      index.emplace(unit_log);
    }
    if (append_failure) std::rethrow_exception(append_failure);
    if (!counts_fit(learned, first.logged, first.units, first.removed_containing))
      return std::nullopt;
    Model model =
        Model::assemble(std::move(first.logged),
                        CompactNormalized{std::move(learned.units), std::move(unit_log),
                                          std::move(learned.removed)},
                        std::move(*index));
    ++read_in_parts;
    return model;
  } catch (const Error&) {
    return std::nullopt;
  }
}

Model read_model(const ModelText& file, std::size_t parts_from) {
  const int version = check_header(file);
  if (std::optional<Model> model = read_in_two_parts(file, version, parts_from))
    return checked_and_counted(file, version, std::move(*model));
  if (!checksum_matches(file, version)) checksum_mismatch(file);
  LoggedTask logged;
  Task& task = logged.header;
  read_header(file, task);
  read_demonstrations(file, logged);
  read_member(file, "cases", false, [&](JsonReader& r) {
    logged.log.set_case_ids(read_cases(r, logged.log.demonstration_count()));
  });
  if (const Member* parameters = file.find("parameters"); parameters != nullptr)
    read_parameters(file, *parameters, logged);
  if (task.told.has_objects()) {
    validate_told(task.told, task.catalogue);
    validate_told_objects(task.told, task.objects);
  }
  // Version 1's "learned" lists every graph branch: only learning again
  // gives them to compare.
  const Member* learned = file.find("learned");
  std::optional<Model> assembled;
  if (learned != nullptr && version >= 2) {
    assembled = assemble_stored(file, *learned, logged);
    if (!assembled) ++relearned_on_load;
  }
  return checked_and_counted(
      file, version,
      assembled ? std::move(*assembled) : learn_located(file, std::move(logged)));
}

}  // namespace
}  // namespace model_reading

namespace detail {
std::string model_checksum(std::string_view model_json) {
  const model_reading::ModelText file(model_json, "model.json");
  // By the file's version, read leniently: one that is not a whole number
  // has the checksum of the versions before 6, and fails at its version.
  int version = 0;
  if (const auto* field = file.find("version")) {
    const std::string& text = field->canonical;
    (void)std::from_chars(text.data(), text.data() + text.size(), version);
  }
  return file.checksum(version);
}
std::size_t models_relearned_on_load() { return model_reading::relearned_on_load.load(); }
std::size_t models_read_in_parts() { return model_reading::read_in_parts.load(); }

Model load_model_in_parts_from(std::string_view text, const std::string& file,
                               std::size_t parts_from) {
  // Known by its first bytes, whatever its name (docs/formats.md).
  if (is_binary_model_file(text)) return load_model_file_binary(text, file);
  return model_reading::read_model(model_reading::ModelText(text, file), parts_from);
}
}  // namespace detail

Model load_model(std::string_view text, const std::string& file) {
  // Two parts only where a second core is to be had.
  const bool two_cores = std::thread::hardware_concurrency() != 1;
  return detail::load_model_in_parts_from(
      text, file,
      two_cores ? detail::kModelPartsFrom : std::numeric_limits<std::size_t>::max());
}

}  // namespace precon
