#include "precon/task/told.hpp"

#include <algorithm>
#include <map>
#include <set>

#include "precon/task/catalogue.hpp"

namespace precon {
namespace {

void check_known(const ToldName& name, const Catalogue& catalogue, const char* what) {
  if (catalogue.find(name.id) == nullptr)
    throw InputError(std::string(what) + " names '" + name.id +
                         "', which is not a behavior of the task",
                     name.where);
}

// The index finds an ID's first entry: any other entry of it is a second.
void check_list(const ToldList<ToldName>& list, const Catalogue& catalogue,
                const char* key) {
  for (const ToldName& name : list) {
    check_known(name, catalogue, key);
    const ToldName* first = list.find(name.id);
    if (first != &name)
      throw InputError(std::string(key) + ": '" + name.id + "' is told twice (first at " +
                           first->where.to_string() + ")",
                       name.where);
  }
}

// A told cycle: depth-first over "Y needs X" from every behavior; the first
// edge back to the path closes it.
void check_acyclic(const ToldFacts& told) {
  enum class Mark { none, open, done };
  std::map<std::string, Mark> mark;
  std::vector<std::string> path;
  auto visit = [&](auto&& self, const std::string& y) -> void {
    mark[y] = Mark::open;
    path.push_back(y);
    if (const ToldPreconditions* told_y = told.preconditions_of(y)) {
      for (const auto& x : told_y->needs) {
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

void validate_told(const ToldFacts& told, const Catalogue& catalogue) {
  for (const ToldPreconditions& p : told.preconditions) {
    check_known(p.behavior, catalogue, "preconditions");
    const ToldPreconditions* first = told.preconditions_of(p.behavior.id);
    if (first != &p)
      throw InputError("preconditions: '" + p.behavior.id + "' is told twice (first at " +
                           first->behavior.where.to_string() + ")",
                       p.behavior.where);
    std::set<std::string_view> listed;
    for (const ToldName& x : p.needs) {
      check_known(x, catalogue, "preconditions");
      if (x.id == p.behavior.id)
        throw InputError("preconditions: '" + x.id + "' cannot need itself", x.where);
      if (!listed.insert(x.id).second)
        throw InputError(
            "preconditions of '" + p.behavior.id + "': '" + x.id + "' is listed twice",
            x.where);
    }
  }
  check_list(told.required, catalogue, "required");
  check_list(told.optional, catalogue, "optional");
  for (const auto& r : told.required) {
    if (const ToldName* o = told.optional.find(r.id))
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

void add_names(ToldList<ToldName>& into, const ToldList<ToldName>& from) {
  for (const auto& n : from) {
    if (into.find(n.id) == nullptr) into.push_back(n);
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
    if (const ToldName* o = b.optional.find(r.id)) conflict(r, *o);
  }
  for (const auto& r : b.required) {
    if (const ToldName* o = a.optional.find(r.id)) conflict(r, *o);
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
