#include "biped/report/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <sstream>

#include "biped/io/atomic_file.h"
#include "report/format.h"
#include "report/svg_safety.h"

namespace biped::report {

namespace {
std::string num(double v) { return fixed(v, 2); }

std::string tickLabel(double v, double step) {
  char b[32];
  int digits = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  if (std::fabs(v) < step * 1e-6) v = 0;
  std::snprintf(b, sizeof b, "%.*f", std::min(digits, 6), v);
  return b;
}

// Rough rendered width of 12 px sans-serif text (for legend boxes).
double textWidth(const std::string& s, double px = 12) {
  size_t chars = 0;
  for (unsigned char c : s)
    if ((c & 0xC0) != 0x80) ++chars;  // count UTF-8 code points
  return 0.58 * px * static_cast<double>(chars);
}

uint64_t fnv(const std::string& s) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) { h ^= c; h *= 1099511628211ull; }
  return h;
}
}  // namespace

std::string escapeXml(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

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
SvgPlot& SvgPlot::mark(Marker m) { markers_.push_back(std::move(m)); return *this; }
SvgPlot& SvgPlot::size(int w, int h) { w_ = w; h_ = h; return *this; }
SvgPlot& SvgPlot::xRange(double lo, double hi) { xr_ = {lo, hi}; return *this; }
SvgPlot& SvgPlot::yRange(double lo, double hi) { yr_ = {lo, hi}; return *this; }
SvgPlot& SvgPlot::subtitle(std::string text) { subtitle_ = std::move(text); return *this; }
SvgPlot& SvgPlot::legend(LegendPlace where) { legend_ = where; return *this; }

// The plot area: the data ranges, their ticks, the frame's pixel edges, and the id of
// its clip path.
struct SvgPlot::Frame {
  double x0, x1, y0, y1;
  std::vector<double> xt, yt;
  double L, R, T, B;
  std::string clip;
  double X(double v) const { return L + (v - x0) / (x1 - x0) * (R - L); }
  double Y(double v) const { return B - (v - y0) / (y1 - y0) * (B - T); }
};

// Ranges fitted to the series, marks and reference lines (padded, widened to the
// ticks) unless fixed.
SvgPlot::Frame SvgPlot::frame() const {
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (auto& s : series_) {
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]); x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]); y1 = std::max(y1, s.y[i]);
    }
  }
  for (auto& m : markers_) {
    if (!std::isfinite(m.x) || !std::isfinite(m.y)) continue;
    x0 = std::min(x0, m.x); x1 = std::max(x1, m.x);
    y0 = std::min(y0, m.y); y1 = std::max(y1, m.y);
  }
  for (auto& r : refs_) {
    if (r.horizontal) { y0 = std::min(y0, r.v); y1 = std::max(y1, r.v); }
    else { x0 = std::min(x0, r.v); x1 = std::max(x1, r.v); }
  }
  if (!std::isfinite(x0)) { x0 = 0; x1 = 1; }
  if (!std::isfinite(y0)) { y0 = 0; y1 = 1; }
  if (x1 - x0 < 1e-12) { x0 -= 1; x1 += 1; }
  if (y1 - y0 < 1e-12) { y0 -= 1; y1 += 1; }
  if (!yr_) {
    const double py = 0.05 * (y1 - y0);
    y0 -= py; y1 += py;
  }
  if (!xr_ && !markers_.empty()) {  // room for the marks' dots at the ends
    const double px = 0.03 * (x1 - x0);
    x0 -= px; x1 += px;
  }
  if (xr_) { x0 = xr_->first; x1 = xr_->second; }
  if (yr_) { y0 = yr_->first; y1 = yr_->second; }
  const auto xt = niceTicks(x0, x1), yt = niceTicks(y0, y1);
  if (!xr_) { x0 = std::min(x0, xt.front()); x1 = std::max(x1, xt.back()); }
  if (!yr_) { y0 = std::min(y0, yt.front()); y1 = std::max(y1, yt.back()); }
  Frame f;
  f.x0 = x0, f.x1 = x1, f.y0 = y0, f.y1 = y1;
  f.xt = xt, f.yt = yt;
  f.L = 80, f.R = w_ - 20, f.T = subtitle_.empty() ? 40 : 54, f.B = h_ - 56;
  f.clip =
      "clip" + std::to_string(fnv(title_ + "|" + xl_ + "|" + yl_ + "|" + subtitle_ + "|" +
                                  std::to_string(w_) + "x" + std::to_string(h_)) % 1000000007ull);
  return f;
}

