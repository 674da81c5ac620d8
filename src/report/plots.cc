#include "biped/report/plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "biped/io/atomic_file.h"
#include "biped/io/csv.h"
#include "biped/core/error.h"
#include "report/format.h"
#include "report/svg_safety.h"

namespace biped::report {

namespace {
std::vector<double> opt(const io::CsvTable& t, const std::string& name) {
  return t.has(name) ? t.column(name) : std::vector<double>{};
}

bool anyNonZero(const std::vector<double>& v) {
  for (double x : v)
    if (std::fabs(x) > 1e-12) return true;
  return false;
}

// A series with every field named (no partial aggregate initialization).
Series S(std::string label, std::vector<double> x, std::vector<double> y, std::string color = "",
         bool markers = false, bool dashed = false, double width = 1.5) {
  Series s;
  s.label = std::move(label);
  s.x = std::move(x);
  s.y = std::move(y);
  s.color = std::move(color);
  s.markers = markers;
  s.dashed = dashed;
  s.width = width;
  return s;
}

// Reference lines (bounds, limits) are drawn when the data come within this share
// of them; otherwise a subtitle gives their value.
constexpr double kNear = 0.5;

double peakAbs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v)
    if (std::isfinite(x)) m = std::max(m, std::fabs(x));
  return m;
}

std::string fmt3(double v) { return general(v, 4); }

std::string withWhat(const std::string& title, const std::string& what) {
  return what.empty() ? title : title + " (" + what + ")";
}
}  // namespace

TrajectoryData TrajectoryData::fromCsv(const io::CsvTable& table) {
  TrajectoryData d;
  d.t = table.column("time");
  d.theta1 = table.column("theta1");
  d.theta2 = table.column("theta2");
  d.omega1 = opt(table, "omega1");
  d.omega2 = opt(table, "omega2");
  d.tau1 = opt(table, "tau1");
  d.tau2 = opt(table, "tau2");
  d.trunk_mass = opt(table, "trunk_mass");
  return d;
}

TrajectoryData plotData(const Trajectory& t) {
  TrajectoryData d;
  d.t = t.column(0);
  d.theta1 = t.column(1);
  d.theta2 = t.column(2);
  d.omega1 = t.column(3);
  d.omega2 = t.column(4);
  d.tau1 = t.column(5);
  d.tau2 = t.column(6);
  d.trunk_mass = t.column(7);
  // The last row holds the final state and no torque: repeat the previous torque so
  // the torque trace does not drop to zero at the end.
  if (d.tau1.size() >= 2) {
    d.tau1.back() = d.tau1[d.tau1.size() - 2];
    d.tau2.back() = d.tau2[d.tau2.size() - 2];
  }
  return d;
}

SvgPlot phasePortrait(const TrajectoryData& d, int link, const std::string& what, const PlotBounds& b) {
  const bool one = link == 1;
  const auto& th = one ? d.theta1 : d.theta2;
  const auto& om = one ? d.omega1 : d.omega2;
  const std::string n = one ? "1" : "2";
  SvgPlot p(withWhat(std::string("Phase portrait, link ") + n + (one ? " (shank)" : " (trunk)"), what),
            "theta" + n + " [rad]", "omega" + n + " = d theta" + n + "/dt [rad/s]");
  p.add(S("trajectory", th, om));
  if (!th.empty() && th.size() == om.size()) {
    p.mark({th.front(), om.front(), "start", "#2ca02c", false});
    size_t last = th.size() - 1;
    while (last > 0 && !(std::isfinite(th[last]) && std::isfinite(om[last]))) --last;
    p.mark({th[last], om[last], "end", "#d62728", true});
  }
  // Bounds only when the motion comes near them (else they squash the picture).
  const double lim = one ? b.theta1 : b.theta2;
  if (b.show_angle_bounds && peakAbs(th) >= kNear * lim)
    p.vline(-lim, "failure bound").vline(lim, "");
  else if (b.show_angle_bounds)
    p.subtitle("failure bound |theta" + n + "| = " + fmt3(lim) + " rad lies outside this view");
  return p;
}

