#include "report/html_text.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "biped/report/svg_plot.h"
#include "report/format.h"

namespace biped::report::html {

std::string esc(const std::string& s) { return escapeXml(s); }

bool looksNumeric(const std::string& s) {
  if (s.empty()) return false;
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

// A JSON value as one table cell; null and non-finite numbers are kMissing.
std::string jsonText(const io::Json& j) {
  switch (j.type()) {
    case io::Json::Type::kNull: return kMissing;
    case io::Json::Type::kBool: return j.boolean() ? "true" : "false";
    case io::Json::Type::kNumber: return std::isfinite(j.number()) ? general(j.number(), 6) : kMissing;
    case io::Json::Type::kString: return j.string();
    case io::Json::Type::kArray: {
      bool scalars = true;
      for (size_t i = 0; i < j.size(); ++i)
        if (j[i].isArray() || j[i].isObject()) scalars = false;
      if (!scalars) return "(" + std::to_string(j.size()) + " entries)";
      std::string s = "[";
      for (size_t i = 0; i < j.size(); ++i) s += (i ? ", " : "") + jsonText(j[i]);
      return s + "]";
    }
    case io::Json::Type::kObject: return "{...}";
  }
  return "";
}

void flatten(const io::Json& j, const std::string& prefix,
             std::vector<std::pair<std::string, std::string>>& out) {
  if (j.isObject()) {
    for (const auto& [k, v] : j.items()) flatten(v, prefix.empty() ? k : prefix + "." + k, out);
  } else {
    out.emplace_back(prefix, jsonText(j));
  }
}

namespace {

// `code` spans of an already escaped line.
std::string inlineCode(const std::string& escaped) {
  std::string o;
  bool open = false;
  for (char c : escaped) {
    if (c == '`') {
      o += open ? "</code>" : "<code>";
      open = !open;
    } else {
      o += c;
    }
  }
  if (open) o += "</code>";
  return o;
}

}  // namespace

// Markdown subset: '#' headings, '|' tables, '- ' lists, `code`, paragraphs of
// consecutive lines. Every piece of text is escaped; links and HTML stay text.
std::string markdownHtml(const std::string& text) {
  std::ostringstream o;
  std::istringstream in(text);
  std::string line, para;
  bool in_table = false, header = true, in_list = false;
  auto cellsOf = [](const std::string& l) {
    std::vector<std::string> cells;
    std::string t = l;
    if (!t.empty() && t.front() == '|') t.erase(0, 1);
    if (!t.empty() && t.back() == '|') t.pop_back();
    std::stringstream ss(t);
    std::string c;
    while (std::getline(ss, c, '|')) {
      const size_t a = c.find_first_not_of(' '), b = c.find_last_not_of(' ');
      cells.push_back(a == std::string::npos ? "" : c.substr(a, b - a + 1));
    }
    return cells;
  };
  auto flushPara = [&] {
    if (!para.empty()) o << "<p>" << inlineCode(esc(para)) << "</p>\n";
    para.clear();
  };
  auto closeBlocks = [&] {
    flushPara();
    if (in_table) { o << "</table>\n"; in_table = false; }
    if (in_list) { o << "</ul>\n"; in_list = false; }
  };
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const size_t first = line.find_first_not_of(' ');
    const std::string body = first == std::string::npos ? "" : line.substr(first);
    if (!body.empty() && body[0] == '|') {
      const auto cells = cellsOf(body);
      if (!in_table) { closeBlocks(); o << "<table>\n"; in_table = true; header = true; }
      if (std::all_of(cells.begin(), cells.end(), [](const std::string& c) {
            return !c.empty() && c.find_first_not_of("-: ") == std::string::npos;
          }))
        continue;
      o << "<tr>";
      for (auto& c : cells) {
        std::string cell = c;
        const bool bold = cell.size() > 4 && cell.rfind("**", 0) == 0 && cell.substr(cell.size() - 2) == "**";
        if (bold) cell = cell.substr(2, cell.size() - 4);
        o << (header ? "<th>" : looksNumeric(cell) || (!cell.empty() && std::isdigit(static_cast<unsigned char>(cell[0])))
                                    ? "<td class=\"n\">" : "<td>")
          << (bold ? "<b>" : "") << inlineCode(esc(cell)) << (bold ? "</b>" : "")
          << (header ? "</th>" : "</td>");
      }
      o << "</tr>\n";
      header = false;
      continue;
    }
    if (body.rfind("- ", 0) == 0) {
      if (!in_list) { closeBlocks(); o << "<ul>\n"; in_list = true; }
      o << "<li>" << inlineCode(esc(body.substr(2))) << "</li>\n";
      continue;
    }
    if (body.empty()) { closeBlocks(); continue; }
    size_t h = 0;
    while (h < body.size() && body[h] == '#') ++h;
    if (h > 0) {
      closeBlocks();
      o << "<h4>" << esc(body.substr(std::min(body.size(), h + 1))) << "</h4>\n";
      continue;
    }
    if (in_table || in_list) closeBlocks();
    para += (para.empty() ? "" : " ") + body;
  }
  closeBlocks();
  return o.str();
}

// A relative path as an href: every byte outside [A-Za-z0-9._~/-] percent-encoded, so no
// file name can become a URL scheme (javascript:) or break out of the attribute.
std::string hrefOf(const std::string& rel) {
  static const char* hex = "0123456789ABCDEF";
  std::string o;
  for (unsigned char c : rel) {
    if (std::isalnum(c) || c == '.' || c == '_' || c == '~' || c == '/' || c == '-') {
      o += static_cast<char>(c);
    } else {
      o += '%';
      o += hex[c >> 4];
      o += hex[c & 15];
    }
  }
  return o;
}

}  // namespace biped::report::html
