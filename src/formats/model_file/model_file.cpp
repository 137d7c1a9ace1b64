#include "precon/formats/model_file.hpp"

#include <algorithm>
#include <cstdint>
#include <optional>
#include <ostream>
#include <span>
#include <streambuf>

#include "formats/json/json.hpp"
#include "formats/model_file/model_file_detail.hpp"
#include "formats/model_file/model_scanner.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"
#include "precon/util/hash.hpp"
#include "task/log_reader.hpp"
#include "util/files.hpp"
#include "util/huge_pages.hpp"
#include "util/strings.hpp"
#include "util/text_checks.hpp"

namespace precon {
namespace {

using detail::DemonstrationSpans;
using nlohmann::json;

Location position_to_location(std::string_view text, std::size_t byte,
                              const std::string& file) {
  int line = 1;
  int column = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return Location{file, line, column};
}

// An output stream's buffer that feeds an Fnv1a: nlohmann::json dumps into
// it without building the text.
class HashingBuffer : public std::streambuf {
 public:
  explicit HashingBuffer(Fnv1a& hash) : hash_(hash) {}

 protected:
  int_type overflow(int_type c) override {
    if (c != traits_type::eof()) hash_ += static_cast<char>(c);
    return traits_type::not_eof(c);
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    hash_ += std::string_view(s, static_cast<std::size_t>(n));
    return n;
  }

 private:
  Fnv1a& hash_;
};

// FNV-1a over the compact dump of everything but the checksum itself: any
// change to the content changes it. `object` has no "checksum".
std::string content_checksum(const json& object) {
  Fnv1a hash;
  HashingBuffer buffer(hash);
  std::ostream out(&buffer);
  out << object;
  return hash.hex();
}

}  // namespace

namespace detail {
std::string model_checksum(std::string_view model_json) {
  json object = json::parse(model_json);
  object.erase("checksum");
  return content_checksum(object);
}
}  // namespace detail

namespace {

const json& field(const json& object, const char* key, const std::string& file) {
  auto it = object.find(key);
  if (it == object.end()) {
    throw InputError(std::string("model file has no '") + key + "'",
                     Location{file, 0, 0});
  }
  return *it;
}

}  // namespace

namespace {

// True when nlohmann::json writes `text` as it is, between quotes.
bool is_plain(std::string_view text) {
  return std::all_of(text.begin(), text.end(), [](char c) {
    auto byte = static_cast<unsigned char>(c);
    return byte >= 0x20 && byte < 0x80 && c != '"' && c != '\\';
  });
}

// The demonstrations in step notation as JSON strings, written from the
// event log: one text per distinct step, so neither a Step nor a json value
// is built per demonstration.
class DemonstrationTexts {
 public:
  explicit DemonstrationTexts(const Model& model) : log_(model.event_log()) {
    const auto& behaviors = model.catalogue().behaviors();
    for (std::uint32_t s = 0; s < log_.symbol_count(); ++s) {
      const Symbol& symbol = log_.symbol(s);
      text_.push_back(format_step(behaviors[symbol.behavior].id, symbol.amount));
      plain_.push_back(is_plain(text_.back()) ? 1 : 0);
    }
  }

  [[nodiscard]] std::size_t size() const { return log_.demonstration_count(); }

  // The bytes of every demonstration as a JSON string, quotes included: a
  // step's text escapes alike wherever it stands.
  [[nodiscard]] std::size_t written_size() const {
    std::vector<std::size_t> written(text_.size());
    for (std::size_t s = 0; s < text_.size(); ++s)
      written[s] = plain_[s] != 0 ? text_[s].size() : json(text_[s]).dump().size() - 2;
    std::size_t total = 0;
    for (std::size_t d = 0; d < size(); ++d) {
      auto steps = log_.demonstration(d);
      total += 2 + steps.size();  // quotes, and a space between steps (one too many)
      for (std::uint32_t s : steps) total += written[s];
    }
    return total;
  }

