// precon compare LEARNED.json REFERENCE.json: edge precision, recall and F1
// of a task graph ({"nodes", "edges"}) against a reference one.
#include "apps/precon/cli_common.hpp"
#include "formats/json/json.hpp"
#include "formats/json/json_reader.hpp"
#include "formats/task_graph/task_graph.hpp"
#include "precon/util/error.hpp"
#include "util/files.hpp"

namespace precon::cli {
namespace {

bool is_task_file_name(std::string_view path) {
  return path.ends_with(".yaml") || path.ends_with(".yml") || path.ends_with(".txt");
}

// The task graph JSON of `path`. Its syntax is checked by precon's own JSON
// reader first, so that an error is "FILE:LINE:COLUMN: what", never the
// parser library's message; a task file instead of its graph is named so.
nlohmann::json read_graph_json(const std::string& path) {
  std::string text = read_file(path);
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  const bool json_like =
      first != std::string::npos && (text[first] == '{' || text[first] == '[');
  if (is_task_file_name(path) || !json_like) {
    throw InputError(
        "expected a task graph (JSON), got " +
            std::string(is_task_file_name(path) ? "a task file" : "something else") +
            "; a task's graph is what 'precon graph TASK --precedence --format json' "
            "prints",
        Location{path, 1, first == std::string::npos ? 1 : static_cast<int>(first) + 1});
  }
  detail::JsonReader reader(text, path);
  reader.skip_value();
  reader.next();  // the end of the text: anything after the value is an error
  return nlohmann::json::parse(text);
}

std::vector<std::pair<std::string, std::string>> load_graph(const std::string& path,
                                                            bool terminals, bool expand) {
  nlohmann::json graph = read_graph_json(path);
  auto edges = read_task_graph(graph, path);
  // Annotated graphs are over single steps: a generalized behavior's node is
  // compared as the chain of its members.
  if (expand) edges = expand_members(edges, read_task_graph_members(graph, path));
  if (!terminals) {
    std::erase_if(edges, [](const auto& e) {
      return e.first == "START" || e.second == "END" || e.first == "END" ||
             e.second == "START";
    });
  }
  return edges;
}

std::string ratio_text(const std::optional<Amount>& value) {
  if (!value) return "n/a";
  // Three decimals from exact integers: round(1000 * num / den).
  std::int64_t milli = (2000 * value->num() + value->den()) / (2 * value->den());
  std::string digits = std::to_string(milli % 1000);
  digits.insert(0, 3 - digits.size(), '0');
  return std::to_string(milli / 1000) + "." + digits + " (" + value->to_string() + ")";
}

nlohmann::json ratio_json(const std::optional<Amount>& value) {
  return value ? nlohmann::json(value->to_double()) : nlohmann::json();
}

nlohmann::json edges_json(const std::vector<std::pair<std::string, std::string>>& edges) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& [a, b] : edges) out.push_back({a, b});
  return out;
}

struct CompareOptions {
  std::string learned;
  std::string reference;
  Format format = Format::text;
  bool no_terminals = false;
  bool no_expand = false;
};

void run_compare(const CompareOptions& opt) {
  auto learned = load_graph(opt.learned, !opt.no_terminals, !opt.no_expand);
  auto reference = load_graph(opt.reference, !opt.no_terminals, !opt.no_expand);
  GraphComparison r = compare_graphs(learned, reference);
  if (opt.format == Format::json) {
    auto exact = [](const std::optional<Amount>& v) {
      return v ? nlohmann::json(v->to_string()) : nlohmann::json();
    };
    nlohmann::json out = {{"precision", ratio_json(r.precision())},
                          {"recall", ratio_json(r.recall())},
                          {"f1", ratio_json(r.f1())},
                          {"precision_exact", exact(r.precision())},
                          {"recall_exact", exact(r.recall())},
                          {"f1_exact", exact(r.f1())},
                          {"learned_edges", r.learned},
                          {"reference_edges", r.reference},
                          {"matched", r.matched},
                          {"missing", edges_json(r.missing)},
                          {"extra", edges_json(r.extra)}};
    emit(out.dump(2) + "\n");
    return;
  }
  std::string out = "precision " + ratio_text(r.precision()) + "\nrecall    " +
                    ratio_text(r.recall()) + "\nF1        " + ratio_text(r.f1()) + "\n" +
                    std::to_string(r.matched) + " of " + std::to_string(r.learned) +
                    " learned edges are in the reference's " +
                    std::to_string(r.reference) + "\n";
  for (const auto& [a, b] : r.missing) out += "missing: " + a + " -> " + b + "\n";
  for (const auto& [a, b] : r.extra) out += "extra:   " + a + " -> " + b + "\n";
  emit(out);
}

}  // namespace

void add_compare_command(CLI::App& app) {
  auto opt = std::make_shared<CompareOptions>();
  CLI::App* cmd = app.add_subcommand(
      "compare", "Edge precision, recall and F1 of a task graph against a reference");
  cmd->add_option("LEARNED", opt->learned,
                  "Task graph JSON, e.g. from graph --precedence")
      ->required();
  cmd->add_option("REFERENCE", opt->reference,
                  "The reference (annotated) task graph JSON")
      ->required();
  cmd->add_flag("--no-terminals", opt->no_terminals,
                "Leave out the edges from START and to END");
  cmd->add_flag("--no-expand", opt->no_expand,
                "Compare generalized behaviors as single nodes instead of the chains of "
                "their members (the graph's \"members\")");
  add_format_option(*cmd, opt->format, {Format::text, Format::json});
  cmd->callback([opt] { run_compare(*opt); });
}

}  // namespace precon::cli
