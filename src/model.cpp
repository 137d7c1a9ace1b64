#include "precon/model.hpp"

#include "precon/error.hpp"

namespace precon {

Model Model::learn(Task task) {
  Model model;
  model.task_ = std::move(task);
  model.normalized_ = normalize(model.task_);
  model.graphs_ = build_graphs(model.normalized_);
  model.index_ = PrefixIndex(model.normalized_.demonstrations);
  return model;
}

std::optional<MemberRef> Model::locate(std::string_view behavior) const {
  const auto& units = normalized_.units;
  for (UnitId u = 0; u < units.size(); ++u) {
    for (std::size_t m = 0; m < units[u].members.size(); ++m) {
      if (units[u].members[m] == behavior) return MemberRef{u, m};
    }
  }
  return std::nullopt;
}

const Removal* Model::removal(std::string_view behavior) const {
  for (const auto& r : normalized_.removed) {
    if (r.behavior == behavior) return &r;
  }
  return nullptr;
}

std::optional<UnitId> Model::unit_by_id(std::string_view id) const {
  for (UnitId u = 0; u < normalized_.units.size(); ++u) {
    if (normalized_.units[u].id == id) return u;
  }
  return std::nullopt;
}

const std::vector<Amount>& Model::allowed_amounts(std::string_view behavior) const {
  const BehaviorSpec* spec = task_.catalogue.find(behavior);
  if (spec == nullptr) throw Error("unknown behavior '" + std::string(behavior) + "'");
  return spec->amounts;
}

std::string Model::describe(const std::vector<UnitId>& history) const {
  if (history.empty()) return "(nothing yet)";
  std::string out;
  for (UnitId u : history) {
    if (!out.empty()) out += ' ';
    out += unit(u).id;
  }
  return out;
}

}  // namespace precon