// Title, grid, ticks, zero lines, the frame and the axis labels.
void SvgPlot::writeAxes(std::ostream& o, const Frame& f) const {
  o << svgRootOpen() << " width=\"" << w_ << "\" height=\"" << h_
    << "\" viewBox=\"0 0 " << w_ << " " << h_ << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  o << "<defs><clipPath id=\"" << f.clip << "\"><rect x=\"" << f.L << "\" y=\"" << f.T << "\" width=\""
    << f.R - f.L << "\" height=\"" << f.B - f.T << "\"/></clipPath></defs>\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << w_ / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">"
    << escapeXml(title_) << "</text>\n";
  if (!subtitle_.empty())
    o << "<text x=\"" << w_ / 2 << "\" y=\"40\" text-anchor=\"middle\" font-size=\"11\" fill=\"#555\">"
      << escapeXml(subtitle_) << "</text>\n";
  const double xstep = f.xt.size() > 1 ? f.xt[1] - f.xt[0] : 1, ystep = f.yt.size() > 1 ? f.yt[1] - f.yt[0] : 1;
  for (double v : f.xt) {
    if (v < f.x0 - 1e-12 || v > f.x1 + 1e-12) continue;
    o << "<line x1=\"" << num(f.X(v)) << "\" y1=\"" << f.T << "\" x2=\"" << num(f.X(v)) << "\" y2=\"" << f.B
      << "\" stroke=\"#eee\"/>\n";
    o << "<text x=\"" << num(f.X(v)) << "\" y=\"" << f.B + 16 << "\" text-anchor=\"middle\">"
      << tickLabel(v, xstep) << "</text>\n";
  }
  for (double v : f.yt) {
    if (v < f.y0 - 1e-12 || v > f.y1 + 1e-12) continue;
    o << "<line x1=\"" << f.L << "\" y1=\"" << num(f.Y(v)) << "\" x2=\"" << f.R << "\" y2=\"" << num(f.Y(v))
      << "\" stroke=\"#eee\"/>\n";
    o << "<text x=\"" << f.L - 6 << "\" y=\"" << num(f.Y(v) + 4) << "\" text-anchor=\"end\">"
      << tickLabel(v, ystep) << "</text>\n";
  }
  // Zero lines, slightly darker, when zero is inside the range.
  if (f.x0 < 0 && f.x1 > 0)
    o << "<line x1=\"" << num(f.X(0)) << "\" y1=\"" << f.T << "\" x2=\"" << num(f.X(0)) << "\" y2=\"" << f.B
      << "\" stroke=\"#ccc\"/>\n";
  if (f.y0 < 0 && f.y1 > 0)
    o << "<line x1=\"" << f.L << "\" y1=\"" << num(f.Y(0)) << "\" x2=\"" << f.R << "\" y2=\"" << num(f.Y(0))
      << "\" stroke=\"#ccc\"/>\n";
  o << "<rect x=\"" << f.L << "\" y=\"" << f.T << "\" width=\"" << f.R - f.L << "\" height=\"" << f.B - f.T
    << "\" fill=\"none\" stroke=\"black\"/>\n";
  o << "<text x=\"" << (f.L + f.R) / 2 << "\" y=\"" << h_ - 18 << "\" text-anchor=\"middle\">"
    << escapeXml(xl_) << "</text>\n";
  o << "<text transform=\"translate(18," << (f.T + f.B) / 2 << ") rotate(-90)\" text-anchor=\"middle\">"
    << escapeXml(yl_) << "</text>\n";
}

