#include "apps/precon/demo_reports.hpp"

#include <filesystem>
#include <vector>

#include "apps/precon/embedded_examples.hpp"
#include "apps/precon/process.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"
#include "present/report.hpp"
#include "tools/thesis.hpp"
#include "util/files.hpp"

namespace precon::cli {
namespace {

struct Written {
  std::string id;
  std::string file;
  std::string title;
};

std::string index_html(const std::vector<Written>& reports) {
  std::string out =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<title>precon: the thesis scenarios</title>\n<style>body{font:15px/1.6 system-ui,"
      "sans-serif;max-width:760px;margin:32px auto;padding:0 16px;color:#1d2330}"
      "a{color:#2d6cb5}code{color:#5c6473}</style>\n</head>\n<body>\n"
      "<h1>The thesis scenarios</h1>\n<p>One report per experiment of <i>Learning to "
      "Generalize from Demonstrations</i> (Browne &amp; Nicolescu, 2012), written by "
      "<code>precon demo --reports</code>.</p>\n<ul>\n";
  for (const auto& r : reports) {
    out += "<li><a href=\"" + html_escape(r.file) + "\">" + html_escape(r.id) +
           "</a> · " + html_escape(r.title) + "</li>\n";
  }
  return out + "</ul>\n</body>\n</html>\n";
}

}  // namespace

std::string write_demo_reports(const std::string& dir, std::uint64_t seed) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw InputError("--reports: cannot create the directory: " + ec.message(), {dir});
  std::vector<Written> written;
  for (const auto& file : embedded_examples()) {
    std::string path = "examples/thesis/" + std::string(file.name);
    Task task = parse_task_yaml(file.content, path);
    ThesisScenario thesis = parse_thesis_scenario(file.content, path);
    std::string title = task.name;
    ReportOptions options;
    options.rendering = dot_rendering();
    options.source = path;
    options.seed = seed;
    for (const auto& h : thesis.helper) options.helpers.push_back(parse_helper_event(h));
    auto model = std::make_shared<const Model>(Model::learn(std::move(task)));
    std::string name = thesis.id + ".html";
    write_file_atomically((std::filesystem::path(dir) / name).string(),
                          report_html(model, options));
    written.push_back({thesis.id, name, title});
  }
  std::string index = (std::filesystem::path(dir) / "index.html").string();
  write_file_atomically(index, index_html(written));
  return "reports: " + std::to_string(written.size()) + " HTML reports in " + dir +
         "/ (open " + index + ")\n";
}

}  // namespace precon::cli
