#pragma once
// Which SVG the HTML report may inline as markup. The report is a file people mail, so
// an SVG found in a directory must never bring a script into it: only the project's own
// plots (root element carrying kSvgMarker, written by svg_plot.cc) that also pass a strict
// whitelist check are inlined; everything else is embedded as an <img> with a data: URI,
// where a browser runs no script and loads nothing. A faked marker on a hostile file
// therefore fails the whitelist and still ends up as an image.
#include <string>

namespace biped::report {

// The attribute the project's SVG writer puts on every root <svg> element, right after
// the namespace: `<svg xmlns="http://www.w3.org/2000/svg" data-biped="plot" ...`.
inline constexpr const char* kSvgMarker = "data-biped=\"plot\"";

// The opening of every SVG document this project draws (namespace, then the marker).
std::string svgRootOpen();

// Why `svg` may not be inlined, or "" when it may: it starts with svgRootOpen() (after an
// optional XML declaration) and contains only whitelisted elements and attributes, every
// attribute double-quoted with plain values, local url(#id) references, text only in
// <text>/<tspan>, known entities, balanced tags, nothing after the root.
std::string whyNotInline(const std::string& svg);

// `svg` without a leading XML declaration.
std::string stripXmlDeclaration(const std::string& svg);

// An <img> that shows `svg` from a base64 data: URI (scripts in it never run).
std::string svgAsImage(const std::string& svg, const std::string& alt);

// RFC 4648 base64 of `bytes`.
std::string base64(const std::string& bytes);

}  // namespace biped::report
