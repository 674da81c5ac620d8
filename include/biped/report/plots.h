#pragma once
// The project's standard pictures, built on SvgPlot from plain columns so any layer
// (simulate, scenarios, training, identification, the HTML report) draws them the
// same way: phase portraits, time series of angles / torque / trunk mass, learning
// curves from a progress.csv, measured-vs-predicted fits, grouped bar charts.
#include <string>
#include <utility>
#include <vector>

#include "biped/control/trajectory.h"
#include "biped/report/svg_plot.h"

namespace biped::io { class CsvTable; }

namespace biped::report {

// The trajectory columns as vectors (time,theta1,theta2,omega1,omega2,tau1,tau2,
// trunk_mass; docs/formats.md); missing optional columns are left empty.
struct TrajectoryData {
  std::vector<double> t, theta1, theta2, omega1, omega2, tau1, tau2, trunk_mass;
  // Throws InputError naming the file when time/theta1/theta2 are missing.
  static TrajectoryData fromCsv(const io::CsvTable& table);
};
// The columns of a simulated run (the last row's torque repeats the one before it:
// that row holds the final state and no torque).
TrajectoryData plotData(const Trajectory& t);

// What to draw as reference lines: failure bounds (rad) and torque limits (N m).
struct PlotBounds {
  double theta1 = 0.209;
  double theta2 = 0.1046;
  double torque_limit1 = 0.0;  // 0: no line
  double torque_limit2 = 0.0;
  bool show_angle_bounds = true;
  // Events marked on the time axes (e.g. pushes): time (s) and label.
  std::vector<std::pair<double, std::string>> events;
};

// θ̇ vs θ of link 1 or 2, start and end marked, failure bounds dashed.
SvgPlot phasePortrait(const TrajectoryData& d, int link, const std::string& what,
                      const PlotBounds& b = {});
// θ̇ vs θ of several labelled runs on one picture (e.g. the paper's Fig. 4 and 5 side
// by side); failure bounds dashed; dots where a run has only a few samples.
SvgPlot phasePortraits(const std::string& title,
                       const std::vector<std::pair<std::string, TrajectoryData>>& runs, int link,
                       const PlotBounds& b = {});
// Angles, applied torque (held steps: a row's torque acts until the next row) and
// carried trunk mass over time, stacked on one time axis.
std::string timeSeriesSvg(const TrajectoryData& d, const std::string& what, const PlotBounds& b = {});
// Writes DIR/phase_theta1.svg, DIR/phase_theta2.svg and DIR/time_series.svg.
void writeTrajectoryPlots(const TrajectoryData& d, const std::string& dir, const std::string& what,
                          const PlotBounds& b = {});

// Link lengths for pictures of the biped (shank = link 1, trunk = link 2 to the
// body mass), and where they came from (said in the caption).
struct BipedGeometry {
  double shank = 0.2;  // m
  double trunk = 0.2;  // m
  std::string source = "the paper model's link lengths: no model.yaml beside it";
};

// Knee and body-mass positions (m) for absolute angles theta1, theta2 (rad) with the ankle
// at the origin, x forward, z up: x1 = l1 sin theta1, z1 = l1 cos theta1, then the trunk.
struct BipedPose {
  double knee_x = 0, knee_z = 0, mass_x = 0, mass_z = 0;
};
BipedPose bipedPose(double theta1, double theta2, const BipedGeometry& g);

// The biped itself through a run: on the left the run replayed in real time as an SVG
// animation (SMIL, no script; repeats), on the right six stick-figure snapshots at evenly
// spaced times, the last at the final sample. Angles true to scale; the body-mass dot grows
// with the carried trunk mass.
std::string bipedFigureSvg(const TrajectoryData& d, const BipedGeometry& g, const std::string& what);

// Learning curves from a learner's progress.csv (columns episode, steps, return,
// epsilon, balance time; "balance_time" or "balance time"): balance time and return
// per episode (raw, faint, and a moving average) and epsilon. Throws InputError
// naming the file and the missing column.
std::string learningCurveSvg(const io::CsvTable& progress, const std::string& what = "");
// The greedy checks of a training run (checks.csv): the check score and the success on
// every check set (trunk masses, randomized plants) against episodes; episode 0 is the
// starting table, so the learning's share reads off the curve.
std::string validationCurveSvg(const io::CsvTable& checks, const std::string& what = "");

// Identification fit: measured vs predicted (e.g. torque) over time, with the
// residual below. `quantity` names the signal with its unit, e.g. "tau1 [N m]".
std::string fitSvg(const std::string& title, const std::vector<double>& t,
                   const std::vector<double>& measured, const std::vector<double>& predicted,
                   const std::string& quantity, const std::string& time_label = "time [s]");

// Grouped bars: one group per category, one bar per series (e.g. controller), values
// with their numbers printed on the bars. `y_max` 0: fitted.
struct BarSeries {
  std::string label;
  std::vector<double> values;  // one per category
  std::string color;
};
std::string barChartSvg(const std::string& title, const std::vector<std::string>& categories,
                        const std::vector<BarSeries>& series, const std::string& y_label,
                        double y_max = 0.0, const std::string& value_format = "%.2f");

// A trailing moving average (window w samples) — the learning curves' smoothing.
std::vector<double> movingAverage(const std::vector<double>& v, size_t w);

}  // namespace biped::report
