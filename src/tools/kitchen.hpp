// A simulated kitchen (the twin of Section 4.2's NAO experiment): a bowl that
// the robot and a helping person add to. The session learns what happened
// only by comparing the bowl before and after (the robot's sensing), never
// from the helper declaring it. docs/simulate.md.
//
// Tools layer (precon_tools): for the precon program and the tests, not part
// of precon::precon or precon/precon.hpp; no promise of a stable interface.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "precon/exec/session.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/amount.hpp"
#include "util/progress.hpp"

namespace precon {

// What the bowl holds: for each behavior, the total amount added (stirs done
// count as Stir's amount). Behaviors never done are absent, never zero.
using Bowl = std::map<std::string, Amount>;

// The world: a bowl that only ever gains.
class Kitchen {
 public:
  // A behavior's effect: the bowl holds `amount` more of it.
  void act(const Step& step);
  [[nodiscard]] const Bowl& bowl() const { return bowl_; }

 private:
  Bowl bowl_;
};

// What happened between two observations: one step per behavior whose amount
// grew, in the catalogue's order (then by name for undeclared behaviors).
// Throws Error if an amount shrank: nothing in this world takes away.
[[nodiscard]] std::vector<Step> sense(const Model& model, const Bowl& before,
                                      const Bowl& after);

// The bowl at the end of each demonstration, in the task's order.
[[nodiscard]] std::vector<Bowl> demonstrated_bowls(const Model& model);
// The bowl at the end of demonstration `d` (0-based), summed from the
// model's event log: what one demonstration's steps cost, never the task's.
[[nodiscard]] Bowl demonstrated_bowl(const Model& model, std::size_t d);
// Sum over the model's (kept) behaviors of |a - b|: how far apart two bowls
// are. Behaviors the model removed as irrelevant are not compared.
[[nodiscard]] Amount bowl_deviation(const Model& model, const Bowl& a, const Bowl& b);
// "F 2, Sa 1, St 5" in the catalogue's order.
[[nodiscard]] std::string bowl_text(const Model& model, const Bowl& bowl);
[[nodiscard]] nlohmann::json bowl_json(const Model& model, const Bowl& bowl);

// A draw with probability exactly `p` (an Amount in [0, 1]): a 64-bit value
// v is a success when v < p * 2^64, compared in 128-bit integers.
[[nodiscard]] bool draw_below(std::uint64_t value, const Amount& p);

// SplitMix64 over precon::mix64: the simulation's only source of randomness.
class Draws {
 public:
  explicit Draws(std::uint64_t seed);
  [[nodiscard]] std::uint64_t next();
  [[nodiscard]] bool chance(const Amount& p) { return draw_below(next(), p); }
  // Uniform in [0, n); n > 0.
  [[nodiscard]] std::size_t below(std::size_t n) { return scale(next(), n); }

 private:
  [[nodiscard]] static std::size_t scale(std::uint64_t value, std::size_t n);
  std::uint64_t state_;
};

// Which steps the helper may do.
enum class HelperChoice {
  any,    // the robot's next step, or any behavior the recipe still lacks
  robot,  // only the step the robot would have done (fully or partly)
};

struct SimulationOptions {
  std::size_t trials = 100;
  std::uint64_t seed = 0;     // trial i uses seed + i
  Amount helper_rate{1, 4};   // per robot turn, the chance the helper acts first
  Amount partial_rate{1, 2};  // the chance a helper step is only part of a step
  HelperChoice helper_choice = HelperChoice::any;
  std::size_t max_steps = 10000;  // a guard; a trial cut off is "unfinished"
  ProgressCallback on_progress;   // after each trial, with the trials done
};

// Parses a probability "0.25" or "1/4" in [0, 1]; throws Error naming `flag`.
[[nodiscard]] Amount parse_probability(const std::string& text, const std::string& flag);
[[nodiscard]] std::optional<HelperChoice> parse_helper_choice(const std::string& text);

struct Trial {
  std::uint64_t seed = 0;
  std::size_t recipe = 0;  // the demonstration the helper has in mind (0-based)
  SessionState state;
  Bowl bowl;
  bool unfinished = false;  // cut off by max_steps
  std::size_t robot_steps = 0;
  std::size_t helper_steps = 0;
  // The demonstrated final bowl nearest to this one, and how far it is.
  std::size_t nearest = 0;
  Amount deviation;
  [[nodiscard]] bool matches() const { return deviation.is_zero(); }
};

// The demonstrated final bowls as every trial needs them, made once per
// model in one pass over its event log: the distinct bowls on the kept
// behaviors (a log of 100,000 demonstrations has a few hundred) and each
// one's first demonstration, so that a trial's nearest bowl costs what the
// distinct bowls cost and its recipe what one demonstration costs.
class DemonstratedBowls {
 public:
  // `model` must outlive it.
  explicit DemonstratedBowls(const Model& model);

