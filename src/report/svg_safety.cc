// The whitelist behind HtmlReport::svg: a small strict tokenizer over the subset of SVG
// the project writes. Anything it does not know is a reason not to inline.
#include "report/svg_safety.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <set>
#include <vector>

#include "biped/report/svg_plot.h"

namespace biped::report {

namespace {

const char* kSvgNs = "http://www.w3.org/2000/svg";

// Elements the project's plots and pictures use. No script, style, foreignObject, a,
// use, image, title/desc (HTML integration points), no set (writes any attribute).
const std::set<std::string>& elements() {
  static const std::set<std::string> e = {
      "svg",  "g",      "defs",   "clipPath", "rect", "line",    "polyline",
      "polygon", "path", "circle", "ellipse", "text", "tspan", "animate", "animateTransform"};
  return e;
}

// Presentation and geometry attributes, and SMIL timing. No on*, href, style, class.
const std::set<std::string>& attributes() {
  static const std::set<std::string> a = {
      "xmlns", "data-biped", "id", "width", "height", "viewBox", "x", "y", "x1", "y1", "x2",
      "y2", "cx", "cy", "r", "rx", "ry", "points", "d", "fill", "stroke", "stroke-width",
      "stroke-dasharray", "stroke-linejoin", "stroke-linecap", "stroke-opacity", "fill-opacity",
      "opacity", "font-family", "font-size", "font-weight", "font-style", "text-anchor",
      "dominant-baseline", "transform", "clip-path", "visibility", "preserveAspectRatio",
      // SMIL (animate, animateTransform)
      "attributeName", "type", "values", "keyTimes", "dur", "begin", "repeatCount", "calcMode",
      "from", "to", "additive", "accumulate", "restart"};
  return a;
}

// What an animation may change: geometry and visibility, never a reference.
const std::set<std::string>& animatable() {
  static const std::set<std::string> a = {"transform", "x",  "y",  "x1",      "y1",
                                          "x2",        "y2", "cx", "cy",      "r",
                                          "width",     "height", "points", "opacity", "visibility"};
  return a;
}

bool nameChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '-'; }

// Attribute values: numbers, colours, lists, transforms, font names. No ':' (no URL
// scheme), no '&', quotes or angle brackets, no backslash (CSS escapes).
bool plainValue(const std::string& v) {
  for (char c : v)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || std::strchr(" .,;#%()_+-", c))) return false;
  // url(...) only as a local reference url(#id).
  for (size_t i = v.find("url("); i != std::string::npos; i = v.find("url(", i + 1)) {
    size_t j = i + 4;
    if (j >= v.size() || v[j] != '#') return false;
    ++j;
    while (j < v.size() && (std::isalnum(static_cast<unsigned char>(v[j])) || v[j] == '_' || v[j] == '-')) ++j;
    if (j >= v.size() || v[j] != ')') return false;
  }
  return true;
}

// Length of a known entity at s[i] ('&'), or 0.
size_t entityLength(const std::string& s, size_t i) {
  for (const char* e : {"&lt;", "&gt;", "&amp;", "&quot;", "&apos;"})
    if (s.compare(i, std::strlen(e), e) == 0) return std::strlen(e);
  size_t j = i + 1;
  if (j >= s.size() || s[j] != '#') return 0;
  ++j;
  const bool hex = j < s.size() && s[j] == 'x';
  if (hex) ++j;
  const size_t start = j;
  while (j < s.size() && (hex ? std::isxdigit(static_cast<unsigned char>(s[j]))
                              : std::isdigit(static_cast<unsigned char>(s[j]))))
    ++j;
  if (j == start || j - start > 6 || j >= s.size() || s[j] != ';') return 0;
  return j + 1 - i;
}

bool isSpace(char c) { return c == ' ' || c == '\n' || c == '\t' || c == '\r'; }

}  // namespace

std::string svgRootOpen() { return std::string("<svg xmlns=\"") + kSvgNs + "\" " + kSvgMarker; }

std::string stripXmlDeclaration(const std::string& svg) {
  if (svg.rfind("<?xml", 0) != 0) return svg;
  const size_t e = svg.find("?>");
  if (e == std::string::npos) return svg;
  size_t b = e + 2;
  while (b < svg.size() && isSpace(svg[b])) ++b;
  return svg.substr(b);
}

