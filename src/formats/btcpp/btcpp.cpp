#include "formats/btcpp/btcpp.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "learn/unit_log.hpp"
#include "precon/exec/run.hpp"
#include "precon/exec/session.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/demonstration.hpp"
#include "task/decompose.hpp"
#include "util/markup.hpp"

namespace precon {
namespace {

constexpr const char* kMainTree = "Task";

// The <TreeNodesModel> that declares Step and its ports (what Groot2 shows),
// then the actions of behaviors with parameters, then its end.
constexpr const char* kNodesModel = R"(  <TreeNodesModel>
    <Action ID="Step">
      <input_port name="behavior" type="std::string">The precon behavior ID to do</input_port>
      <input_port name="amount" type="std::string">How much: exact text ("2", "0.5", "1/3")</input_port>
      <description>One precon step (docs/formats.md, "BehaviorTree.CPP")</description>
    </Action>
)";
constexpr const char* kNodesModelEnd = "  </TreeNodesModel>\n";
constexpr const char* kStepPorts =
    R"(      <input_port name="behavior" type="std::string">The precon behavior ID to do</input_port>
      <input_port name="amount" type="std::string">How much: exact text ("2", "0.5", "1/3")</input_port>
)";

// A tree with no step: BehaviorTree.CPP refuses a control node without a
// child, so the tree succeeds at once instead.
constexpr const char* kNothingToDo = R"(    <AlwaysSuccess name="nothing to do"/>)";

std::string indent(std::size_t depth) { return std::string(2 * depth, ' '); }

// A comment's text may not contain "--"; IDs and amounts never do, names may.
std::string comment_text(std::string text) {
  for (std::size_t at = text.find("--"); at != std::string::npos; at = text.find("--"))
    text.replace(at, 2, "- -");
  if (!text.empty() && text.back() == '-') text += ' ';
  return text;
}

// Kept apart from the other sources of a unity batch.
namespace btcpp_parameters {

// A port named as the parameter, but for the names BehaviorTree.CPP keeps
// for itself on a node (ID, name, _skipIf...) and Step's own ports.
std::string port_name(const std::string& parameter) {
  bool reserved = parameter == "ID" || parameter == "name" || parameter == "behavior" ||
                  parameter == "amount" ||
                  (!parameter.empty() && parameter.front() == '_');
  return reserved ? "arg_" + parameter : parameter;
}

std::string blackboard_entry(const std::string& key) { return "{" + key + "}"; }

// The blackboard key of one behavior's parameter, `Clean_toy`: each
// behavior its own, so that two behaviors with a parameter of the same name
// (Find's toy and Clean's toy) are given their objects apart.
std::string parameter_key(const std::string& behavior, const std::string& parameter) {
  return behavior + "_" + parameter;
}

// The actions the steps are: Step, or for a behavior with parameters
// (issue 36) Step_<behavior>, with a port per parameter. Made without a
// ParameterModel, or over a catalogue without parameters, every step is a
// Step, as before parameters existed.
class StepActions {
 public:
  StepActions() = default;
  StepActions(const ParameterModel& parameters, const Task& header)
      : parameters_(&parameters), header_(&header) {}

  // The behavior's spec when its steps are a Step_<behavior>, else nullptr.
  [[nodiscard]] const BehaviorSpec* parameterized(const std::string& behavior) const {
    if (header_ == nullptr) return nullptr;
    const BehaviorSpec* spec = header_->catalogue.find(behavior);
    return spec != nullptr && !spec->parameters.empty() ? spec : nullptr;
  }

  // The quantifier whose loop a behavior's steps run in ("every toy"), when
  // the behavior declares its parameter.
  [[nodiscard]] const Quantifier* loop(const std::string& behavior) const {
    const BehaviorSpec* spec = parameterized(behavior);
    if (spec == nullptr) return nullptr;
    const Quantifier* q = parameters_->quantifier(behavior);
    if (q == nullptr) return nullptr;
    for (const ParameterSpec& p : spec->parameters)
      if (p.name == q->parameter) return q;
    return nullptr;
  }

