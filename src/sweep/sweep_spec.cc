#include "biped/sweep/sweep_spec.h"

#include <yaml-cpp/yaml.h>

#include <sstream>

#include "biped/io/atomic_file.h"
#include "biped/io/csv.h"
#include "biped/core/error.h"
#include "io/yaml_fields.h"
#include "biped/model/model_yaml.h"

namespace biped::sweep {

namespace {
std::string scalarText(const YAML::Node& n) {
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}
}  // namespace

SweepSpec SweepSpec::parse(const std::string& text, const std::string& source) {
  io::FieldReader r(io::parseYaml(text, source), source);
  SweepSpec s;
  s.source = source;
  s.model_path = r.string("model");
  YAML::Node ms = r.raw("model_overrides");
  if (ms.IsDefined() && !ms.IsNull()) {
    if (!ms.IsMap()) r.fail("model_overrides", "expected a mapping of field: value");
    for (auto it = ms.begin(); it != ms.end(); ++it)
      s.model_overrides.push_back(it->first.Scalar() + "=" + scalarText(it->second));
  }
  s.config_path = r.string("config", "");
  for (auto& c : r.children("configs")) {
    ConfigCell cell;
    cell.name = c.string("name");
    for (char ch : cell.name)
      if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' || ch == '.'))
        c.fail("name", "use letters, digits, '-', '_' and '.' only (it names files)");
    YAML::Node set = c.raw("set");
    if (set.IsDefined() && !set.IsNull()) {
      if (!set.IsMap()) c.fail("set", "expected a mapping of config path: value");
      for (auto it = set.begin(); it != set.end(); ++it)
        cell.overrides.push_back(it->first.Scalar() + "=" + scalarText(it->second));
    }
    c.finish();
    for (auto& other : s.configs)
      if (other.name == cell.name) c.fail("name", "'" + cell.name + "' appears twice");
    s.configs.push_back(cell);
  }
  if (s.configs.empty()) r.fail("configs", "needs at least one configuration");
  YAML::Node seeds = r.raw("seeds");
  if (seeds.IsScalar()) {
    const long n = r.integer("seeds", std::nullopt, 1, 100000);
    for (long i = 1; i <= n; ++i) s.seeds.push_back(i);
  } else {
    for (double v : r.numbers("seeds")) {
      if (v != static_cast<long>(v) || v < 0) r.fail("seeds", "expected whole numbers >= 0");
      s.seeds.push_back(static_cast<long>(v));
    }
  }
  if (s.seeds.empty()) r.fail("seeds", "needs at least one seed");
  io::FieldReader e = r.child("evaluate", true);
  s.eval_episodes = e.integer("episodes", 200, 1, 1000000);
  s.eval_seed = e.integer("seed", 1000, 0);
  s.eval_plant = plantKindFrom(e.choice("plant", {"simbody", "analytic"}, "simbody"));
  s.eval_duration = e.positive("duration", 10.0);
  s.eval_masses = e.numbers("trunk_masses", std::vector<double>{});
  for (double m : s.eval_masses)
    if (!(m > 0)) e.fail("trunk_masses", "masses must be > 0 kg");
  e.finish();
  s.threads = static_cast<int>(r.integer("threads", 2, 1, 256));
  r.finish();
  // Resolve now, so a bad config or model fails before any work starts.
  cellModel(s);
  for (size_t i = 0; i < s.configs.size(); ++i) cellConfig(s, i * s.seeds.size());
  return s;
}

SweepSpec SweepSpec::load(const std::string& path) { return parse(io::readFile(path), path); }

std::string SweepSpec::toYaml() const {
  std::ostringstream o;
  auto quote = [](const std::string& v) {
    YAML::Emitter e;
    e << YAML::DoubleQuoted << v;
    return std::string(e.c_str());
  };
  o << "# resolved sweep (" << cellCount() << " cells: " << configs.size() << " configs x "
    << seeds.size() << " seeds), from " << source << "\n";
  o << "model: " << quote(model_path) << "\n";
  if (!model_overrides.empty()) {
    o << "model_overrides:\n";
    for (auto& m : model_overrides) {
      const size_t eq = m.find('=');
      o << "  " << m.substr(0, eq) << ": " << m.substr(eq + 1) << "\n";
    }
  }
  o << "config: " << quote(config_path) << "\n";
  o << "configs:\n";
  for (auto& c : configs) {
    o << "  - name: " << quote(c.name) << "\n    set: {";
    for (size_t i = 0; i < c.overrides.size(); ++i) {
      const size_t eq = c.overrides[i].find('=');
      o << (i ? ", " : "") << c.overrides[i].substr(0, eq) << ": " << c.overrides[i].substr(eq + 1);
    }
    o << "}\n";
  }
  o << "seeds: [";
  for (size_t i = 0; i < seeds.size(); ++i) o << (i ? ", " : "") << seeds[i];
  o << "]\nevaluate:\n  episodes: " << eval_episodes << "\n  seed: " << eval_seed
    << "\n  plant: " << plantKindName(eval_plant) << "\n  duration: " << io::formatDouble(eval_duration)
    << "\n  trunk_masses: [";
  for (size_t i = 0; i < eval_masses.size(); ++i) o << (i ? ", " : "") << io::formatDouble(eval_masses[i]);
  o << "]\nthreads: " << threads << "\n";
  return o.str();
}

BipedModel cellModel(const SweepSpec& s) { return loadModel(s.model_path, s.model_overrides); }

learn::TrainConfig cellConfig(const SweepSpec& s, size_t index) {
  if (index >= s.cellCount())
    throw InputError(s.source + ": cell index " + std::to_string(index) + " out of range [0, " +
                     std::to_string(s.cellCount()) + ")");
  const ConfigCell& c = s.configs[index / s.seeds.size()];
  learn::TrainConfig cfg = learn::loadTrainConfig(s.config_path, c.overrides);
  cfg.seed = s.seeds[index % s.seeds.size()];
  return cfg;
}

}  // namespace biped::sweep