SvgPlot phasePortraits(const std::string& title,
                       const std::vector<std::pair<std::string, TrajectoryData>>& runs, int link,
                       const PlotBounds& b) {
  const bool one = link == 1;
  const std::string n = one ? "1" : "2";
  SvgPlot p(title, "theta" + n + " [rad]", "omega" + n + " [rad/s]");
  for (const auto& [label, d] : runs) {
    Series s = S(label, one ? d.theta1 : d.theta2, one ? d.omega1 : d.omega2);
    s.markers = s.x.size() < 10;
    p.add(s);
  }
  const double lim = one ? b.theta1 : b.theta2;
  p.vline(-lim, "bound").vline(lim);
  return p;
}

std::string timeSeriesSvg(const TrajectoryData& d, const std::string& what, const PlotBounds& b) {
  std::vector<SvgPlot> panels;
  SvgPlot a("Link angles", "time [s]", "angle [rad]");
  a.size(720, 270);
  a.add(S("theta1 (shank)", d.t, d.theta1)).add(S("theta2 (trunk)", d.t, d.theta2));
  const bool near1 = peakAbs(d.theta1) >= kNear * b.theta1, near2 = peakAbs(d.theta2) >= kNear * b.theta2;
  if (b.show_angle_bounds && !d.t.empty() && (near1 || near2)) {
    // Bounds as dashed lines in each angle's colour, so the two read apart.
    const std::vector<double> tt{d.t.front(), d.t.back()};
    const auto rep = [](double v) { return std::vector<double>{v, v}; };
    a.add(S("theta1 failure bound", tt, rep(b.theta1), "#1f77b4", false, true, 1.0));
    a.add(S("", tt, rep(-b.theta1), "#1f77b4", false, true, 1.0));
    a.add(S("theta2 failure bound", tt, rep(b.theta2), "#d62728", false, true, 1.0));
    a.add(S("", tt, rep(-b.theta2), "#d62728", false, true, 1.0));
  } else if (b.show_angle_bounds) {
    a.subtitle("failure bounds |theta1| = " + fmt3(b.theta1) + " rad, |theta2| = " + fmt3(b.theta2) +
               " rad lie outside this view");
  }
  for (auto& [t, label] : b.events) a.vline(t, label);
  panels.push_back(a);
  if (!d.tau1.empty()) {
    SvgPlot t("Applied joint torque", "time [s]", "torque [N m]");
    t.size(720, 230);
    // Held steps: a row's torque is applied until the next row's time (docs/formats.md, motion logs).
    Series t1 = S("tau1 (ankle)", d.t, d.tau1);
    t1.held = true;
    t.add(t1);
    if (anyNonZero(d.tau2)) {
      Series t2 = S("tau2 (knee)", d.t, d.tau2);
      t2.held = true;
      t.add(t2);
    }
    const double peak = std::max(peakAbs(d.tau1), peakAbs(d.tau2));
    if (b.torque_limit1 > 0 && peak >= kNear * b.torque_limit1)
      t.hline(b.torque_limit1, "ankle torque limit").hline(-b.torque_limit1);
    else if (b.torque_limit1 > 0)
      t.subtitle("ankle torque limit +-" + fmt3(b.torque_limit1) + " N m lies outside this view");
    for (auto& [tt, label] : b.events) t.vline(tt, "");
    panels.push_back(t);
  }
  if (!d.trunk_mass.empty()) {
    SvgPlot m("Trunk mass carried by the stance leg", "time [s]", "mass [kg]");
    m.size(720, 210);
    m.add(S("trunk mass", d.t, d.trunk_mass, "#2ca02c"));
    m.legend(LegendPlace::kNone);
    panels.push_back(m);
  }
  return stackSvg(panels, withWhat("Time series", what));
}

void writeTrajectoryPlots(const TrajectoryData& d, const std::string& dir, const std::string& what,
                          const PlotBounds& b) {
  io::ensureDirectory(dir);
  if (!d.omega1.empty()) phasePortrait(d, 1, what, b).write(io::joinPath(dir, "phase_theta1.svg"));
  if (!d.omega2.empty()) phasePortrait(d, 2, what, b).write(io::joinPath(dir, "phase_theta2.svg"));
  io::writeFileAtomic(io::joinPath(dir, "time_series.svg"), timeSeriesSvg(d, what, b));
}

BipedPose bipedPose(double theta1, double theta2, const BipedGeometry& g) {
  BipedPose p;
  p.knee_x = g.shank * std::sin(theta1);
  p.knee_z = g.shank * std::cos(theta1);
  p.mass_x = p.knee_x + g.trunk * std::sin(theta2);
  p.mass_z = p.knee_z + g.trunk * std::cos(theta2);
  return p;
}

