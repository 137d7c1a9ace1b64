#include "tests/visual_support.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "util/process.hpp"

namespace precon::test {

const DrawnNode& DrawnGraph::node(const std::string& name) const {
  auto it = nodes.find(name);
  if (it == nodes.end()) throw std::runtime_error("no node named " + name);
  return it->second;
}

const DrawnNode& DrawnGraph::labelled(const std::string& label) const {
  const DrawnNode* found = nullptr;
  for (const auto& [name, n] : nodes) {
    if (n.label != label) continue;
    if (found != nullptr) throw std::runtime_error("two nodes labelled " + label);
    found = &n;
  }
  if (found == nullptr) throw std::runtime_error("no node labelled " + label);
  return *found;
}

namespace {

std::string text_of(const nlohmann::json& object, const char* key) {
  auto it = object.find(key);
  return it != object.end() && it->is_string() ? it->get<std::string>() : "";
}

}  // namespace

DrawnGraph read_dot(const std::string& dot) {
  ProcessResult r = run_process({"dot", "-Tjson"}, dot);
  if (r.exit_code != 0) {
    ADD_FAILURE() << "dot rejected the DOT: " << r.err << "\n" << dot;
    throw std::runtime_error("dot rejected the DOT");
  }
  auto j = nlohmann::json::parse(r.out);
  DrawnGraph g;
  std::vector<std::string> names;  // by _gvid: Graphviz's index into objects
  for (const auto& o : j.value("objects", nlohmann::json::array())) {
    std::string name = text_of(o, "name");
    names.push_back(name);
    if (o.contains("nodes") || !o.contains("pos")) {  // a subgraph
      if (name.rfind("cluster", 0) == 0) g.cluster_labels.push_back(text_of(o, "label"));
      continue;
    }
    DrawnNode n;
    n.name = name;
    n.label = text_of(o, "label");
    n.final = text_of(o, "peripheries") == "2";
    n.cls = text_of(o, "class");
    std::string pos = text_of(o, "pos");
    n.x = std::stod(pos.substr(0, pos.find(',')));
    n.y = std::stod(pos.substr(pos.find(',') + 1));
    g.nodes[name] = n;
  }
  for (const auto& e : j.value("edges", nlohmann::json::array())) {
    if (text_of(e, "style") == "invis") continue;
    DrawnEdge edge;
    edge.tail = names.at(e["tail"].get<std::size_t>());
    edge.head = names.at(e["head"].get<std::size_t>());
    edge.label = text_of(e, "label");
    edge.style = text_of(e, "style");
    edge.cls = text_of(e, "class");
    g.edges.push_back(edge);
  }
  return g;
}

std::optional<PngSize> png_size(const std::string& bytes) {
  static const std::string kSignature("\x89PNG\r\n\x1a\n", 8);
  if (bytes.size() < 24 || bytes.compare(0, 8, kSignature) != 0) return std::nullopt;
  if (bytes.compare(12, 4, "IHDR") != 0) return std::nullopt;
  auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i)
      v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
    return v;
  };
  return PngSize{be32(16), be32(20)};
}

std::string xml_errors(const std::string& path) {
  ProcessResult r = run_process({"xmllint", "--noout", path}, "");
  return r.exit_code == 0 ? ""
                          : "xmllint exit " + std::to_string(r.exit_code) + ": " + r.err;
}

std::string chromium(const std::string& file, const std::vector<std::string>& flags,
                     const std::string& scratch_dir) {
  static int runs = 0;
  std::string profile = scratch_dir + "/chromium-profile-" + std::to_string(::getpid()) +
                        "-" + std::to_string(++runs);
  std::filesystem::create_directories(profile);
  std::vector<std::string> argv{"chromium",
                                "--headless",
                                "--no-sandbox",
                                "--disable-gpu",
                                "--disable-quic",
                                "--no-first-run",
                                "--disable-background-networking",
                                "--disable-component-update",
                                "--disable-sync",
                                "--user-data-dir=" + profile};
  argv.insert(argv.end(), flags.begin(), flags.end());
  argv.push_back("file://" + std::filesystem::absolute(file).string());
  // Chromium not installed is a failure of the environment, never a skip.
  ProcessResult r = run_process(argv, "");
  std::filesystem::remove_all(profile);
  if (r.exit_code != 0) {
    throw std::runtime_error("chromium failed (exit " + std::to_string(r.exit_code) +
                             "): " + r.err);
  }
  return r.out;
}

std::size_t count(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (auto at = text.find(needle); at != std::string::npos;
       at = text.find(needle, at + needle.size())) {
    ++n;
  }
  return n;
}

}  // namespace precon::test
