// precon learn TASK -o MODEL.json: save what was learned as a model file.
#include <iostream>

#include "apps/precon/cli_common.hpp"
#include "precon/io/merge.hpp"
#include "precon/io/model_io.hpp"
#include "precon/learn/model.hpp"
#include "precon/learn/unit_log.hpp"
#include "precon/task/scene.hpp"
#include "precon/task/segment.hpp"
#include "precon/task/task_io.hpp"
#include "precon/util/files.hpp"

namespace precon::cli {
namespace {

struct LearnOptions {
  std::string source;
  std::string output;
  std::vector<std::string> tracks;
  std::vector<std::string> add;
};

void run_learn(const LearnOptions& opt) {
  std::shared_ptr<const Model> model;
  if (opt.tracks.empty()) {
    model = load(opt.source);
  } else {
    Task task = load_task(opt.source);
    Scene scene = load_scene(opt.source, task.catalogue);
    task.demonstrations.clear();
    for (const auto& track : opt.tracks)
      task.demonstrations.push_back(demonstration_from_track(scene, track));
    validate(task);
    model = std::make_shared<const Model>(Model::learn(std::move(task)));
  }
  if (!opt.add.empty()) {
    Task task = model->task();
    for (const auto& path : opt.add) task = with_file(task, path);
    model = std::make_shared<const Model>(Model::learn(std::move(task)));
  }
  write_file_atomically(opt.output, save_model(*model));
  emit("learned " + std::to_string(model->units().size()) + " units from " +
       std::to_string(model->demonstration_count()) + " demonstrations: " + opt.output +
       "\n");
}

}  // namespace

void add_learn_command(CLI::App& app) {
  auto opt = std::make_shared<LearnOptions>();
  CLI::App* cmd = app.add_subcommand("learn", "Learn a task and save the model file");
  add_source_option(*cmd, opt->source);
  cmd->add_option("-o,--output", opt->output, "Model file to write (JSON)")->required();
  cmd->add_option("--tracks", opt->tracks,
                  "Hand-tracking logs (CSV), one per demonstration: they replace the "
                  "task's typed demonstrations, segmented with its scene "
                  "(docs/sensing.md)");
  cmd->add_option("--add", opt->add,
                  "More demonstrations to learn with TASK's (text, YAML task or model "
                  "file; repeatable): the result is exactly learning all at once");
  cmd->callback([opt] { run_learn(*opt); });
}

}  // namespace precon::cli
