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

std::set<std::string> ids_of(const std::vector<ToldName>& names) {
  std::set<std::string> out;
  for (const auto& n : names) out.insert(n.id);
  return out;
}

bool has_id(const ToldGroup& group, std::string_view id) {
  return std::any_of(group.behaviors.begin(), group.behaviors.end(),
                     [&](const ToldName& n) { return n.id == id; });
}

const ToldName* name_in(const ToldGroup& group, std::string_view id) {
  for (const auto& n : group.behaviors)
    if (n.id == id) return &n;
  return nullptr;
}

// A group's own shape: known behaviors, two or more, each once.
void check_group(const ToldGroup& group, const Catalogue& catalogue, const char* key) {
  if (group.behaviors.size() < 2)
    throw InputError(std::string(key) + ": a group needs two behaviors or more, such as " +
                         "[L, M]",
                     group.where);
  std::set<std::string_view> listed;
  for (const ToldName& n : group.behaviors) {
    check_known(n, catalogue, key);
    if (!listed.insert(n.id).second)
      throw InputError(std::string(key) + ": '" + n.id + "' is listed twice in one group",
                       n.where);
  }
}

// What the alternatives say with each other and with the rest, without the
// catalogue (merge_told checks it too): a behavior in one alternatives group
// at most, a not_alternatives group told once, no pair told both ways, no
// alternative told required. Each message names both places.
void check_alternatives(const ToldFacts& told) {
  for (std::size_t g = 0; g < told.alternatives.size(); ++g) {
    for (const ToldName& n : told.alternatives[g].behaviors) {
      for (std::size_t h = 0; h < g; ++h) {
        if (const ToldName* first = name_in(told.alternatives[h], n.id))
          throw InputError("alternatives: '" + n.id + "' is in two groups, " +
                               describe_alternatives(told.alternatives[h]) + " at " +
                               first->where.to_string() + " and " +
                               describe_alternatives(told.alternatives[g]),
                           n.where);
      }
      if (const ToldName* r = told.required.find(n.id))
        throw InputError("'" + n.id + "' is told required (at " + r->where.to_string() +
                             ") and one of alternatives, which are never all done",
                         n.where);
    }
  }
  for (std::size_t g = 0; g < told.not_alternatives.size(); ++g) {
    const ToldGroup& group = told.not_alternatives[g];
    for (std::size_t h = 0; h < g; ++h) {
      if (ids_of(told.not_alternatives[h].behaviors) == ids_of(group.behaviors))
        throw InputError("not_alternatives: " + describe_not_alternatives(group) +
                             " is told twice (first at " +
                             told.not_alternatives[h].where.to_string() + ")",
                         group.where);
    }
    for (std::size_t i = 0; i < group.behaviors.size(); ++i) {
      const ToldGroup* choice = told.alternatives_of(group.behaviors[i].id);
      if (choice == nullptr) continue;
      for (std::size_t j = 0; j < group.behaviors.size(); ++j) {
        if (j != i && has_id(*choice, group.behaviors[j].id))
          throw InputError("'" + group.behaviors[i].id + "' and '" +
                               group.behaviors[j].id + "' are told alternatives (at " +
                               choice->where.to_string() + ") and not alternatives",
                           group.where);
      }
    }
  }
}

// "Clean.toy": an object parameter of a behavior of the catalogue.
void check_parameter_key(const ToldName& key, const Catalogue& catalogue, const char* list) {
  const std::size_t dot = key.id.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == key.id.size())
    throw InputError(std::string(list) + ": expected a key BEHAVIOR.PARAMETER, such as " +
                         "Clean.toy, got '" + key.id + "'",
                     key.where);
  const std::string behavior = key.id.substr(0, dot);
  const std::string name = key.id.substr(dot + 1);
  const BehaviorSpec* spec = catalogue.find(behavior);
  if (spec == nullptr)
    throw InputError(std::string(list) + " names '" + behavior +
                         "', which is not a behavior of the task",
                     key.where);
  auto it = std::find_if(spec->parameters.begin(), spec->parameters.end(),
                         [&](const ParameterSpec& p) { return p.name == name; });
  if (it == spec->parameters.end())
    throw InputError(std::string(list) + ": '" + behavior + "' has no parameter '" + name +
                         "'",
                     key.where);
  if (it->kind != ParameterKind::object)
    throw InputError(std::string(list) + ": " + behavior + "'s " + name +
                         " is a number, not an object",
                     key.where);
}

void check_objects_list(const ToldList<ToldObjects>& list, const Catalogue& catalogue,
                        const char* key) {
  for (const ToldObjects& told : list) {
    check_parameter_key(told.parameter, catalogue, key);
    const ToldObjects* first = list.find(told.parameter.id);
    if (first != &told)
      throw InputError(std::string(key) + ": '" + told.parameter.id +
                           "' is told twice (first at " +
                           first->parameter.where.to_string() + ")",
                       told.parameter.where);
    std::set<std::string_view> listed;
    for (const ToldName& object : told.objects) {
      if (!listed.insert(object.id).second)
        throw InputError(std::string(key) + " of '" + told.parameter.id + "': '" +
                             object.id + "' is listed twice",
                         object.where);
    }
  }
}

const ToldName* object_in(const ToldObjects& told, std::string_view id) {
  for (const auto& n : told.objects)
    if (n.id == id) return &n;
  return nullptr;
}