namespace {

// Radius (px) of the body-mass dot: its area grows with the carried mass.
double massRadius(double mass) {
  if (!std::isfinite(mass) || mass <= 0) return 7.0;
  return std::clamp(3.0 + 5.0 * std::sqrt(mass / 8.5), 3.0, 14.0);
}

// One stick figure with the ankle at (0, 0) in a group placed at (x, y): shank and trunk as
// lines, knee and body mass as dots; `px` pixels per metre.
std::string stickFigure(const BipedPose& p, double px, double mass, double x, double y) {
  std::ostringstream o;
  const std::string kx = fixed(p.knee_x * px), kz = fixed(-p.knee_z * px);
  const std::string mx = fixed(p.mass_x * px), mz = fixed(-p.mass_z * px);
  o << "<g transform=\"translate(" << fixed(x) << "," << fixed(y) << ")\">\n"
    << "<line x1=\"0\" y1=\"0\" x2=\"" << kx << "\" y2=\"" << kz << "\" stroke=\"" << kPalette[0]
    << "\" stroke-width=\"4\" stroke-linecap=\"round\"/>\n"
    << "<line x1=\"" << kx << "\" y1=\"" << kz << "\" x2=\"" << mx << "\" y2=\"" << mz << "\" stroke=\""
    << kPalette[1] << "\" stroke-width=\"4\" stroke-linecap=\"round\"/>\n"
    << "<circle cx=\"" << kx << "\" cy=\"" << kz << "\" r=\"3\" fill=\"white\" stroke=\"black\"/>\n"
    << "<circle cx=\"" << mx << "\" cy=\"" << mz << "\" r=\"" << fixed(massRadius(mass)) << "\" fill=\"#333\"/>\n"
    << "</g>\n";
  return o.str();
}

// Ground, foot and the dashed upright through the ankle at (x, y), `height` px tall.
std::string groundAndUpright(double x, double y, double height, double half_width) {
  std::ostringstream o;
  o << "<line x1=\"" << fixed(x - half_width) << "\" y1=\"" << fixed(y) << "\" x2=\"" << fixed(x + half_width)
    << "\" y2=\"" << fixed(y) << "\" stroke=\"#888\" stroke-width=\"2\"/>\n"
    << "<line x1=\"" << fixed(x) << "\" y1=\"" << fixed(y) << "\" x2=\"" << fixed(x) << "\" y2=\""
    << fixed(y - height) << "\" stroke=\"#ccc\" stroke-dasharray=\"4,3\"/>\n"
    << "<polygon points=\"" << fixed(x - 9) << "," << fixed(y) << " " << fixed(x + 9) << "," << fixed(y) << " "
    << fixed(x) << "," << fixed(y - 6) << "\" fill=\"#555\"/>\n";
  return o.str();
}

// Index of the first sample at or after time `t` (the last one if none).
size_t sampleAt(const std::vector<double>& time, double t) {
  const auto it = std::lower_bound(time.begin(), time.end(), t);
  return it == time.end() ? time.size() - 1 : static_cast<size_t>(it - time.begin());
}

// The figure's layout: 720 x 310 px, the replay on the left, `snaps` snapshots in
// cells on the right, one pixel scale for both.
struct FigureLayout {
  static constexpr int w = 720, h = 310, ground = 250, snaps = 6;
  static constexpr double cell = (w - 220.0) / snaps;
  size_t used = 0;             // the usable rows: finite, up to the first non-finite one
  std::vector<size_t> shots;   // the snapshots' rows
  double px = 0, height = 0;   // px per m; an upright biped's height in px
};

FigureLayout figureLayout(const TrajectoryData& d, const BipedGeometry& g) {
  FigureLayout f;
  const size_t n = std::min({d.t.size(), d.theta1.size(), d.theta2.size()});
  // The usable rows: finite, up to the first non-finite one (a failed run's end).
  size_t& used = f.used;
  while (used < n && std::isfinite(d.t[used]) && std::isfinite(d.theta1[used]) && std::isfinite(d.theta2[used]))
    ++used;
  const double tall = 175;  // px for an upright biped
  const int snaps = FigureLayout::snaps;
  const double cell = FigureLayout::cell;
  if (used > 0) {
    const double t0 = d.t[0], t1 = d.t[used - 1];
    for (int k = 0; k < snaps; ++k) {
      const size_t i = sampleAt(d.t, t0 + (t1 - t0) * k / (snaps - 1));
      f.shots.push_back(std::min(i, used - 1));
    }
    f.shots.back() = used - 1;
  }
  // One scale for every figure, so the snapshots compare: upright fills `tall` unless the
  // lean would leave a snapshot's cell.
  double reach = 0;
  for (size_t i : f.shots) {
    const BipedPose p = bipedPose(d.theta1[i], d.theta2[i], g);
    reach = std::max({reach, std::fabs(p.knee_x), std::fabs(p.mass_x)});
  }
  double px = tall / std::max(1e-9, g.shank + g.trunk);
  if (reach * px > cell / 2 - 8) px = (cell / 2 - 8) / reach;
  double reach_all = 0;
  for (size_t i = 0; i < used; ++i) {
    const BipedPose p = bipedPose(d.theta1[i], d.theta2[i], g);
    reach_all = std::max({reach_all, std::fabs(p.knee_x), std::fabs(p.mass_x)});
  }
  if (reach_all * px > 92) px = 92 / reach_all;
  f.px = px;
  f.height = (g.shank + g.trunk) * px;
  return f;
}

double trunkMassAt(const TrajectoryData& d, size_t i) { return i < d.trunk_mass.size() ? d.trunk_mass[i] : NAN; }

// Left: the run replayed in real time (SMIL, no script), repeating; a bar shows the time.
std::string replaySvg(const TrajectoryData& d, const BipedGeometry& g, const FigureLayout& f) {
  std::ostringstream o;
  const size_t used = f.used;
  const double px = f.px;
  const int ground = FigureLayout::ground;
  auto massAt = [&](size_t i) { return trunkMassAt(d, i); };
  const double ax = 100, t0 = d.t[0], span = d.t[used - 1] - t0;
  o << "<text x=\"" << ax << "\" y=\"60\" text-anchor=\"middle\" font-size=\"11\">replay, real time</text>\n";
  o << groundAndUpright(ax, ground, f.height, 80);
  const size_t stride = std::max<size_t>(1, used / 200);
  std::vector<size_t> keys;
  for (size_t i = 0; i < used; i += stride) keys.push_back(i);
  if (keys.back() != used - 1) keys.push_back(used - 1);
  const bool animate = span > 0 && keys.size() > 1;
  auto list = [&](auto value) {
    std::string s;
    for (size_t k = 0; k < keys.size(); ++k) s += (k ? ";" : "") + value(keys[k]);
    return s;
  };
  const std::string key_times = list([&](size_t i) { return fixed((d.t[i] - t0) / span, 5); });
  const std::string dur = fixed(span, 3) + "s";
  // SMIL: rotations of a group, or one attribute's values, at the samples' times.
  auto timing = [&] { return "\" keyTimes=\"" + key_times + "\" dur=\"" + dur + "\" repeatCount=\"indefinite\"/>\n"; };
  auto rotation = [&](const std::string& values) {
    return animate ? "<animateTransform attributeName=\"transform\" type=\"rotate\" values=\"" + values + timing()
                   : std::string();
  };
  auto attribute = [&](const std::string& name, const std::string& values) {
    return animate ? "<animate attributeName=\"" + name + "\" values=\"" + values + timing() : std::string();
  };
  const double deg = 180.0 / 3.14159265358979323846;  // degrees per radian
  const double l1 = g.shank * px, l2 = g.trunk * px;
  // Nested groups: the shank turns by theta1 about the ankle, the trunk by theta2 - theta1
  // about the knee (SVG angles are clockwise with y down, like theta toward +x).
  o << "<g transform=\"translate(" << fixed(ax) << "," << ground << ")\">\n<g transform=\"rotate("
    << fixed(d.theta1[0] * deg, 3) << ")\">\n"
    << rotation(list([&](size_t i) { return fixed(d.theta1[i] * deg, 3); }))
    << "<line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"" << fixed(-l1) << "\" stroke=\"" << kPalette[0]
    << "\" stroke-width=\"5\" stroke-linecap=\"round\"/>\n"
    << "<g transform=\"translate(0," << fixed(-l1) << ")\">\n<g transform=\"rotate("
    << fixed((d.theta2[0] - d.theta1[0]) * deg, 3) << ")\">\n"
    << rotation(list([&](size_t i) { return fixed((d.theta2[i] - d.theta1[i]) * deg, 3); }))
    << "<line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"" << fixed(-l2) << "\" stroke=\"" << kPalette[1]
    << "\" stroke-width=\"5\" stroke-linecap=\"round\"/>\n"
    << "<circle cx=\"0\" cy=\"0\" r=\"3.5\" fill=\"white\" stroke=\"black\"/>\n"
    << "<circle cx=\"0\" cy=\"" << fixed(-l2) << "\" r=\"" << fixed(massRadius(massAt(0)) * 1.3) << "\" fill=\"#333\">\n"
    << (d.trunk_mass.size() >= used
            ? attribute("r", list([&](size_t i) { return fixed(massRadius(massAt(i)) * 1.3); }))
            : std::string())
    << "</circle>\n</g>\n</g>\n</g>\n</g>\n";
  o << "<rect x=\"20\" y=\"" << ground + 16 << "\" width=\"160\" height=\"6\" fill=\"#eee\"/>\n"
    << "<rect x=\"20\" y=\"" << ground + 16 << "\" width=\"" << (animate ? "0" : "160")
    << "\" height=\"6\" fill=\"" << kPalette[0] << "\">\n"
    << (animate ? "<animate attributeName=\"width\" values=\"0;160\" dur=\"" + dur +
                      "\" repeatCount=\"indefinite\"/>\n"
                : std::string())
    << "</rect>\n"
    << "<text x=\"20\" y=\"" << ground + 36 << "\" font-size=\"11\">" << fixed(t0, 1) << " s</text>\n"
    << "<text x=\"180\" y=\"" << ground + 36 << "\" font-size=\"11\" text-anchor=\"end\">"
    << fixed(d.t[used - 1], 1) << " s</text>\n";
  return o.str();
}

// Right: snapshots at evenly spaced times, the last at the final sample.
std::string snapshotsSvg(const TrajectoryData& d, const BipedGeometry& g, const FigureLayout& f) {
  std::ostringstream o;
  const int w = FigureLayout::w, ground = FigureLayout::ground;
  const double cell = FigureLayout::cell, px = f.px, height = f.height;
  const std::vector<size_t>& shots = f.shots;
  auto massAt = [&](size_t i) { return trunkMassAt(d, i); };
  o << "<text x=\"" << 220 + (w - 220) / 2 << "\" y=\"60\" text-anchor=\"middle\" font-size=\"11\">"
    << "snapshots through the run</text>\n";
  for (size_t k = 0; k < shots.size(); ++k) {
    const size_t i = shots[k];
    const double cx = 220 + cell * (k + 0.5);
    o << groundAndUpright(cx, ground, height, cell / 2 - 8);
    o << stickFigure(bipedPose(d.theta1[i], d.theta2[i], g), px, massAt(i), cx, ground);
    o << "<text x=\"" << fixed(cx) << "\" y=\"" << ground + 18 << "\" text-anchor=\"middle\">t = "
      << fixed(d.t[i], 2) << " s</text>\n";
    if (std::isfinite(massAt(i)))
      o << "<text x=\"" << fixed(cx) << "\" y=\"" << ground + 33 << "\" text-anchor=\"middle\" font-size=\"11\" "
        << "fill=\"#555\">" << fixed(massAt(i), 1) << " kg</text>\n";
  }
  return o.str();
}

}  // namespace

