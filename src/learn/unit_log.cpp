#include "learn/unit_log.hpp"

#include "util/huge_pages.hpp"

namespace precon {

std::size_t UnitLog::StepHash::operator()(const UnitStep& step) const noexcept {
  std::uint64_t h = step.unit;
  for (const auto& a : step.amounts) {
    h = h * 0x9e3779b97f4a7c15ULL ^ static_cast<std::uint64_t>(a.num());
    h = h * 0x9e3779b97f4a7c15ULL ^ static_cast<std::uint64_t>(a.den());
  }
  return static_cast<std::size_t>(h ^ (h >> 29));
}

void UnitLog::reserve_steps(std::size_t steps, std::size_t demonstrations) {
  starts_.reserve(demonstrations + 1);
  detail::reserve_on_huge_pages(steps_, steps);
}

std::uint32_t UnitLog::intern(const UnitStep& step) {
  auto it = symbol_ids_.find(step);
  if (it != symbol_ids_.end()) return it->second;
  auto symbol = static_cast<std::uint32_t>(symbols_.size());
  symbols_.push_back(step);
  symbol_ids_.emplace(step, symbol);
  return symbol;
}

UnitSequence UnitLog::sequence(std::size_t d) const {
  UnitSequence out;
  for (std::uint32_t s : demonstration(d)) out.push_back(symbols_[s]);
  return out;
}

}  // namespace precon
