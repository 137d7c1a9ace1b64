// What the demonstrations say of the behaviors' parameters, the state of the
// world and "all of them" (issue 36; the thesis's Chapter 5, the
// generalizations it names and could not make; docs/parameters.md).
//
// Learned beside the precondition graphs and the constraints, never inside
// them: those see behaviors and amounts as always (a parameter's value does
// not split a behavior: where the value depends on the world or on another
// argument, a rule below chooses it). A task without parameters has an empty
// ParameterModel and nothing here changes what precon does with it.
//
// Plain data: every rule says how much evidence stands behind it.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "precon/learn/fwd.hpp"
#include "precon/task/task.hpp"

namespace precon {

// A test of one attribute: "toy.color = yellow", "bowl_3.empty = true",
// "toy.color ≠ yellow" (negated). `subject` names an argument of the same
// step (its object is tested), or an object of the world.
struct AttributeTest {
  std::string subject;
  std::string attribute;
  std::string value;
  bool negated = false;
  friend bool operator==(const AttributeTest&, const AttributeTest&) = default;
};

// A set of objects described by their attributes: those whose attributes
// include `shared` and, when `varying` is set, whose `varying` attribute is
// one of `values`: "a toy that is blue or yellow" is shared {kind: toy},
// varying "color", values {blue, yellow}; "any toy" is shared {kind: toy}.
// `excluded` are pairs the objects must not have ("the other toys": not
// yellow).
struct Category {
  Attributes shared{};
  std::string varying{};
  std::vector<std::string> values{};
  Attributes excluded{};
  friend bool operator==(const Category&, const Category&) = default;
};

// Whether `attributes` (an object's) belong to `category`.
[[nodiscard]] bool in_category(const Attributes& attributes, const Category& category);

// A decision list: the first case whose tests all hold gives the answer,
// else `otherwise`. Learned from the demonstrations' choices, each case with
// the decisions it covers; `correct` of `decisions` is how many of the
// demonstrations' own choices the whole list reproduces.
struct DecisionCase {
  std::vector<AttributeTest> when{};
  std::string then{};
  std::size_t support = 0;  // decisions of the demonstrations it covers
  friend bool operator==(const DecisionCase&, const DecisionCase&) = default;
};
struct DecisionList {
  std::vector<DecisionCase> cases{};
  std::string otherwise{};
  std::size_t correct = 0;
  std::size_t decisions = 0;
  friend bool operator==(const DecisionList&, const DecisionList&) = default;
};

// Which of the objects that qualify a step takes: those meeting every test
// of `prefer` (tests on the candidate, subject "" ), then the one with the
// least (`descending`: the most) `order_by` attribute ("the nearest empty
// bowl": prefer empty = true, order_by distance). Empty when the
// demonstrations' choices follow no such rule (then: the first not used).
struct ObjectChoice {
  std::vector<AttributeTest> prefer{};
  std::string order_by{};
  bool descending = false;
  std::size_t correct = 0;    // the demonstrations' choices it reproduces
  std::size_t decisions = 0;  // choices among two or more qualifying objects
  friend bool operator==(const ObjectChoice&, const ObjectChoice&) = default;
};

// "Would red_toy do as Clean's toy?" (issue 36): where the category's
// consistent hypotheses disagree on an object, the one whose answer splits
// their posterior most evenly. `hypotheses` (distinct in their members among
// the objects) with `weights`, their posterior (each the likelihood of the
// teacher's choices under it, normalized: equal priors), likeliest first;
// `yes`, the posterior mass of those that take `object` in.
struct CategoryAsk {
  std::string object{};
  double yes = 0;
  std::vector<Category> hypotheses{};
  std::vector<double> weights{};
  friend bool operator==(const CategoryAsk&, const CategoryAsk&) = default;
};

// One parameter of one behavior, generalized from the values it was given.
struct LearnedParameter {
  std::string behavior;
  std::string name;
  ParameterKind kind = ParameterKind::object;
  std::size_t uses = 0;  // steps that gave it a value
  // The distinct values seen, in the order first seen.
  std::vector<std::string> seen{};
  // Always the same value: that value (then nothing below is used to choose).
  std::optional<std::string> constant{};