  // One step as an element; `given`, when not null, the step's own
  // arguments (an execution's).
  [[nodiscard]] std::string element(const Model& model, const std::string& behavior,
                                    const std::string& amount,
                                    const std::vector<Argument>* given) const {
    const BehaviorSpec* spec = parameterized(behavior);
    std::string out = spec == nullptr ? "<Step" : "<Step_" + behavior;
    const BehaviorSpec* named = model.catalogue().find(behavior);
    if (named != nullptr && !named->name.empty())
      out += " name=\"" + xml_escape(named->name) + "\"";
    out += " behavior=\"" + xml_escape(behavior) + "\" amount=\"" + xml_escape(amount) +
           "\"";
    if (spec != nullptr)
      for (const ParameterSpec& p : spec->parameters)
        out += " " + port_name(p.name) + "=\"" +
               xml_escape(value(behavior, p, given, given == nullptr)) + "\"";
    return out + "/>";
  }

  // A quantified behavior's step (lines, indented from the leaf's depth)
  // inside the loop over its queue: once per object in it.
  [[nodiscard]] static std::vector<std::string> looped(const Quantifier& q,
                                                       const std::string& step) {
    const std::string entry = blackboard_entry(parameter_key(q.behavior, q.parameter));
    return {"<LoopString queue=\"" + xml_escape(blackboard_entry(queue_key(q))) +
                "\" value=\"" + xml_escape(entry) +
                "\" if_empty=\"SUCCESS\">",
            "  " + step, "</LoopString>"};
  }

  // The <TreeNodesModel>: Step, then each behavior with parameters in
  // catalogue order.
  [[nodiscard]] std::string nodes_model() const {
    std::string out = kNodesModel;
    if (header_ != nullptr)
      for (const BehaviorSpec& spec : header_->catalogue.behaviors())
        if (!spec.parameters.empty()) out += action_model(spec);
    return out + kNodesModelEnd;
  }

 private:
  [[nodiscard]] static std::string queue_key(const Quantifier& q) {
    return q.behavior + "_" + q.parameter + "_queue";
  }

  // A port's value: the step's own argument; else, in the task tree, the
  // loop's entry for a quantified parameter; a constant; a number's
  // target; else the blackboard entry the controller fills.
  [[nodiscard]] std::string value(const std::string& behavior, const ParameterSpec& p,
                                  const std::vector<Argument>* given,
                                  bool in_plan) const {
    if (given != nullptr)
      for (const Argument& a : *given)
        if (a.name == p.name) return a.value;
    const Quantifier* q = in_plan ? loop(behavior) : nullptr;
    if (q != nullptr && q->parameter == p.name)
      return blackboard_entry(parameter_key(behavior, p.name));
    if (const LearnedParameter* learned = parameters_->find(behavior, p.name)) {
      if (learned->constant) return *learned->constant;
      if (p.kind == ParameterKind::number && learned->target)
        return learned->target->to_string();
    }
    return blackboard_entry(parameter_key(behavior, p.name));
  }

  [[nodiscard]] static std::string port_description(const ParameterSpec& p) {
    if (p.kind == ParameterKind::number)
      return p.unit.empty() ? "A number" : "A number in " + p.unit;
    std::string category;
    for (const auto& [key, value] : p.category)
      category += (category.empty() ? "" : ", ") + key + ": " + value;
    return category.empty() ? "An object" : "An object with " + category;
  }

  [[nodiscard]] static std::string action_model(const BehaviorSpec& spec) {
    std::string out =
        "    <Action ID=\"Step_" + xml_escape(spec.id) + "\">\n" + kStepPorts;
    for (const ParameterSpec& p : spec.parameters)
      out += "      <input_port name=\"" + xml_escape(port_name(p.name)) +
             "\" type=\"std::string\">" + xml_escape(port_description(p)) +
             "</input_port>\n";
    return out + "      <description>One precon step of " + xml_escape(spec.id) +
           " with its parameters (docs/interop.md, "
           "\"BehaviorTree.CPP\")</description>\n" +
           "    </Action>\n";
  }

