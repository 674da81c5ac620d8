// The report in a real browser (Debian's chromium, headless; scripts/install-deps.sh
// installs it, so these run wherever `make test` runs). A machine without it fails here
// rather than skipping quietly; BIPED_NO_BROWSER=1 skips on purpose.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>

#include "biped/report/html_report.h"
#include "biped/report/plots.h"
#include "report/svg_safety.h"
#include "report_test_util.h"

namespace biped::report {
namespace {

using test::put;
using test::slurp;

// The browser, or "" after skipping/failing the test.
std::string browserOrStop() {
  const std::string b = test::findBrowser();
  if (b.empty() && std::getenv("BIPED_NO_BROWSER") == nullptr)
    ADD_FAILURE() << "no chromium in PATH: scripts/install-deps.sh installs it (BIPED_NO_BROWSER=1 skips)";
  return b;
}

std::string titleOf(const std::string& dom) {
  const size_t a = dom.find("<title>"), b = dom.find("</title>");
  return a == std::string::npos || b == std::string::npos ? "(no title)" : dom.substr(a + 7, b - a - 7);
}

// A directory like the demo's: a scenario run and a training run.
std::string demoLikeDir(const std::string& name) {
  const std::string d = test::tmpDir(name);
  std::system(("mkdir -p " + d + "/scenario " + d + "/train").c_str());
  put(d + "/scenario/metrics.json", "{\"survived\": true, \"peak_theta1\": 0.031}\n");
  put(d + "/scenario/trajectory.csv", test::trajectoryCsv(test::dampedTrajectory()));
  std::string prog = "episode,steps,return,epsilon,balance_time\n";
  for (int e = 1; e <= 50; ++e)
    prog += std::to_string(e) + ",10," + std::to_string(-1 + e * 0.01) + ",0.5," + std::to_string(e * 0.1) + "\n";
  put(d + "/train/progress.csv", prog);
  put(d + "/train/summary.json", "{\"episodes\": 50, \"greedy_success\": 0.4}\n");
  return d;
}

// Non-blank: the screenshot of the report is much larger (as PNG) than one of an empty page.
TEST(Browser, RendersTheReport) {
  const std::string browser = browserOrStop();
  if (browser.empty()) GTEST_SKIP() << "BIPED_NO_BROWSER set";
  const std::string d = demoLikeDir("browser");
  buildReport(d);
  put(d + "/blank.html", "<!DOCTYPE html><html><body></body></html>\n");
  test::runBrowser(browser, d + "/blank.html", "--screenshot=" + d + "/blank.png");
  test::runBrowser(browser, d + "/report.html", "--screenshot=" + d + "/report.png");
  std::ifstream blank_png(d + "/blank.png", std::ios::binary | std::ios::ate), png(d + "/report.png", std::ios::binary);
  ASSERT_TRUE(blank_png && png) << "the browser wrote no screenshot";
  const long blank = static_cast<long>(blank_png.tellg());
  char sig[8] = {};
  png.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  png.seekg(0, std::ios::end);
  const long page = static_cast<long>(png.tellg());
  EXPECT_GT(page, 8 * blank) << "report screenshot " << page << " bytes vs blank " << blank;
}

// Issue 11's check: a directory with a hostile SVG (script, onload, foreignObject with
// HTML, javascript: link), the same behind a faked marker, hostile Markdown, JSON, YAML and
// CSV, and symbolic links out of it. In the browser no script runs (each tries to change
// document.title), the CSP is there, and what the links point at is absent. Controls show
// the browser does run such scripts here, and that each defence holds on its own.
TEST(Browser, NoScriptRunsFromAHostileDirectory) {
  const std::string browser = browserOrStop();
  if (browser.empty()) GTEST_SKIP() << "BIPED_NO_BROWSER set";
  const std::string outside = test::tmpDir("browser-outside");
  put(outside + "/secret.md", "SECRET-FILE-CONTENT\n");
  put(outside + "/secret.json", "{\"k\": \"SECRET-DIR-CONTENT\"}\n");
  const std::string d = test::tmpDir("browser-hostile");
  const std::string payload =
      " onload=\"document.title='PWNED-onload'\">"
      "<script>document.title='PWNED-script'</script>"
      "<foreignObject width=\"100\" height=\"100\"><body xmlns=\"http://www.w3.org/1999/xhtml\">"
      "<img src=\"x\" onerror=\"document.title='PWNED-foreignObject'\"/></body></foreignObject>"
      "<a xlink:href=\"javascript:document.title='PWNED-href'\"><rect width=\"50\" height=\"50\"/></a></svg>\n";
  const std::string evil = "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" "
                           "width=\"100\" height=\"100\"" + payload;
  put(d + "/evil.svg", evil);
  put(d + "/faked.svg", svgRootOpen() + " width=\"100\" height=\"100\"" + payload);
  put(d + "/notes.md", "# <script>document.title='PWNED-md'</script>\n"
                      "<img src=x onerror=\"document.title='PWNED-md-img'\"> [x](javascript:alert(1))\n");
  put(d + "/m.json", "{\"<script>document.title='PWNED-json'</script>\": \"<img src=x onerror=alert(1)>\"}\n");
  put(d + "/config.yaml", "a: \"</pre><script>document.title='PWNED-yaml'</script>\"\n");
  put(d + "/log.csv", "time,theta1,theta2,omega1,omega2\n0,<img src=x onerror=\"document.title='PWNED-csv'\">,0,0,0\n");
  ASSERT_EQ(::symlink((outside + "/secret.md").c_str(), (d + "/leak.md").c_str()), 0);
  ASSERT_EQ(::symlink(outside.c_str(), (d + "/leakdir").c_str()), 0);
  const ReportSummary s = buildReport(d);
  EXPECT_EQ(s.skipped.size(), 2u);
  const std::string html = slurp(s.path);

  // Controls: the hostile SVG inline in a bare page runs here (so "unchanged" means
  // something); the report without its CSP still runs nothing (escaping and images hold
  // alone); the raw SVG inline under the report's CSP runs nothing (the CSP holds alone).
  put(d + "/control.html", "<!DOCTYPE html><html><head><title>control</title></head><body>" + evil + "</body></html>");
  const std::string meta_start = "<meta http-equiv=\"Content-Security-Policy\"";
  const size_t m = html.find(meta_start);
  ASSERT_NE(m, std::string::npos);
  std::string no_csp = html;
  no_csp.erase(m, html.find('>', m) + 1 - m);
  put(d + "/no_csp.html", no_csp);
  std::string csp_only = html;
  csp_only.insert(csp_only.find("</body>"), evil);
  put(d + "/csp_only.html", csp_only);

  const std::string control = test::runBrowser(browser, d + "/control.html", "--dump-dom");
  ASSERT_FALSE(control.empty()) << "the browser printed no DOM";
  EXPECT_EQ(titleOf(control).rfind("PWNED", 0), 0u) << "scripts do not run in this browser: " << titleOf(control);

  const std::string dom = test::runBrowser(browser, d + "/report.html", "--dump-dom");
  ASSERT_FALSE(dom.empty());
  EXPECT_EQ(titleOf(dom), "biped report");
  EXPECT_NE(dom.find("http-equiv=\"Content-Security-Policy\" content=\"default-src 'none';"), std::string::npos);
  EXPECT_EQ(dom.find("SECRET"), std::string::npos);
  EXPECT_EQ(dom.find("<script"), std::string::npos);
  EXPECT_EQ(dom.find("foreignObject"), std::string::npos);
  EXPECT_NE(dom.find("evil.svg (shown as an image: no biped marker)"), std::string::npos);
  EXPECT_NE(dom.find("faked.svg (shown as an image: attribute 'onload' not allowed)"), std::string::npos);
  EXPECT_NE(dom.find("Not included: leak.md"), std::string::npos);

  EXPECT_EQ(titleOf(test::runBrowser(browser, d + "/no_csp.html", "--dump-dom")), "biped report");
  EXPECT_EQ(titleOf(test::runBrowser(browser, d + "/csp_only.html", "--dump-dom")), "biped report");
}

}  // namespace
}  // namespace biped::report
