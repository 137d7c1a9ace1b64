// What the event log readers share: activity names to symbols, each distinct
// name looked up once (StepTextTable), errors at the event's location.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "precon/task/activity_names.hpp"
#include "precon/task/amount.hpp"
#include "precon/task/event_log.hpp"
#include "precon/util/error.hpp"

namespace precon::detail {

class LogBuilder {
 public:
  explicit LogBuilder(LoggedTask& out) : out_(out), names_(out.header.catalogue) {}

  // The symbol of `activity` done once (amount 1).
  std::uint32_t symbol(std::string_view activity, const Location& where) {
    if (const std::uint32_t* known = unit_symbols_.find(activity)) return *known;
    std::uint32_t s = out_.log.intern(behavior(activity, where, Amount(1)), Amount(1));
    unit_symbols_.insert(activity, s);
    return s;
  }
  // The symbol of `activity` done with `amount` (> 0).
  std::uint32_t symbol(std::string_view activity, const Amount& amount,
                       const Location& where) {
    if (amount == Amount(1)) return symbol(activity, where);
    return out_.log.intern(behavior(activity, where, amount), amount);
  }
  // The symbol of an event that gives its behavior's ID (`precon:behavior`;
  // `activity` is then the behavior's name): `id` is checked, and the name,
  // once per distinct (ID, name).
  std::uint32_t symbol(std::string_view activity, std::string_view id,
                       const Amount& amount, const Location& where) {
    if (amount.is_zero()) throw InputError("amount must be greater than 0, got 0", where);
    // An ID has no NUL: ID, NUL, name is one key per pair.
    key_.assign(id);
    key_ += '\0';
    key_.append(activity);
    if (amount == Amount(1)) {
      if (const std::uint32_t* known = named_unit_symbols_.find(key_)) return *known;
    }
    std::uint32_t b = 0;
    if (const std::uint32_t* known = named_behaviors_.find(key_)) {
      b = *known;
      out_.header.catalogue.allow(out_.header.catalogue.behaviors()[b].id, amount);
    } else {
      try {
        b = static_cast<std::uint32_t>(names_.allow(activity, id, amount));
      } catch (const InputError& e) {
        if (!e.where().file.empty()) throw;
        throw InputError(e.message(), where);
      }
      named_behaviors_.insert(key_, b);
    }
    std::uint32_t s = out_.log.intern(b, amount);
    if (amount == Amount(1)) named_unit_symbols_.insert(key_, s);
    return s;
  }

 private:
  std::uint32_t behavior(std::string_view activity, const Location& where,
                         const Amount& amount) {
    if (amount.is_zero()) throw InputError("amount must be greater than 0, got 0", where);
    if (const std::uint32_t* known = behaviors_.find(activity)) {
      out_.header.catalogue.allow(out_.header.catalogue.behaviors()[*known].id, amount);
      return *known;
    }
    try {
      auto b = static_cast<std::uint32_t>(names_.allow(activity, amount));
      behaviors_.insert(activity, b);
      return b;
    } catch (const InputError& e) {
      if (!e.where().file.empty()) throw;
      throw InputError(e.message(), where);
    }
  }

  LoggedTask& out_;
  ActivityTable names_;
  StepTextTable unit_symbols_;
  StepTextTable behaviors_;
  // Events with precon:behavior, by ID, NUL, name.
  StepTextTable named_unit_symbols_;
  StepTextTable named_behaviors_;
  std::string key_;
};

// Appends one demonstration's symbols to the log (none: nothing).
inline void push_demonstration(EventLog& log, const std::vector<std::uint32_t>& steps,
                               int line) {
  if (steps.empty()) return;
  for (std::uint32_t s : steps) log.push(s);
  log.end_demonstration(line);
}

}  // namespace precon::detail
