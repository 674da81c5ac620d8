// Plots and the HTML report: what a reader needs is there (titles, axis labels with
// units, legends), bad input names the file, the page is self-contained.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "biped/io/csv.h"
#include "biped/core/error.h"
#include "biped/report/html_report.h"
#include "biped/report/plots.h"
#include "biped/report/svg_plot.h"
#include "report_test_util.h"

namespace biped::report {
namespace {

using test::count;
using test::put;
using test::slurp;
std::string tmp(const std::string& name) { return test::tmpDir(name); }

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
  // From trajectory.csv the biped, two phase portraits and the time series; a learning curve.
  EXPECT_EQ(s.figures, 5);
  const std::string html = slurp(s.path);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("peak_theta1"), std::string::npos);
  EXPECT_NE(html.find("0.031"), std::string::npos);
  EXPECT_EQ(html.find("per_run.a"), std::string::npos);  // per-run rows summarized away
  EXPECT_NE(html.find("Phase portrait, link 1"), std::string::npos);
  EXPECT_NE(html.find("The biped through the run (scenario/trajectory.csv)"), std::string::npos);
  EXPECT_NE(html.find("Learning curves"), std::string::npos);
  EXPECT_EQ(html.find("<img"), std::string::npos);  // every figure drawn by biped, so inline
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

// Torque is a held command (docs/formats.md: a row's torque acts until the next row): drawn as a
// staircase, so between two samples the line is flat at the earlier value.
TEST(Plots, TorqueIsDrawnAsHeldSteps) {
  SvgPlot p("t", "x", "y");
  Series s{"held", {0, 1, 2}, {0, 1, 0}, "#000", false, false, 1.5};
  s.held = true;
  p.add(s).xRange(0, 2).yRange(0, 1).size(280, 156);  // plot area x 80..260, y 40..100
  const std::string svg = p.str();
  // (0,0) -> (1,0) -> (1,1) -> (2,1) -> (2,0): each value kept up to the next sample.
  EXPECT_NE(svg.find("points=\"80.00,100.00 170.00,100.00 170.00,40.00 260.00,40.00 260.00,100.00 \""),
            std::string::npos) << svg;
  // The same series unheld is the straight line between samples.
  SvgPlot q("t", "x", "y");
  s.held = false;
  q.add(s).xRange(0, 2).yRange(0, 1).size(280, 156);
  EXPECT_NE(q.str().find("points=\"80.00,100.00 170.00,40.00 260.00,100.00 \""), std::string::npos);
  // The standard time series holds its torque.
  const std::string ts = timeSeriesSvg(test::dampedTrajectory(), "x");
  const size_t torque = ts.find("Applied joint torque");
  ASSERT_NE(torque, std::string::npos);
  EXPECT_NE(ts.find("stroke-linejoin=\"miter\"", torque), std::string::npos);
}

// The model geometry (docs/formats.md): x1 = l1 sin theta1, z1 = l1 cos theta1, the body mass l2 further along theta2.
TEST(Plots, BipedPoseFollowsTheModelsAngles) {
  BipedGeometry g;
  g.shank = 0.3;
  g.trunk = 0.5;
  const BipedPose up = bipedPose(0, 0, g);
  EXPECT_DOUBLE_EQ(up.knee_x, 0);
  EXPECT_DOUBLE_EQ(up.knee_z, 0.3);
  EXPECT_DOUBLE_EQ(up.mass_z, 0.8);
  const BipedPose p = bipedPose(0.2, -0.1, g);
  EXPECT_NEAR(p.knee_x, 0.3 * std::sin(0.2), 1e-15);  // positive theta leans toward +x
  EXPECT_NEAR(p.knee_z, 0.3 * std::cos(0.2), 1e-15);
  EXPECT_NEAR(p.mass_x, 0.3 * std::sin(0.2) + 0.5 * std::sin(-0.1), 1e-15);
  EXPECT_NEAR(p.mass_z, 0.3 * std::cos(0.2) + 0.5 * std::cos(-0.1), 1e-15);
  const BipedPose side = bipedPose(M_PI / 2, M_PI / 2, g);  // lying flat forward
  EXPECT_NEAR(side.mass_x, 0.8, 1e-12);
  EXPECT_NEAR(side.mass_z, 0.0, 1e-12);
}

// The picture of the biped: snapshots at the right times with the carried mass, a replay
// animated by SMIL (no script) with one key per sample, and the first frame's pose.
TEST(Plots, BipedFigureShowsSnapshotsAndAnAnimatedReplay) {
  const TrajectoryData d = test::dampedTrajectory();  // 2 s, 101 samples, 4 -> 8.5 kg at 1 s
  const std::string svg = bipedFigureSvg(d, BipedGeometry{}, "run");
  EXPECT_NE(svg.find("The biped through the run (run)"), std::string::npos);
  for (const char* t : {"t = 0.00 s", "t = 0.40 s", "t = 0.80 s", "t = 1.20 s", "t = 1.60 s", "t = 2.00 s"})
    EXPECT_NE(svg.find(t), std::string::npos) << t;
  EXPECT_EQ(test::count(svg, ">4.0 kg<"), 3u);
  EXPECT_EQ(test::count(svg, ">8.5 kg<"), 3u);
  EXPECT_EQ(test::count(svg, "<animateTransform attributeName=\"transform\" type=\"rotate\""), 2u);
  EXPECT_NE(svg.find("dur=\"2.000s\" repeatCount=\"indefinite\""), std::string::npos);
  const size_t keys = svg.find("keyTimes=\"");
  ASSERT_NE(keys, std::string::npos);
  const std::string key_times = svg.substr(keys + 10, svg.find('"', keys + 10) - keys - 10);
  EXPECT_EQ(test::count(key_times, ";"), 100u);  // 101 keys
  EXPECT_EQ(key_times.rfind("0.00000;0.01000;", 0), 0u);
  // The shank group starts at theta1(0) = 0.03 rad = 1.719 degrees.
  EXPECT_NE(svg.find("<g transform=\"rotate(1.719)\">"), std::string::npos);
  EXPECT_EQ(svg.find("<script"), std::string::npos);
  // No samples: a labelled empty picture, not a crash.
  EXPECT_NE(bipedFigureSvg(TrajectoryData{}, BipedGeometry{}, "").find("no samples"), std::string::npos);
}

// The picture uses the link lengths of a model.yaml beside the trajectory, and says so.
TEST(HtmlReport, BipedPictureTakesLinkLengthsFromAModelBesideIt) {
  const std::string d = tmp("geometry");
  put(d + "/trajectory.csv", test::trajectoryCsv(test::dampedTrajectory()));
  std::string model = slurp(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml");
  const size_t shank = model.find("length: 0.2"), trunk = model.find("length: 0.2", shank + 1);
  ASSERT_NE(trunk, std::string::npos);
  model.replace(trunk, 11, "length: 0.5");
  model.replace(shank, 11, "length: 0.3");
  std::string html = slurp(buildReport(d).path);
  EXPECT_NE(html.find("link lengths 0.2 m and 0.2 m"), std::string::npos);
  EXPECT_NE(html.find("from trajectory.csv; the paper model's link lengths: no model.yaml beside it"), std::string::npos);
  put(d + "/model.yaml", model);
  html = slurp(buildReport(d).path);
  EXPECT_NE(html.find("link lengths 0.3 m and 0.5 m"), std::string::npos);
  EXPECT_NE(html.find("from trajectory.csv; link lengths from model.yaml"), std::string::npos);
}

}  // namespace
}  // namespace biped::report