  const ParameterModel* parameters_ = nullptr;
  const Task* header_ = nullptr;
};

}  // namespace btcpp_parameters
using btcpp_parameters::StepActions;

// The plan's instances and the order every tree must keep, by plan index
// (0 = done first): the learned precedence, closed, with each fixed-position
// instance after everything the plan does before it and before everything
// after it. All planned instances are done, so any order that keeps these
// puts a fixed instance where the plan put it.
class PlanOrder {
 public:
  PlanOrder(const Constraints& c, const std::vector<UnitId>& plan) {
    std::vector<std::size_t> occurrences;
    for (UnitId unit : plan) {
      if (unit >= occurrences.size()) occurrences.resize(unit + 1, 0);
      if (auto id = c.instance_of(unit, ++occurrences[unit])) instances_.push_back(*id);
    }
    std::size_t n = instances_.size();
    words_ = (n + 63) / 64;
    before_.assign(n, std::vector<std::uint64_t>(words_, 0));
    std::vector<bool> fixed(n);
    for (std::size_t i = 0; i < n; ++i)
      fixed[i] = c.fixed_position(instances_[i]).has_value();
    // In plan order, so that each instance's predecessors are closed first;
    // the latest first, so that a predecessor already implied adds nothing
    // (a chain costs one merge a step). An edge the plan goes against (a
    // relaxed plan) is left out: the tree is the plan.
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i; j-- > 0;) {
        if (precedes(j, i)) continue;
        if (!fixed[i] && !fixed[j] && !c.precedes(instances_[j], instances_[i])) continue;
        set(j, i);
        for (std::size_t w = 0; w < words_; ++w) before_[i][w] |= before_[j][w];
      }
    }
  }

  [[nodiscard]] std::size_t size() const { return instances_.size(); }
  [[nodiscard]] InstanceId instance(std::size_t i) const { return instances_[i]; }
  [[nodiscard]] bool precedes(std::size_t a, std::size_t b) const {
    return ((before_[b][a / 64] >> (a % 64)) & 1U) != 0;
  }

 private:
  void set(std::size_t a, std::size_t b) {
    before_[b][a / 64] |= std::uint64_t{1} << (a % 64);
  }

  std::vector<InstanceId> instances_;
  std::size_t words_ = 0;
  std::vector<std::vector<std::uint64_t>> before_;  // [b]: the bits of every a before b
};

// The plan as a tree whose left-to-right order is the plan, by contiguous
// stretches of it (plan indices [first, last)): a Sequence where every step
// of a stretch precedes every step after it, a Parallel of stretches no
// order relates, and otherwise a Sequence of layers, each a Parallel of
// consecutive steps no order relates. Every order the tree allows keeps
// PlanOrder.
class TreeWriter {
 public:
  TreeWriter(const Model& model, const Constraints& c, const PlanOrder& order,
             const StepActions& actions)
      : model_(model), c_(c), order_(order), actions_(actions) {}

  // The steps a node can start and end with, in some order it allows.
  struct Ends {
    std::vector<std::size_t> first;
    std::vector<std::size_t> last;
  };

  std::string node(std::size_t first, std::size_t last, std::size_t depth, Ends& ends) {
    if (last - first == 1) return leaf(first, depth, ends);
    std::vector<std::size_t> cuts = series_cuts(first, last);
    if (!cuts.empty()) return block("Sequence", pieces(first, last, cuts), depth, ends);
    cuts = parallel_cuts(first, last);
    if (!cuts.empty()) return block("Parallel", pieces(first, last, cuts), depth, ends);
    return layers(first, last, depth, ends);
  }

  // The plan itself, one Sequence.
  std::string sequence(std::size_t depth) {
    std::string out = indent(depth) + "<Sequence>\n";
    Ends ends;
    for (std::size_t i = 0; i < order_.size(); ++i) out += leaf(i, depth + 1, ends);
    return out + indent(depth) + "</Sequence>\n";
  }

  // Whether some order the tree allows puts a behavior right after itself
  // (two steps that read as one, which the planner avoids): the tree is then
  // the plan as one Sequence.
  [[nodiscard]] bool repeats_a_behavior() const { return repeats_; }

