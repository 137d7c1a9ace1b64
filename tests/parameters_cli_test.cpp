// Issue 36 through the commands: explain's parameters section (text and
// JSON), run --world in a scene nobody demonstrated, check reporting a value
// outside its category and an object left out, the model file keeping
// parameters, and tasks without parameters unchanged.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "formats/model_file/model_file_detail.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "tests/cli_support.hpp"
#include "util/files.hpp"

namespace precon::parameters_cli_test {
namespace {

using nlohmann::json;

std::string future_work(const std::string& name) {
  return test::source_dir() + "/examples/future-work/" + name;
}

class ParametersCli : public test::CliTest {};

TEST_F(ParametersCli, ExplainSaysWhatWasLearnedOfParameters) {
  auto r = run("explain " + future_work("toys-box-shelf.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("parameters, the world and \"all of them\":"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("every toy"), std::string::npos) << r.out;
  auto j = run("explain " + future_work("toys-box-shelf.yaml") + " --format json");
  ASSERT_EQ(j.exit_code, 0) << j.err;
  json out = json::parse(j.out);
  ASSERT_TRUE(out.contains("parameters"));
  ASSERT_EQ(out["parameters"]["quantifiers"].size(), 1u);
  EXPECT_EQ(out["parameters"]["quantifiers"][0]["behavior"], "Put");
  EXPECT_EQ(out["parameters"]["quantifiers"][0]["counts"], json({2, 3, 4}));
  EXPECT_FALSE(out["parameters"]["lines"].empty());
}

TEST_F(ParametersCli, ATaskWithoutParametersExplainsAsBefore) {
  std::string task = write("t.txt", "A B C\nA C B\n");
  auto text = run("explain " + task);
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_EQ(text.out.find("parameters"), std::string::npos) << text.out;
  auto j = run("explain " + task + " --format json");
  EXPECT_FALSE(json::parse(j.out).contains("parameters"));
  auto world = run("run " + task + " --world \"[a b]\"");
  EXPECT_EQ(world.exit_code, 2);
  EXPECT_NE(world.err.find("no parameters"), std::string::npos) << world.err;
}

TEST_F(ParametersCli, RunPutsEveryToyOfANewSceneWhereItsColorSays) {
  auto r = run("run " + future_work("toys-box-shelf.yaml") +
               " --mode generalize --world \"[banana frog ball star box shelf]\" --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  json out = json::parse(r.out);
  ASSERT_TRUE(out.contains("with_arguments")) << r.out;
  std::string steps;
  for (const auto& s : out["with_arguments"]) steps += s.get<std::string>() + " ";
  for (const char* expected :
       {"Put(1, toy=banana, place=box)", "Put(1, toy=frog, place=shelf)",
        "Put(1, toy=ball, place=shelf)", "Put(1, toy=star, place=box)"}) {
    EXPECT_NE(steps.find(expected), std::string::npos) << steps;
  }
  EXPECT_EQ(steps.find("duck"), std::string::npos) << steps;
  EXPECT_EQ(steps.find("car"), std::string::npos) << steps;
}

TEST_F(ParametersCli, TheWorldMayBeAYamlFileOrAStateFile) {
  const std::string yaml = write("world.yaml", "banana:\nfrog:\nbox:\nshelf:\n");
  const std::string text = write("world.txt", "[banana frog box shelf]\n");
  const std::string task = future_work("toys-box-shelf.yaml");
  auto from_yaml = run("run " + task + " --mode generalize --world " + yaml);
  ASSERT_EQ(from_yaml.exit_code, 0) << from_yaml.err;
  EXPECT_NE(from_yaml.out.find("Put(1, toy=banana, place=box)"), std::string::npos)
      << from_yaml.out;
  EXPECT_NE(from_yaml.out.find("Put(1, toy=frog, place=shelf)"), std::string::npos);
  EXPECT_EQ(from_yaml.out, run("run " + task + " --mode generalize --world " + text).out);
  const std::string bad = write("bad.yaml", "banana:\nteddy:\n");
  auto refused = run("run " + task + " --world " + bad);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("bad.yaml:2:1"), std::string::npos) << refused.err;
}

TEST_F(ParametersCli, RunRefusesAnUnknownObjectInTheWorld) {
  auto r = run("run " + future_work("toys-box-shelf.yaml") + " --world \"[teddy box]\"");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown object 'teddy'"), std::string::npos) << r.err;
}

TEST_F(ParametersCli, CheckReportsAValueOutsideItsCategory) {
  auto r = run("check " + future_work("blue-or-yellow-toy.yaml") +
               " \"Find(toy=red_toy) Clean(toy=red_toy) Store\"");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("inconsistent"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("red_toy"), std::string::npos) << r.out;
  auto ok = run("check " + future_work("blue-or-yellow-toy.yaml") +
                " \"Find(toy=yellow_toy) Clean(toy=yellow_toy) Store\"");
  EXPECT_NE(ok.out.find("consistent and complete"), std::string::npos) << ok.out;
  auto j = run("check " + future_work("blue-or-yellow-toy.yaml") +
               " \"Find(toy=red_toy) Clean(toy=red_toy) Store\" --format json");
  json out = json::parse(j.out);
  EXPECT_FALSE(out["consistent"].get<bool>());
  ASSERT_TRUE(out.contains("parameters"));
  EXPECT_EQ(out["first_error"], 1);
}

TEST_F(ParametersCli, CheckReportsAToyLeftOut) {
  auto r = run("check " + future_work("toys-box-shelf.yaml") +
               " \"[duck car box shelf] Open Put(toy=duck, place=box) Close\" --mode generalize");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.find("consistent and complete"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("car"), std::string::npos) << r.out;
}

TEST_F(ParametersCli, TheModelFileKeepsParametersObjectsAndStates) {
  const std::string model = path("m.json");
  auto learned = run("learn " + future_work("empty-bowl.yaml") + " -o " + model);
  ASSERT_EQ(learned.exit_code, 0) << learned.err;
  Model loaded = load_model(read_file(model), model);
  Task task = load_task(future_work("empty-bowl.yaml"));
  EXPECT_EQ(loaded.build_task().objects.size(), task.objects.size());
  ASSERT_EQ(loaded.build_task().demonstrations.size(), task.demonstrations.size());
  for (std::size_t d = 0; d < task.demonstrations.size(); ++d) {
    EXPECT_EQ(loaded.build_task().demonstrations[d].steps, task.demonstrations[d].steps);
    EXPECT_EQ(loaded.build_task().demonstrations[d].states.size(),
              task.demonstrations[d].states.size());
  }
  // The same explanation from the file as from the task.
  EXPECT_EQ(run("explain " + model).out, run("explain " + future_work("empty-bowl.yaml")).out);
  EXPECT_EQ(json::parse(read_file(model))["version"], kModelFormatVersionWithParameters);
  // The binary model file keeps them too (its version 2).
  auto bin = run("learn " + future_work("empty-bowl.yaml") + " -o " + path("m.bin"));
  ASSERT_EQ(bin.exit_code, 0) << bin.err;
  EXPECT_EQ(run("explain " + path("m.bin")).out, run("explain " + model).out);
}

TEST_F(ParametersCli, AModelFileWhoseParametersDoNotFitIsRefused) {
  const std::string model = path("m.json");
  ASSERT_EQ(run("learn " + future_work("push-chair.yaml") + " -o " + model).exit_code, 0);
  json file = json::parse(read_file(model));
  file["parameters"]["demonstrations"][0][1] = "Grasp(chair=chair_1) Release";
  file.erase("checksum");
  std::string text = file.dump(2);
  file["checksum"] = detail::model_checksum(text);
  write("bad.json", file.dump(2));
  auto r = run("explain " + path("bad.json"));
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.err.find("does not have the steps"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace precon::parameters_cli_test