std::string bipedFigureSvg(const TrajectoryData& d, const BipedGeometry& g, const std::string& what) {
  const FigureLayout f = figureLayout(d, g);
  const int w = FigureLayout::w, h = FigureLayout::h;
  std::ostringstream o;
  o << svgRootOpen() << " width=\"" << w << "\" height=\"" << h << "\" viewBox=\"0 0 " << w << " " << h
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << w / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">"
    << escapeXml(withWhat("The biped through the run", what)) << "</text>\n";
  o << "<text x=\"" << w / 2 << "\" y=\"40\" text-anchor=\"middle\" font-size=\"11\" fill=\"#555\">"
    << escapeXml("shank blue, trunk red, dot size: trunk mass; angles true to scale (link lengths " +
                 general(g.shank, 3) + " m and " + general(g.trunk, 3) + " m)")
    << "</text>\n";
  if (f.used == 0) {
    o << "<text x=\"" << w / 2 << "\" y=\"" << h / 2 << "\" text-anchor=\"middle\">no samples</text>\n</svg>\n";
    return o.str();
  }
  o << replaySvg(d, g, f) << snapshotsSvg(d, g, f);
  o << "</svg>\n";
  return o.str();
}

std::vector<double> movingAverage(const std::vector<double>& v, size_t w) {
  std::vector<double> out(v.size());
  w = std::max<size_t>(1, w);
  double sum = 0;
  for (size_t i = 0; i < v.size(); ++i) {
    sum += v[i];
    if (i >= w) sum -= v[i - w];
    out[i] = sum / static_cast<double>(std::min(i + 1, w));
  }
  return out;
}