  // Demonstration d as a JSON string.
  template <class Out>
  void write(Out& out, std::size_t d) const {
    auto steps = log_.demonstration(d);
    // Steps joined by spaces are plain when every step is.
    bool plain = std::all_of(steps.begin(), steps.end(),
                             [&](std::uint32_t s) { return plain_[s] != 0; });
    if (plain) {
      out += '"';
      join(out, steps);
      out += '"';
      return;
    }
    std::string line;
    join(line, steps);
    out += json(line).dump();
  }

 private:
  template <class Out>
  void join(Out& out, std::span<const std::uint32_t> steps) const {
    for (std::size_t i = 0; i < steps.size(); ++i) {
      if (i > 0) out += ' ';
      out += text_[steps[i]];
    }
  }

  const EventLog& log_;
  std::vector<std::string> text_;  // per symbol
  std::vector<char> plain_;        // per symbol
};

// Writes `root` with a "demonstrations" array spliced in at its place among
// the keys, exactly as nlohmann::json would dump the whole object (compact,
// or with 2-space indentation), into `out`: a string, or an Fnv1a for the
// checksum. A model's demonstrations are most of its size, and a json value
// per demonstration costs more than learning them. `demonstrations` has
// size() and write(out, d), which writes demonstration d as a JSON string.
template <class Out, class Demonstrations>
void write_model_object(Out& out, const json& root, const Demonstrations& demonstrations,
                        bool pretty) {
  const std::string_view kKey = "demonstrations";
  const std::string_view separator = pretty ? ",\n  " : ",";
  const std::string_view colon = pretty ? ": " : ":";
  bool first = true;
  bool spliced = false;
  auto begin_member = [&](std::string_view key) {
    out += first ? std::string_view(pretty ? "{\n  " : "{") : separator;
    first = false;
    out += '"';
    out += key;
    out += '"';
    out += colon;
  };
  auto write_demonstrations = [&] {
    begin_member(kKey);
    if (demonstrations.size() == 0) {
      out += std::string_view("[]");
    } else {
      out += std::string_view(pretty ? "[\n    " : "[");
      for (std::size_t d = 0; d < demonstrations.size(); ++d) {
        if (d > 0) out += std::string_view(pretty ? ",\n    " : ",");
        demonstrations.write(out, d);
      }
      out += std::string_view(pretty ? "\n  ]" : "]");
    }
    spliced = true;
  };
  for (const auto& [key, value] : root.items()) {
    if (!spliced && std::string_view(key).compare(kKey) > 0) write_demonstrations();
    begin_member(key);
    if (!pretty) {
      out += value.dump();
      continue;
    }
    // Nested one level deeper: every line of its own dump moves 2 spaces in
    // (a dumped string never holds a raw newline).
    for (char c : value.dump(2)) {
      out += c;
      if (c == '\n') out += std::string_view("  ");
    }
  }
  if (!spliced) write_demonstrations();
  out += std::string_view(pretty ? "\n}" : "}");
}

// The constraint statistics as the model file keeps them (docs/formats.md):
// the pairs that ever came in that order, as [before, after, holds, adjacent].
json statistics_json(const ConstraintStatistics& st) {
  json instances = json::array();
  for (const auto& i : st.instances) {
    json amounts = json::array();
    for (const auto& vote : i.amounts) {
      json totals = json::array();
      for (const auto& a : vote.amounts) totals.push_back(a.to_string());
      amounts.push_back(
          {{"amounts", totals}, {"count", vote.count}, {"first", vote.first}});
    }
    instances.push_back({{"support", i.support},
                         {"position", i.position ? json(*i.position) : json()},
                         {"same_position", i.same_position},
                         {"amounts", amounts}});
  }
  const std::size_t n = st.instances.size();
  json pairs = json::array();
  for (std::size_t before = 0; before < n; ++before) {
    for (std::size_t after = 0; after < n; ++after) {
      std::uint32_t holds = st.holds[after * n + before];
      if (holds > 0)
        pairs.push_back({before, after, holds, st.adjacent[after * n + before]});
    }
  }
  return {{"demonstrations", st.demonstrations},
          {"count_votes", st.count_votes},
          {"instances", instances},
          {"pairs", pairs}};
}

// Reads what statistics_json writes, and checks that it fits `model` (its
// counts are not recounted: docs/formats.md).
ConstraintStatistics statistics_from_json(const json& j, const Model& model,
                                          const std::string& file) {
  auto fail = [&](const std::string& what) {
    throw InputError("model file: constraint_statistics: " + what, Location{file, 0, 0});
  };
  if (!j.is_object()) fail("expected an object");
  ConstraintStatistics st;
  st.demonstrations = j.at("demonstrations").get<std::size_t>();
  st.count_votes = j.at("count_votes").get<std::vector<std::vector<std::size_t>>>();
  for (const auto& i : j.at("instances")) {
    ConstraintStatistics::InstanceCounts counts;
    counts.support = i.at("support").get<std::size_t>();
    if (!i.at("position").is_null())
      counts.position = i.at("position").get<std::size_t>();
    counts.same_position = i.at("same_position").get<std::size_t>();
    if (counts.support > st.demonstrations || counts.same_position > counts.support)
      fail("an instance counted in more demonstrations than there are");
    for (const auto& vote : i.at("amounts")) {
      ConstraintStatistics::AmountVote v;
      for (const auto& a : vote.at("amounts")) v.amounts.push_back(amount_from_json(a));
      v.count = vote.at("count").get<std::size_t>();
      v.first = vote.at("first").get<std::size_t>();
      counts.amounts.push_back(std::move(v));
    }
    st.instances.push_back(std::move(counts));
  }
  const std::size_t n = st.instances.size();
  st.holds.assign(n * n, 0);
  st.adjacent.assign(n * n, 0);
  for (const auto& pair : j.at("pairs")) {
    if (!pair.is_array() || pair.size() != 4)
      fail("a pair is [before, after, holds, adjacent]");
    auto before = pair[0].get<std::size_t>();
    auto after = pair[1].get<std::size_t>();
    auto holds = pair[2].get<std::uint32_t>();
    auto adjacent = pair[3].get<std::uint32_t>();
    if (before >= n || after >= n || before == after) fail("a pair of unknown instances");
    if (holds > st.demonstrations || adjacent > holds)
      fail("a pair counted in more demonstrations than there are");
    st.holds[after * n + before] = holds;
    st.adjacent[after * n + before] = adjacent;
  }
  try {
    Constraints::check_fits(model, st);
  } catch (const InputError& e) {
    fail(e.what());
  }
  return st;
}

}  // namespace

namespace {

ToldFacts told_from_json(const json& value, const std::string& file) {
  const Location where{file, 0, 0};
  auto bad = [&](const std::string& what) {
    throw InputError("malformed model file: \"told\": " + what, where);
  };
  if (!value.is_object()) bad("expected an object");
  auto names = [&](const json& list, const char* key) {
    std::vector<ToldName> out;
    if (!list.is_array()) bad(std::string(key) + ": expected a list of behavior IDs");
    for (const auto& n : list) {
      if (!n.is_string()) bad(std::string(key) + ": expected a behavior ID");
      out.push_back(ToldName{n.get<std::string>(), where});
    }
    return out;
  };
  ToldFacts told;
  for (const auto& [key, item] : value.items()) {
    if (key == "preconditions") {
      if (!item.is_array()) bad("preconditions: expected a list");
      for (const auto& p : item) {
        if (!p.is_object() || !p.contains("behavior") || !p["behavior"].is_string() ||
            !p.contains("needs"))
          bad("preconditions: expected {\"behavior\": ..., \"needs\": [...]}");
        told.preconditions.push_back(
            ToldPreconditions{ToldName{p["behavior"].get<std::string>(), where},
                              names(p["needs"], "needs")});
      }
    } else if (key == "required") {
      told.required = names(item, "required");
    } else if (key == "optional") {
      told.optional = names(item, "optional");
    } else {
      bad("unknown key '" + printable(key) + "'");
    }
  }
  return told;
}

}  // namespace

std::string save_model(const Model& model) {
  const Task& task = model.header();
  json behaviors = json::array();
  for (const auto& spec : task.catalogue.behaviors()) {
    json amounts = json::array();
    for (const auto& a : spec.amounts) amounts.push_back(a.to_string());
    behaviors.push_back({{"id", spec.id},
                         {"name", spec.name},
                         {"amounts", amounts},
                         {"unit", spec.unit}});
  }
  json out = {{"format", "precon-model"},
              {"version", kModelFormatVersion},
              {"name", task.name},
              {"threshold", task.threshold.to_string()},
              {"catalogue_given", task.catalogue_given},
              {"behaviors", behaviors},
              {"learned", learned_json(model)},
              {"constraint_statistics", statistics_json(Constraints::count(model))}};
  // A model with told facts needs a reader that knows them (version 4): an
  // older one would refuse it rather than drop what the teacher said.
  if (!task.told.empty()) {
    out["version"] = kModelFormatVersion;
    out["told"] = told_json(task.told);
  } else {
    out["version"] = kModelFormatVersionWithoutTold;
  }
  DemonstrationTexts demonstrations(model);
  Fnv1a hash;
  write_model_object(hash, out, demonstrations, /*pretty=*/false);
  out["checksum"] = hash.hex();
  // Sized up front: a model file is as large as its log, and growing the
  // text copies it into fresh pages at every doubling. The demonstrations
  // take their own bytes and 6 a line; the rest is as long as its own dump.
  std::string text;
  detail::reserve_on_huge_pages(text, demonstrations.written_size() +
                                          6 * demonstrations.size() + out.dump(2).size() +
                                          64);
  write_model_object(text, out, demonstrations, /*pretty=*/true);
  text += '\n';
  return text;
}

namespace {

json parse_model_json(std::string_view text, const std::string& file) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    auto colon = what.find("parse error");
    throw InputError(
        "invalid JSON: " + (colon == std::string::npos ? what : what.substr(colon)),
        position_to_location(text, e.byte > 0 ? e.byte - 1 : 0, file));
  } catch (const json::exception& e) {
    // Not a syntax error but still unreadable, e.g. a number too large to hold.
    std::string what = e.what();
    auto bracket = what.find("] ");
    throw InputError("invalid JSON: " +
                         (bracket == std::string::npos ? what : what.substr(bracket + 2)),
                     Location{file, 0, 0});
  }
}

