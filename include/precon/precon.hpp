// precon for embedders: one include for the public API that precon::precon
// links (the core, formats and present libraries; docs/development.md,
// "The public API"). A robot controller that needs no file format can
// include the core headers alone (util, task, learn, exec) and link
// precon::precon_core, which has no dependency.
//
//   auto model = precon::load_source("task.yaml");          // a task or model file
//   precon::LearnedTask learned(model);                     // what is learned, once
//   precon::Session session(model, learned.policy(precon::Mode::imitate), 0);
//   while (auto step = session.next()) {
//     robot.do_step(step->step);
//     session.record(step->step, precon::Actor::robot);     // or Actor::helper
//   }
//
// The public headers are the ones this file includes, and only those: the
// list below is the list (tests/packaging/installed_test.sh reads it). Every
// other installed header is included by one of them for the types it
// needs, and says which to include instead (`// IWYU pragma: private`).
// Everything else (normalization, graphs, the prefix index, evaluation, the
// exports, the serve protocol, the web server, the HTML report, generators)
// is private to precon: its headers are in src/, not installed.
#pragma once

#include "precon/version.hpp"

// util
#include "precon/util/error.hpp"

// task: the domain
#include "precon/task/task.hpp"
#include "precon/task/told.hpp"

// learn: what is learned
#include "precon/learn/model.hpp"
#include "precon/learn/parameters.hpp"

// exec: executing and checking
#include "precon/exec/check.hpp"
#include "precon/exec/learned_task.hpp"
#include "precon/exec/parameters.hpp"
#include "precon/exec/run.hpp"
#include "precon/exec/session.hpp"

// formats: files in and out
#include "precon/formats/event_log.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/formats/source.hpp"
#include "precon/formats/task_file.hpp"

// present: for people
#include "precon/present/explain.hpp"
