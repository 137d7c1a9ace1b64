#include "tools/kitchen.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

#include "formats/json/json.hpp"
#include "precon/exec/policy.hpp"
#include "precon/exec/run.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"
#include "precon/util/hash.hpp"
#include "task/decompose.hpp"
#include "util/strings.hpp"

namespace precon {
namespace {

constexpr std::size_t kNotKept = std::numeric_limits<std::size_t>::max();

// Keeps the helper's draws apart from the policy's tie-breaks on the same seed.
constexpr std::uint64_t kKitchenSalt = 0x6B697463'68656E21ULL;  // "kitchen!"

Amount amount_in(const Bowl& bowl, const std::string& behavior) {
  auto it = bowl.find(behavior);
  return it == bowl.end() ? Amount{} : it->second;
}

Amount distance(const Amount& a, const Amount& b) { return a < b ? b - a : a - b; }

// Catalogue position first, so that sensed steps come in a stable order.
std::vector<std::string> ordered_behaviors(const Model& model, const Bowl& a,
                                           const Bowl& b) {
  std::vector<std::string> names;
  for (const auto& [name, amount] : a) names.push_back(name);
  for (const auto& [name, amount] : b) {
    if (!a.count(name)) names.push_back(name);
  }
  auto key = [&model](const std::string& name) {
    auto index = model.catalogue().index_of(name);
    return std::make_pair(index.value_or(std::numeric_limits<std::size_t>::max()), name);
  };
  std::sort(
      names.begin(), names.end(),
      [&key](const std::string& x, const std::string& y) { return key(x) < key(y); });
  return names;
}

// The step the robot would do first for `behavior` to reach `target` from
// what the bowl holds; nullopt when nothing is missing or reachable.
std::optional<Step> first_step_towards(const Model& model, const std::string& behavior,
                                       const Amount& target, const Bowl& bowl) {
  Amount have = amount_in(bowl, behavior);
  if (have >= target || model.catalogue().find(behavior) == nullptr) return std::nullopt;
  Decomposition plan = decompose(target - have, model.allowed_amounts(behavior));
  if (plan.parts.empty()) return std::nullopt;
  return Step{behavior, plan.parts.front(), {}};
}

// The helper's turn: the robot's next step or (HelperChoice::any) a first
// step of any behavior the recipe still lacks, chosen uniformly; then, with
// the partial rate, only an allowed amount smaller than that step.
Step helper_step(const Model& model, const SimulationOptions& options,
                 const Proposal& proposal, const Bowl& recipe, const Bowl& bowl,
                 Draws& draws) {
  std::vector<Step> candidates{proposal.step};
  if (options.helper_choice == HelperChoice::any) {
    for (const auto& behavior : ordered_behaviors(model, recipe, {})) {
      if (behavior == proposal.step.behavior) continue;
      if (auto step = first_step_towards(model, behavior, recipe.at(behavior), bowl))
        candidates.push_back(*step);
    }
  }
  Step step = candidates[draws.below(candidates.size())];
  if (draws.chance(options.partial_rate)) {
    std::vector<Amount> smaller;
    for (const auto& amount : model.allowed_amounts(step.behavior)) {
      if (amount < step.amount && !amount.is_zero()) smaller.push_back(amount);
    }
    if (!smaller.empty()) step.amount = smaller[draws.below(smaller.size())];
  }
  return step;
}

int badness(const Trial& trial) {
  if (trial.unfinished) return 3;
  switch (trial.state.outcome) {
    case Outcome::done:
      return 0;
    case Outcome::stuck:
      return 1;
    case Outcome::diverged:
      return 2;
    case Outcome::in_progress:
      return 3;
  }
  return 3;
}

std::string outcome_name(const Trial& trial) {
  return trial.unfinished ? "unfinished" : std::string(to_string(trial.state.outcome));
}

std::string choice_name(HelperChoice choice) {
  return choice == HelperChoice::robot ? "robot" : "any";
}

}  // namespace

void Kitchen::act(const Step& step) { bowl_[step.behavior] += step.amount; }

std::vector<Step> sense(const Model& model, const Bowl& before, const Bowl& after) {
  std::vector<Step> steps;
  for (const auto& behavior : ordered_behaviors(model, before, after)) {
    Amount was = amount_in(before, behavior);
    Amount is = amount_in(after, behavior);
    if (is < was) {
      throw InputError("the bowl lost " + (was - is).to_string() + " of " + behavior +
                       ": nothing in the kitchen takes away");
    }
    if (is > was) steps.push_back(Step{behavior, is - was, {}});
  }
  return steps;
}

Bowl demonstrated_bowl(const Model& model, std::size_t d) {
  const EventLog& log = model.event_log();
  const auto& behaviors = model.catalogue().behaviors();
  Bowl bowl;
  for (std::uint32_t s : log.demonstration(d)) {
    const Symbol& symbol = log.symbol(s);
    bowl[behaviors[symbol.behavior].id] += symbol.amount;
  }
  return bowl;
}

std::vector<Bowl> demonstrated_bowls(const Model& model) {
  std::vector<Bowl> bowls;
  bowls.reserve(model.demonstration_count());
  for (std::size_t d = 0; d < model.demonstration_count(); ++d)
    bowls.push_back(demonstrated_bowl(model, d));
  return bowls;
}

DemonstratedBowls::DemonstratedBowls(const Model& model) : model_(&model) {
  const auto& behaviors = model.catalogue().behaviors();
  // Kept: the behaviors bowl_deviation compares (located in a unit).
  std::vector<std::size_t> place(behaviors.size(), kNotKept);
  for (std::size_t b = 0; b < behaviors.size(); ++b) {
    if (!model.locate(behaviors[b].id)) continue;
    place[b] = kept_.size();
    kept_.emplace(behaviors[b].id, kept_.size());
  }
  const EventLog& log = model.event_log();
  demonstrations_ = log.demonstration_count();
  Kept bowl(kept_.size());
  for (std::size_t d = 0; d < log.demonstration_count(); ++d) {
    std::fill(bowl.begin(), bowl.end(), Amount{});
    for (std::uint32_t s : log.demonstration(d)) {
      const Symbol& symbol = log.symbol(s);
      if (place[symbol.behavior] != kNotKept)
        bowl[place[symbol.behavior]] += symbol.amount;
    }
    if (index_.try_emplace(bowl, static_cast<std::uint32_t>(distinct_.size())).second) {
      distinct_.push_back(bowl);
      first_.push_back(d);
    }
  }
  scale_distinct();
}

namespace {

// lcm(a, b), or nullopt past 64 bits.
std::optional<std::int64_t> lcm_of(std::int64_t a, std::int64_t b) {
  std::int64_t out = 0;
  if (__builtin_mul_overflow(a / std::gcd(a, b), b, &out)) return std::nullopt;
  return out;
}

}  // namespace

void DemonstratedBowls::scale_distinct() {
  const std::size_t k = kept_.size();
  std::int64_t denominator = 1;
  auto fold_in = [&denominator](const Amount& amount) {
    auto lcm = lcm_of(denominator, amount.den());
    if (lcm) denominator = *lcm;
    return lcm.has_value();
  };
  for (const Kept& bowl : distinct_) {
    for (const Amount& amount : bowl) {
      if (!fold_in(amount)) return;
    }
  }
  for (const auto& [behavior, place] : kept_) {
    for (const Amount& amount : model_->allowed_amounts(behavior)) {
      if (!fold_in(amount)) return;
    }
  }
  denominator_ = denominator;
  scaled_.reserve(distinct_.size() * k);
  std::vector<std::int64_t> row;
  for (const Kept& bowl : distinct_) {
    if (!scaled(bowl, row)) {
      denominator_ = 0;
      scaled_.clear();
      return;
    }
    scaled_.insert(scaled_.end(), row.begin(), row.end());
  }
}

// Every value at most INT64_MAX / (2 (K + 1)): a sum of K differences of
// two of them never overflows.
bool DemonstratedBowls::scaled(const Kept& kept, std::vector<std::int64_t>& out) const {
  if (denominator_ == 0) return false;
  const std::int64_t limit = std::numeric_limits<std::int64_t>::max() /
                             (2 * static_cast<std::int64_t>(kept.size() + 1));
  out.resize(kept.size());
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const Amount& amount = kept[i];
    if (denominator_ % amount.den() != 0) return false;
    std::int64_t value = 0;
    if (__builtin_mul_overflow(amount.num(), denominator_ / amount.den(), &value) ||
        value > limit)
      return false;
    out[i] = value;
  }
  return true;
}