// Reference lines, series (clipped to the frame) and marks.
void SvgPlot::writeData(std::ostream& o, const Frame& f) const {
  o << "<g clip-path=\"url(#" << f.clip << ")\">\n";
  for (auto& r : refs_) {
    if (r.horizontal)
      o << "<line x1=\"" << f.L << "\" y1=\"" << num(f.Y(r.v)) << "\" x2=\"" << f.R << "\" y2=\"" << num(f.Y(r.v))
        << "\" stroke=\"#888\" stroke-dasharray=\"5,4\"/>\n";
    else
      o << "<line x1=\"" << num(f.X(r.v)) << "\" y1=\"" << f.T << "\" x2=\"" << num(f.X(r.v)) << "\" y2=\"" << f.B
        << "\" stroke=\"#888\" stroke-dasharray=\"5,4\"/>\n";
    if (!r.label.empty()) {
      // Keep the label inside the frame: below a line at the top, left of one at the right.
      const bool below = r.horizontal && f.Y(r.v) - 16 < f.T;
      const bool left = !r.horizontal && f.X(r.v) + 8 + textWidth(r.label, 11) > f.R;
      o << "<text x=\"" << num(r.horizontal ? f.L + 6 : f.X(r.v) + (left ? -4 : 4)) << "\" y=\""
        << num(r.horizontal ? (below ? f.Y(r.v) + 13 : f.Y(r.v) - 4) : f.B - 6) << "\" fill=\"#666\" font-size=\"11\""
        << (left ? " text-anchor=\"end\"" : "") << ">" << escapeXml(r.label) << "</text>\n";
    }
  }
  for (auto& s : series_) {
    const size_t n = std::min(s.x.size(), s.y.size());
    // Thin long series to at most ~4000 points: a picture, not a data file.
    const size_t stride = std::max<size_t>(1, n / 4000);
    if (s.markers) {
      for (size_t i = 0; i < n; i += stride)
        if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]))
          o << "<circle cx=\"" << num(f.X(s.x[i])) << "\" cy=\"" << num(f.Y(s.y[i])) << "\" r=\""
            << num(s.width * 1.33) << "\" fill=\"" << s.color << "\"/>\n";
    } else {
      // A non-finite sample breaks the line instead of joining across it. A held series
      // keeps each value until the next drawn sample's x (a staircase).
      bool open = false;
      for (size_t i = 0; i < n; i += stride) {
        const bool ok = std::isfinite(s.x[i]) && std::isfinite(s.y[i]);
        if (ok && !open) {
          o << "<polyline fill=\"none\" stroke=\"" << s.color << "\" stroke-width=\"" << num(s.width)
            << "\" stroke-linejoin=\"" << (s.held ? "miter" : "round") << "\""
            << (s.dashed ? " stroke-dasharray=\"6,4\"" : "") << " points=\"";
          open = true;
        }
        if (ok) {
          o << num(f.X(s.x[i])) << "," << num(f.Y(s.y[i])) << " ";
          const size_t next = i + stride;
          if (s.held && next < n && std::isfinite(s.x[next]) && std::isfinite(s.y[next]))
            o << num(f.X(s.x[next])) << "," << num(f.Y(s.y[i])) << " ";
        }
        if (!ok && open) { o << "\"/>\n"; open = false; }
      }
      if (open) o << "\"/>\n";
    }
  }
  o << "</g>\n";
  for (auto& m : markers_) {
    if (!std::isfinite(m.x) || !std::isfinite(m.y)) continue;
    o << "<circle cx=\"" << num(f.X(m.x)) << "\" cy=\"" << num(f.Y(m.y)) << "\" r=\"4.5\" "
      << (m.hollow ? "fill=\"white\" stroke=\"" + m.color + "\" stroke-width=\"2\""
                   : "fill=\"" + m.color + "\"")
      << "/>\n";
    if (!m.label.empty()) {
      const bool left = f.X(m.x) > f.R - textWidth(m.label, 11) - 12;
      o << "<text x=\"" << num(f.X(m.x) + (left ? -8 : 8)) << "\" y=\"" << num(f.Y(m.y) - 6)
        << "\" font-size=\"11\"" << (left ? " text-anchor=\"end\"" : "") << ">" << escapeXml(m.label)
        << "</text>\n";
    }
  }
}

