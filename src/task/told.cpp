#include "precon/task/told.hpp"

#include <algorithm>
#include <map>
#include <set>

#include "precon/task/catalogue.hpp"

namespace precon {
namespace {

const ToldName* find_name(const std::vector<ToldName>& list, std::string_view id) {
  for (const auto& n : list) {
    if (n.id == id) return &n;
  }
  return nullptr;
}

void check_known(const ToldName& name, const Catalogue& catalogue, const char* what) {
  if (catalogue.find(name.id) == nullptr)
    throw InputError(std::string(what) + " names '" + name.id +
                         "', which is not a behavior of the task",
                     name.where);
}

void check_list(const std::vector<ToldName>& list, const Catalogue& catalogue,
                const char* key) {
  for (std::size_t i = 0; i < list.size(); ++i) {
    check_known(list[i], catalogue, key);
    for (std::size_t j = 0; j < i; ++j) {
      if (list[j].id == list[i].id)
        throw InputError(std::string(key) + ": '" + list[i].id +
                             "' is told twice (first at " + list[j].where.to_string() +
                             ")",
                         list[i].where);
    }
  }
}

// A told cycle: depth-first over "Y needs X" from every behavior; the first
// edge back to the path closes it.
void check_acyclic(const ToldFacts& told) {
  std::map<std::string, const ToldPreconditions*> by_behavior;
  for (const auto& p : told.preconditions) by_behavior[p.behavior.id] = &p;
  enum class Mark { none, open, done };
  std::map<std::string, Mark> mark;
  std::vector<std::string> path;
  auto visit = [&](auto&& self, const std::string& y) -> void {
    mark[y] = Mark::open;
    path.push_back(y);
    auto it = by_behavior.find(y);
    if (it != by_behavior.end()) {
      for (const auto& x : it->second->needs) {
        Mark m = mark[x.id];
        if (m == Mark::open) {
          std::string cycle;
          auto start = std::find(path.begin(), path.end(), x.id);
          for (auto p = start; p != path.end(); ++p) cycle += *p + " needs ";
          cycle += x.id;
          throw InputError("the told preconditions close a cycle: " + cycle, x.where);
        }
        if (m == Mark::none) self(self, x.id);
      }
    }
    path.pop_back();
    mark[y] = Mark::done;
  };
  for (const auto& p : told.preconditions) {
    if (mark[p.behavior.id] == Mark::none) visit(visit, p.behavior.id);
  }
}

}  // namespace

const ToldPreconditions* ToldFacts::preconditions_of(std::string_view y) const {
  for (const auto& p : preconditions) {
    if (p.behavior.id == y) return &p;
  }
  return nullptr;
}

bool ToldFacts::needs(std::string_view y, std::string_view x) const {
  std::vector<std::string_view> stack{y};
  std::set<std::string_view> seen;
  while (!stack.empty()) {
    std::string_view b = stack.back();
    stack.pop_back();
    if (!seen.insert(b).second) continue;
    const ToldPreconditions* p = preconditions_of(b);
    if (p == nullptr) continue;
    for (const auto& n : p->needs) {
      if (n.id == x) return true;
      stack.push_back(n.id);
    }
  }
  return false;
}

bool ToldFacts::is_required(std::string_view y) const {
  return find_name(required, y) != nullptr;
}

bool ToldFacts::is_optional(std::string_view y) const {
  return find_name(optional, y) != nullptr;
}

void validate_told(const ToldFacts& told, const Catalogue& catalogue) {
  for (std::size_t i = 0; i < told.preconditions.size(); ++i) {
    const ToldPreconditions& p = told.preconditions[i];
    check_known(p.behavior, catalogue, "preconditions");
    for (std::size_t j = 0; j < i; ++j) {
      if (told.preconditions[j].behavior.id == p.behavior.id)
        throw InputError("preconditions: '" + p.behavior.id +
                             "' is told twice (first at " +
                             told.preconditions[j].behavior.where.to_string() + ")",
                         p.behavior.where);
    }
    for (std::size_t k = 0; k < p.needs.size(); ++k) {
      const ToldName& x = p.needs[k];
      check_known(x, catalogue, "preconditions");
      if (x.id == p.behavior.id)
        throw InputError("preconditions: '" + x.id + "' cannot need itself", x.where);
      for (std::size_t j = 0; j < k; ++j) {
        if (p.needs[j].id == x.id)
          throw InputError(
              "preconditions of '" + p.behavior.id + "': '" + x.id + "' is listed twice",
              x.where);
      }
    }
  }
  check_list(told.required, catalogue, "required");
  check_list(told.optional, catalogue, "optional");
  for (const auto& r : told.required) {
    if (const ToldName* o = find_name(told.optional, r.id))
      throw InputError("'" + r.id + "' is told both required (at " + r.where.to_string() +
                           ") and optional",
                       o->where);
  }
  check_acyclic(told);
}

namespace {

std::set<std::string> ids_of(const std::vector<ToldName>& names) {
  std::set<std::string> out;
  for (const auto& n : names) out.insert(n.id);
  return out;
}

void add_names(std::vector<ToldName>& into, const std::vector<ToldName>& from) {
  for (const auto& n : from) {
    if (find_name(into, n.id) == nullptr) into.push_back(n);
  }
}

}  // namespace

ToldFacts merge_told(const ToldFacts& a, const ToldFacts& b) {
  ToldFacts out = a;
  for (const auto& p : b.preconditions) {
    const ToldPreconditions* mine = a.preconditions_of(p.behavior.id);
    if (mine == nullptr) {
      out.preconditions.push_back(p);
    } else if (ids_of(mine->needs) != ids_of(p.needs)) {
      throw InputError("the told preconditions of '" + p.behavior.id + "' disagree: " +
                           describe(*mine) + " at " + mine->behavior.where.to_string() +
                           ", " + describe(p) + " at " + p.behavior.where.to_string(),
                       p.behavior.where);
    }
  }
  auto conflict = [](const ToldName& x, const ToldName& y) {
    throw InputError("'" + x.id + "' is told required at " + x.where.to_string() +
                         " and optional at " + y.where.to_string(),
                     y.where);
  };
  for (const auto& r : a.required) {
    if (const ToldName* o = find_name(b.optional, r.id)) conflict(r, *o);
  }
  for (const auto& r : b.required) {
    if (const ToldName* o = find_name(a.optional, r.id)) conflict(r, *o);
  }
  add_names(out.required, b.required);
  add_names(out.optional, b.optional);
  return out;
}

std::string describe(const ToldPreconditions& told) {
  std::string out = told.behavior.id + " needs ";
  if (told.needs.empty()) return out + "nothing first (told)";
  for (std::size_t i = 0; i < told.needs.size(); ++i) {
    if (i > 0) out += i + 1 == told.needs.size() ? " and " : ", ";
    out += told.needs[i].id;
  }
  return out + " (told)";
}

}  // namespace precon