 private:
  using Stretch = std::pair<std::size_t, std::size_t>;

  // Whether `b` done right after `a` would continue a's last behavior.
  [[nodiscard]] bool touching(std::size_t a, std::size_t b) const {
    return unit_of(a).members.back() == unit_of(b).members.front();
  }
  // What keeps two steps out of one Parallel: an order, or the risk of
  // touching in either order.
  [[nodiscard]] bool bound(std::size_t a, std::size_t b) const {
    return order_.precedes(a, b) || touching(a, b) || touching(b, a);
  }
  [[nodiscard]] const Unit& unit_of(std::size_t i) const {
    return model_.unit(c_.instance(order_.instance(i)).unit);
  }

  // The cuts m in (first, last) with every step before m preceding every
  // step from m on: no step b >= m has an unrelated step in [first, m).
  [[nodiscard]] std::vector<std::size_t> series_cuts(std::size_t first,
                                                     std::size_t last) const {
    std::vector<std::size_t> lowest(last - first, last);  // lowest unrelated before b
    for (std::size_t b = first; b < last; ++b)
      for (std::size_t a = first; a < b; ++a)
        if (!order_.precedes(a, b)) {
          lowest[b - first] = a;
          break;
        }
    return cuts_where(first, last, lowest);
  }

  // The cuts m with nothing binding a step before m to one from m on.
  [[nodiscard]] std::vector<std::size_t> parallel_cuts(std::size_t first,
                                                       std::size_t last) const {
    std::vector<std::size_t> lowest(last - first, last);  // lowest bound before b
    for (std::size_t b = first; b < last; ++b)
      for (std::size_t a = first; a < b; ++a)
        if (bound(a, b)) {
          lowest[b - first] = a;
          break;
        }
    return cuts_where(first, last, lowest);
  }

  // The cuts m that no step b >= m reaches across: lowest[b] >= m for all.
  [[nodiscard]] static std::vector<std::size_t> cuts_where(
      std::size_t first, std::size_t last, const std::vector<std::size_t>& lowest) {
    std::vector<std::size_t> cuts;
    std::size_t reach = last;  // the minimum of lowest[b] over b >= m
    for (std::size_t m = last - 1; m > first; --m) {
      reach = std::min(reach, lowest[m - first]);
      if (reach >= m) cuts.push_back(m);
    }
    std::reverse(cuts.begin(), cuts.end());
    return cuts;
  }

  [[nodiscard]] static std::vector<Stretch> pieces(std::size_t first, std::size_t last,
                                                   const std::vector<std::size_t>& cuts) {
    std::vector<Stretch> out;
    std::size_t from = first;
    for (std::size_t m : cuts) {
      out.emplace_back(from, m);
      from = m;
    }
    out.emplace_back(from, last);
    return out;
  }

  // Neither cut exists (an "N": a before c, b before c and d; or an order the
  // plan interleaves): a Sequence of layers, each the longest run of
  // consecutive steps nothing binds.
  std::string layers(std::size_t first, std::size_t last, std::size_t depth, Ends& ends) {
    std::vector<Stretch> runs;
    for (std::size_t b = first; b < last; ++b) {
      bool joins = !runs.empty();
      for (std::size_t a = joins ? runs.back().first : b; joins && a < b; ++a)
        joins = !bound(a, b);
      if (joins)
        runs.back().second = b + 1;
      else
        runs.emplace_back(b, b + 1);
    }
    std::string out =
        indent(depth) + "<!-- layers in the plan's order (docs/formats.md) -->\n";
    // Each run a leaf, or a Parallel of its single steps (no cut needed:
    // nothing binds them).
    out += indent(depth) + "<Sequence>\n";
    std::vector<Ends> parts;
    for (const auto& [from, to] : runs) {
      parts.emplace_back();
      if (to - from == 1) {
        out += leaf(from, depth + 1, parts.back());
        continue;
      }
      std::vector<Stretch> singles;
      for (std::size_t x = from; x < to; ++x) singles.emplace_back(x, x + 1);
      out += block("Parallel", singles, depth + 1, parts.back());
    }
    join_in_sequence(parts, ends);
    return out + indent(depth) + "</Sequence>\n";
  }

