// An independent checker of Declare models on traces, for the export tests:
// each template as its LTLf formula (Pesic and van der Aalst's Declare,
// "DECLARE: Full Support for Loosely-Structured Processes", 2007; De
// Giacomo and Vardi's LTLf semantics on finite traces; the formulas as
// Declare4Py's documentation lists them), evaluated literally on a trace of
// activity names. Nothing here comes from src/formats/declare.
//
// Also the rule Declare4Py's .decl parser applies to an `activity` line
// (DeclareParseDetector.is_event_name_definition: ^\w+ [\w ]+$, Python's \w
// being a letter, a digit or '_' by Unicode), with glibc's iswalnum under a
// UTF-8 locale standing in for Python's str.isalnum.
#pragma once

#include <gtest/gtest.h>

#include <clocale>
#include <cstddef>
#include <cstdlib>
#include <cwchar>
#include <cwctype>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace precon::test::ltlf {

using Trace = std::vector<std::string>;
// A formula: whether it holds at position i of the trace (i <= size; at
// size, past the last event, only what holds on the empty suffix).
using Formula = std::function<bool(const Trace&, std::size_t)>;

inline Formula atom(std::string a) {
  return [a](const Trace& t, std::size_t i) { return i < t.size() && t[i] == a; };
}
inline Formula lnot(Formula f) {
  return [f](const Trace& t, std::size_t i) { return !f(t, i); };
}
inline Formula land(Formula f, Formula g) {
  return [f, g](const Trace& t, std::size_t i) { return f(t, i) && g(t, i); };
}
inline Formula implies(Formula f, Formula g) {
  return [f, g](const Trace& t, std::size_t i) { return !f(t, i) || g(t, i); };
}
// Strong next: there is a next event, and f holds there.
inline Formula next(Formula f) {
  return [f](const Trace& t, std::size_t i) { return i + 1 < t.size() && f(t, i + 1); };
}
// Eventually (now or later) and always (now and at every later event).
inline Formula eventually(Formula f) {
  return [f](const Trace& t, std::size_t i) {
    for (std::size_t j = i; j < t.size(); ++j)
      if (f(t, j)) return true;
    return false;
  };
}
inline Formula always(Formula f) {
  return [f](const Trace& t, std::size_t i) {
    for (std::size_t j = i; j < t.size(); ++j)
      if (!f(t, j)) return false;
    return true;
  };
}
// Weak until: f holds until g does, or f holds to the end.
inline Formula weak_until(Formula f, Formula g) {
  return [f, g](const Trace& t, std::size_t i) {
    for (std::size_t j = i; j < t.size(); ++j) {
      if (g(t, j)) return true;
      if (!f(t, j)) return false;
    }
    return true;
  };
}

// existence(n, A) = F(A & X(existence(n-1, A))), existence(1, A) = F A.
inline Formula existence(std::size_t n, const std::string& a) {
  if (n <= 1) return eventually(atom(a));
  return eventually(land(atom(a), next(existence(n - 1, a))));
}

// The Declare template `name` (with its number, "Exactly2") over `args`;
// throws std::invalid_argument for a template this checker does not know.
inline Formula declare_template(const std::string& name,
                                const std::vector<std::string>& args) {
  auto number = [&](const std::string& prefix) -> std::size_t {
    std::string digits = name.substr(prefix.size());
    return digits.empty() ? 1 : static_cast<std::size_t>(std::stoul(digits));
  };
  auto starts = [&](const std::string& prefix) { return name.rfind(prefix, 0) == 0; };
  const std::string& a = args.at(0);
  if (starts("Existence")) return existence(number("Existence"), a);
  if (starts("Absence")) return lnot(existence(number("Absence"), a));
  if (starts("Exactly")) {
    std::size_t n = number("Exactly");
    return land(existence(n, a), lnot(existence(n + 1, a)));
  }
  if (name == "Init") return atom(a);
  const std::string& b = args.at(1);
  if (name == "Precedence") return weak_until(lnot(atom(b)), atom(a));
  if (name == "Response") return always(implies(atom(a), eventually(atom(b))));
  if (name == "Chain Response") return always(implies(atom(a), next(atom(b))));
  // G(X b -> a), and b not first (nothing comes directly before it).
  if (name == "Chain Precedence")
    return land(lnot(atom(b)), always(implies(next(atom(b)), atom(a))));
  throw std::invalid_argument("no LTLf formula for the template " + name);
}

inline bool holds(const std::string& name, const std::vector<std::string>& args,
                  const Trace& trace) {
  return declare_template(name, args)(trace, 0);
}

// Whether Declare4Py reads "activity NAME" as an activity line: "activity",
// one space, then letters, digits, '_' and spaces (Python's [\w ]+).
inline bool declare4py_reads_activity(const std::string& name) {
  static const bool utf8 = std::setlocale(LC_CTYPE, "C.UTF-8") != nullptr;
  EXPECT_TRUE(utf8) << "no C.UTF-8 locale";
  if (name.empty()) return false;
  std::mbstate_t state{};
  const char* at = name.data();
  const char* end = name.data() + name.size();
  while (at < end) {
    wchar_t wc = 0;
    std::size_t used = std::mbrtowc(&wc, at, static_cast<std::size_t>(end - at), &state);
    if (used == 0 || used > static_cast<std::size_t>(end - at)) return false;
    if (wc != L' ' && wc != L'_' && std::iswalnum(static_cast<std::wint_t>(wc)) == 0)
      return false;
    at += used;
  }
  return true;
}

}  // namespace precon::test::ltlf
