// Plots and the HTML report: what a reader needs is there (titles, axis labels with
// units, legends), bad input names the file, the page is self-contained.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "biped/io/csv.h"
#include "biped/io/error.h"
#include "biped/report/html_report.h"
#include "biped/report/plots.h"
#include "biped/report/svg_plot.h"

namespace biped::report {
namespace {

std::string tmp(const std::string& name) {
  const std::string d = "/tmp/biped-report-test-" + name + "-" + std::to_string(::getpid());
  std::system(("rm -rf " + d + " && mkdir -p " + d).c_str());
  return d;
}

void put(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

size_t count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t i = s.find(what); i != std::string::npos; i = s.find(what, i + 1)) ++n;
  return n;
}

TEST(SvgPlot, HasTitleAxisLabelsLegendAndEscapes) {
  SvgPlot p("Angles <test> & more", "time [s]", "angle [rad]");
  p.add({"theta1", {0, 1, 2}, {0, 0.1, 0.05}, "", false, false, 1.5});
  p.add({"theta2", {0, 1, 2}, {0, -0.1, NAN}, "", false, false, 1.5});
  p.hline(0.05, "bound").mark({1, 0.1, "peak", "#000", false});
  const std::string s = p.str();
  EXPECT_EQ(s.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u);
  EXPECT_NE(s.find("Angles &lt;test&gt; &amp; more"), std::string::npos);
  EXPECT_NE(s.find(">time [s]<"), std::string::npos);
  EXPECT_NE(s.find(">angle [rad]<"), std::string::npos);
  EXPECT_NE(s.find(">theta1<"), std::string::npos);  // legend entries
  EXPECT_NE(s.find(">theta2<"), std::string::npos);
  EXPECT_NE(s.find(">peak<"), std::string::npos);
  EXPECT_NE(s.find("clip-path"), std::string::npos);
  EXPECT_EQ(count(s, "<polyline"), 2u);  // theta2 stops at its NaN instead of joining
}

TEST(SvgPlot, StackNestsEveryPlot) {
  SvgPlot a("A", "x", "y"), b("B", "x", "y");
  a.size(600, 200);
  b.size(600, 300);
  const std::string s = stackSvg({a, b}, "both");
  EXPECT_EQ(count(s, "<svg"), 3u);
  EXPECT_NE(s.find("height=\"534\""), std::string::npos);  // 34 title + 200 + 300
  EXPECT_NE(s.find("y=\"234\""), std::string::npos);
}

TEST(Plots, LearningCurveFromProgressCsv) {
  std::string csv = "episode,steps,return,epsilon,balance_time\n";
  for (int e = 1; e <= 200; ++e)
    csv += std::to_string(e) + "," + std::to_string(e * 3) + "," + std::to_string(-1.0 + e / 200.0) + "," +
           std::to_string(1.0 - e / 250.0) + "," + std::to_string(e * 0.05) + "\n";
  const std::string s = learningCurveSvg(io::CsvTable::parse(csv, "progress.csv"), "seed 1");
  EXPECT_NE(s.find("Learning curves (seed 1)"), std::string::npos);
  EXPECT_NE(s.find("balance time [s]"), std::string::npos);
  EXPECT_NE(s.find("epsilon [-]"), std::string::npos);
  EXPECT_NE(s.find("moving average (4 rows)"), std::string::npos);
  try {
    learningCurveSvg(io::CsvTable::parse("episode,steps\n1,2\n", "p.csv"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("p.csv"), std::string::npos) << e.what();
  }
  const auto ma = movingAverage({1, 2, 3, 4}, 2);
  EXPECT_EQ(ma, (std::vector<double>{1, 1.5, 2.5, 3.5}));
}

TEST(Plots, FitShowsMeasuredPredictedAndResidual) {
  std::vector<double> t, m, p;
  for (int i = 0; i < 100; ++i) {
    t.push_back(i * 0.01);
    p.push_back(std::sin(i * 0.1));
    m.push_back(p.back() + (i % 2 ? 0.1 : -0.1));
  }
  const std::string s = fitSvg("Ankle torque fit", t, m, p, "tau1 [N m]");
  EXPECT_NE(s.find(">measured<"), std::string::npos);
  EXPECT_NE(s.find(">predicted (fitted model)<"), std::string::npos);
  EXPECT_NE(s.find("RMS residual 0.1"), std::string::npos);
  EXPECT_NE(s.find("tau1 [N m]"), std::string::npos);
}

TEST(Plots, BarsCarryTheirNumbers) {
  const std::string s = barChartSvg("Scores", {"model", "delay"}, {{"lqr", {0.95, 0.25}, ""}, {"policy", {0.5, NAN}, ""}},
                                    "score", 1.0);
  EXPECT_NE(s.find(">0.95<"), std::string::npos);
  EXPECT_NE(s.find(">0.25<"), std::string::npos);
  EXPECT_NE(s.find(">n/a<"), std::string::npos);
  EXPECT_NE(s.find(">policy<"), std::string::npos);
}

// A directory like the demo's: a scenario run and a training run.
std::string demoLikeDir(const std::string& name) {
  const std::string d = tmp(name);
  std::system(("mkdir -p " + d + "/scenario " + d + "/train").c_str());
  put(d + "/scenario/metrics.json", "{\"survived\": true, \"peak_theta1\": 0.031, \"runs\": 3, \"per_run\": [{\"a\": 1}]}\n");
  std::string traj = "time,theta1,theta2,omega1,omega2,tau1,tau2,trunk_mass\n";
  for (int i = 0; i <= 100; ++i) {
    const double t = i * 0.02, a = 0.03 * std::exp(-t) * std::cos(6 * t);
    traj += std::to_string(t) + "," + std::to_string(a) + "," + std::to_string(-a) + "," +
            std::to_string(-0.18 * std::exp(-t)) + ",0,0.5,0," + std::to_string(i < 50 ? 4.0 : 8.5) + "\n";
  }
  put(d + "/scenario/trajectory.csv", traj);
  std::string prog = "episode,steps,return,epsilon,balance_time\n";
  for (int e = 1; e <= 50; ++e)
    prog += std::to_string(e) + ",10," + std::to_string(-1 + e * 0.01) + ",0.5," + std::to_string(e * 0.1) + "\n";
  put(d + "/train/progress.csv", prog);
  put(d + "/train/summary.json", "{\"episodes\": 50, \"greedy_success\": 0.4}\n");
  put(d + "/train/config.yaml", "alpha: 0.2\n");
  return d;
}

TEST(HtmlReport, GathersNumbersAndInlineFiguresWithoutNetwork) {
  const std::string d = demoLikeDir("html");
  const ReportSummary s = buildReport(d);
  EXPECT_EQ(s.path, d + "/report.html");
  EXPECT_EQ(s.sections, 2);
  EXPECT_EQ(s.figures, 4);  // phase portraits and time series from trajectory.csv, learning curve
  const std::string html = slurp(s.path);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("peak_theta1"), std::string::npos);
  EXPECT_NE(html.find("0.031"), std::string::npos);
  EXPECT_EQ(html.find("per_run.a"), std::string::npos);  // per-run rows summarized away
  EXPECT_NE(html.find("Phase portrait, link 1"), std::string::npos);
  EXPECT_NE(html.find("Learning curves"), std::string::npos);
  EXPECT_NE(html.find("greedy_success"), std::string::npos);
  EXPECT_NE(html.find("<details><summary>config.yaml"), std::string::npos);
  // Training before scenarios, whatever the directory names.
  EXPECT_LT(html.find("training: train"), html.find("scenario: scenario"));
  // Self-contained: no scripts, nothing fetched (the SVG namespace is only a name).
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("href=\"http"), std::string::npos);
  EXPECT_EQ(html.find("@import"), std::string::npos);
  // Rebuilding does not include the previous report in itself.
  buildReport(d);
  EXPECT_EQ(slurp(s.path), html);
}

