// precon for embedders: one include for the public API that precon::precon
// links (the core, formats and present libraries; docs/development.md,
// "Layers and targets"). A robot controller that needs no file format can
// include the core headers alone (util, task, learn, exec) and link
// precon::precon_core, which has no dependency.
//
//   auto model = precon::load_source("task.yaml");          // a task or model file
//   precon::Session session(model, precon::make_policy(precon::Mode::imitate, model), 0);
//   while (auto step = session.next()) {
//     robot.do_step(step->step);
//     session.record(step->step, precon::Actor::robot);     // or Actor::helper
//   }
//
// Everything else (normalization, graphs, the prefix index, the serve
// protocol, the web server, the HTML report, generators) is private to
// precon: its headers are in src/, not installed.
#pragma once

#include "precon/version.hpp"

// util
#include "precon/util/error.hpp"

// task: the domain
#include "precon/task/amount.hpp"
#include "precon/task/catalogue.hpp"
#include "precon/task/demonstration.hpp"
#include "precon/task/event_log.hpp"
#include "precon/task/task.hpp"

// learn: what is learned
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"

// exec: executing and checking
#include "precon/exec/check.hpp"
#include "precon/exec/evaluate.hpp"
#include "precon/exec/learned_task.hpp"
#include "precon/exec/mode.hpp"
#include "precon/exec/policy.hpp"
#include "precon/exec/policy_factory.hpp"
#include "precon/exec/run.hpp"
#include "precon/exec/session.hpp"

// formats: files in and out
#include "precon/formats/btcpp.hpp"
#include "precon/formats/declare.hpp"
#include "precon/formats/event_log.hpp"
#include "precon/formats/log_export.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/formats/source.hpp"
#include "precon/formats/task_file.hpp"

// present: for people
#include "precon/present/check_output.hpp"
#include "precon/present/explain.hpp"
