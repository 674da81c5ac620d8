#include "report/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "io/atomic_file.h"

namespace biped::report {

namespace {
const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b"};

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else o += c;
  }
  return o;
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

std::string tickLabel(double v, double step) {
  char b[32];
  int digits = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  if (std::fabs(v) < step * 1e-6) v = 0;
  std::snprintf(b, sizeof b, "%.*f", std::min(digits, 6), v);
  return b;
}
}  // namespace

std::vector<double> niceTicks(double lo, double hi, int target) {
  if (!(hi > lo)) { hi = lo + 1; lo -= 1; }
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * mag >= raw) { step = m * mag; break; }
  std::vector<double> t;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step)
    t.push_back(v);
  return t;
}

SvgPlot::SvgPlot(std::string title, std::string x_label, std::string y_label)
    : title_(std::move(title)), xl_(std::move(x_label)), yl_(std::move(y_label)) {}

SvgPlot& SvgPlot::add(Series s) {
  if (s.color.empty()) s.color = kPalette[series_.size() % 6];
  series_.push_back(std::move(s));
  return *this;
}
SvgPlot& SvgPlot::hline(double y, const std::string& label) { refs_.push_back({true, y, label}); return *this; }
SvgPlot& SvgPlot::vline(double x, const std::string& label) { refs_.push_back({false, x, label}); return *this; }
SvgPlot& SvgPlot::size(int w, int h) { w_ = w; h_ = h; return *this; }

std::string SvgPlot::str() const {
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (auto& s : series_) {
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]); x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]); y1 = std::max(y1, s.y[i]);
    }
  }
  for (auto& r : refs_) {
    if (r.horizontal) { y0 = std::min(y0, r.v); y1 = std::max(y1, r.v); }
    else { x0 = std::min(x0, r.v); x1 = std::max(x1, r.v); }
  }
  if (!std::isfinite(x0)) { x0 = 0; x1 = 1; y0 = 0; y1 = 1; }
  if (x1 - x0 < 1e-12) { x0 -= 1; x1 += 1; }
  if (y1 - y0 < 1e-12) { y0 -= 1; y1 += 1; }
  const double py = 0.05 * (y1 - y0);
  y0 -= py; y1 += py;
  const auto xt = niceTicks(x0, x1), yt = niceTicks(y0, y1);
  x0 = std::min(x0, xt.front()); x1 = std::max(x1, xt.back());
  y0 = std::min(y0, yt.front()); y1 = std::max(y1, yt.back());
  const double L = 80, R = w_ - 20, T = 40, B = h_ - 60;
  auto X = [&](double v) { return L + (v - x0) / (x1 - x0) * (R - L); };
  auto Y = [&](double v) { return B - (v - y0) / (y1 - y0) * (B - T); };

  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w_ << "\" height=\"" << h_
    << "\" viewBox=\"0 0 " << w_ << " " << h_ << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << w_ / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" << esc(title_)
    << "</text>\n";
  for (double v : xt) {
    o << "<line x1=\"" << num(X(v)) << "\" y1=\"" << T << "\" x2=\"" << num(X(v)) << "\" y2=\"" << B
      << "\" stroke=\"#eee\"/>\n";
    o << "<text x=\"" << num(X(v)) << "\" y=\"" << B + 16 << "\" text-anchor=\"middle\">"
      << tickLabel(v, xt.size() > 1 ? xt[1] - xt[0] : 1) << "</text>\n";
  }
  for (double v : yt) {
    o << "<line x1=\"" << L << "\" y1=\"" << num(Y(v)) << "\" x2=\"" << R << "\" y2=\"" << num(Y(v))
      << "\" stroke=\"#eee\"/>\n";
    o << "<text x=\"" << L - 6 << "\" y=\"" << num(Y(v) + 4) << "\" text-anchor=\"end\">"
      << tickLabel(v, yt.size() > 1 ? yt[1] - yt[0] : 1) << "</text>\n";
  }
  o << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << R - L << "\" height=\"" << B - T
    << "\" fill=\"none\" stroke=\"black\"/>\n";
  o << "<text x=\"" << (L + R) / 2 << "\" y=\"" << h_ - 20 << "\" text-anchor=\"middle\">" << esc(xl_)
    << "</text>\n";
  o << "<text transform=\"translate(18," << (T + B) / 2 << ") rotate(-90)\" text-anchor=\"middle\">"
    << esc(yl_) << "</text>\n";
  for (auto& r : refs_) {
    if (r.horizontal)
      o << "<line x1=\"" << L << "\" y1=\"" << num(Y(r.v)) << "\" x2=\"" << R << "\" y2=\"" << num(Y(r.v))
        << "\" stroke=\"#888\" stroke-dasharray=\"5,4\"/>\n";
    else
      o << "<line x1=\"" << num(X(r.v)) << "\" y1=\"" << T << "\" x2=\"" << num(X(r.v)) << "\" y2=\"" << B
        << "\" stroke=\"#888\" stroke-dasharray=\"5,4\"/>\n";
    if (!r.label.empty())
      o << "<text x=\"" << num(r.horizontal ? R - 4 : X(r.v) + 4) << "\" y=\""
        << num(r.horizontal ? Y(r.v) - 4 : T + 14) << "\" fill=\"#666\" text-anchor=\""
        << (r.horizontal ? "end" : "start") << "\">" << esc(r.label) << "</text>\n";
  }
  o << "<g clip-path=\"none\">\n";
  for (auto& s : series_) {
    const size_t n = std::min(s.x.size(), s.y.size());
    // Thin long series to at most ~4000 points: a picture, not a data file.
    const size_t stride = std::max<size_t>(1, n / 4000);
    if (s.markers) {
      for (size_t i = 0; i < n; i += stride)
        if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]))
          o << "<circle cx=\"" << num(X(s.x[i])) << "\" cy=\"" << num(Y(s.y[i]))
            << "\" r=\"2\" fill=\"" << s.color << "\"/>\n";
    } else {
      o << "<polyline fill=\"none\" stroke=\"" << s.color << "\" stroke-width=\"1.5\""
        << (s.dashed ? " stroke-dasharray=\"6,4\"" : "") << " points=\"";
      for (size_t i = 0; i < n; i += stride)
        if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]))
          o << num(X(s.x[i])) << "," << num(Y(s.y[i])) << " ";
      o << "\"/>\n";
    }
  }
  o << "</g>\n";
  double ly = T + 16;
  for (auto& s : series_) {
    if (s.label.empty()) continue;
    o << "<line x1=\"" << R - 150 << "\" y1=\"" << ly - 4 << "\" x2=\"" << R - 130 << "\" y2=\"" << ly - 4
      << "\" stroke=\"" << s.color << "\" stroke-width=\"3\"/>\n";
    o << "<text x=\"" << R - 125 << "\" y=\"" << ly << "\">" << esc(s.label) << "</text>\n";
    ly += 16;
  }
  o << "</svg>\n";
  return o.str();
}

void SvgPlot::write(const std::string& path) const { io::writeFileAtomic(path, str()); }

}  // namespace biped::report