namespace {

// Text from s[i] to the next '<': only whitespace outside <text>/<tspan>; entities must
// be known ones. Advances i; returns the refusal ("" when fine).
std::string scanText(const std::string& s, size_t& i, const std::vector<std::string>& open, bool root_done) {
  const bool in_text = !open.empty() && (open.back() == "text" || open.back() == "tspan");
  for (; i < s.size() && s[i] != '<'; ++i) {
    if (s[i] == '&') {
      const size_t n = entityLength(s, i);
      if (n == 0) return "unknown entity";
      i += n - 1;
    } else if (s[i] == '>') {
      return "stray '>'";
    }
    if (!isSpace(s[i]) && (!in_text || root_done)) return "text outside <text>";
  }
  return "";
}

// The closing tag at s[i] ("</"): it must close the innermost open element.
std::string scanClosingTag(const std::string& s, size_t& i, std::vector<std::string>& open, bool& root_done) {
  size_t j = i + 2, b = j;
  while (j < s.size() && nameChar(s[j])) ++j;
  const std::string name = s.substr(b, j - b);
  while (j < s.size() && isSpace(s[j])) ++j;
  if (j >= s.size() || s[j] != '>') return "malformed closing tag";
  if (open.empty() || open.back() != name) return "unbalanced </" + name + ">";
  open.pop_back();
  if (open.empty()) root_done = true;
  i = j + 1;
  return "";
}

// The attributes of a tag from s[j] to its '>' or "/>": allowed names, once each,
// double-quoted plain values. Sets the animation's attributeName and self_closing.
std::string scanAttributes(const std::string& s, size_t& j, std::string& attr_name_value, bool& self_closing) {
  std::set<std::string> seen;
  for (;;) {
    const size_t before = j;
    while (j < s.size() && isSpace(s[j])) ++j;
    if (j >= s.size()) return "unterminated tag";
    if (s[j] == '>') { ++j; break; }
    if (s[j] == '/' && j + 1 < s.size() && s[j + 1] == '>') { j += 2; self_closing = true; break; }
    if (j == before) return "no space before an attribute";
    const size_t ab = j;
    while (j < s.size() && nameChar(s[j])) ++j;
    const std::string an = s.substr(ab, j - ab);
    if (!attributes().count(an)) return "attribute '" + an + "' not allowed";
    if (!seen.insert(an).second) return "attribute '" + an + "' twice";
    if (j + 1 >= s.size() || s[j] != '=' || s[j + 1] != '"') return "attribute '" + an + "' not double-quoted";
    const size_t vb = j + 2, ve = s.find('"', vb);
    if (ve == std::string::npos) return "unterminated attribute";
    const std::string v = s.substr(vb, ve - vb);
    if (an == "xmlns") {
      if (v != kSvgNs) return "foreign namespace";
    } else if (an == "data-biped") {
      if (v != "plot") return "bad marker";
    } else if (!plainValue(v)) {
      return "attribute '" + an + "' has a disallowed value";
    }
    if (an == "attributeName") attr_name_value = v;
    j = ve + 1;
  }
  return "";
}

// The opening tag at s[i]: an allowed element in an allowed place, with its attributes.
std::string scanOpeningTag(const std::string& s, size_t& i, std::vector<std::string>& open, bool& root_done) {
  size_t j = i + 1, b = j;
  while (j < s.size() && nameChar(s[j])) ++j;
  const std::string name = s.substr(b, j - b);
  if (!elements().count(name)) return "element <" + name + "> not allowed";
  if (open.empty() && name != "svg") return "root is not <svg>";
  if (!open.empty() && (open.back() == "text" || open.back() == "tspan") && name != "tspan")
    return "<" + name + "> inside text";
  if (open.size() > 64) return "nested too deep";
  std::string attr_name_value;  // attributeName of an animation
  bool self_closing = false;
  const std::string why = scanAttributes(s, j, attr_name_value, self_closing);
  if (!why.empty()) return why;
  if ((name == "animate" || name == "animateTransform") && !animatable().count(attr_name_value))
    return "animation of '" + attr_name_value + "' not allowed";
  if (!self_closing) open.push_back(name);
  else if (open.empty()) root_done = true;
  i = j;
  return "";
}

}  // namespace

std::string whyNotInline(const std::string& input) {
  const std::string s = stripXmlDeclaration(input);
  if (s.rfind(svgRootOpen(), 0) != 0) return "no biped marker";
  if (s.find('\0') != std::string::npos) return "NUL byte";
  std::vector<std::string> open;
  bool root_done = false;
  size_t i = 0;
  while (i < s.size()) {
    std::string why;
    if (s[i] != '<') {
      why = scanText(s, i, open, root_done);
    } else {
      if (root_done) return "content after the root element";
      if (i + 1 < s.size() && (s[i + 1] == '!' || s[i + 1] == '?')) return "comment, CDATA or declaration";
      const bool closing = i + 1 < s.size() && s[i + 1] == '/';
      why = closing ? scanClosingTag(s, i, open, root_done) : scanOpeningTag(s, i, open, root_done);
    }
    if (!why.empty()) return why;
  }
  if (!open.empty()) return "unclosed <" + open.back() + ">";
  if (!root_done) return "no root element";
  return "";
}

std::string base64(const std::string& bytes) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string o;
  o.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) | static_cast<unsigned char>(bytes[i + 2]);
    o += t[v >> 18 & 63];
    o += t[v >> 12 & 63];
    o += t[v >> 6 & 63];
    o += t[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    o += t[v >> 18 & 63];
    o += t[v >> 12 & 63];
    o += i + 1 < bytes.size() ? t[v >> 6 & 63] : '=';
    o += '=';
  }
  return o;
}

std::string svgAsImage(const std::string& svg, const std::string& alt) {
  return "<img alt=\"" + escapeXml(alt) + "\" src=\"data:image/svg+xml;base64," + base64(svg) + "\">";
}

}  // namespace biped::report
