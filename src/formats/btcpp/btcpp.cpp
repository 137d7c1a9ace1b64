#include "formats/btcpp/btcpp.hpp"

#include <algorithm>
#include <cstddef>
#include <numeric>
#include <string>
#include <vector>

#include "learn/unit_log.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/demonstration.hpp"
#include "util/markup.hpp"

namespace precon {
namespace {

constexpr const char* kMainTree = "Task";  // no unit ID: generalized ones have '+'

// The <TreeNodesModel> that declares Step and its ports (what Groot2 shows).
constexpr const char* kNodesModel = R"(  <TreeNodesModel>
    <Action ID="Step">
      <input_port name="behavior" type="std::string">The precon behavior ID to do</input_port>
      <input_port name="amount" type="std::string">How much: exact text ("2", "0.5", "1/3")</input_port>
      <description>One precon step (docs/formats.md, "BehaviorTree.CPP")</description>
    </Action>
  </TreeNodesModel>
)";

std::string indent(std::size_t depth) { return std::string(2 * depth, ' '); }

// A comment's text may not contain "--"; IDs and amounts never do, names may.
std::string comment_text(std::string text) {
  for (std::size_t at = text.find("--"); at != std::string::npos; at = text.find("--"))
    text.replace(at, 2, "- -");
  if (!text.empty() && text.back() == '-') text += ' ';
  return text;
}

std::string step_element(const Model& model, const std::string& behavior,
                         const std::string& amount) {
  std::string out = "<Step";
  const BehaviorSpec* spec = model.catalogue().find(behavior);
  if (spec != nullptr && !spec->name.empty())
    out += " name=\"" + xml_escape(spec->name) + "\"";
  out += " behavior=\"" + xml_escape(behavior) + "\" amount=\"" + xml_escape(amount) +
         "\"/>";
  return out;
}

// The series-parallel decomposition of the planned instances' order.
class TreeWriter {
 public:
  TreeWriter(const Model& model, const Constraints& c) : model_(model), c_(c) {}

  std::string node(const std::vector<InstanceId>& set, std::size_t depth) {
    if (set.size() == 1) return leaf(set.front(), depth);
    auto parts = components(set, /*related=*/true);
    if (parts.size() > 1) return block("Parallel", parts, depth);
    parts = components(set, /*related=*/false);
    if (parts.size() > 1) {
      order_series(parts, set);
      return block("Sequence", parts, depth);
    }
    return layers(set, depth);
  }

  [[nodiscard]] std::string subtrees() const {
    std::string out;
    for (UnitId unit : generalized_) {
      const Unit& u = model_.unit(unit);
      out += "  <BehaviorTree ID=\"" + xml_escape(u.id) + "\">\n    <Sequence>\n";
      for (std::size_t m = 0; m < u.members.size(); ++m) {
        out +=
            "      " +
            step_element(model_, u.members[m], "{amount_" + std::to_string(m + 1) + "}") +
            "\n";
      }
      out += "    </Sequence>\n  </BehaviorTree>\n";
    }
    return out;
  }

 private:
  [[nodiscard]] bool related(InstanceId a, InstanceId b) const {
    return c_.precedes(a, b) || c_.precedes(b, a);
  }

  // The connected components of the comparability graph (`related`) or of
  // its complement, each ascending, in the order of their first instance.
  [[nodiscard]] std::vector<std::vector<InstanceId>> components(
      const std::vector<InstanceId>& set, bool related_edges) const {
    std::vector<int> part(set.size(), -1);
    std::vector<std::vector<InstanceId>> out;
    for (std::size_t start = 0; start < set.size(); ++start) {
      if (part[start] >= 0) continue;
      int id = static_cast<int>(out.size());
      out.emplace_back();
      std::vector<std::size_t> stack{start};
      part[start] = id;
      while (!stack.empty()) {
        std::size_t x = stack.back();
        stack.pop_back();
        out.back().push_back(set[x]);
        for (std::size_t y = 0; y < set.size(); ++y) {
          if (part[y] >= 0 || related(set[x], set[y]) != related_edges) continue;
          part[y] = id;
          stack.push_back(y);
        }
      }
      std::sort(out.back().begin(), out.back().end());
    }
    return out;
  }

  // Series parts are totally ordered: every instance of an earlier part
  // precedes every one of a later part, so the fewest predecessors decide.
  void order_series(std::vector<std::vector<InstanceId>>& parts,
                    const std::vector<InstanceId>& set) const {
    auto fewest = [&](const std::vector<InstanceId>& part) {
      std::size_t best = set.size();
      for (InstanceId x : part) best = std::min(best, predecessors_in(x, set));
      return best;
    };
    std::vector<std::pair<std::size_t, std::size_t>> keys;
    for (std::size_t i = 0; i < parts.size(); ++i) keys.emplace_back(fewest(parts[i]), i);
    std::sort(keys.begin(), keys.end());
    std::vector<std::vector<InstanceId>> sorted;
    for (const auto& key : keys) sorted.push_back(std::move(parts[key.second]));
    parts = std::move(sorted);
  }