  // kind object: the set the values were drawn from, how many objects (of
  // the task, or of its scenes and states) have its shared attributes (the
  // evidence: `seen` of `available`), and whether every one of them was
  // seen ("any").
  Category category{};
  std::size_t available = 0;
  bool any = false;
  // How many other categories the demonstrations fit as well (as likely,
  // with other members among the objects; docs/parameters.md, "An object
  // parameter: the category"): then `category` is the one preferred, not
  // determined, and `alternative` is the first other (in the stated order).
  std::size_t alternatives = 0;
  std::optional<Category> alternative{};
  // What to ask the teacher of the category, when the demonstrations and
  // the told objects leave it uncertain (never for a constant).
  std::optional<CategoryAsk> ask{};
  // The value chosen by another argument or the world ("place = box when
  // toy.color = yellow, else shelf"), when the demonstrations show one.
  std::optional<DecisionList> rule{};
  // Which qualifying object is taken ("the nearest empty bowl").
  std::optional<ObjectChoice> choice{};

  // kind number: the range seen and the target (their mean), in `unit`.
  std::optional<Amount> low{};
  std::optional<Amount> high{};
  std::optional<Amount> target{};
  std::string unit{};

  friend bool operator==(const LearnedParameter&, const LearnedParameter&) = default;
};

// "Put every yellow toy in the box": in every demonstration `behavior` was
// done once for each object of `category` present in its world (as many
// times as there were), the object given as `parameter`. Executed, it is
// done once per such object present, whatever their number; a demonstration
// that leaves one out breaks it.
struct Quantifier {
  std::string behavior;
  std::string parameter;
  Category category{};
  std::size_t demonstrations = 0;     // the demonstrations that show it (all)
  std::vector<std::size_t> counts{};  // objects done, per demonstration
  friend bool operator==(const Quantifier&, const Quantifier&) = default;
};

// A choice between behaviors made by the state of the world: where
// `options` qualified, the teacher did the one `rule` gives in the state
// before it ("Tu when bread.toasted = false, else Ha").
struct BehaviorChoice {
  std::vector<std::string> options{};
  DecisionList rule{};
  friend bool operator==(const BehaviorChoice&, const BehaviorChoice&) = default;
};

struct ParameterModel {
  std::vector<LearnedParameter>
      parameters{};  // by behavior (catalogue order), then parameter
  std::vector<Quantifier> quantifiers{};
  std::vector<BehaviorChoice> choices{};

  [[nodiscard]] bool empty() const {
    return parameters.empty() && quantifiers.empty() && choices.empty();
  }
  [[nodiscard]] const LearnedParameter* find(std::string_view behavior,
                                             std::string_view parameter) const;
  [[nodiscard]] const Quantifier* quantifier(std::string_view behavior) const;
  friend bool operator==(const ParameterModel&, const ParameterModel&) = default;
};

// Learns from a validated task's demonstrations (their arguments and
// states) over its catalogue's parameters and its objects. Deterministic;
// empty for a task whose catalogue declares no parameter and whose
// demonstrations record no state (choices between behaviors need only
// states). docs/parameters.md, "What is learned", states each rule.
[[nodiscard]] ParameterModel learn_parameters(const Task& task);

// The same, from a model's demonstrations (what learn_parameters of
// model.build_task() learns), read from its event log and parameters
// without a task made of them.
[[nodiscard]] ParameterModel learn_parameters(const Model& model);

// A category in words, without its article, the one wording of every
// saying of parameters (describe_parameters, check's messages): "yellow
// toy", "empty bowl", "toy that is blue or yellow", "toy that is not
// yellow", "toy whose place is box" (a value naming an object of `header` is
// a relation), "object". `declared`: attributes the parameter's declaration
// requires, read as if shared.
[[nodiscard]] std::string describe_category(const Task& header, const Category& category,
                                            const Attributes& declared = {});

// What was learned, in words, a line each ("Clean's toy: a toy that is blue
// or yellow (2 of 3 toys seen, in 4 steps)", "Put: every toy (in 3 of 3
// demonstrations: 2, 3, 4 toys)", "Push's distance: 10 cm (seen 8–12)").
[[nodiscard]] std::vector<std::string> describe_parameters(const ParameterModel& model,
                                                           const Task& header);

}  // namespace precon
