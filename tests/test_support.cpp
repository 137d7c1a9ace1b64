#include "tests/test_support.hpp"

#include <fstream>
#include <sstream>

#include "learn/unit_log.hpp"
#include "precon/exec/policy.hpp"
#include "precon/exec/policy_factory.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"

namespace precon::test {

std::string source_dir() { return PRECON_SOURCE_DIR; }

std::string example_path(const std::string& id) {
  return source_dir() + "/examples/thesis/" + id + ".yaml";
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::vector<std::string> example_ids() {
  std::istringstream list(read_text(source_dir() + "/examples/thesis/scenarios.cmake"));
  std::vector<std::string> ids;
  for (std::string line; std::getline(list, line);) {
    auto end = line.find(".yaml");
    if (end == std::string::npos) continue;
    auto begin = line.find_first_not_of(' ');
    ids.push_back(line.substr(begin, end - begin));
  }
  return ids;
}

std::shared_ptr<const Model> learn_text(const std::string& demonstrations) {
  return std::make_shared<const Model>(
      Model::learn(parse_task_text(demonstrations, "test.txt")));
}

Model learn_model(const std::string& demonstrations) {
  return Model::learn(parse_task_text(demonstrations, "test.txt"));
}

std::shared_ptr<const Model> load_example(const std::string& id) {
  return std::make_shared<const Model>(Model::learn(load_task(example_path(id))));
}

std::string run_sequence(const std::shared_ptr<const Model>& model, std::uint64_t seed,
                         const std::vector<std::string>& helpers) {
  std::vector<HelperEvent> events;
  for (const auto& h : helpers) events.push_back(parse_helper_event(h));
  auto state = execute(model, make_policy("imitate", model), seed, events);
  return format_execution(state.steps, false);
}

std::string units_text(const Model& model, const std::vector<UnitId>& units) {
  std::string out;
  for (UnitId u : units) out += (out.empty() ? "" : " ") + model.unit(u).id;
  return out;
}

}  // namespace precon::test
