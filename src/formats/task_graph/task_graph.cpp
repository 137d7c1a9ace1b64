#include "formats/task_graph/task_graph.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "formats/dot/dot.hpp"
#include "learn/unit_log.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"
#include "util/strings.hpp"

namespace precon {

namespace {

std::vector<std::pair<std::string, std::string>> task_graph_edges(const Constraints& c) {
  const std::size_t n = c.instances().size();
  auto reduced = c.reduction();
  std::vector<bool> has_pred(n, false);
  std::vector<bool> has_succ(n, false);
  for (const auto& p : reduced) {
    has_succ[p.before] = true;
    has_pred[p.after] = true;
  }
  std::vector<std::pair<std::string, std::string>> edges;
  for (InstanceId i = 0; i < n; ++i) {
    if (!has_pred[i]) edges.emplace_back("START", c.instance(i).id);
  }
  for (const auto& p : reduced)
    edges.emplace_back(c.instance(p.before).id, c.instance(p.after).id);
  for (InstanceId i = 0; i < n; ++i) {
    if (!has_succ[i]) edges.emplace_back(c.instance(i).id, "END");
  }
  if (n == 0) edges.emplace_back("START", "END");
  return edges;
}

// The habits the graph leaves out: orders the demonstrations kept that are
// not required, between units, with no other candidate order between them.
std::vector<Precedence> drawn_habits(const Constraints& c) {
  std::vector<Precedence> out = c.covering_candidates();
  std::erase_if(out, [&](const Precedence& p) { return c.precedes(p.before, p.after); });
  return out;
}

}  // namespace

nlohmann::json precedence_graph_json(const Constraints& c) {
  nlohmann::json nodes = nlohmann::json::array({"START"});
  for (const auto& i : c.instances()) nodes.push_back(i.id);
  nodes.push_back("END");
  nlohmann::json edges = nlohmann::json::array();
  // Per edge, in the same order: its evidence (START and END edges hold by
  // definition: strength 1, required, not told).
  nlohmann::json evidence = nlohmann::json::array();
  std::map<std::pair<std::string, std::string>, const Precedence*> by_ids;
  const auto reduced = c.reduction();
  for (const auto& p : reduced)
    by_ids[{c.instance(p.before).id, c.instance(p.after).id}] = &p;
  for (const auto& [a, b] : task_graph_edges(c)) {
    edges.push_back({a, b});
    auto it = by_ids.find({a, b});
    const Precedence* p = it == by_ids.end() ? nullptr : it->second;
    evidence.push_back({{"from", a},
                        {"to", b},
                        {"strength", p != nullptr ? rounded_strength(p->strength) : 1.0},
                        {"required", true},
                        {"told", p != nullptr && p->told}});
  }
  nlohmann::json habits = nlohmann::json::array();
  for (const auto& p : drawn_habits(c)) {
    habits.push_back({{"from", c.instance(p.before).id},
                      {"to", c.instance(p.after).id},
                      {"strength", rounded_strength(p.strength)},
                      {"required", false},
                      {"told", false}});
  }
  return {{"nodes", nodes},
          {"edges", edges},
          {"edge_evidence", evidence},
          {"habits", habits},
          {"confidence", c.confidence().to_string()}};
}

nlohmann::json precedence_graph_json(const Model& model, const Constraints& c) {
  nlohmann::json out = precedence_graph_json(c);
  nlohmann::json members = nlohmann::json::object();
  for (const auto& i : c.instances()) {
    const Unit& unit = model.unit(i.unit);
    if (unit.members.size() < 2) continue;
    // "W+T#2" is done as "W#2 T#2".
    std::string suffix = i.id.size() > unit.id.size() ? i.id.substr(unit.id.size()) : "";
    nlohmann::json names = nlohmann::json::array();
    for (const auto& m : unit.members) names.push_back(m + suffix);
    members[i.id] = names;
  }
  out["members"] = members;
  return out;
}

std::vector<std::pair<std::string, std::string>> expand_members(
    const std::vector<std::pair<std::string, std::string>>& edges,
    const std::map<std::string, std::vector<std::string>>& members) {
  std::set<std::pair<std::string, std::string>> seen;
  std::vector<std::pair<std::string, std::string>> out;
  auto add = [&](const std::string& a, const std::string& b) {
    if (seen.emplace(a, b).second) out.emplace_back(a, b);
  };
  auto first = [&](const std::string& node) {
    auto it = members.find(node);
    return it == members.end() || it->second.empty() ? node : it->second.front();
  };
  auto last = [&](const std::string& node) {
    auto it = members.find(node);
    return it == members.end() || it->second.empty() ? node : it->second.back();
  };
  for (const auto& [node, names] : members) {
    for (std::size_t k = 1; k < names.size(); ++k) add(names[k - 1], names[k]);
  }
  for (const auto& [a, b] : edges) add(last(a), first(b));
  return out;
}

std::map<std::string, std::vector<std::string>> read_task_graph_members(
    const nlohmann::json& graph, const std::string& file) {
  std::map<std::string, std::vector<std::string>> out;
  if (!graph.is_object() || !graph.contains("members")) return out;
  const auto& members = graph["members"];
  auto bad = [&] {
    throw InputError(
        "expected \"members\" to map each node to its list of member names, such as "
        "{\"W+T\": [\"W\", \"T\"]}",
        Location{file, 0, 0});
  };
  if (!members.is_object()) bad();
  for (const auto& [node, names] : members.items()) {
    if (!names.is_array() || names.empty()) bad();
    for (const auto& name : names) {
      if (!name.is_string()) bad();
      out[node].push_back(name.get<std::string>());
    }
  }
  return out;
}

std::string precedence_graph_dot(const Constraints& c, const std::string& title,
                                 std::string_view note,
                                 const std::vector<std::string>& unit_notes) {
  // The font of every other picture (dot.hpp), not Graphviz's serif default.
  std::string out = "digraph " + dot_quote(title) + " {\n" + dot_font_attributes() +
                    "  rankdir=LR;\n  node [shape=box];\n";
  if (!note.empty()) out += "  label=" + dot_quote(wrapped_label(note)) + ";\n  labelloc=t;\n";
  out += "  \"START\" [shape=circle];\n  \"END\" [shape=doublecircle];\n";
  for (const auto& i : c.instances()) {
    out += "  " + dot_quote(i.id);
    std::string label = i.id;
    if (auto p = c.fixed_position(&i - c.instances().data()))
      label += " (always " + ordinal(*p) + ")";
    if (i.unit < unit_notes.size() && !unit_notes[i.unit].empty())
      label += "\n" + unit_notes[i.unit];
    if (label != i.id) out += " [label=" + dot_quote(label) + "]";
    out += ";\n";
  }
  std::set<std::pair<InstanceId, InstanceId>> told;
  for (const auto& p : c.reduction()) {
    if (p.told) told.emplace(p.before, p.after);
  }
  std::map<std::string, InstanceId> id_of;
  for (InstanceId i = 0; i < c.instances().size(); ++i) id_of[c.instance(i).id] = i;
  for (const auto& [a, b] : task_graph_edges(c)) {
    out += "  " + dot_quote(a) + " -> " + dot_quote(b);
    auto ia = id_of.find(a), ib = id_of.find(b);
    if (ia != id_of.end() && ib != id_of.end() && told.count({ia->second, ib->second}))
      out += " [penwidth=2, label=\"told\"]";
    out += ";\n";
  }
  // Habits: kept by the demonstrations, not required; dashed, with their
  // strength (docs/constraints.md, "Two decisions").
  for (const auto& p : drawn_habits(c)) {
    out += "  " + dot_quote(c.instance(p.before).id) + " -> " +
           dot_quote(c.instance(p.after).id) +
           " [style=dashed, constraint=false, label=" +
           dot_quote(strength_text(p.strength)) + "];\n";
  }
  return out + "}\n";
}

std::string precedence_graph_text(const Constraints& c) {
  std::string out;
  for (const auto& [a, b] : task_graph_edges(c)) out += a + " -> " + b + "\n";
  return out;
}

std::vector<std::pair<std::string, std::string>> read_task_graph(
    const nlohmann::json& graph, const std::string& file) {
  Location where{file, 0, 0};
  if (!graph.is_object() || !graph.contains("edges") || !graph["edges"].is_array()) {
    throw InputError(
        "expected a task graph {\"nodes\": [...], \"edges\": [[\"a\", \"b\"], ...]}",
        where);
  }
  std::set<std::pair<std::string, std::string>> seen;
  std::vector<std::pair<std::string, std::string>> edges;
  const auto& list = graph["edges"];
  for (std::size_t e = 0; e < list.size(); ++e) {
    const auto& edge = list[e];
    if (!edge.is_array() || edge.size() != 2 || !edge[0].is_string() ||
        !edge[1].is_string()) {
      throw InputError("edges[" + std::to_string(e) +
                           "]: expected [\"from\", \"to\"], got " + edge.dump(),
                       where);
    }
    std::pair<std::string, std::string> pair{edge[0].get<std::string>(),
                                             edge[1].get<std::string>()};
    if (seen.insert(pair).second) edges.push_back(std::move(pair));
  }
  return edges;
}

GraphComparison compare_graphs(
    const std::vector<std::pair<std::string, std::string>>& learned,
    const std::vector<std::pair<std::string, std::string>>& reference) {
  std::set<std::pair<std::string, std::string>> l(learned.begin(), learned.end());
  std::set<std::pair<std::string, std::string>> r(reference.begin(), reference.end());
  GraphComparison out;
  out.learned = l.size();
  out.reference = r.size();
  for (const auto& e : l) {
    if (r.count(e) != 0) {
      ++out.matched;
    } else {
      out.extra.push_back(e);
    }
  }
  for (const auto& e : r) {
    if (l.count(e) == 0) out.missing.push_back(e);
  }
  return out;
}

namespace {
std::optional<Amount> ratio(std::size_t k, std::size_t n) {
  if (n == 0) return std::nullopt;
  return Amount(static_cast<std::int64_t>(k), static_cast<std::int64_t>(n));
}
}  // namespace

std::optional<Amount> GraphComparison::precision() const {
  return ratio(matched, learned);
}
std::optional<Amount> GraphComparison::recall() const {
  return ratio(matched, reference);
}
// 2PR/(P+R) = 2 matched / (learned + reference), exactly.
std::optional<Amount> GraphComparison::f1() const {
  return ratio(2 * matched, learned + reference);
}

}  // namespace precon