// Legend: a boxed key in the corner with the fewest data points under it.
void SvgPlot::writeLegend(std::ostream& o, const Frame& f) const {
  std::vector<const Series*> keyed;
  double lw = 0;
  for (auto& s : series_)
    if (!s.label.empty()) {
      keyed.push_back(&s);
      lw = std::max(lw, textWidth(s.label));
    }
  if (!keyed.empty() && legend_ != LegendPlace::kNone) {
    const double bw = lw + 44, bh = 16.0 * keyed.size() + 8;
    auto corner = [&](LegendPlace p) {
      const bool right = p == LegendPlace::kTopRight || p == LegendPlace::kBottomRight;
      const bool top = p == LegendPlace::kTopRight || p == LegendPlace::kTopLeft;
      return std::make_pair(right ? f.R - bw - 6 : f.L + 6, top ? f.T + 6 : f.B - bh - 6);
    };
    LegendPlace place = legend_;
    if (place == LegendPlace::kAuto) {
      size_t best = SIZE_MAX;
      for (LegendPlace p : {LegendPlace::kTopRight, LegendPlace::kTopLeft, LegendPlace::kBottomRight,
                            LegendPlace::kBottomLeft}) {
        const auto [bx, by] = corner(p);
        size_t count = 0;
        for (auto& s : series_)
          for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
            const double px = f.X(s.x[i]), py = f.Y(s.y[i]);
            if (px >= bx - 4 && px <= bx + bw + 4 && py >= by - 4 && py <= by + bh + 4) ++count;
          }
        if (count < best) { best = count; place = p; }
      }
    }
    const auto [bx, by] = corner(place);
    o << "<rect x=\"" << num(bx) << "\" y=\"" << num(by) << "\" width=\"" << num(bw) << "\" height=\""
      << num(bh) << "\" fill=\"white\" fill-opacity=\"0.88\" stroke=\"#bbb\"/>\n";
    double ly = by + 17;
    for (auto* s : keyed) {
      if (s->markers)
        o << "<circle cx=\"" << num(bx + 18) << "\" cy=\"" << num(ly - 4) << "\" r=\"3\" fill=\""
          << s->color << "\"/>\n";
      else
        o << "<line x1=\"" << num(bx + 8) << "\" y1=\"" << num(ly - 4) << "\" x2=\"" << num(bx + 30)
          << "\" y2=\"" << num(ly - 4) << "\" stroke=\"" << s->color << "\" stroke-width=\"3\""
          << (s->dashed ? " stroke-dasharray=\"6,4\"" : "") << "/>\n";
      o << "<text x=\"" << num(bx + 36) << "\" y=\"" << num(ly) << "\">" << escapeXml(s->label)
        << "</text>\n";
      ly += 16;
    }
  }
}

std::string SvgPlot::str() const {
  const Frame f = frame();
  std::ostringstream o;
  writeAxes(o, f);
  writeData(o, f);
  writeLegend(o, f);
  o << "</svg>\n";
  return o.str();
}

void SvgPlot::write(const std::string& path) const { io::writeFileAtomic(path, str()); }

std::string stackSvg(const std::vector<SvgPlot>& plots, const std::string& title) {
  int w = 0, h = title.empty() ? 0 : 34;
  for (auto& p : plots) w = std::max(w, p.width());
  std::ostringstream body;
  int y = h;
  for (auto& p : plots) {
    std::string s = p.str();
    // Place the plot's own <svg> element inside the stack.
    s.replace(0, 4, "<svg x=\"0\" y=\"" + std::to_string(y) + "\"");
    body << s;
    y += p.height();
  }
  h = y;
  std::ostringstream o;
  o << svgRootOpen() << " width=\"" << w << "\" height=\"" << h
    << "\" viewBox=\"0 0 " << w << " " << h << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  if (!title.empty())
    o << "<text x=\"" << w / 2 << "\" y=\"24\" text-anchor=\"middle\" font-size=\"17\" font-weight=\"bold\">"
      << escapeXml(title) << "</text>\n";
  o << body.str() << "</svg>\n";
  return o.str();
}

void writeStack(const std::string& path, const std::vector<SvgPlot>& plots, const std::string& title) {
  io::writeFileAtomic(path, stackSvg(plots, title));
}

}  // namespace biped::report