  std::string block(const std::string& kind, const std::vector<Stretch>& parts,
                    std::size_t depth, Ends& ends) {
    std::string out = indent(depth) + "<" + kind;
    // Every child must succeed, and one failure fails the block.
    if (kind == "Parallel")
      out +=
          " success_count=\"" + std::to_string(parts.size()) + "\" failure_count=\"1\"";
    out += ">\n";
    std::vector<Ends> children(parts.size());
    for (std::size_t k = 0; k < parts.size(); ++k)
      out += node(parts[k].first, parts[k].second, depth + 1, children[k]);
    if (kind == "Parallel") {
      // Any child may start or end it (with an asynchronous Step, interleaved).
      for (const Ends& child : children) {
        ends.first.insert(ends.first.end(), child.first.begin(), child.first.end());
        ends.last.insert(ends.last.end(), child.last.begin(), child.last.end());
      }
    } else {
      join_in_sequence(children, ends);
    }
    return out + indent(depth) + "</" + kind + ">\n";
  }

  // The ends of a Sequence of parts, noting when a part's possible last step
  // and the next part's possible first one touch.
  void join_in_sequence(const std::vector<Ends>& parts, Ends& ends) {
    for (std::size_t k = 0; k + 1 < parts.size(); ++k)
      for (std::size_t a : parts[k].last)
        for (std::size_t b : parts[k + 1].first) repeats_ = repeats_ || touching(a, b);
    ends.first = parts.front().first;
    ends.last = parts.back().last;
  }

  // A member's total as the steps that do it: the fewest amounts it may do
  // in one step (Model::allowed_amounts), larger first, as the planner does them
  // (St 5 with 1-4 allowed: St(4) St(1)); a Step never asks for more than
  // one step can do.
  [[nodiscard]] std::vector<std::string> step_elements(const std::string& behavior,
                                                       const Amount& total) const {
    std::vector<std::string> out;
    std::vector<Amount> parts{total};
    const std::vector<Amount>& allowed = model_.allowed_amounts(behavior);
    if (!allowed.empty()) {
      Decomposition d = decompose(total, allowed);
      if (!d.parts.empty()) parts = std::move(d.parts);
    }
    for (const Amount& part : parts)
      out.push_back(actions_.element(model_, behavior, part.to_string(), nullptr));
    return out;
  }

  // A Step, or the steps of a unit (a generalized behavior's members, a
  // total done in more than one step) as a Sequence named by the unit, each
  // amount a literal: nothing passes through a SubTree port.
  std::string leaf(std::size_t i, std::size_t depth, Ends& ends) {
    ends.first = {i};
    ends.last = {i};
    const Instance& instance = c_.instance(order_.instance(i));
    const Unit& unit = model_.unit(instance.unit);
    // Each step one line, but a quantified member: a loop doing its first
    // step once per object (the plan's other steps of it were its
    // demonstrations' other objects).
    std::vector<std::vector<std::string>> blocks;
    for (std::size_t m = 0; m < unit.members.size(); ++m) {
      std::vector<std::string> steps = step_elements(unit.members[m], instance.totals[m]);
      if (const Quantifier* q = actions_.loop(unit.members[m])) {
        blocks.push_back(StepActions::looped(*q, steps.front()));
        continue;
      }
      for (std::string& step : steps) blocks.push_back({std::move(step)});
    }
    auto lines = [](const std::vector<std::string>& block, std::size_t at) {
      std::string text;
      for (const std::string& line : block) text += indent(at) + line + "\n";
      return text;
    };
    if (blocks.size() == 1) return lines(blocks.front(), depth);
    std::string out = indent(depth) + "<Sequence name=\"" + xml_escape(unit.id) + "\">\n";
    for (const auto& block : blocks) out += lines(block, depth + 1);
    return out + indent(depth) + "</Sequence>\n";
  }

