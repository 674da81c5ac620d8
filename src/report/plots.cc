#include "biped/report/plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "biped/io/atomic_file.h"
#include "biped/io/csv.h"
#include "biped/io/error.h"

namespace biped::report {

namespace {
const char* kBarPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b"};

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

std::string fmt3(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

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
    t.add(S("tau1 (ankle)", d.t, d.tau1));
    if (anyNonZero(d.tau2)) t.add(S("tau2 (knee)", d.t, d.tau2));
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
  auto f2 = [](double v) { char b[32]; std::snprintf(b, sizeof b, "%.2f", v); return std::string(b); };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h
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
      const std::string color = series[s].color.empty() ? kBarPalette[s % 6] : series[s].color;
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
          << "\" text-anchor=\"middle\" font-size=\"10\" fill=\"#999\">n/a</text>\n";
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
    const std::string color = series[s].color.empty() ? kBarPalette[s % 6] : series[s].color;
    o << "<rect x=\"" << f2(lx) << "\" y=\"" << h - 26 << "\" width=\"14\" height=\"12\" fill=\"" << color << "\"/>\n";
    o << "<text x=\"" << f2(lx + 20) << "\" y=\"" << h - 16 << "\">" << escapeXml(series[s].label) << "</text>\n";
    lx += 40 + 7.0 * series[s].label.size();
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace biped::report