// The model in `root`, a model file's JSON document. `demonstrations`, when
// given, holds the file's demonstrations, read from its text, and `root` has
// none (its "demonstrations" key is removed); else they are in `root`.
Model model_from_json(json& root, const DemonstrationSpans* demonstrations,
                      const std::string& file) {
  try {
    if (!root.is_object() || root.value("format", "") != "precon-model") {
      throw InputError("not a precon model file (expected \"format\": \"precon-model\")",
                       Location{file, 1, 1});
    }
    // As strictly as a task file: 2.9 is not version 2.
    const json& version_field = field(root, "version", file);
    if (!version_field.is_number_integer())
      throw InputError("model format version must be a whole number, got " +
                           printable(version_field.dump()),
                       Location{file, 0, 0});
    int version = version_field.get<int>();
    if (version > kModelFormatVersion) {
      throw InputError("model format version " + std::to_string(version) +
                           " is newer than this precon reads (" +
                           std::to_string(kModelFormatVersion) + "); upgrade precon",
                       Location{file, 0, 0});
    }
    if (version < 1)
      throw InputError("invalid model format version", Location{file, 0, 0});
    std::string checksum;
    if (auto it = root.find("checksum"); it != root.end() && it->is_string()) {
      checksum = it->get<std::string>();
      root.erase(it);
    }
    std::string content;
    if (demonstrations != nullptr) {
      Fnv1a hash;
      write_model_object(hash, root, *demonstrations, /*pretty=*/false);
      content = hash.hex();
    } else {
      content = content_checksum(root);
    }
    if (checksum.empty() || checksum != content) {
      throw InputError(
          "model file checksum does not match its content: the file was modified or "
          "corrupted; relearn it with 'precon learn'",
          Location{file, 0, 0});
    }
    LoggedTask logged;
    Task& task = logged.header;
    task.source = file;
    task.name = root.value("name", "");
    auto threshold = Amount::parse(field(root, "threshold", file).get<std::string>());
    if (!threshold || *threshold > Amount(1)) {
      throw InputError("invalid threshold in model file", Location{file, 0, 0});
    }
    task.threshold = *threshold;
    task.catalogue_given = field(root, "catalogue_given", file).get<bool>();
    for (const auto& b : field(root, "behaviors", file)) {
      BehaviorSpec spec{
          b.at("id").get<std::string>(), b.value("name", ""), {}, b.value("unit", "")};
      for (const auto& a : b.at("amounts")) {
        Amount amount = amount_from_json(a);
        if (amount.is_zero()) {
          throw InputError("behavior '" + printable(spec.id) +
                               "': an allowed amount must be greater than 0, got 0",
                           Location{file, 0, 0});
        }
        spec.amounts.push_back(amount);
      }
      task.catalogue.add(std::move(spec));
    }
    if (auto it = root.find("told"); it != root.end()) {
      task.told = told_from_json(*it, file);
      validate_told(task.told, task.catalogue);
    }
    LogReader reader(logged);
    std::size_t index = 0;
    auto read = [&](std::string_view demonstration) {
      ++index;
      Location where{file + " (demonstration " + std::to_string(index) + ")", 0, 0};
      if (!reader.read(demonstration, where))
        throw InputError("empty demonstration", where);
    };
    if (demonstrations != nullptr) {
      for (std::size_t d = 0; d < demonstrations->size(); ++d)
        read(demonstrations->text(d));
    } else {
      for (const auto& d : field(root, "demonstrations", file))
        read(d.get_ref<const std::string&>());
    }
    if (index == 0)
      throw InputError("the task has no demonstrations", Location{file, 0, 0});
    Model model = Model::learn(std::move(logged));
    bool consistent =
        !root.contains("learned") ||
        root["learned"] == (version == 1 ? graph_json(model) : learned_json(model));
    if (!consistent) {
      throw InputError(
          "model file is inconsistent: what it says was learned does not match its "
          "demonstrations (was it edited by hand?); relearn it with 'precon learn'",
          Location{file, 0, 0});
    }
    // Version 3 keeps what the constraint model is learned from; older
    // files count it again when a command needs it.
    if (auto it = root.find("constraint_statistics"); it != root.end())
      return model.with_constraint_statistics(statistics_from_json(*it, model, file));
    return model;
  } catch (const json::exception& e) {
    throw InputError(std::string("malformed model file: ") + e.what(),
                     Location{file, 0, 0});
  }
}