// No object told both to fit a parameter and not to (merge_told checks it
// too).
void check_fits(const ToldFacts& told) {
  for (const ToldObjects& in : told.fits) {
    const ToldObjects* out = told.does_not_fit.find(in.parameter.id);
    if (out == nullptr) continue;
    for (const ToldName& object : out->objects) {
      if (const ToldName* fit = object_in(in, object.id))
        throw InputError("'" + object.id + "' is told to fit " + in.parameter.id + " (at " +
                             fit->where.to_string() + ") and not to fit it",
                         object.where);
    }
  }
}

}  // namespace

const ToldGroup* ToldFacts::alternatives_of(std::string_view id) const {
  for (const auto& group : alternatives)
    if (has_id(group, id)) return &group;
  return nullptr;
}

bool ToldFacts::told_not_alternatives(std::string_view a, std::string_view b) const {
  return std::any_of(not_alternatives.begin(), not_alternatives.end(),
                     [&](const ToldGroup& g) { return a != b && has_id(g, a) && has_id(g, b); });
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
  for (const auto& group : told.alternatives) check_group(group, catalogue, "alternatives");
  for (const auto& group : told.not_alternatives)
    check_group(group, catalogue, "not_alternatives");
  check_alternatives(told);
  check_objects_list(told.fits, catalogue, "fits");
  check_objects_list(told.does_not_fit, catalogue, "does_not_fit");
  check_fits(told);
}

void validate_told_objects(const ToldFacts& told, const std::vector<std::string>& declared) {
  if (declared.empty()) return;
  for (const auto* list : {&told.fits, &told.does_not_fit}) {
    for (const ToldObjects& entry : *list) {
      for (const ToldName& object : entry.objects) {
        if (!std::binary_search(declared.begin(), declared.end(), object.id))
          throw InputError((list == &told.fits ? "fits of '" : "does_not_fit of '") +
                               entry.parameter.id + "': unknown object '" + object.id + "'",
                           object.where);
      }
    }
  }
}

namespace {

void add_names(ToldList<ToldName>& into, const ToldList<ToldName>& from) {
  for (const auto& n : from) {
    if (into.find(n.id) == nullptr) into.push_back(n);
  }
}

// The objects told of each parameter, joined (each object once, in the
// order told: a's first). A list cannot change in place: it is rebuilt.
ToldList<ToldObjects> joined_objects(const ToldList<ToldObjects>& a,
                                     const ToldList<ToldObjects>& b) {
  std::vector<ToldObjects> out = a.entries();
  for (const ToldObjects& told : b) {
    auto mine = std::find_if(out.begin(), out.end(), [&](const ToldObjects& o) {
      return o.parameter.id == told.parameter.id;
    });
    if (mine == out.end()) {
      out.push_back(told);
      continue;
    }
    for (const ToldName& object : told.objects)
      if (object_in(*mine, object.id) == nullptr) mine->objects.push_back(object);
  }
  return out;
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
  // Alternatives: the same group (as a set) is kept once; a group sharing a
  // behavior with a different one is a disagreement.
  for (const auto& group : b.alternatives) {
    const ToldGroup* same = nullptr;
    for (const auto& mine : a.alternatives) {
      const bool shares = std::any_of(group.behaviors.begin(), group.behaviors.end(),
                                      [&](const ToldName& n) { return has_id(mine, n.id); });
      if (!shares) continue;
      if (ids_of(mine.behaviors) != ids_of(group.behaviors))
        throw InputError("the told alternatives disagree: " + describe_alternatives(mine) +
                             " at " + mine.where.to_string() + ", " +
                             describe_alternatives(group) + " at " +
                             group.where.to_string(),
                         group.where);
      same = &mine;
    }
    if (same == nullptr) out.alternatives.push_back(group);
  }
  for (const auto& group : b.not_alternatives) {
    const bool known = std::any_of(
        a.not_alternatives.begin(), a.not_alternatives.end(),
        [&](const ToldGroup& mine) { return ids_of(mine.behaviors) == ids_of(group.behaviors); });
    if (!known) out.not_alternatives.push_back(group);
  }
  check_alternatives(out);
  out.fits = joined_objects(a.fits, b.fits);
  out.does_not_fit = joined_objects(a.does_not_fit, b.does_not_fit);
  check_fits(out);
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

namespace {

std::string joined(const ToldGroup& group, const char* last) {
  std::string out;
  for (std::size_t i = 0; i < group.behaviors.size(); ++i) {
    if (i > 0) out += i + 1 == group.behaviors.size() ? last : ", ";
    out += group.behaviors[i].id;
  }
  return out;
}

}  // namespace

std::string describe_alternatives(const ToldGroup& group) {
  return joined(group, " or ") + " (told)";
}

std::string describe_not_alternatives(const ToldGroup& group) {
  return joined(group, " and ") + " are not alternatives (told)";
}

std::string describe_objects(const ToldObjects& told, bool fits) {
  std::string out;
  for (std::size_t i = 0; i < told.objects.size(); ++i) {
    if (i > 0) out += i + 1 == told.objects.size() ? " and " : ", ";
    out += told.objects[i].id;
  }
  std::string parameter = told.parameter.id;
  if (const std::size_t dot = parameter.find('.'); dot != std::string::npos)
    parameter = parameter.substr(0, dot) + "'s " + parameter.substr(dot + 1);
  return out + (fits ? " would do as " : " would not do as ") + parameter + " (told)";
}

}  // namespace precon