  // Demonstrations.
  [[nodiscard]] std::size_t size() const { return demonstrations_; }
  // The final bowl of demonstration `d` (0-based), every behavior included.
  [[nodiscard]] Bowl bowl(std::size_t d) const { return demonstrated_bowl(*model_, d); }

  struct Nearest {
    std::size_t demonstration = 0;  // the first one nearest
    Amount deviation;
  };
  // The first demonstration (in the task's order) whose bowl is nearest to
  // `bowl` by bowl_deviation, and that deviation: what scanning every
  // demonstration's bowl gives. Throws Error when there are none.
  [[nodiscard]] Nearest nearest(const Bowl& bowl) const;

 private:
  using Kept = std::vector<Amount>;  // per kept behavior, in catalogue order
  [[nodiscard]] Kept kept_part(const Bowl& bowl) const;
  // The distinct bowls as integers over one common denominator, when they
  // and every allowed amount fit one: a trial's nearest bowl is then found
  // in integer sums, exactly, and its Amount made once.
  void scale_distinct();
  [[nodiscard]] bool scaled(const Kept& kept, std::vector<std::int64_t>& out) const;
  [[nodiscard]] Nearest nearest_scaled(const std::vector<std::int64_t>& bowl) const;
  [[nodiscard]] Nearest nearest_exact(const Kept& bowl) const;

  const Model* model_;
  std::map<std::string, std::size_t, std::less<>> kept_;  // behavior -> its place in Kept
  std::size_t demonstrations_ = 0;
  std::vector<Kept> distinct_;           // in order of their first demonstration
  std::vector<std::size_t> first_;       // per distinct bowl: its first demonstration
  std::map<Kept, std::uint32_t> index_;  // a distinct bowl's place in distinct_
  std::int64_t denominator_ = 0;         // 0: no scaled table
  std::vector<std::int64_t> scaled_;     // distinct bowl i is [i * K, (i + 1) * K)
};

// One trial of a Simulation made for it (which costs a pass over the log:
// many trials share one Simulation).
[[nodiscard]] Trial run_trial(std::shared_ptr<const Model> model,
                              std::shared_ptr<const Policy> policy,
                              const SimulationOptions& options, std::uint64_t seed);

struct SimulationReport {
  SimulationOptions options;
  std::string mode;  // the policy's name
  std::size_t trials = 0;
  std::size_t done = 0;
  std::size_t diverged = 0;
  std::size_t stuck = 0;
  std::size_t unfinished = 0;
  std::size_t robot_steps = 0;
  std::size_t helper_steps = 0;
  std::size_t matching_bowls = 0;  // final bowls equal to a demonstrated one
  // The worst trial: not done before done (unfinished, then diverged, then
  // stuck), then the largest deviation, then the most helper steps, then the
  // first seed. Absent when there were no trials.
  std::optional<Trial> worst;
};

// What depends only on the model and the policy, made once for all trials:
// a trial then costs what its session's steps cost (docs/simulate.md,
// "Costs"). The model and policy are shared, never copied.
class Simulation {
 public:
  Simulation(std::shared_ptr<const Model> model, std::shared_ptr<const Policy> policy);

  // One run: before each of the robot's turns the helper may act; the
  // session is told both actors' steps by sense(). Throws InputError when
  // the task has no demonstrations.
  [[nodiscard]] Trial run_trial(const SimulationOptions& options,
                                std::uint64_t seed) const;
  // options.trials runs from options.seed.
  [[nodiscard]] SimulationReport run(const SimulationOptions& options) const;

 private:
  std::shared_ptr<const Model> model_;
  std::shared_ptr<const Policy> policy_;
  DemonstratedBowls bowls_;
};

// Whether `a` ranks worse than `b` by the order above (strictly).
[[nodiscard]] bool worse_than(const Trial& a, const Trial& b);

// Simulation(model, policy).run(options).
[[nodiscard]] SimulationReport simulate(std::shared_ptr<const Model> model,
                                        std::shared_ptr<const Policy> policy,
                                        const SimulationOptions& options);

[[nodiscard]] std::string simulation_text(const Model& model,
                                          const SimulationReport& report);
[[nodiscard]] nlohmann::json simulation_json(const Model& model,
                                             const SimulationReport& report);

}  // namespace precon
