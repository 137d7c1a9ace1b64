#include "precon/task/catalogue.hpp"

#include <algorithm>

#include "precon/task/demonstration.hpp"
#include "precon/util/error.hpp"
#include "util/strings.hpp"

namespace precon {
namespace {
// A catalogue of at most this many behaviors is searched in order (index_of).
constexpr std::size_t kFewBehaviors = 8;

void insert_sorted(std::vector<Amount>& amounts, const Amount& amount) {
  auto it = std::lower_bound(amounts.begin(), amounts.end(), amount);
  if (it == amounts.end() || *it != amount) amounts.insert(it, amount);
}
}  // namespace

void Catalogue::add(BehaviorSpec spec) {
  if (!is_valid_behavior_id(spec.id)) {
    throw InputError("invalid behavior ID '" + spec.id +
                     "': expected a letter, then letters, digits or '_'");
  }
  if (find(spec.id) != nullptr)
    throw InputError("behavior '" + spec.id + "' is declared twice");
  std::vector<Amount> sorted;
  for (const auto& amount : spec.amounts) insert_sorted(sorted, amount);
  spec.amounts = std::move(sorted);
  index_.emplace(spec.id, behaviors_.size());
  behaviors_.push_back(std::move(spec));
}

void Catalogue::allow(std::string_view id, const Amount& amount) {
  auto index = index_of(id);
  if (!index) {
    add(BehaviorSpec{std::string(id), "", {amount}, ""});
    return;
  }
  insert_sorted(behaviors_[*index].amounts, amount);
}

void Catalogue::set_parameters(std::string_view id, std::vector<ParameterSpec> parameters) {
  auto index = index_of(id);
  if (!index) throw InternalError("set_parameters: behavior '" + std::string(id) + "' is not declared");
  behaviors_[*index].parameters = std::move(parameters);
}

const BehaviorSpec* Catalogue::find(std::string_view id) const {
  auto index = index_of(id);
  return index ? &behaviors_[*index] : nullptr;
}

std::optional<std::size_t> Catalogue::index_of(std::string_view id) const {
  // A catalogue of a few behaviors is searched in order: a parameterized
  // task's reading looks each step's behavior up, and hashing its ID costs
  // more than comparing it with a few (perf, BM_ReadAndLearnParameterized).
  if (behaviors_.size() <= kFewBehaviors) {
    for (std::size_t b = 0; b < behaviors_.size(); ++b) {
      if (behaviors_[b].id == id) return b;
    }
    return std::nullopt;
  }
  auto it = index_.find(id);
  if (it == index_.end()) return std::nullopt;
  return it->second;
}

bool BehaviorSpec::allows(const Amount& amount) const {
  return std::binary_search(amounts.begin(), amounts.end(), amount);
}

bool Catalogue::allows(std::string_view id, const Amount& amount) const {
  const BehaviorSpec* spec = find(id);
  return spec != nullptr && spec->allows(amount);
}

namespace {

// Units written the same for any amount: abbreviations ("2 tsp", "3 min")
// and symbols. A unit with no vowel or under three letters is one too.
bool is_abbreviation(const std::string& unit) {
  if (unit.size() < 3 || unit.find_first_of("aeiouAEIOU") == std::string::npos ||
      unit.back() == '.')
    return true;
  for (const char* a : {"tsp", "tbsp", "min", "sec", "pcs", "lbs"}) {
    if (unit == a) return true;
  }
  return false;
}

}  // namespace

std::string format_quantity(const Amount& amount, const std::string& unit) {
  if (unit.empty()) return amount.to_string();
  // Up to one of a unit reads as one ("1 minute", "0.5 cup"); more, or
  // none, is plural ("2 minutes", "1.5 cups").
  bool singular = amount > Amount(0) && amount <= Amount(1);
  bool plural = !singular && !is_abbreviation(unit);
  return amount.to_string() + " " + (plural ? plural_noun(unit) : unit);
}

}  // namespace precon
