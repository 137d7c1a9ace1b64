#include "learn/unit_log.hpp"

#include "precon/util/error.hpp"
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

std::shared_ptr<const UnitLog> UnitLog::view(std::shared_ptr<const UnitLog> whole,
                                             std::size_t count, std::size_t left_out) {
  const std::size_t n = whole->demonstration_count();
  const bool all_but_one = left_out < count;
  if (whole->view_ || (all_but_one && count + 1 != n) || (!all_but_one && count > n))
    throw InternalError("a view of demonstrations the log does not have");
  View v;
  v.count = count;
  v.left_out = all_but_one ? left_out : count;
  v.steps = all_but_one ? whole->steps_.size() - whole->demonstration(left_out).size()
                        : whole->starts_[count];
  return viewing(std::move(whole), std::move(v));
}

std::shared_ptr<const UnitLog> UnitLog::range(std::shared_ptr<const UnitLog> whole,
                                              std::size_t from, std::size_t to) {
  if (whole->view_ || from > to || to > whole->demonstration_count())
    throw InternalError("a view of demonstrations the log does not have");
  View v;
  v.first = from;
  v.count = to - from;
  v.left_out = v.count;
  v.steps = whole->starts_[to] - whole->starts_[from];
  return viewing(std::move(whole), std::move(v));
}

std::shared_ptr<const UnitLog> UnitLog::viewing(std::shared_ptr<const UnitLog> whole,
                                                View v) {
  auto out = std::make_shared<UnitLog>();
  out->symbols_ = whole->symbols_;
  out->symbol_ids_ = whole->symbol_ids_;
  v.whole = std::move(whole);
  out->view_ = std::make_shared<const View>(std::move(v));
  return out;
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
