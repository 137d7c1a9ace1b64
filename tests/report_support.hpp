// What the report tests share (report_test.cpp, on the HTML text;
// report_browser_test.cpp, in headless Chromium).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "learn/precondition_graph.hpp"
#include "precon/exec/run.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "present/report.hpp"
#include "tests/cli_support.hpp"
#include "tests/test_support.hpp"
#include "tests/visual_support.hpp"
#include "tools/thesis.hpp"
#include "util/files.hpp"

namespace precon::test {

namespace fs = std::filesystem;

inline std::string thesis_report(const std::string& id) {
  ThesisScenario thesis =
      parse_thesis_scenario(test::read_text(test::example_path(id)), id + ".yaml");
  ReportOptions options;
  options.source = "examples/thesis/" + id + ".yaml";
  for (const auto& h : thesis.helper) options.helpers.push_back(parse_helper_event(h));
  return report_html(test::load_example(id), options);
}

inline std::size_t drawn_nodes(const Model& model) {
  std::size_t n = 0;
  for (const auto& g : model.graphs()) {
    for (const auto& node : g.nodes()) n += g.points_to_root(node) ? 0 : 1;
  }
  return n;
}

// The part of the page in <section id="ID">.
inline std::string section(const std::string& html, const std::string& id) {
  std::size_t start = html.find("<section id=\"" + id + "\">");
  if (start == std::string::npos) return {};
  return html.substr(start, html.find("</section>", start) - start);
}

// The first demonstration of each variant (demonstrations done step for step
// alike): the rows of the page.
inline std::vector<std::size_t> variant_firsts(const Model& model) {
  std::vector<std::size_t> firsts;
  std::set<std::string> seen;
  for (std::size_t d = 0; d < model.demonstration_count(); ++d) {
    if (seen.insert(format_steps(model.build_task().demonstrations[d].steps)).second)
      firsts.push_back(d);
  }
  return firsts;
}

class ReportDir : public test::TempDirTest {
 protected:
  std::string write(const std::string& name, const std::string& html) const {
    std::string file = path(name);
    write_file_atomically(file, html);
    return file;
  }
};

// The structure every scenario's report has: every graph, with its nodes,
// the demonstrations (removed steps struck through), and both timelines.
// `page` is the HTML as written or the DOM a browser built from it.
inline void expect_report_structure(const std::string& page, const Model& model) {
  ASSERT_NE(page.find("</html>"), std::string::npos) << page.substr(0, 400);
  std::string graphs = section(page, "graphs");
  EXPECT_EQ(count(graphs, "<figure class=\"graph\""), model.units().size());
  EXPECT_EQ(count(graphs, "<svg"), model.units().size());
  EXPECT_EQ(count(graphs, "class=\"node"), drawn_nodes(model));
  EXPECT_EQ(count(section(page, "requires"), "<svg"), 1u);
  EXPECT_EQ(count(page, "<tr class=\"demonstration\">"), variant_firsts(model).size());
  EXPECT_NE(page.find("<ol class=\"timeline\" id=\"timeline-run-alone\">"),
            std::string::npos);
  EXPECT_NE(page.find("id=\"run-helper\""), std::string::npos);
  std::size_t removed_steps = 0;
  for (std::size_t d : variant_firsts(model)) {
    for (const auto& s : model.build_task().demonstrations[d].steps)
      removed_steps += model.removal(s.behavior) ? 1 : 0;
  }
  EXPECT_EQ(count(page, "<td><del class=\"removed\" title="), removed_steps);
}

}  // namespace precon::test
