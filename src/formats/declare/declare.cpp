#include "formats/declare/declare.hpp"

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "formats/event_log/log_export.hpp"
#include "learn/normalize.hpp"
#include "learn/unit_log.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "util/strings.hpp"

namespace precon {
namespace {

// The name Declare sees: the exported logs' activity name, unless the .decl
// syntax cannot hold it (brackets, commas and bars delimit; lines end).
std::string decl_name(const Model& model, const std::string& behavior) {
  std::string name = activity_name(model, behavior);
  bool unsafe = name.find_first_of("[],|#\r\n") != std::string::npos || name.empty() ||
                name.front() == ' ' || name.back() == ' ';
  return unsafe ? behavior : name;
}

std::string of_demonstrations(std::size_t k, std::size_t n) {
  return std::to_string(k) + " of " + std::to_string(n) + " " +
         plural(n, "demonstration");
}

class DeclWriter {
 public:
  DeclWriter(const Model& model, const Constraints& c)
      : model_(model), c_(c), n_(model.demonstration_count()) {}

  std::string write() {
    header();
    activities();
    sequences();
    counts();
    init();
    precedence();
    inexpressible();
    return out_;
  }

 private:
  void line(const std::string& text) { out_ += text + "\n"; }
  void comment(const std::string& text) { line("# " + text); }
  std::string name(const std::string& behavior) const {
    return decl_name(model_, behavior);
  }

  void header() {
    std::string title = model_.header().name.empty() ? "task" : model_.header().name;
    comment("precon: the learned constraints of " + title +
            " in Declare (docs/formats.md, \"Declare\")");
    comment("learned from " + std::to_string(n_) + " " + plural(n_, "demonstration") +
            "; each constraint's support is the comment above it");
  }

  void activities() {
    for (const Unit& unit : model_.units())
      for (const std::string& member : unit.members) line("activity " + name(member));
    for (const Removal& r : model_.removed()) {
      comment("removed as irrelevant, not an activity here: " + r.behavior + " (in " +
              of_demonstrations(r.demonstrations, r.of) + ")");
    }
  }

  // A generalized behavior: each member directly followed by the next.
  void sequences() {
    for (const Unit& unit : model_.units()) {
      if (unit.members.size() < 2) continue;
      comment(unit.id + ": its members always together, in this order (in " +
              of_demonstrations(unit.demonstrations, n_) + ")");
      for (std::size_t m = 0; m + 1 < unit.members.size(); ++m) {
        line("Chain Succession[" + name(unit.members[m]) + ", " +
             name(unit.members[m + 1]) + "] | | |");
      }
    }
  }

  // How many times: the fewest and most any demonstration does the unit.
  void counts() {
    for (UnitId u = 0; u < model_.units().size(); ++u) {
      const Unit& unit = model_.unit(u);
      std::size_t low = c_.min_count(u);
      std::size_t high = c_.max_count(u);
      if (high == 0) continue;
      std::string times =
          low == high ? std::to_string(low) + " " + plural(low, "time")
                      : std::to_string(low) + " to " + std::to_string(high) + " times";
      for (const std::string& member : unit.members) {
        comment(name(member) + ": " + times + " (in " + of_demonstrations(n_, n_) + ")");
        std::string arg = "[" + name(member) + "] | |";
        if (low == high) {
          line("Exactly" + std::to_string(low) + arg);
          continue;
        }
        if (low > 0) line("Existence" + std::to_string(low) + arg);
        line("Absence" + std::to_string(high + 1) + arg);
      }
    }
  }

  void init() {
    for (const FixedPosition& f : c_.fixed_positions()) {
      if (f.position != 1) continue;
      const Instance& instance = c_.instance(f.instance);
      comment(instance.id + " always first (in " + of_demonstrations(n_, n_) + ")");
      line("Init[" + name(model_.unit(instance.unit).members.front()) + "] | |");
    }
  }

