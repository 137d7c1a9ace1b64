// What precon asks the teacher (issue 31; docs/constraints.md, "Questions"):
// the questions whose answers decide the most of what the demonstrations
// leave open, best first.
//
// Private: include "precon/exec/learned_task.hpp", which includes this
// (docs/development.md, "The public API").
#pragma once
// IWYU pragma: private, include "precon/exec/learned_task.hpp"

#include <cstddef>
#include <string>
#include <vector>

#include "precon/learn/constraints.hpp"
#include "precon/learn/fwd.hpp"
#include "precon/task/told.hpp"

namespace precon {

enum class QuestionKind {
  preconditions,  // "What must be done before Y?": Y's told preconditions
  required,       // "Is Y needed every time?": required or optional
  alternatives,   // "Are L and M alternatives?": a choice or independent
  category,       // "Would red_toy do as Clean's toy?": fits or does_not_fit
};

[[nodiscard]] const char* question_kind_name(QuestionKind kind);

// One candidate order "X before Y" a preconditions question would decide,
// with its evidence.
struct QuestionCandidate {
  std::string behavior;      // X: the last member of its unit (what is done just before)
  std::string instance;      // X's instance ("Sa", "St#2", "W+T")
  std::size_t holds = 0;     // demonstrations where X came first
  std::size_t together = 0;  // demonstrations with both
  double strength = 0;       // the order's posterior (Precedence::strength)
  bool required = false;     // at least the confidence
  // No other candidate between X and Y: an edge of the task graph. The
  // score counts these; the others are implied through them.
  bool covering = false;
  // X is the member right before Y in Y's generalized behavior (the link
  // of a strict sequence).
  bool in_sequence = false;
};

struct Question {
  QuestionKind kind = QuestionKind::preconditions;
  std::string behavior;  // Y: a catalogue behavior (its unit's first member)
  std::string instance;  // Y's instance ("P", "W+T")
  // The candidate orders into Y, strongest first (preconditions); empty for
  // a required question.
  std::vector<QuestionCandidate> candidates;
  // required: the demonstrations with Y, of all; alternatives: with any of
  // the options, of all.
  std::size_t demonstrations = 0;
  std::size_t of = 0;
  // alternatives: the behaviors asked about (two or more, `behavior` first),
  // their instances and the demonstrations with each (never two of them in
  // one), and whether the demonstrations made them a choice already.
  std::vector<std::string> options;
  std::vector<std::string> option_instances;
  std::vector<std::size_t> option_demonstrations;
  bool learned_choice = false;
  // alternatives: the posterior that they are alternatives; category: the
  // posterior that `object` is in the category.
  double probability = 0;
  // category: the parameter (`behavior` is its behavior), the object asked
  // about, the values seen, and the hypotheses it decides between (in words,
  // with their posterior, likeliest first, and whether each takes it in).
  std::string parameter;
  std::string object;
  std::vector<std::string> seen;
  std::vector<std::string> hypotheses;
  std::vector<double> hypothesis_weights;
  std::vector<bool> hypothesis_takes;
  // How many constraints the answer decides (candidate orders, or 1), and
  // the same count weighted by how unsure each is: the ranking's score.
  std::size_t decides = 0;
  double score = 0;

  // "What must be done before P?", "Is Bo needed every time?", "Are Ha and
  // Tu alternatives?"
  [[nodiscard]] std::string text() const;
  // A line of evidence per candidate (or the count), for `?` and explain.
  [[nodiscard]] std::vector<std::string> evidence() const;
};

// How unsure a probability p leaves its constraint: 1 - |2p - 1| (1 at 1/2,
// 0 when decided either way).
[[nodiscard]] double doubt(double p);

// The score: a precondition question sums the doubt of the covering
// candidates into Y (the edges the task graph draws into Y or leaves out:
// doubt(p) is twice the chance that the graph's call on one is wrong, so
// the score is twice the edges the answer is expected to correct); a later
// member of a generalized behavior, the doubt of its link; a required
// question, the doubt of (s + 1) / (n + 2) for s of n demonstrations; an
// alternatives question, the doubt of alternatives_probability; a category
// question, the doubt of the posterior that the object is in the category.
// Every question whose answer would decide something, by score (highest
// first; ties: preconditions, then required, then alternatives, then
// category questions, then by behavior ID, options and parameter):
// deterministic. What is told
// already is not asked again.
[[nodiscard]] std::vector<Question> questions(const Model& model, const Constraints& c);

// The posterior that options done in counts[i] of n demonstrations, never
// two in one, are alternatives (exclusive: each demonstration does one of
// them or none, Dirichlet(1, ..., 1) over the k + 1 outcomes) rather than
// independent (each option in a demonstration with its own rate, uniform
// priors), the two equally likely a priori (docs/constraints.md,
// "Questions"). 0 when the counts sum past n (two in one).
[[nodiscard]] double alternatives_probability(const std::vector<std::size_t>& counts,
                                              std::size_t n);

// A category question answered: the object in `fits` (yes) or in
// `does_not_fit` (no) of the question's "BEHAVIOR.PARAMETER", told at
// `where`.
[[nodiscard]] ToldFacts category_answer(const Question& q, bool fits, const Location& where);

// A demonstration that breaks what the teacher said (learn and eval warn;
// the demonstration is kept: a model accepts the data it learned from).
struct ToldBreak {
  std::size_t demonstration = 0;  // 0-based
  int line = 0;                   // where it starts in its file (0: unknown)
  std::string fact;               // "P needs Bo", "T is needed every time"
  std::string what;               // "P at step 2 with no Bo before it", "no T"
};

// Every break of a told precondition, a told "required", told alternatives
// (two of them done) or a told "does not fit" (a step given that object), by
// demonstration, at most `limit` (the count of all is `*total` when given).
[[nodiscard]] std::vector<ToldBreak> told_breaks(const Model& model, std::size_t limit,
                                                 std::size_t* total = nullptr);

}  // namespace precon