DemonstratedBowls::Kept DemonstratedBowls::kept_part(const Bowl& bowl) const {
  Kept out(kept_.size());
  for (const auto& [behavior, amount] : bowl) {
    auto at = kept_.find(behavior);
    if (at != kept_.end()) out[at->second] = amount;
  }
  return out;
}

// Over the distinct bowls in order of their first demonstration, which is
// the order a scan of every demonstration would first meet each: the first
// nearest distinct bowl's first demonstration is the first nearest one. A
// bowl equal to a demonstrated one is found at once; otherwise a sum is cut
// off as soon as it exceeds the best so far (it could only grow).
DemonstratedBowls::Nearest DemonstratedBowls::nearest(const Bowl& bowl) const {
  if (distinct_.empty())
    throw InputError("the task has no demonstrations to compare with");
  const Kept kept = kept_part(bowl);
  if (auto same = index_.find(kept); same != index_.end())
    return Nearest{first_[same->second], Amount{}};
  std::vector<std::int64_t> row;
  return scaled(kept, row) ? nearest_scaled(row) : nearest_exact(kept);
}

DemonstratedBowls::Nearest DemonstratedBowls::nearest_scaled(
    const std::vector<std::int64_t>& bowl) const {
  const std::size_t k = bowl.size();
  std::size_t best = 0;
  std::int64_t best_total = 0;
  for (std::size_t i = 0; i < distinct_.size(); ++i) {
    const std::int64_t* other = scaled_.data() + i * k;
    std::int64_t total = 0;
    bool beyond = false;
    for (std::size_t m = 0; m < k && !beyond; ++m) {
      total += bowl[m] < other[m] ? other[m] - bowl[m] : bowl[m] - other[m];
      beyond = i > 0 && total > best_total;
    }
    if (i == 0 || (!beyond && total < best_total)) {
      best = i;
      best_total = total;
    }
  }
  return Nearest{first_[best], Amount(best_total, denominator_)};
}