  const Model& model_;
  const Constraints& c_;
  const PlanOrder& order_;
  const StepActions& actions_;
  bool repeats_ = false;
};

std::string document(const std::string& comment, const std::string& main,
                     const StepActions& actions) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- " + comment_text(comment) +
         " -->\n<root BTCPP_format=\"4\" main_tree_to_execute=\"" + kMainTree +
         "\">\n  <BehaviorTree ID=\"" + kMainTree + "\">\n" + main +
         "  </BehaviorTree>\n" + actions.nodes_model() + "</root>\n";
}

std::string title(const Model& model) {
  return model.header().name.empty() ? std::string("task") : model.header().name;
}

std::string task_tree(const Model& model, const Constraints& c,
                      const std::vector<UnitId>& plan, const StepActions& actions) {
  PlanOrder order(c, plan);
  std::string main = std::string(kNothingToDo) + "\n";
  if (order.size() > 0) {
    TreeWriter writer(model, c, order, actions);
    TreeWriter::Ends ends;
    main = writer.node(0, order.size(), 2, ends);
    if (writer.repeats_a_behavior()) main = writer.sequence(2);
  }
  return document("precon: the learned order of " + title(model) +
                      " as a BehaviorTree.CPP tree (docs/formats.md)",
                  main, actions);
}

std::string execution_tree(const Model& model, const SessionState& state,
                           const StepActions& actions,
                           const std::vector<std::vector<Argument>>* arguments) {
  std::string main = "    <Sequence>\n";
  bool robot = false;
  for (std::size_t i = 0; i < state.steps.size(); ++i) {
    const ExecutedStep& step = state.steps[i];
    std::string text = format_step(step.behavior, step.amount);
    if (step.actor == Actor::helper) {
      // The helper's step as it said it, with its arguments (the objects it
      // used): a comment, for it is not the robot's to do.
      if (!step.arguments.empty()) text = format_step(given_step(step));
      main += "      <!-- helper: " + comment_text(text) + " -->\n";
    } else if (step.ignored) {
      main += "      <!-- ignored: " + comment_text(text) + " -->\n";
    } else {
      robot = true;
      const std::vector<Argument>* given =
          arguments != nullptr && i < arguments->size() ? &(*arguments)[i] : nullptr;
      static const std::vector<Argument> kNone;
      if (arguments != nullptr && given == nullptr) given = &kNone;
      main += "      " +
              actions.element(model, step.behavior, step.amount.to_string(), given) +
              "\n";
    }
  }
  if (!robot) main += "  " + std::string(kNothingToDo) + "\n";
  main += "    </Sequence>\n";
  return document("precon: one execution of " + title(model) +
                      " as a BehaviorTree.CPP tree (docs/formats.md)",
                  main, actions);
}

}  // namespace

std::string btcpp_task_tree(const Model& model, const Constraints& c,
                            const std::vector<UnitId>& plan) {
  return task_tree(model, c, plan, StepActions{});
}

std::string btcpp_task_tree(const Model& model, const Constraints& c,
                            const std::vector<UnitId>& plan,
                            const ParameterModel& parameters, const Task& header) {
  return task_tree(model, c, plan, StepActions(parameters, header));
}

std::string btcpp_task_tree(LearnedTask& task, const ConstraintOptions& options) {
  SessionState plan =
      execute(task.shared_model(), task.policy(Mode::generalize, options), 0);
  // With parameters, their ports (nothing is learned for a task without).
  if (task.model().has_parameters())
    return btcpp_task_tree(task.model(), *task.constraints(options), plan.history,
                           *task.parameters(), task.model().header());
  return btcpp_task_tree(task.model(), *task.constraints(options), plan.history);
}

std::string btcpp_execution_tree(const Model& model, const SessionState& state) {
  return execution_tree(model, state, StepActions{}, nullptr);
}

std::string btcpp_execution_tree(const Model& model, const SessionState& state,
                                 const ParameterModel& parameters, const Task& header,
                                 const std::vector<std::vector<Argument>>& arguments) {
  return execution_tree(model, state, StepActions(parameters, header), &arguments);
}

}  // namespace precon
