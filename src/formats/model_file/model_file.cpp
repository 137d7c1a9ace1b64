// Writing a model file (docs/formats.md, "Model file"); model_reader.cpp
// reads it.
#include "precon/formats/model_file.hpp"

#include <algorithm>
#include <cstdint>
#include <span>

#include "formats/binary/binary.hpp"
#include "formats/json/json.hpp"
#include "formats/json/json_reader.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/event_log.hpp"
#include "precon/util/error.hpp"
#include "precon/util/hash.hpp"
#include "util/files.hpp"
#include "util/huge_pages.hpp"
#include "util/strings.hpp"
#include "util/xxh64.hpp"

namespace precon {
namespace {

using nlohmann::json;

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
      plain_.push_back(detail::json_plain_text(text_.back()) ? 1 : 0);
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
// or with 2-space indentation), into `out`: a string, or an Xxh64 for the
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

// "parameters" (version 5): each behavior's declared parameters, the
// objects, and the demonstrations that have arguments or states, each in the
// plain-text notation with its index (docs/parameters.md).
json parameter_spec_json(const ParameterSpec& spec) {
  json out = {{"name", spec.name},
              {"kind", spec.kind == ParameterKind::object ? "object" : "number"}};
  if (spec.kind == ParameterKind::object) {
    json category = json::object();
    for (const auto& [key, value] : spec.category) category[key] = value;
    out["category"] = std::move(category);
  } else {
    out["unit"] = spec.unit;
  }
  return out;
}

json parameters_json(const Model& model) {
  const Task& header = model.header();
  json behaviors = json::object();
  for (const auto& spec : header.catalogue.behaviors()) {
    if (spec.parameters.empty()) continue;
    json list = json::array();
    for (const auto& p : spec.parameters) list.push_back(parameter_spec_json(p));
    behaviors[spec.id] = std::move(list);
  }
  json objects = json::array();
  for (const auto& object : header.objects) {
    json attributes = json::object();
    for (const auto& [key, value] : object.attributes) attributes[key] = value;
    objects.push_back({{"name", object.name}, {"attributes", std::move(attributes)}});
  }
  std::vector<std::size_t> which;
  for (const auto& a : model.parameters().arguments) which.push_back(a.demonstration);
  for (const auto& s : model.parameters().states) which.push_back(s.demonstration);
  std::sort(which.begin(), which.end());
  which.erase(std::unique(which.begin(), which.end()), which.end());
  json demonstrations = json::array();
  const Task& task = which.empty() ? header : model.build_task();
  for (std::size_t d : which)
    demonstrations.push_back({d, format_demonstration(task.demonstrations.at(d))});
  return {{"behaviors", std::move(behaviors)},
          {"objects", std::move(objects)},
          {"demonstrations", std::move(demonstrations)}};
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
  // Version 6 for every model: its checksum is XXH64, which a precon older
  // than version 6 cannot check, so it refuses the file as newer than it
  // reads (as it would refuse told facts, parameters or told objects of
  // parameters it does not know).
  if (!task.told.empty()) out["told"] = told_json(task.told);
  if (model.has_parameters()) out["parameters"] = parameters_json(model);
  // The case IDs of a log's demonstrations, in their order: optional, and
  // read by no older precon (it ignores a key it does not know, which the
  // checksum still covers), which learns the same model without them.
  const EventLog& log = model.event_log();
  if (log.has_case_ids()) {
    json cases = json::array();
    for (std::size_t d = 0; d < log.demonstration_count(); ++d)
      cases.push_back(std::string(log.case_id(d)));
    out["cases"] = std::move(cases);
  }
  DemonstrationTexts demonstrations(model);
  detail::Xxh64 hash;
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

std::string save_model_binary_file(const Model& model) {
  return detail::save_model_file_binary(model);
}

std::string save_model_as(const Model& model, std::string_view path) {
  return path.ends_with(".bin") ? save_model_binary_file(model) : save_model(model);
}

}  // namespace precon