DemonstratedBowls::Nearest DemonstratedBowls::nearest_exact(const Kept& kept) const {
  Nearest best;
  for (std::size_t i = 0; i < distinct_.size(); ++i) {
    Amount total;
    bool beyond = false;
    for (std::size_t m = 0; m < kept.size() && !beyond; ++m) {
      total += distance(kept[m], distinct_[i][m]);
      beyond = i > 0 && total > best.deviation;
    }
    if (i == 0 || (!beyond && total < best.deviation)) best = Nearest{first_[i], total};
  }
  return best;
}

Amount bowl_deviation(const Model& model, const Bowl& a, const Bowl& b) {
  Amount total;
  for (const auto& behavior : ordered_behaviors(model, a, b)) {
    if (model.locate(behavior))
      total += distance(amount_in(a, behavior), amount_in(b, behavior));
  }
  return total;
}

std::string bowl_text(const Model& model, const Bowl& bowl) {
  std::string out;
  for (const auto& behavior : ordered_behaviors(model, bowl, {})) {
    out += (out.empty() ? "" : ", ") + behavior + " " + bowl.at(behavior).to_string();
  }
  return out.empty() ? "(empty)" : out;
}

nlohmann::json bowl_json(const Model& /*model*/, const Bowl& bowl) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [behavior, amount] : bowl) out[behavior] = amount_json(amount);
  return out;
}

bool draw_below(std::uint64_t value, const Amount& p) {
  // value < p * 2^64  <=>  value * den < num * 2^64; both fit 128 bits.
  const detail::Uint128 left =
      static_cast<detail::Uint128>(value) * static_cast<detail::Uint128>(p.den());
  const detail::Uint128 right = static_cast<detail::Uint128>(p.num()) << 64;
  return left < right;
}

