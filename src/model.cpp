#include "precon/model.hpp"

#include "precon/error.hpp"

namespace precon {

Model Model::learn(Task task) {
  Model model;
  model.task_ = std::move(task);
  model.normalized_ = normalize(model.task_);
  model.index_ = PrefixIndex(model.normalized_.demonstrations);
  const auto& units = model.normalized_.units;
  for (UnitId u = 0; u < units.size(); ++u) {
    model.unit_ids_.emplace(units[u].id, u);
    for (std::size_t m = 0; m < units[u].members.size(); ++m)
      model.members_.emplace(units[u].members[m], MemberRef{u, m});
  }
  return model;
}

const std::vector<PreconditionGraph>& Model::graphs() const {
  std::call_once(graphs_->once,
                 [this] { graphs_->graphs = build_graphs(normalized_); });
  return graphs_->graphs;
}

std::optional<MemberRef> Model::locate(std::string_view behavior) const {
  auto it = members_.find(behavior);
  if (it == members_.end()) return std::nullopt;
  return it->second;
}

const Removal* Model::removal(std::string_view behavior) const {
  for (const auto& r : normalized_.removed) {
    if (r.behavior == behavior) return &r;
  }
  return nullptr;
}

std::optional<UnitId> Model::unit_by_id(std::string_view id) const {
  auto it = unit_ids_.find(id);
  if (it == unit_ids_.end()) return std::nullopt;
  return it->second;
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
