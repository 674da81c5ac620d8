#pragma once
// Text for the HTML report (html_report.cc): table cells from JSON, the Markdown subset
// the outputs' README files use, hrefs. Every piece of text comes out escaped.
#include <string>
#include <utility>
#include <vector>

#include "biped/io/json.h"

namespace biped::report::html {

std::string esc(const std::string& s);
// A cell that reads as a number (right-aligned in tables).
bool looksNumeric(const std::string& s);
// A JSON value as one table cell; null and non-finite numbers are kMissing.
std::string jsonText(const io::Json& j);
// An object's leaves as (dotted path, cell text) rows.
void flatten(const io::Json& j, const std::string& prefix, std::vector<std::pair<std::string, std::string>>& out);
// Markdown subset: '#' headings, '|' tables, '- ' lists, `code`, paragraphs of
// consecutive lines. Every piece of text is escaped; links and HTML stay text.
std::string markdownHtml(const std::string& text);
// A relative path as an href: every byte outside [A-Za-z0-9._~/-] percent-encoded, so no
// file name can become a URL scheme (javascript:) or break out of the attribute.
std::string hrefOf(const std::string& rel);

}  // namespace biped::report::html
