#include "io/yaml_fields.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "biped/io/atomic_file.h"
#include "biped/io/csv.h"
#include "biped/core/error.h"

namespace biped::io {

namespace {
// Nodes set by --set carry marks of their own one-line document; messages about them
// say "(from an override)" instead of a line of the file.
thread_local std::vector<YAML::Node> t_override_nodes;
bool fromOverride(const YAML::Node& n) {
  for (const auto& o : t_override_nodes)
    if (o.is(n)) return true;
  return false;
}
std::string lineOf(const YAML::Mark& m) {
  if (m.line < 0) return "";
  return ":" + std::to_string(m.line + 1);
}
std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "?";
}
}  // namespace

YAML::Node parseYaml(const std::string& text, const std::string& source,
                     const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(source + lineOf(e.mark) + ": malformed YAML: " + e.msg);
  }
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw InputError(source + ": expected a YAML mapping at the top level");
  t_override_nodes.clear();
  for (const auto& o : overrides) applyOverride(root, o, source);
  return root;
}

YAML::Node loadYaml(const std::string& path, const std::vector<std::string>& overrides) {
  return parseYaml(readFile(path), path, overrides);
}

void applyOverride(YAML::Node& root, const std::string& assignment, const std::string& source) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("override '" + assignment + "': expected PATH=VALUE");
  const std::string path = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  std::vector<std::string> keys;
  std::stringstream ss(path);
  std::string k;
  while (std::getline(ss, k, '.')) {
    if (k.empty()) throw InputError("override '" + assignment + "': empty key in path");
    keys.push_back(k);
  }
  YAML::Node parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw InputError("override " + path + ": value '" + value + "' is not valid YAML");
  }
  // yaml-cpp nodes are handles: walk with fresh handles, never by reassigning one.
  std::vector<YAML::Node> chain{root};
  for (size_t i = 0; i + 1 < keys.size(); ++i) {
    YAML::Node next = chain.back()[keys[i]];
    if (next.IsDefined() && !next.IsNull() && !next.IsMap())
      throw InputError(source + ": override " + path + ": '" + keys[i] + "' is not a mapping");
    if (!next.IsDefined() || next.IsNull()) {
      chain.back()[keys[i]] = YAML::Node(YAML::NodeType::Map);
      next = chain.back()[keys[i]];
    }
    chain.push_back(next);
  }
  chain.back()[keys.back()] = parsed;
  t_override_nodes.push_back(chain.back()[keys.back()]);
}

FieldReader::FieldReader(const YAML::Node& node, std::string source, std::string prefix)
    : node_(node), source_(std::move(source)), prefix_(std::move(prefix)) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) {
    throw InputError(source_ + lineOf(node_.Mark()) + ": key '" + prefix_ +
                     "': expected a mapping, got " + describe(node_));
  }
}

YAML::Node FieldReader::node(const std::string& key) const {
  if (!node_.IsDefined() || node_.IsNull()) return YAML::Node();
  for (auto it = node_.begin(); it != node_.end(); ++it)
    if (it->first.Scalar() == key) return it->second;
  return YAML::Node();
}

bool FieldReader::has(const std::string& key) const {
  YAML::Node n = node(key);
  return n.IsDefined() && !n.IsNull();
}

std::string FieldReader::where(const std::string& key) const {
  YAML::Node n = node(key);
  if (n.IsDefined() && fromOverride(n)) return source_ + ": key '" + path(key) + "' (from an override)";
  std::string line = n.IsDefined() ? lineOf(n.Mark()) : lineOf(node_.Mark());
  return source_ + line + ": key '" + path(key) + "'";
}

void FieldReader::fail(const std::string& key, const std::string& what) const {
  throw InputError(where(key) + ": " + what);
}

double FieldReader::number(const std::string& key, std::optional<double> fallback, double lo,
                           double hi) {
  known_.push_back(key);
  used_.push_back(key);
  YAML::Node n = node(key);
  if (!n.IsDefined() || n.IsNull()) {
    if (!fallback) fail(key, "missing (a number is required)");
    return *fallback;
  }
  if (!n.IsScalar()) fail(key, "expected a number, got " + describe(n));
  const std::string& s = n.Scalar();
  if (s == ".nan" || s == ".NaN" || s == ".NAN" || s == ".inf" || s == "-.inf" || s == "+.inf" ||
      s == ".Inf" || s == "-.Inf")
    fail(key, "expected a finite number, got '" + s + "'");
  char* end = nullptr;
  double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size()) fail(key, "expected a number, got '" + s + "'");
  if (!std::isfinite(v)) fail(key, "expected a finite number, got '" + s + "'");
  if (v < lo || v > hi) {
    std::string range = "[" + formatDouble(lo) + ", " + formatDouble(hi) + "]";
    fail(key, "value " + s + " is out of range " + range);
  }
  return v;
}

