// Every thesis scenario (examples/thesis/, from ../shared/thesis/scenarios.yaml)
// against what the algorithm can produce (tests/data/thesis_expected.yaml,
// derived independently by tests/tools/reference_outputs.py) and what the
// thesis printed.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <set>

#include "learn/normalize.hpp"
#include "learn/unit_log.hpp"
#include "precon/exec/policy_factory.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/demonstration.hpp"
#include "tests/test_support.hpp"
#include "tools/thesis.hpp"

namespace precon {
namespace {

constexpr std::uint64_t kSeeds = 100;

std::string canonical(const std::string& steps) {
  return format_steps(parse_steps(steps));
}

std::set<std::string> canonical_set(const YAML::Node& list) {
  std::set<std::string> out;
  for (const auto& item : list) out.insert(canonical(item.as<std::string>()));
  return out;
}

class Scenario : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    model_ = test::load_example(GetParam());
    thesis_ = parse_thesis_scenario(test::read_text(test::example_path(GetParam())),
                                    GetParam());
    YAML::Node all =
        YAML::LoadFile(test::source_dir() + "/tests/data/thesis_expected.yaml");
    expected_ = all["scenarios"][GetParam()];
    ASSERT_TRUE(expected_) << "no expected data for " << GetParam();
  }

  std::shared_ptr<const Model> model_;
  ThesisScenario thesis_;
  YAML::Node expected_;
};

TEST_P(Scenario, EverySeedGivesASequenceTheAlgorithmCanProduceAndAllAreReached) {
  std::set<std::string> valid = canonical_set(expected_["valid_outputs"]);
  ASSERT_FALSE(valid.empty());
  std::set<std::string> produced;
  for (std::uint64_t seed = 0; seed < kSeeds; ++seed) {
    std::string sequence = test::run_sequence(model_, seed);
    EXPECT_TRUE(valid.count(sequence)) << "seed " << seed << ": " << sequence;
    produced.insert(sequence);
  }
  EXPECT_EQ(produced, valid);
}

TEST_P(Scenario, WhatTheThesisPrintedIsAmongThem) {
  std::set<std::string> valid = canonical_set(expected_["valid_outputs"]);
  if (!thesis_.output.empty()) {
    EXPECT_TRUE(valid.count(canonical(thesis_.output)));
  }
  std::set<std::string> listed;
  for (const auto& v : thesis_.valid_outputs) listed.insert(canonical(v));
  EXPECT_EQ(listed, valid) << "examples/thesis/" << GetParam()
                           << ".yaml lists other outputs";
}

TEST_P(Scenario, TheHelperRunGivesTheThesisSequence) {
  if (thesis_.helper.empty()) {
    EXPECT_FALSE(expected_["helper"])
        << "the derived data has a helper run the example lacks";
    return;
  }
  for (std::uint64_t seed = 0; seed < kSeeds; seed += 7) {
    std::vector<HelperEvent> events;
    for (const auto& h : thesis_.helper) events.push_back(parse_helper_event(h));
    auto state = execute(model_, make_policy("imitate", model_), seed, events);
    EXPECT_EQ(state.outcome, Outcome::done);
    std::string sequence = format_execution(state.steps, false);
    EXPECT_TRUE(canonical_set(expected_["helper_outputs"]).count(sequence)) << sequence;
    if (!thesis_.helper_output.empty()) {
      EXPECT_EQ(sequence, canonical(thesis_.helper_output));
    }
    if (!thesis_.helper_robot_steps.empty()) {
      EXPECT_EQ(format_execution_by(state.steps, Actor::robot),
                canonical(thesis_.helper_robot_steps));
    }
  }
}

TEST_P(Scenario, LearnsTheUnitsAndRemovalsTheThesisDescribes) {
  std::vector<std::string> units;
  for (const auto& u : model_->units()) units.push_back(u.id);
  std::sort(units.begin(), units.end());
  EXPECT_EQ(units, expected_["units"].as<std::vector<std::string>>());
  for (const auto& group : thesis_.generalized_behaviors) {
    std::string id;
    for (const auto& m : group) id += (id.empty() ? "" : "+") + m;
    EXPECT_TRUE(model_->unit_by_id(id).has_value()) << id;
  }
  std::vector<std::string> removed;
  for (const auto& r : model_->normalized().removed) removed.push_back(r.behavior);
  EXPECT_EQ(removed, expected_["removed"].as<std::vector<std::string>>());
  for (const auto& r : thesis_.removed_behaviors)
    EXPECT_NE(model_->removal(r), nullptr) << r;
}

INSTANTIATE_TEST_SUITE_P(Thesis, Scenario, ::testing::ValuesIn(test::example_ids()),
                         [](const auto& param_info) {
                           std::string name = param_info.param;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

}  // namespace
}  // namespace precon
