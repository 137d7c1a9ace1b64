// One learning run on one page: a self-contained HTML report of a task
// (catalogue, demonstrations, what was learned, every precondition graph, and
// an execution with and without a helper). See docs/visualization.md.
//
// Tools layer (precon_tools): for the precon program and the tests, not part
// of precon::precon or precon/precon.hpp; no promise of a stable interface.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "formats/dot/dot.hpp"
#include "precon/exec/mode.hpp"
#include "precon/exec/run.hpp"
#include "precon/learn/model.hpp"
#include "util/markup.hpp"  // html_escape, for the report and its callers

namespace precon {

class LearnedTask;

struct ReportOptions {
  std::string source;  // the file the task came from, shown in the header
  std::uint64_t seed = 0;
  // The policy of the runs shown under "Execution": imitate replays the
  // demonstrations' histories, generalize executes the constraint model.
  Mode mode = Mode::imitate;
  std::vector<HelperEvent> helpers;  // the run "with the helper"
  // Draws DOT as SVG; the default runs Graphviz's `dot` (render_dot) as
  // `rendering` says.
  std::function<std::string(std::string_view dot)> render_svg;
  DotRendering rendering;
};

// The whole page. Throws Error when the graphs cannot be drawn.
[[nodiscard]] std::string report_html(LearnedTask& task, const ReportOptions& options);
// The same for a model of its own.
[[nodiscard]] std::string report_html(const std::shared_ptr<const Model>& model,
                                      const ReportOptions& options);

}  // namespace precon
