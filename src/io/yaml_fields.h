#pragma once
// Schema-checked reading of YAML documents. Every reader of a YAML file (model,
// training config, scenario, column map, sweep) goes through FieldReader, so all of
// them report errors the same way: "file:line: key 'a.b': expected ..., got ...",
// and all refuse unknown keys with the nearest known key as a suggestion.
#include <yaml-cpp/yaml.h>

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace biped::io {

// Loads `path` and applies `overrides` ("dotted.path=value", as given to --set).
// Throws InputError naming the file (and line) on unreadable or malformed YAML, or on
// a malformed override.
YAML::Node loadYaml(const std::string& path, const std::vector<std::string>& overrides = {});
YAML::Node parseYaml(const std::string& text, const std::string& source,
                     const std::vector<std::string>& overrides = {});

// Sets one dotted path in `root` to the YAML scalar `value`, creating maps as needed.
void applyOverride(YAML::Node& root, const std::string& assignment, const std::string& source);

// Reads the keys of one YAML mapping and remembers which were read; finish() then
// refuses the rest. Children share the file name and extend the dotted prefix.
class FieldReader {
 public:
  FieldReader(const YAML::Node& node, std::string source, std::string prefix = "");

  bool has(const std::string& key) const;
  // A number; `fallback` when absent (required when nullopt). Bounds are inclusive.
  double number(const std::string& key, std::optional<double> fallback = std::nullopt,
                double lo = -std::numeric_limits<double>::infinity(),
                double hi = std::numeric_limits<double>::infinity());
  // A number that must be > 0.
  double positive(const std::string& key, std::optional<double> fallback = std::nullopt);
  long integer(const std::string& key, std::optional<long> fallback = std::nullopt,
               long lo = std::numeric_limits<long>::min(),
               long hi = std::numeric_limits<long>::max());
  bool boolean(const std::string& key, std::optional<bool> fallback = std::nullopt);
  std::string string(const std::string& key, std::optional<std::string> fallback = std::nullopt);
  // One of `choices`; the error lists them.
  std::string choice(const std::string& key, const std::vector<std::string>& choices,
                     std::optional<std::string> fallback = std::nullopt);
  std::vector<double> numbers(const std::string& key,
                              std::optional<std::vector<double>> fallback = std::nullopt);
  // A nested mapping (required unless `optional`; an absent optional map reads as empty).
  FieldReader child(const std::string& key, bool optional = false);
  // A list of mappings.
  std::vector<FieldReader> children(const std::string& key, bool optional = false);
  // The raw node, marked as read.
  YAML::Node raw(const std::string& key);

  // Throws on the first key that was never read, suggesting the nearest known one.
  void finish() const;

  // "file:line: key 'prefix.key'" for messages about a value read here.
  std::string where(const std::string& key) const;
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  const std::string& source() const { return source_; }
  std::string path(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

 private:
  YAML::Node node(const std::string& key) const;
  YAML::Node node_;
  std::string source_;
  std::string prefix_;
  mutable std::vector<std::string> used_;
  std::vector<std::string> known_;  // keys asked for, even if absent (for suggestions)
};

// Edit distance, for "did you mean" suggestions.
size_t editDistance(const std::string& a, const std::string& b);

// `text` as YAML comment lines, "# " before each of its lines (empty text: nothing).
std::string yamlComment(const std::string& text);

}  // namespace biped::io
