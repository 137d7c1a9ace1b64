// The rounds of precon.dask.learn (src/learn/shard.hpp): each statistic
// crosses between Dask's workers as the bytes of the binary format
// (src/formats/binary/).
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "learn/shard.hpp"
#include "learn/shard_order.hpp"

namespace precon::python {

namespace {

using detail::BinaryWriter;

ShardNeighbours neighbours_unpickle(const py::bytes& bytes) {
  return detail::load_shard_neighbours(bytes_view(bytes));
}

py::bytes neighbours_pickle(const ShardNeighbours& table) {
  return pickled([&](BinaryWriter& w) { detail::write_shard_neighbours(w, table); });
}

ShardPlan plan_unpickle(const py::bytes& bytes) {
  return detail::load_shard_plan(bytes_view(bytes));
}

// Round 1 and its reduction: relevance counts, then the plan.
void bind_relevance_rounds(py::module_& mod) {
  mod.def(
      "_shard_relevance",
      [](const PyTask& t) {
        ShardRelevance relevance = relevance_of(t.task);
        return pickled(
            [&](BinaryWriter& w) { detail::write_shard_relevance(w, relevance); });
      },
      "Internal (precon.dask): round 1 on a shard, relevance counts.");
  mod.def(
      "_shard_first_cases",
      [](const PyTask& t) { return first_cases_of(t.task); },
      "Internal (precon.dask): round 1 on a shard, each behavior's first case.");
  mod.def(
      "_shard_plan",
      [](const std::vector<py::bytes>& parts,
         const std::vector<std::optional<std::vector<std::string>>>& first_cases) {
        std::vector<ShardRelevance> shards;
        for (const auto& part : parts)
          shards.push_back(detail::load_shard_relevance(bytes_view(part)));
        ShardPlan plan = plan_shards_in_case_order(shards, first_cases);
        return pickled([&](BinaryWriter& w) { detail::write_shard_plan(w, plan); });
      },
      "Internal (precon.dask): the reduction of round 1, the plan.");
}

// Round 2 and its reduction: neighbour tables, merged, then the units.
void bind_neighbour_rounds(py::module_& mod) {
  mod.def(
      "_shard_neighbours",
      [](const PyTask& t, const py::bytes& plan) {
        return neighbours_pickle(neighbours_of(t.task, plan_unpickle(plan)));
      },
      "Internal (precon.dask): round 2 on a shard, its neighbour table.");
  mod.def(
      "_shard_merge_neighbours",
      [](const std::vector<py::bytes>& parts) {
        if (parts.empty()) throw InputError("no neighbour tables to merge");
        ShardNeighbours merged = neighbours_unpickle(parts.front());
        for (std::size_t i = 1; i < parts.size(); ++i)
          merge_neighbours(merged, neighbours_unpickle(parts[i]));
        return neighbours_pickle(merged);
      },
      "Internal (precon.dask): neighbour tables merged.");
  mod.def(
      "_shard_units",
      [](const py::bytes& plan, const py::bytes& neighbours) {
        std::vector<Unit> units =
            units_of(neighbours_unpickle(neighbours), plan_unpickle(plan));
        return pickled([&](BinaryWriter& w) { detail::write_units_binary(w, units); });
      },
      "Internal (precon.dask): the units of the merged neighbour table.");
}

Model assemble_from_bytes(const ShardPlan& plan, std::vector<Unit> units,
                          const std::vector<const LoggedTask*>& shards,
                          const std::vector<std::string_view>& unit_logs) {
  std::vector<ShardUnitLog> logs;
  for (auto view : unit_logs) logs.push_back(detail::load_shard_unit_log(view, units));
  std::vector<const ShardUnitLog*> log_ptrs;
  for (const auto& log : logs) log_ptrs.push_back(&log);
  return assemble_shards_in_case_order(plan, std::move(units), shards, log_ptrs);
}

// Round 3 and the model: unit logs, then the model of the shards.
void bind_unit_rounds(py::module_& mod) {
  mod.def(
      "_shard_unit_log",
      [](const PyTask& t, const py::bytes& plan, const py::bytes& units) {
        ShardPlan p = plan_unpickle(plan);
        std::vector<Unit> u = detail::load_units_binary(bytes_view(units));
        ShardUnitLog out;
        {
          py::gil_scoped_release release;
          out = unit_log_of(t.task, p, u);
        }
        return pickled([&](BinaryWriter& w) { detail::write_shard_unit_log(w, out); });
      },
      "Internal (precon.dask): round 3 on a shard, its unit log.");
  mod.def(
      "_shard_assemble",
      [](const py::bytes& plan, const py::bytes& units, const std::vector<PyTask*>& tasks,
         const std::vector<py::bytes>& unit_logs) {
        ShardPlan p = plan_unpickle(plan);
        std::vector<Unit> u = detail::load_units_binary(bytes_view(units));
        std::vector<std::string_view> views;
        for (const auto& b : unit_logs) views.push_back(bytes_view(b));
        std::vector<const LoggedTask*> shards;
        for (const PyTask* t : tasks) shards.push_back(&t->task);
        py::gil_scoped_release release;
        return PyModel(std::make_shared<const Model>(
            assemble_from_bytes(p, std::move(u), shards, views)));
      },
      "Internal (precon.dask): the model of the shards, in case order.");
}

}  // namespace

void bind_dask(py::module_& mod) {
  bind_relevance_rounds(mod);
  bind_neighbour_rounds(mod);
  bind_unit_rounds(mod);
}

}  // namespace precon::python
