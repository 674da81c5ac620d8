#pragma once
// Line and scatter plots as standalone SVG files: axes with ticks, axis labels with
// units, a title and a legend. No external libraries, no network.
#include <string>
#include <vector>

namespace biped::report {

struct Series {
  std::string label;
  std::vector<double> x, y;
  std::string color;      // empty: the next of a fixed palette
  bool markers = false;   // dots instead of a line
  bool dashed = false;
};

class SvgPlot {
 public:
  SvgPlot(std::string title, std::string x_label, std::string y_label);
  SvgPlot& add(Series s);
  // Horizontal or vertical reference lines (e.g. failure bounds), dashed grey.
  SvgPlot& hline(double y, const std::string& label = "");
  SvgPlot& vline(double x, const std::string& label = "");
  SvgPlot& size(int width, int height);
  std::string str() const;
  void write(const std::string& path) const;  // atomic

 private:
  struct Ref { bool horizontal; double v; std::string label; };
  std::string title_, xl_, yl_;
  std::vector<Series> series_;
  std::vector<Ref> refs_;
  int w_ = 720, h_ = 480;
};

// "Nice" tick positions covering [lo, hi].
std::vector<double> niceTicks(double lo, double hi, int target = 6);

}  // namespace biped::report