std::string learningCurveSvg(const io::CsvTable& progress, const std::string& what) {
  const auto& ep = progress.column("episode");
  std::string bt_name = progress.has("balance_time") ? "balance_time" : "balance time";
  if (!progress.has(bt_name))
    throw InputError(progress.source() + ": missing column 'balance_time'");
  const auto& bt = progress.column(bt_name);
  const auto& ret = progress.column("return");
  const size_t w = std::max<size_t>(1, ep.size() / 50);
  const std::string avg = "moving average (" + std::to_string(w) + " rows)";
  std::vector<SvgPlot> panels;
  SvgPlot a("Balance time per episode", "episode", "balance time [s]");
  a.size(720, 260);
  a.add(S("per row", ep, bt, "#aec7e8", false, false, 1.0)).add(S(avg, ep, movingAverage(bt, w), "#1f77b4", false, false, 2.0));
  panels.push_back(a);
  SvgPlot r("Return per episode", "episode", "return [-]");
  r.size(720, 240);
  r.add(S("per row", ep, ret, "#f4b6b6", false, false, 1.0)).add(S(avg, ep, movingAverage(ret, w), "#d62728", false, false, 2.0));
  panels.push_back(r);
  if (progress.has("epsilon")) {
    SvgPlot e("Exploration rate", "episode", "epsilon [-]");
    e.size(720, 200);
    e.add(S("epsilon", ep, progress.column("epsilon"), "#2ca02c"));
    e.legend(LegendPlace::kNone);
    panels.push_back(e);
  }
  return stackSvg(panels, withWhat("Learning curves", what));
}

