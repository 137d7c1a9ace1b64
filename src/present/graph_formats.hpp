// The formats of `precon graph` (and the Python module's graph()): one
// choice of format and one function that writes a model's graphs in it, so
// that the program and the module cannot drift apart.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "formats/dot/dot.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/fwd.hpp"

namespace precon {

class LearnedTask;

enum class GraphFormat { text, json, dot, svg, png, btcpp };

// "text", "json", "dot", "svg", "png", "btcpp": the default first.
[[nodiscard]] const std::vector<std::string>& graph_format_names();
[[nodiscard]] std::optional<GraphFormat> parse_graph_format(std::string_view name);
[[nodiscard]] std::string_view graph_format_name(GraphFormat format);
// The format named `name`, for a front end that takes it as text (Python's
// format=); otherwise InputError "format: expected one of text, json, ...,
// got 'NAME'" about the field "format" (field()).
[[nodiscard]] GraphFormat graph_format_from_name(std::string_view name);
// Binary output (PNG), which a terminal cannot show.
[[nodiscard]] bool is_binary_graph_format(GraphFormat format);

struct GraphRequest {
  // Only this unit's precondition graph (not with precedence or btcpp).
  std::optional<UnitId> only;
  // The constraint model's task graph (`graph --precedence`) instead of the
  // precondition graphs; btcpp is always the constraint model's order.
  bool precedence = false;
  ConstraintOptions constraints;
  // A picture on its own (svg, png) explains its shapes and labels.
  bool legend = true;
  // How svg and png are drawn (Graphviz's program and its timeout).
  DotRendering rendering;
};

// The graphs in `format` (the constraint model's from `task`). Throws
// InputError for a request the format cannot show (btcpp of one unit's
// graph), and Error when Graphviz fails.
[[nodiscard]] std::string graph_output(LearnedTask& task, GraphFormat format,
                                       const GraphRequest& request);

}  // namespace precon
