#pragma once
// Line and scatter plots as standalone SVG files: axes with ticks, axis labels with
// units, a title and a legend. No external libraries, no network. Every root <svg> carries
// the project's marker, by which the HTML report knows its own plots (report/svg_safety.h).
#include <iosfwd>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace biped::report {

struct Series {
  std::string label;
  std::vector<double> x, y;
  std::string color;      // empty: the next of a fixed palette
  bool markers = false;   // dots instead of a line
  bool dashed = false;
  double width = 1.5;     // line width (px) or dot radius / 0.75 for markers
  bool held = false;      // a held command (zero-order hold): each value stays until the
                          // next sample's x, drawn as a staircase, not a line between samples
};

// A labelled point (e.g. "start" on a phase portrait).
struct Marker {
  double x = 0, y = 0;
  std::string label;
  std::string color = "#000";
  bool hollow = false;  // ring instead of a dot
};

enum class LegendPlace { kAuto, kTopRight, kTopLeft, kBottomRight, kBottomLeft, kNone };

class SvgPlot {
 public:
  SvgPlot(std::string title, std::string x_label, std::string y_label);
  SvgPlot& add(Series s);
  // Horizontal or vertical reference lines (e.g. failure bounds), dashed grey.
  SvgPlot& hline(double y, const std::string& label = "");
  SvgPlot& vline(double x, const std::string& label = "");
  SvgPlot& mark(Marker m);
  SvgPlot& size(int width, int height);
  // Fixed axis ranges (default: fitted to the data and reference lines).
  SvgPlot& xRange(double lo, double hi);
  SvgPlot& yRange(double lo, double hi);
  // A smaller second line under the title (conditions, units).
  SvgPlot& subtitle(std::string text);
  SvgPlot& legend(LegendPlace where);
  std::string str() const;
  void write(const std::string& path) const;  // atomic
  int width() const { return w_; }
  int height() const { return h_; }

 private:
  struct Ref { bool horizontal; double v; std::string label; };
  struct Frame;  // the plot area (svg_plot.cc)
  Frame frame() const;
  void writeAxes(std::ostream& o, const Frame& f) const;
  void writeData(std::ostream& o, const Frame& f) const;
  void writeLegend(std::ostream& o, const Frame& f) const;
  std::string title_, xl_, yl_, subtitle_;
  std::vector<Series> series_;
  std::vector<Ref> refs_;
  std::vector<Marker> markers_;
  std::optional<std::pair<double, double>> xr_, yr_;
  LegendPlace legend_ = LegendPlace::kAuto;
  int w_ = 720, h_ = 480;
};

// Several plots one above the other in one SVG (e.g. angles, torque and mass over a
// shared time axis), with an optional overall title.
std::string stackSvg(const std::vector<SvgPlot>& plots, const std::string& title = "");
void writeStack(const std::string& path, const std::vector<SvgPlot>& plots,
                const std::string& title = "");

// "Nice" tick positions covering [lo, hi].
std::vector<double> niceTicks(double lo, double hi, int target = 6);

// Text made safe for SVG/HTML element content and attribute values.
std::string escapeXml(const std::string& s);

}  // namespace biped::report