  // Declare's Precedence[A, B] is "no B before the first A": exactly "the
  // first A before the first B", and implied by "the k-th A before the first
  // B". Orders onto a later occurrence have no Declare equivalent.
  void precedence() {
    std::vector<std::string> activities;
    std::map<std::string, std::size_t> index;
    auto id_of = [&](const std::string& behavior) {
      auto [it, added] = index.emplace(behavior, activities.size());
      if (added) activities.push_back(behavior);
      return it->second;
    };
    std::vector<std::pair<std::pair<std::size_t, std::size_t>, const Precedence*>> edges;
    std::map<std::pair<std::size_t, std::size_t>, std::size_t> seen;
    for (const Precedence& p : c_.precedence()) {
      const Instance& before = c_.instance(p.before);
      const Instance& after = c_.instance(p.after);
      if (after.occurrence != 1 || before.unit == after.unit) continue;
      std::size_t x = id_of(model_.unit(before.unit).members.back());
      std::size_t y = id_of(model_.unit(after.unit).members.front());
      if (seen.emplace(std::make_pair(x, y), edges.size()).second)
        edges.push_back({{x, y}, &p});
    }
    // The relation is transitive already (U#1 precedes U#k): drop what two
    // others imply.
    std::size_t n = activities.size();
    std::size_t words = (n + 63) / 64;
    std::vector<std::vector<std::uint64_t>> succ(n, std::vector<std::uint64_t>(words));
    std::vector<std::vector<std::uint64_t>> pred(n, std::vector<std::uint64_t>(words));
    for (const auto& [e, p] : edges) {
      succ[e.first][e.second / 64] |= std::uint64_t{1} << (e.second % 64);
      pred[e.second][e.first / 64] |= std::uint64_t{1} << (e.first % 64);
    }
    for (const auto& [e, p] : edges) {
      bool implied = false;
      for (std::size_t w = 0; w < words && !implied; ++w)
        implied = (succ[e.first][w] & pred[e.second][w]) != 0;
      if (implied) continue;
      comment(c_.describe(*p) + (p->told ? " (told by the teacher; in " : " (in ") +
              std::to_string(p->holds) + " of " +
              std::to_string(p->together) + " demonstrations with both)");
      line("Precedence[" + name(activities[e.first]) + ", " + name(activities[e.second]) +
           "] | | |");
    }
  }

  void inexpressible() {
    std::vector<std::string> notes;
    for (const Precedence& p : c_.reduction()) {
      const Instance& before = c_.instance(p.before);
      const Instance& after = c_.instance(p.after);
      if (after.occurrence > 1 && before.unit != after.unit)
        notes.push_back("an order onto a later occurrence: " + c_.describe(p));
    }
    for (const FixedPosition& f : c_.fixed_positions()) {
      if (f.position != 1)
        notes.push_back("a fixed position: " + c_.instance(f.instance).id + " always " +
                        ordinal(f.position));
    }
    for (const Choice& choice : c_.choices())
      notes.push_back("a choice: " + c_.describe(choice));
    std::string amounts;
    for (const Instance& instance : c_.instances()) {
      if (!instance.planned) continue;
      std::string totals;
      for (const Amount& a : instance.totals)
        totals += (totals.empty() ? "" : "+") + a.to_string();
      amounts += (amounts.empty() ? "" : ", ") + instance.id + " " + totals;
    }
    if (!amounts.empty()) notes.push_back("the amounts (totals per member): " + amounts);
    if (notes.empty()) return;
    comment("No Declare equivalent (docs/formats.md, \"Declare\"):");
    for (const std::string& note : notes) comment("  " + note);
  }

  const Model& model_;
  const Constraints& c_;
  std::size_t n_;
  std::string out_;
};

}  // namespace

std::string declare_model(const Model& model, const Constraints& c) {
  return DeclWriter(model, c).write();
}

}  // namespace precon