Draws::Draws(std::uint64_t seed) : state_(mix64(seed ^ kKitchenSalt)) {}

std::uint64_t Draws::next() {
  state_ += 0x9E3779B97F4A7C15ULL;
  return mix64(state_);
}

std::size_t Draws::scale(std::uint64_t value, std::size_t n) {
  return scale_to(value, n);
}

Amount parse_probability(const std::string& text, const std::string& flag) {
  auto amount = Amount::parse(text);
  if (!amount || *amount > Amount(1)) {
    throw InputError(
        flag + ": expected a probability from 0 to 1 (such as 0.25 or 1/3), got \"" +
        text + "\"");
  }
  return *amount;
}

std::optional<HelperChoice> parse_helper_choice(const std::string& text) {
  if (text == "any") return HelperChoice::any;
  if (text == "robot") return HelperChoice::robot;
  return std::nullopt;
}

Simulation::Simulation(std::shared_ptr<const Model> model,
                       std::shared_ptr<const Policy> policy)
    : model_(std::move(model)), policy_(std::move(policy)), bowls_(*model_) {}

Trial Simulation::run_trial(const SimulationOptions& options, std::uint64_t seed) const {
  const Model& model = *model_;
  Trial trial;
  trial.seed = seed;
  Draws draws(seed);
  if (bowls_.size() == 0) throw InputError("the task has no demonstrations to simulate");
  trial.recipe = draws.below(bowls_.size());
  const Bowl recipe = bowls_.bowl(trial.recipe);

  Session session(model_, policy_, seed);
  Kitchen kitchen;
  // The session hears of an action only through what changed in the bowl.
  auto act = [&](const Step& step, Actor actor) {
    Bowl before = kitchen.bowl();
    kitchen.act(step);
    for (const auto& sensed : sense(model, before, kitchen.bowl()))
      session.record(sensed, actor);
  };
  while (true) {
    if (session.state().steps.size() >= options.max_steps) {
      trial.unfinished = true;
      break;
    }
    auto proposal = session.next();
    if (!proposal) break;
    if (draws.chance(options.helper_rate)) {
      act(helper_step(model, options, *proposal, recipe, kitchen.bowl(), draws),
          Actor::helper);
    } else {
      act(proposal->step, Actor::robot);
    }
  }
  trial.state = session.state();
  trial.bowl = kitchen.bowl();
  for (const auto& step : trial.state.steps)
    ++(step.actor == Actor::robot ? trial.robot_steps : trial.helper_steps);
  DemonstratedBowls::Nearest nearest = bowls_.nearest(trial.bowl);
  trial.nearest = nearest.demonstration;
  trial.deviation = nearest.deviation;
  return trial;
}

Trial run_trial(std::shared_ptr<const Model> model, std::shared_ptr<const Policy> policy,
                const SimulationOptions& options, std::uint64_t seed) {
  return Simulation(std::move(model), std::move(policy)).run_trial(options, seed);
}

bool worse_than(const Trial& a, const Trial& b) {
  if (badness(a) != badness(b)) return badness(a) > badness(b);
  if (a.deviation != b.deviation) return a.deviation > b.deviation;
  return a.helper_steps > b.helper_steps;
}

SimulationReport Simulation::run(const SimulationOptions& options) const {
  SimulationReport report;
  report.options = options;
  // The report outlives whoever showed the progress.
  report.options.on_progress = nullptr;
  report.mode = std::string(policy_->name());
  for (std::size_t i = 0; i < options.trials; ++i) {
    Trial trial = run_trial(options, options.seed + i);
    ++report.trials;
    if (trial.unfinished) {
      ++report.unfinished;
    } else if (trial.state.outcome == Outcome::done) {
      ++report.done;
    } else if (trial.state.outcome == Outcome::diverged) {
      ++report.diverged;
    } else {
      ++report.stuck;
    }
    report.robot_steps += trial.robot_steps;
    report.helper_steps += trial.helper_steps;
    if (trial.matches()) ++report.matching_bowls;
    if (!report.worst || worse_than(trial, *report.worst))
      report.worst = std::move(trial);
    if (options.on_progress) options.on_progress(report.trials);
  }
  return report;
}