std::string validationCurveSvg(const io::CsvTable& checks, const std::string& what) {
  const auto& ep = checks.column("episode");
  std::vector<SvgPlot> panels;
  SvgPlot sc("Greedy check score (episode 0: the starting table)", "episode", "score [-]");
  sc.size(720, 240);
  sc.add(S("score", ep, checks.column("score"), "#1f77b4", true, false, 2.0));
  sc.legend(LegendPlace::kNone);
  panels.push_back(sc);
  SvgPlot su("Greedy check success", "episode", "success [-]");
  su.size(720, 260);
  const char* colours[] = {"#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};
  size_t k = 0;
  for (const std::string& n : checks.names())
    if (n.rfind("success", 0) == 0) {
      std::string label = n == "success" ? "success" : n.substr(8);
      su.add(S(label, ep, checks.column(n), colours[k++ % 5], true, false, 1.5));
    }
  panels.push_back(su);
  return stackSvg(panels, withWhat("Validation curves", what));
}

std::string fitSvg(const std::string& title, const std::vector<double>& t,
                   const std::vector<double>& measured, const std::vector<double>& predicted,
                   const std::string& quantity, const std::string& time_label) {
  const size_t n = std::min({t.size(), measured.size(), predicted.size()});
  std::vector<double> res(n);
  double ss = 0;
  for (size_t i = 0; i < n; ++i) {
    res[i] = measured[i] - predicted[i];
    ss += res[i] * res[i];
  }
  char rms[64];
  std::snprintf(rms, sizeof rms, "RMS residual %.4g", n ? std::sqrt(ss / n) : 0.0);
  SvgPlot f("Measured and predicted", time_label, quantity);
  f.size(720, 300);
  f.add(S("measured", t, measured, "#7f7f7f", true, false, 1.0));
  f.add(S("predicted (fitted model)", t, predicted, "#d62728", false, false, 1.6));
  SvgPlot r("Residual (measured - predicted)", time_label, quantity);
  r.size(720, 220).subtitle(rms);
  r.add(S("residual", t, res, "#1f77b4", false, false, 1.0));
  r.hline(0.0);
  r.legend(LegendPlace::kNone);
  return stackSvg({f, r}, title);
}

std::string barChartSvg(const std::string& title, const std::vector<std::string>& categories,
                        const std::vector<BarSeries>& series, const std::string& y_label,
                        double y_max, const std::string& value_format) {
  const int w = std::max(720, static_cast<int>(categories.size() * (series.size() * 36 + 40) + 120));
  const int h = 420;
  const double L = 70, R = w - 20, T = 44, B = h - 110;
  double top = y_max;
  if (!(top > 0)) {
    for (auto& s : series)
      for (double v : s.values)
        if (std::isfinite(v)) top = std::max(top, v);
    if (!(top > 0)) top = 1;
  }
  const auto ticks = niceTicks(0, top, 5);
  top = std::max(top, ticks.back());
  auto Y = [&](double v) { return B - v / top * (B - T); };
  auto f2 = [](double v) { return fixed(v, 2); };
  std::ostringstream o;
  o << svgRootOpen() << " width=\"" << w << "\" height=\"" << h
    << "\" viewBox=\"0 0 " << w << " " << h << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << w / 2 << "\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">" << escapeXml(title)
    << "</text>\n";
  for (double v : ticks) {
    o << "<line x1=\"" << L << "\" y1=\"" << f2(Y(v)) << "\" x2=\"" << R << "\" y2=\"" << f2(Y(v))
      << "\" stroke=\"#eee\"/>\n";
    char b[32];
    std::snprintf(b, sizeof b, "%g", std::fabs(v) < 1e-12 ? 0.0 : v);
    o << "<text x=\"" << L - 6 << "\" y=\"" << f2(Y(v) + 4) << "\" text-anchor=\"end\">" << b << "</text>\n";
  }
  o << "<text transform=\"translate(18," << (T + B) / 2 << ") rotate(-90)\" text-anchor=\"middle\">"
    << escapeXml(y_label) << "</text>\n";
  const double gw = (R - L) / std::max<size_t>(1, categories.size());
  const double bw = std::min(36.0, (gw - 16) / std::max<size_t>(1, series.size()));
  for (size_t c = 0; c < categories.size(); ++c) {
    const double gx = L + c * gw + (gw - bw * series.size()) / 2;
    for (size_t s = 0; s < series.size(); ++s) {
      const double v = c < series[s].values.size() ? series[s].values[c] : NAN;
      const std::string color = series[s].color.empty() ? kPalette[s % 6] : series[s].color;
      const double x = gx + s * bw;
      if (std::isfinite(v)) {
        o << "<rect x=\"" << f2(x + 1) << "\" y=\"" << f2(Y(std::max(0.0, v))) << "\" width=\"" << f2(bw - 2)
          << "\" height=\"" << f2(B - Y(std::max(0.0, v))) << "\" fill=\"" << color << "\"/>\n";
        char b[32];
        std::snprintf(b, sizeof b, value_format.c_str(), v);
        o << "<text x=\"" << f2(x + bw / 2) << "\" y=\"" << f2(Y(std::max(0.0, v)) - 4)
          << "\" text-anchor=\"middle\" font-size=\"10\">" << b << "</text>\n";
      } else {
        o << "<text x=\"" << f2(x + bw / 2) << "\" y=\"" << f2(B - 4)
          << "\" text-anchor=\"middle\" font-size=\"10\" fill=\"#999\">" << kMissing << "</text>\n";
      }
    }
    // Category names turned 30° so long names fit.
    const double cx = L + c * gw + gw / 2;
    o << "<text transform=\"translate(" << f2(cx) << "," << B + 16 << ") rotate(-25)\" text-anchor=\"end\">"
      << escapeXml(categories[c]) << "</text>\n";
  }
  o << "<line x1=\"" << L << "\" y1=\"" << B << "\" x2=\"" << R << "\" y2=\"" << B << "\" stroke=\"black\"/>\n";
  o << "<line x1=\"" << L << "\" y1=\"" << T << "\" x2=\"" << L << "\" y2=\"" << B << "\" stroke=\"black\"/>\n";
  double lx = L + 10;
  for (size_t s = 0; s < series.size(); ++s) {
    const std::string color = series[s].color.empty() ? kPalette[s % 6] : series[s].color;
    o << "<rect x=\"" << f2(lx) << "\" y=\"" << h - 26 << "\" width=\"14\" height=\"12\" fill=\"" << color << "\"/>\n";
    o << "<text x=\"" << f2(lx + 20) << "\" y=\"" << h - 16 << "\">" << escapeXml(series[s].label) << "</text>\n";
    lx += 40 + 7.0 * series[s].label.size();
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace biped::report