  [[nodiscard]] std::size_t predecessors_in(InstanceId x,
                                            const std::vector<InstanceId>& set) const {
    return static_cast<std::size_t>(std::count_if(
        set.begin(), set.end(), [&](InstanceId y) { return c_.precedes(y, x); }));
  }

  // Not series-parallel (an "N": a before c, b before c and d): a Sequence of
  // layers by the longest chain of predecessors, each layer an antichain.
  std::string layers(const std::vector<InstanceId>& set, std::size_t depth) {
    std::vector<std::size_t> level(set.size(), 0);
    // `set` is ascending by instance, not topological: relax until stable
    // (at most |set| rounds, the longest chain).
    for (bool changed = true; changed;) {
      changed = false;
      for (std::size_t i = 0; i < set.size(); ++i)
        for (std::size_t j = 0; j < set.size(); ++j)
          if (c_.precedes(set[j], set[i]) && level[i] < level[j] + 1) {
            level[i] = level[j] + 1;
            changed = true;
          }
    }
    std::size_t top = *std::max_element(level.begin(), level.end());
    std::vector<std::vector<InstanceId>> parts(top + 1);
    for (std::size_t i = 0; i < set.size(); ++i) parts[level[i]].push_back(set[i]);
    std::string out = indent(depth) +
                      "<!-- not series-parallel: layers by longest chain of predecessors "
                      "(docs/formats.md) -->\n";
    out += indent(depth) + "<Sequence>\n";
    for (const auto& part : parts) {
      if (part.size() == 1) {
        out += leaf(part.front(), depth + 1);
      } else {
        std::vector<std::vector<InstanceId>> singles;
        for (InstanceId x : part) singles.push_back({x});
        out += block("Parallel", singles, depth + 1);
      }
    }
    return out + indent(depth) + "</Sequence>\n";
  }

  std::string block(const std::string& kind,
                    const std::vector<std::vector<InstanceId>>& parts,
                    std::size_t depth) {
    std::string out = indent(depth) + "<" + kind;
    // Every child must succeed, and one failure fails the block.
    if (kind == "Parallel")
      out +=
          " success_count=\"" + std::to_string(parts.size()) + "\" failure_count=\"1\"";
    out += ">\n";
    for (const auto& part : parts) out += node(part, depth + 1);
    return out + indent(depth) + "</" + kind + ">\n";
  }

  std::string leaf(InstanceId id, std::size_t depth) {
    const Instance& instance = c_.instance(id);
    const Unit& unit = model_.unit(instance.unit);
    if (unit.members.size() == 1)
      return indent(depth) +
             step_element(model_, unit.members.front(),
                          instance.totals.front().to_string()) +
             "\n";
    if (std::find(generalized_.begin(), generalized_.end(), instance.unit) ==
        generalized_.end()) {
      generalized_.push_back(instance.unit);
    }
    std::string out = indent(depth) + "<SubTree ID=\"" + xml_escape(unit.id) + "\"";
    for (std::size_t m = 0; m < unit.members.size(); ++m)
      out += " amount_" + std::to_string(m + 1) + "=\"" + instance.totals[m].to_string() +
             "\"";
    return out + "/>\n";
  }

  const Model& model_;
  const Constraints& c_;
  std::vector<UnitId> generalized_;  // in order of first use
};

std::string document(const std::string& comment, const std::string& main,
                     const std::string& subtrees) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- " + comment_text(comment) +
         " -->\n<root BTCPP_format=\"4\" main_tree_to_execute=\"" + kMainTree +
         "\">\n  <BehaviorTree ID=\"" + kMainTree + "\">\n" + main +
         "  </BehaviorTree>\n" + subtrees + kNodesModel + "</root>\n";
}

std::string title(const Model& model) {
  return model.header().name.empty() ? std::string("task") : model.header().name;
}

}  // namespace

std::string btcpp_task_tree(const Model& model, const Constraints& c) {
  std::vector<InstanceId> planned;
  for (InstanceId id = 0; id < c.instances().size(); ++id)
    if (c.instance(id).planned) planned.push_back(id);
  TreeWriter writer(model, c);
  std::string main =
      planned.empty() ? std::string("    <Sequence/>\n") : writer.node(planned, 2);
  return document("precon: the learned order of " + title(model) +
                      " as a BehaviorTree.CPP tree (docs/formats.md)",
                  main, writer.subtrees());
}

std::string btcpp_execution_tree(const Model& model, const SessionState& state) {
  std::string main = "    <Sequence>\n";
  for (const ExecutedStep& step : state.steps) {
    std::string text = format_step(step.behavior, step.amount);
    if (step.actor == Actor::helper) {
      main += "      <!-- helper: " + comment_text(text) + " -->\n";
    } else if (step.ignored) {
      main += "      <!-- ignored: " + comment_text(text) + " -->\n";
    } else {
      main +=
          "      " + step_element(model, step.behavior, step.amount.to_string()) + "\n";
    }
  }
  main += "    </Sequence>\n";
  return document("precon: one execution of " + title(model) +
                      " as a BehaviorTree.CPP tree (docs/formats.md)",
                  main, "");
}

}  // namespace precon
