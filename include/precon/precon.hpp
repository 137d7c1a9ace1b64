// precon for embedders: one include for everything precon::precon links
// (the core and io libraries). A robot controller that needs no file format
// beyond task files can include the core headers alone and link
// precon::precon_core (docs/development.md, "Layers and targets").
//
//   auto model = precon::load_source("task.yaml");          // a task or model file
//   precon::Session session(model, precon::make_policy(precon::Mode::imitate, model), 0);
//   while (auto step = session.next()) {
//     robot.do_step(step->step);
//     session.record(step->step, precon::Actor::robot);     // or Actor::helper
//   }
//
// The tools layer (HTML report, simulated kitchen, generators, thesis
// scenarios) serves the precon program and the tests and is not included.
#pragma once

#include "precon/version.hpp"

// util
#include "precon/util/error.hpp"
#include "precon/util/files.hpp"
#include "precon/util/hash.hpp"
#include "precon/util/process.hpp"
#include "precon/util/strings.hpp"

// task
#include "precon/task/activity_names.hpp"
#include "precon/task/amount.hpp"
#include "precon/task/catalogue.hpp"
#include "precon/task/csv_log.hpp"
#include "precon/task/decompose.hpp"
#include "precon/task/demonstration.hpp"
#include "precon/task/event_log.hpp"
#include "precon/task/intervals.hpp"
#include "precon/task/log_formats.hpp"
#include "precon/task/scene.hpp"
#include "precon/task/segment.hpp"
#include "precon/task/task.hpp"
#include "precon/task/task_io.hpp"
#include "precon/task/xes_reader.hpp"

// learn
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/learn/normalize.hpp"
#include "precon/learn/precondition_graph.hpp"
#include "precon/learn/prefix_index.hpp"
#include "precon/learn/unit_log.hpp"

// exec
#include "precon/exec/check.hpp"
#include "precon/exec/generalize_policy.hpp"
#include "precon/exec/mode.hpp"
#include "precon/exec/policy.hpp"
#include "precon/exec/policy_factory.hpp"
#include "precon/exec/run.hpp"
#include "precon/exec/session.hpp"
#include "precon/exec/tie_break.hpp"

// io
#include "precon/io/btcpp.hpp"
#include "precon/io/check_output.hpp"
#include "precon/io/declare.hpp"
#include "precon/io/describe.hpp"
#include "precon/io/dot.hpp"
#include "precon/io/explain.hpp"
#include "precon/io/graph_formats.hpp"
#include "precon/io/json.hpp"
#include "precon/io/log_export.hpp"
#include "precon/io/merge.hpp"
#include "precon/io/model_io.hpp"
#include "precon/io/protocol.hpp"
#include "precon/io/serve_sensing.hpp"
#include "precon/io/task_graph.hpp"