double FieldReader::positive(const std::string& key, std::optional<double> fallback) {
  double v = number(key, fallback);
  if (!(v > 0)) fail(key, "expected a positive number, got " + formatDouble(v));
  return v;
}

long FieldReader::integer(const std::string& key, std::optional<long> fallback, long lo, long hi) {
  double v = number(key, fallback ? std::optional<double>(static_cast<double>(*fallback))
                                  : std::nullopt);
  if (v != std::floor(v)) fail(key, "expected a whole number, got " + formatDouble(v));
  long i = static_cast<long>(v);
  if (i < lo || i > hi)
    fail(key, "value " + std::to_string(i) + " is out of range [" + std::to_string(lo) + ", " +
                  std::to_string(hi) + "]");
  return i;
}

bool FieldReader::boolean(const std::string& key, std::optional<bool> fallback) {
  known_.push_back(key);
  used_.push_back(key);
  YAML::Node n = node(key);
  if (!n.IsDefined() || n.IsNull()) {
    if (!fallback) fail(key, "missing (true or false is required)");
    return *fallback;
  }
  const std::string s = n.IsScalar() ? n.Scalar() : "";
  if (s == "true" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "no" || s == "off") return false;
  fail(key, "expected true or false, got " + describe(n));
}

std::string FieldReader::string(const std::string& key, std::optional<std::string> fallback) {
  known_.push_back(key);
  used_.push_back(key);
  YAML::Node n = node(key);
  if (!n.IsDefined() || n.IsNull()) {
    if (!fallback) fail(key, "missing (a string is required)");
    return *fallback;
  }
  if (!n.IsScalar()) fail(key, "expected a string, got " + describe(n));
  return n.Scalar();
}

std::string FieldReader::choice(const std::string& key, const std::vector<std::string>& choices,
                                std::optional<std::string> fallback) {
  std::string v = string(key, fallback);
  if (std::find(choices.begin(), choices.end(), v) != choices.end()) return v;
  std::string list;
  for (auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  fail(key, "expected one of {" + list + "}, got '" + v + "'");
}

std::vector<double> FieldReader::numbers(const std::string& key,
                                         std::optional<std::vector<double>> fallback) {
  known_.push_back(key);
  used_.push_back(key);
  YAML::Node n = node(key);
  if (!n.IsDefined() || n.IsNull()) {
    if (!fallback) fail(key, "missing (a list of numbers is required)");
    return *fallback;
  }
  if (!n.IsSequence()) fail(key, "expected a list of numbers, got " + describe(n));
  std::vector<double> out;
  for (size_t i = 0; i < n.size(); ++i) {
    const YAML::Node e = n[i];
    const std::string s = e.IsScalar() ? e.Scalar() : "";
    char* end = nullptr;
    double v = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v))
      fail(key, "element " + std::to_string(i) + ": expected a finite number, got " + describe(e));
    out.push_back(v);
  }
  return out;
}

FieldReader FieldReader::child(const std::string& key, bool optional) {
  known_.push_back(key);
  used_.push_back(key);
  YAML::Node n = node(key);
  if ((!n.IsDefined() || n.IsNull()) && !optional) fail(key, "missing (a mapping is required)");
  if (n.IsDefined() && !n.IsNull() && !n.IsMap()) fail(key, "expected a mapping, got " + describe(n));
  return FieldReader(n, source_, path(key));
}

std::vector<FieldReader> FieldReader::children(const std::string& key, bool optional) {
  known_.push_back(key);
  used_.push_back(key);
  YAML::Node n = node(key);
  std::vector<FieldReader> out;
  if (!n.IsDefined() || n.IsNull()) {
    if (!optional) fail(key, "missing (a list is required)");
    return out;
  }
  if (!n.IsSequence()) fail(key, "expected a list, got " + describe(n));
  for (size_t i = 0; i < n.size(); ++i)
    out.emplace_back(n[i], source_, path(key) + "[" + std::to_string(i) + "]");
  return out;
}

YAML::Node FieldReader::raw(const std::string& key) {
  known_.push_back(key);
  used_.push_back(key);
  return node(key);
}

void FieldReader::finish() const {
  if (!node_.IsDefined() || node_.IsNull()) return;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (std::find(used_.begin(), used_.end(), key) != used_.end()) continue;
    std::string best;
    size_t bestd = 1000;
    for (auto& k : known_) {
      size_t d = editDistance(key, k);
      if (d < bestd) { bestd = d; best = k; }
    }
    std::string msg = source_ + lineOf(it->first.Mark()) + ": unknown key '" + path(key) + "'";
    if (!best.empty() && bestd <= std::max<size_t>(2, key.size() / 3))
      msg += " (did you mean '" + path(best) + "'?)";
    throw InputError(msg);
  }
}

size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string yamlComment(const std::string& text) {
  std::string out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) out += "# " + line + "\n";
  return out;
}

}  // namespace biped::io
