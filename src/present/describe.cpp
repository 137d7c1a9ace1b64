#include "present/describe.hpp"

#include <functional>

#include "formats/dot/dot.hpp"
#include "learn/normalize.hpp"
#include "learn/precondition_graph.hpp"
#include "learn/unit_log.hpp"
#include "precon/exec/run.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"
#include "util/strings.hpp"

namespace precon {

std::string graph_text(const Model& model, UnitId id) {
  const Unit& unit = model.unit(id);
  const PreconditionGraph& graph = model.graphs().at(id);
  NodeLabels labels(model.units());
  std::string out = unit.id;
  if (unit.members.size() > 1) {
    out += "  (generalized behavior:";
    for (const auto& m : unit.members) out += " " + m;
    out += ")";
  }
  out += "  in " + std::to_string(unit.demonstrations) + " of " +
         std::to_string(model.demonstration_count()) + " demonstrations\n";
  std::function<void(std::size_t, const std::string&)> walk =
      [&](std::size_t at, const std::string& prefix) {
        const auto& children = graph.nodes()[at].children;
        for (std::size_t i = 0; i < children.size(); ++i) {
          const GraphNode& node = graph.nodes()[children[i]];
          bool last = i + 1 == children.size();
          out += prefix + (last ? "└─ " : "├─ ") + labels(node);
          if (graph.points_to_root(node)) out += "  (back to " + unit.id + ")";
          out += "\n";
          walk(children[i], prefix + (last ? "   " : "│  "));
        }
      };
  walk(0, "");
  return out;
}

std::string graphs_text(const Model& model) {
  std::string out;
  for (UnitId u = 0; u < model.units().size(); ++u) {
    if (u > 0) out += "\n";
    out += graph_text(model, u);
  }
  return out;
}

std::string learned_text(const Model& model, const std::string& indent) {
  const Normalized& n = model.normalized();
  std::string out;
  for (const auto& r : n.removed) {
    out += indent + "removed " + r.behavior + ": in " + std::to_string(r.demonstrations) +
           " of " + std::to_string(r.of) + " demonstrations, below the threshold " +
           model.header().threshold.to_string() + "\n";
  }
  for (const auto& unit : n.units) {
    if (unit.members.size() > 1) {
      out += indent + "generalized behavior " + unit.id + ": always done consecutively\n";
    }
  }
  for (const auto& r : n.repeats) {
    std::string parts;
    for (const auto& p : r.parts)
      parts += (parts.empty() ? "" : " ") + format_step(r.behavior, p);
    out += indent + "repeat in demonstration " + std::to_string(r.demonstration + 1) +
           ": " + parts + " -> " + r.behavior + " total " + r.total.to_string() + "\n";
  }
  if (out.empty()) out = indent + "nothing removed, merged or repeated\n";
  return out;
}

std::string nothing_learned_text(const Model& model) {
  if (!model.units().empty()) return "";
  const std::vector<Removal>& removed = model.removed();
  if (removed.empty()) return "no behavior is left: the demonstrations have no steps";
  // The first few, so that a log of thousands of behaviors stays one line.
  constexpr std::size_t kNamed = 6;
  std::vector<std::string> support;
  for (std::size_t i = 0; i < removed.size() && i < kNamed; ++i)
    support.push_back(removed[i].behavior + " in " +
                      std::to_string(removed[i].demonstrations));
  if (removed.size() > kNamed)
    support.push_back("and " + std::to_string(removed.size() - kNamed) + " more");
  const Amount& threshold = model.threshold();
  return "every behavior was dropped as irrelevant, so no behavior is left: " +
         std::string(removed.size() == 1 ? "it is" : "each is") +
         " in fewer demonstrations than the threshold " + threshold.to_string() +
         " asks (" + percent(threshold.num(), threshold.den()) + " of " +
         std::to_string(model.demonstration_count()) + "): " + join(support, ", ") +
         "; a lower threshold (the task's threshold:) keeps the behaviors that some "
         "demonstrations leave out";
}

std::string execution_text(const SessionState& state) {
  std::string out = format_execution(state.steps, true) + "\n";
  std::size_t helper = 0;
  for (const auto& s : state.steps) helper += s.actor == Actor::helper ? 1 : 0;
  out += "outcome: " + std::string(to_string(state.outcome)) + " (" +
         count_noun(state.steps.size(), "step") + ": " +
         std::to_string(state.steps.size() - helper) + " by the robot, " +
         std::to_string(helper) + " by the helper" +
         (helper > 0 ? ", in [brackets]" : "") + ")\n";
  if (state.divergence) {
    out += "diverged at step " + std::to_string(state.divergence->step + 1) + ": " +
           state.divergence->message + "\n";
  }
  for (const auto& w : state.warnings) out += "warning: " + w + "\n";
  return out;
}

UnitId find_unit(const Model& model, const std::string& name, std::string_view what) {
  if (auto unit = model.unit_by_id(name)) return *unit;
  if (auto where = model.locate(name)) return where->unit;
  std::string named = std::string(what) + " " + name;
  if (const Removal* r = model.removal(name)) {
    throw InputError(named + ": it was removed as irrelevant (in " +
                     std::to_string(r->demonstrations) + " of " + std::to_string(r->of) +
                     " demonstrations), so it has no graph");
  }
  std::vector<std::string> known;
  for (const auto& unit : model.units()) known.push_back(unit.id);
  throw InputError(named + ": no such behavior (the model has: " + join(known, ", ") +
                   ")");
}

}  // namespace precon
