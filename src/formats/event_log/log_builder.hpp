// What the event log readers share: activity names to symbols, each distinct
// name looked up once (StepTextTable), errors at the event's location.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "formats/event_log/activity_names.hpp"
#include "precon/task/amount.hpp"
#include "precon/task/event_log.hpp"
#include "precon/util/error.hpp"
#include "task/step_text_table.hpp"

namespace precon::detail {

class LogBuilder {
 public:
  explicit LogBuilder(LoggedTask& out) : out_(out), names_(out.header.catalogue) {}

  // The symbol of `activity` done once (amount 1).
  std::uint32_t symbol(std::string_view activity, const Location& where) {
    return symbol(activity, Amount(1), where);
  }
  // The symbol of `activity` done with `amount` (> 0).
  std::uint32_t symbol(std::string_view activity, const Amount& amount,
                       const Location& where) {
    return cached_symbol(unit_symbols_, behaviors_, activity, amount, where,
                         [&] { return names_.allow(activity, amount); });
  }
  // The symbol of an event that gives its behavior's ID (`precon:behavior`;
  // `activity` is then the behavior's name): `id` is checked, and the name,
  // once per distinct (ID, name).
  std::uint32_t symbol(std::string_view activity, std::string_view id,
                       const Amount& amount, const Location& where) {
    // An ID has no NUL: ID, NUL, name is one key per pair.
    key_.assign(id);
    key_ += '\0';
    key_.append(activity);
    return cached_symbol(named_unit_symbols_, named_behaviors_, key_, amount, where,
                         [&] { return names_.allow(activity, id, amount); });
  }

 private:
  // The symbol of the event `key` names, done with `amount`: from `units`
  // (amount 1) or `behaviors` (then the catalogue allows the amount) when
  // the key was met before, else from `allow()` (the ActivityTable, which
  // checks the names), its errors placed at `where`.
  template <typename Allow>
  std::uint32_t cached_symbol(StepTextTable& units, StepTextTable& behaviors,
                              std::string_view key, const Amount& amount,
                              const Location& where, Allow allow) {
    bool once = amount == Amount(1);
    if (once) {
      if (const std::uint32_t* known = units.find(key)) return *known;
    } else if (amount.is_zero()) {
      throw InputError("amount must be greater than 0, got 0", where);
    }
    std::uint32_t b = 0;
    if (const std::uint32_t* known = behaviors.find(key)) {
      b = *known;
      out_.header.catalogue.allow(out_.header.catalogue.behaviors()[b].id, amount);
    } else {
      try {
        b = static_cast<std::uint32_t>(allow());
      } catch (const InputError& e) {
        if (!e.where().file.empty()) throw;
        throw InputError(e.message(), where);
      }
      behaviors.insert(key, b);
    }
    std::uint32_t s = out_.log.intern(b, amount);
    if (once) units.insert(key, s);
    return s;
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