TEST(HtmlReport, RefusesAMissingOrEmptyDirectory) {
  EXPECT_THROW(buildReport("/nonexistent/biped"), InputError);
  EXPECT_THROW(buildReport(tmp("empty")), InputError);
}

// The page rendered by a real browser (Debian's chromium, headless). Non-blank: the
// screenshot of the report is much larger (as PNG) than one of an empty page.
std::string findBrowser() {
  for (const char* b : {"chromium", "chromium-browser", "google-chrome"}) {
    const std::string cmd = std::string("command -v ") + b + " >/dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return b;
  }
  return "";
}

long shoot(const std::string& browser, const std::string& html, const std::string& png) {
  const std::string profile = png + ".profile";
  const std::string cmd = "timeout 90 " + browser +
                          " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
                          "--disable-background-networking --disable-component-update --disable-sync "
                          "--user-data-dir=" + profile + " --window-size=1200,1600 --screenshot=" + png +
                          " file://" + html + " >/dev/null 2>&1";
  std::system(cmd.c_str());
  std::system(("rm -rf " + profile).c_str());
  std::ifstream in(png, std::ios::binary | std::ios::ate);
  return in ? static_cast<long>(in.tellg()) : -1;
}

TEST(HtmlReport, RendersInAHeadlessBrowser) {
  const std::string browser = findBrowser();
  if (browser.empty()) GTEST_SKIP() << "no chromium/chrome in PATH: install chromium to run this check";
  const std::string d = demoLikeDir("browser");
  buildReport(d);
  put(d + "/blank.html", "<!DOCTYPE html><html><body></body></html>\n");
  const long blank = shoot(browser, d + "/blank.html", d + "/blank.png");
  const long page = shoot(browser, d + "/report.html", d + "/report.png");
  ASSERT_GT(blank, 0) << "the browser wrote no screenshot";
  ASSERT_GT(page, 0);
  std::ifstream png(d + "/report.png", std::ios::binary);
  char sig[8] = {};
  png.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  EXPECT_GT(page, 8 * blank) << "report screenshot " << page << " bytes vs blank " << blank;
}

}  // namespace
}  // namespace biped::report
