// What the picture tests share: Graphviz's own reading of our DOT (-Tjson),
// PNG headers, XML checks, and headless Chromium.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace precon::test {

struct DrawnNode {
  std::string name;
  std::string label;
  bool final = false;  // peripheries=2
  std::string cls;     // the class attribute
  double x = 0;
  double y = 0;  // Graphviz's y grows upwards
};

struct DrawnEdge {
  std::string tail;  // node names
  std::string head;
  std::string label;
  std::string style;
  std::string cls;
};

struct DrawnGraph {
  std::map<std::string, DrawnNode> nodes;  // by name
  std::vector<DrawnEdge> edges;
  std::vector<std::string> cluster_labels;  // in the order Graphviz lists them

  [[nodiscard]] const DrawnNode& node(const std::string& name) const;
  // The node with this label; fails the test when there is none or several.
  [[nodiscard]] const DrawnNode& labelled(const std::string& label) const;
};

// Lays the DOT out with `dot -Tjson` and reads it back; fails the test (and
// throws) when Graphviz rejects it.
[[nodiscard]] DrawnGraph read_dot(const std::string& dot);

struct PngSize {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
};
// The size in the IHDR chunk, or nullopt when this is not a PNG.
[[nodiscard]] std::optional<PngSize> png_size(const std::string& bytes);

// xmllint's verdict on a file: empty when it is well-formed XML.
[[nodiscard]] std::string xml_errors(const std::string& path);

// Runs headless Chromium on a file (a fresh profile each time) with the given
// extra flags (--dump-dom, --screenshot=...). Throws when it is missing or fails.
[[nodiscard]] std::string chromium(const std::string& file,
                                   const std::vector<std::string>& flags,
                                   const std::string& scratch_dir);

// How many times `needle` occurs in `text`.
[[nodiscard]] std::size_t count(const std::string& text, const std::string& needle);

}  // namespace precon::test
