// The HTML report in headless Chromium (label `browser`): the DOM a browser
// builds from one scenario's report has the structure report_test.cpp checks
// on the text of every scenario's, and the page renders to a screenshot and
// prints. One scenario: each Chromium launch costs seconds, and what differs
// between scenarios is the text, not how a browser reads it.
#include <gtest/gtest.h>

#include "tests/report_support.hpp"
#include "tests/visual_support.hpp"

namespace precon {
namespace {

using test::ReportDir;
using test::thesis_report;

// sim-7b: generalized behaviors, repeats, removed steps and a helper.
TEST_F(ReportDir, ChromiumBuildsTheReportsStructure) {
  const std::string id = "sim-7b";
  auto model = test::load_example(id);
  std::string path = write(id + ".html", thesis_report(id));
  std::string dom = test::chromium(path, {"--dump-dom"}, dir_.string());
  test::expect_report_structure(dom, *model);
}

TEST_F(ReportDir, ChromiumTakesAScreenshotOfTheReport) {
  std::string path = write("sim-5a.html", thesis_report("sim-5a"));
  std::string shot = (dir_ / "shot.png").string();
  (void)test::chromium(
      path, {"--screenshot=" + shot, "--window-size=1280,2400", "--hide-scrollbars"},
      dir_.string());
  auto size = test::png_size(test::read_text(shot));
  ASSERT_TRUE(size.has_value()) << "no PNG at " << shot;
  EXPECT_EQ(size->width, 1280u);
  EXPECT_EQ(size->height, 2400u);
  // Printed, the page has the same structure (print CSS keeps every graph).
  std::string pdf = (dir_ / "print.pdf").string();
  (void)test::chromium(path, {"--print-to-pdf=" + pdf, "--no-pdf-header-footer"},
                       dir_.string());
  std::string bytes = test::read_text(pdf);
  EXPECT_EQ(bytes.rfind("%PDF-", 0), 0u);
}

}  // namespace
}  // namespace precon