SimulationReport simulate(std::shared_ptr<const Model> model,
                          std::shared_ptr<const Policy> policy,
                          const SimulationOptions& options) {
  return Simulation(std::move(model), std::move(policy)).run(options);
}

// What the task file says (its name, and names in messages) goes to a
// terminal through printable(): a control character in a name is shown as
// \xNN, never sent to the terminal raw.
std::string simulation_text(const Model& model, const SimulationReport& report) {
  const SimulationOptions& o = report.options;
  std::string out =
      "simulate: " +
      printable(model.header().name.empty() ? model.header().source
                                            : model.header().name) +
      "\n";
  out += "  " + std::to_string(report.trials) + " trials from seed " +
         std::to_string(o.seed) + "; helper rate " + o.helper_rate.to_string() +
         ", partial rate " + o.partial_rate.to_string() + ", helper choice " +
         choice_name(o.helper_choice) + ", mode " + report.mode + "\n";
  out += "outcomes: " + std::to_string(report.done) + " done, " +
         std::to_string(report.diverged) + " diverged, " + std::to_string(report.stuck) +
         " stuck, " + std::to_string(report.unfinished) + " unfinished\n";
  out += "steps: " + std::to_string(report.robot_steps) + " by the robot, " +
         std::to_string(report.helper_steps) + " by the helper\n";
  out += "final bowls matching a demonstrated one: " +
         std::to_string(report.matching_bowls) + " of " + std::to_string(report.trials) +
         "\n";
  if (!report.worst) return out + "worst case: none (no trials)\n";
  const Trial& w = *report.worst;
  out += "worst case: seed " + std::to_string(w.seed) + ", " + outcome_name(w) + ", " +
         w.deviation.to_string() + " from demonstration " +
         std::to_string(w.nearest + 1) + "'s bowl (the helper's recipe: demonstration " +
         std::to_string(w.recipe + 1) + ")\n";
  out += "  sequence: " + format_execution(w.state.steps, true) + "\n";
  if (w.state.divergence)
    out += "  divergence: " + printable(w.state.divergence->message) + "\n";
  out += "  bowl: " + bowl_text(model, w.bowl) + "\n";
  for (const auto& warning : w.state.warnings)
    out += "  warning: " + printable(warning) + "\n";
  return out;
}

nlohmann::json simulation_json(const Model& model, const SimulationReport& report) {
  const SimulationOptions& o = report.options;
  nlohmann::json out = {{"trials", report.trials},
                        {"seed", o.seed},
                        // Probabilities are always JSON numbers, 1/3 too (its
                        // exact value is in the text output's header).
                        {"helper_rate", o.helper_rate.to_double()},
                        {"partial_rate", o.partial_rate.to_double()},
                        {"helper_choice", choice_name(o.helper_choice)},
                        {"mode", report.mode},
                        {"done", report.done},
                        {"diverged", report.diverged},
                        {"stuck", report.stuck},
                        {"unfinished", report.unfinished},
                        {"robot_steps", report.robot_steps},
                        {"helper_steps", report.helper_steps},
                        {"matching_bowls", report.matching_bowls},
                        {"worst", nullptr}};
  if (report.worst) {
    const Trial& w = *report.worst;
    nlohmann::json steps = nlohmann::json::array();
    for (const auto& step : w.state.steps) steps.push_back(step_json(step));
    nlohmann::json worst = {{"seed", w.seed},
                            {"outcome", outcome_name(w)},
                            {"recipe", w.recipe + 1},
                            {"nearest", w.nearest + 1},
                            {"deviation", amount_json(w.deviation)},
                            {"sequence", format_execution(w.state.steps, true)},
                            {"steps", steps},
                            {"bowl", bowl_json(model, w.bowl)},
                            {"warnings", w.state.warnings}};
    if (w.state.divergence) {
      worst["divergence"] = divergence_json(*w.state.divergence);
    }
    out["worst"] = worst;
  }
  return out;
}

}  // namespace precon