// A model file read without a JSON value per demonstration: its
// demonstrations from the text, the rest as a JSON document without them (a
// model's demonstrations are most of its size, and a JSON value each costs
// several times what learning them does). nullopt when the file is laid out
// otherwise; reading it as one document then also says what is wrong.
struct ReadFromText {
  DemonstrationSpans demonstrations;
  json root;  // without "demonstrations"
};
std::optional<ReadFromText> read_from_text(std::string_view text) {
  auto demonstrations = DemonstrationSpans::scan(text);
  if (!demonstrations) return std::nullopt;
  json root;
  try {
    root = json::parse(demonstrations->without_array(text));
  } catch (const json::exception&) {
    return std::nullopt;
  }
  root.erase("demonstrations");
  return ReadFromText{std::move(*demonstrations), std::move(root)};
}

// A model file read as one JSON document, its text already checked.
Model model_from_document(std::string_view text, const std::string& file) {
  json root = parse_model_json(text, file);
  return model_from_json(root, nullptr, file);
}

}  // namespace

namespace detail {
Model load_model_document(std::string_view text, const std::string& file) {
  detail::check_text(text, file, detail::kUnlimitedLine);
  detail::check_nesting(text, file);
  return model_from_document(text, file);
}
bool reads_demonstrations_from_text(std::string_view text) {
  return read_from_text(text).has_value();
}
}  // namespace detail

Model load_model(std::string_view text, const std::string& file) {
  detail::check_text(text, file, detail::kUnlimitedLine);
  detail::check_nesting(text, file);
  if (auto read = read_from_text(text))
    return model_from_json(read->root, &read->demonstrations, file);
  return model_from_document(text, file);
}

}  // namespace precon
