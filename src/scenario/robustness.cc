#include "biped/scenario/robustness.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "biped/io/atomic_file.h"
#include "biped/io/csv.h"
#include "biped/io/error.h"
#include "biped/io/random.h"
#include "io/yaml_fields.h"
#include "biped/report/plots.h"
#include "biped/report/svg_plot.h"

namespace biped::scenario {

namespace {

struct CategoryInfo {
  const char* name;
  const char* title;
  const char* unit;
};
const CategoryInfo kCategories[] = {
    {"model", "model inaccuracy (parameter scale)", "x nominal"},
    {"velocity_noise", "velocity noise (sigma on omega1, omega2)", "rad/s"},
    {"torque_noise", "torque noise (sigma on the applied torque)", "N m"},
    {"torque_response", "torque response (first-order lag time constant)", "s"},
    {"time_delay", "time delay (command to torque)", "s"},
    {"perturbation", "perturbations (one body push, impulse)", "N s"},
};

double level(double max, int i, int levels) { return levels > 1 ? max * i / (levels - 1) : max; }

// The nominal model with one parameter scaled; false if the parameter is 0 (nothing
// to scale).
bool scaledModel(const BipedModel& nominal, const std::string& p, double s, BipedModel& out) {
  out = nominal;
  if (p == "shank.length") {
    if (nominal.shank.length == 0) return false;
    out.shank.length *= s;
    out.shank.com *= s;
    return true;
  }
  if (p == "trunk.com") {
    if (nominal.trunk.com == 0) return false;
    out.trunk.com *= s;
    out.trunk.length *= s;
    return true;
  }
  if (p == "trunk.mass") {
    out.trunk.mass *= s;
    out.phase.trunk_mass_double_support *= s;
    out.phase.trunk_mass_single_support *= s;
    return true;
  }
  double* v = findField(out, p);
  if (!v) throw InputError("robustness: no model parameter '" + p + "'");
  if (*v == 0) return false;
  *v *= s;
  return true;
}

struct Job {
  Trial trial;
  ScenarioSpec spec;
  BipedModel plant;
  uint64_t seed;
};

}  // namespace

const std::vector<std::string>& robustnessCategories() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (auto& c : kCategories) v.push_back(c.name);
    return v;
  }();
  return names;
}

RobustnessConfig robustnessConfigFromYaml(const std::string& text, const std::string& source,
                                          const std::vector<std::string>& sets) {
  io::FieldReader r(io::parseYaml(text, source, sets), source);
  RobustnessConfig c;
  c.levels = static_cast<int>(r.integer("levels", c.levels, 2, 1000));
  c.seed = static_cast<uint64_t>(r.integer("seed", 1, 0));
  io::FieldReader m = r.child("model", true);
  c.model_range = m.number("range", c.model_range, 0.0, 0.95);
  if (m.has("parameters")) {
    c.model_parameters.clear();
    YAML::Node list = m.raw("parameters");
    if (!list.IsSequence()) m.fail("parameters", "expected a list of model field paths");
    BipedModel probe;
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string p = list[i].IsScalar() ? list[i].Scalar() : "";
      if (p != "trunk.mass" && !findField(probe, p))
        m.fail("parameters", "element " + std::to_string(i) + ": no model field '" + p + "'");
      c.model_parameters.push_back(p);
    }
  } else {
    m.raw("parameters");
  }
  m.finish();
  c.velocity_noise_max = r.child("velocity_noise", true).number("max", c.velocity_noise_max, 0.0);
  c.torque_noise_max = r.child("torque_noise", true).number("max", c.torque_noise_max, 0.0);
  c.lag_max = r.child("torque_response", true).number("max_lag", c.lag_max, 0.0);
  c.delay_max = r.child("time_delay", true).number("max", c.delay_max, 0.0);
  io::FieldReader p = r.child("perturbation", true);
  c.push_impulse_max = p.number("max_impulse", c.push_impulse_max, 0.0);
  c.push_duration = p.positive("duration", c.push_duration);
  c.push_window_start = p.number("window_start", c.push_window_start, 0.0);
  c.push_window_end = p.number("window_end", c.push_window_end, c.push_window_start);
  p.finish();
  r.finish();
  return c;
}

RobustnessConfig loadRobustnessConfig(const std::string& path, const std::vector<std::string>& sets) {
  if (path.empty()) return robustnessConfigFromYaml("{}", "(built-in defaults)", sets);
  return robustnessConfigFromYaml(io::readFile(path), path, sets);
}

std::string robustnessConfigYaml(const RobustnessConfig& c) {
  using io::formatDouble;
  std::ostringstream o;
  o << "levels: " << c.levels << "\nseed: " << c.seed << "\nmodel:\n  range: " << formatDouble(c.model_range)
    << "   # +- share\n  parameters: [";
  for (size_t i = 0; i < c.model_parameters.size(); ++i) o << (i ? ", " : "") << c.model_parameters[i];
  o << "]\nvelocity_noise: {max: " << formatDouble(c.velocity_noise_max) << "}   # rad/s\n"
    << "torque_noise: {max: " << formatDouble(c.torque_noise_max) << "}   # N m\n"
    << "torque_response: {max_lag: " << formatDouble(c.lag_max) << "}   # s\n"
    << "time_delay: {max: " << formatDouble(c.delay_max) << "}   # s\n"
    << "perturbation: {max_impulse: " << formatDouble(c.push_impulse_max)
    << ", duration: " << formatDouble(c.push_duration) << ", window_start: " << formatDouble(c.push_window_start)
    << ", window_end: " << formatDouble(c.push_window_end) << "}   # N s, s\n";
  return o.str();
}

RobustnessResult runRobustness(const ScenarioSpec& base, const BipedModel& model,
                               const Controller& prototype, const std::string& controller_name,
                               const RobustnessConfig& c, int threads, const RunOptions& options) {
  RobustnessResult res;
  res.controller = controller_name;
  std::vector<Job> jobs;
  const int L = c.levels;
  auto add = [&](const std::string& cat, const std::string& param, int i, double value,
                 const std::string& unit, ScenarioSpec spec, const BipedModel& plant) {
    Job j{Trial{cat, param, i, value, unit, false, 0.0}, std::move(spec), plant,
          runSeed(c.seed, jobs.size())};
    jobs.push_back(std::move(j));
  };
  for (const auto& p : c.model_parameters) {
    BipedModel probe;
    if (!scaledModel(model, p, 1.0, probe)) {
      res.skipped_parameters.push_back(p);
      continue;
    }
    for (int i = 0; i < L; ++i) {
      const double s = 1.0 - c.model_range + (L > 1 ? 2.0 * c.model_range * i / (L - 1) : 0.0);
      BipedModel m;
      scaledModel(model, p, s, m);
      add("model", p, i, s, "x nominal", base, m);
    }
  }
  for (int i = 0; i < L; ++i) {
    ScenarioSpec s = base;
    const double v = level(c.velocity_noise_max, i, L);
    s.sensor_noise.sigma[2] = s.sensor_noise.sigma[3] = v;
    add("velocity_noise", "omega1, omega2", i, v, "rad/s", s, model);
  }
  for (int i = 0; i < L; ++i) {
    ScenarioSpec s = base;
    s.actuation.torque_noise = level(c.torque_noise_max, i, L);
    add("torque_noise", "tau", i, s.actuation.torque_noise, "N m", s, model);
  }
  for (int i = 0; i < L; ++i) {
    ScenarioSpec s = base;
    s.actuation.lag = level(c.lag_max, i, L);
    add("torque_response", "lag", i, s.actuation.lag, "s", s, model);
  }
  for (int i = 0; i < L; ++i) {
    ScenarioSpec s = base;
    s.actuation.delay = base.actuation.delay + level(c.delay_max, i, L);
    add("time_delay", "delay", i, level(c.delay_max, i, L), "s", s, model);
  }
  for (int i = 0; i < L; ++i) {
    ScenarioSpec s = base;
    const double J = level(c.push_impulse_max, i, L);
    // Time and direction of the push from the trial's own seed.
    Rng rng(runSeed(c.seed ^ 0x5055534855ull, static_cast<uint64_t>(i)));
    Push p;
    p.time = c.push_window_start + rng.uniform() * (c.push_window_end - c.push_window_start);
    p.duration = c.push_duration;
    p.force = (rng.uniform() < 0.5 ? -1.0 : 1.0) * J / c.push_duration;
    p.where = "robustness perturbation";
    if (p.time < s.duration) s.pushes.push_back(p);
    add("perturbation", "body push", i, J, "N s", s, model);
  }

  parallelRuns(static_cast<int>(jobs.size()), threads, prototype, [&](int k, Controller& ctl) {
    Job& j = jobs[k];
    RunResult r = runScenario(j.spec, model, j.plant, ctl, j.seed, false, options);
    j.trial.survived = r.metrics.survived;
    j.trial.balance_time = r.metrics.balance_time;
  });
  for (auto& cat : robustnessCategories()) {
    CategoryScore s{cat, 0, 0};
    for (auto& j : jobs)
      if (j.trial.category == cat) {
        ++s.trials;
        s.successes += j.trial.survived;
      }
    res.scores.push_back(s);
  }
  for (auto& j : jobs) res.trials.push_back(j.trial);
  return res;
}

std::string robustnessMarkdown(const std::vector<RobustnessResult>& results, const RobustnessConfig& c) {
  std::ostringstream o;
  o << "| category | levels |";
  for (auto& r : results) o << " " << r.controller << " |";
  o << "\n|---|---|";
  for (size_t i = 0; i < results.size(); ++i) o << "---|";
  o << "\n";
  char b[64];
  for (size_t k = 0; k < robustnessCategories().size(); ++k) {
    const CategoryInfo& info = kCategories[k];
    std::string range;
    if (k == 0) std::snprintf(b, sizeof b, "x%.2f..%.2f", 1 - c.model_range, 1 + c.model_range);
    else {
      const double mx = k == 1 ? c.velocity_noise_max : k == 2 ? c.torque_noise_max : k == 3 ? c.lag_max
                        : k == 4 ? c.delay_max : c.push_impulse_max;
      std::snprintf(b, sizeof b, "0..%g %s", mx, info.unit);
    }
    range = b;
    o << "| " << info.name << " | " << range << " |";
    for (auto& r : results) {
      const auto& s = r.scores[k];
      std::snprintf(b, sizeof b, " %.3f (%d/%d) |", s.score(), s.successes, s.trials);
      o << b;
    }
    o << "\n";
  }
  o << "| **mean** | |";
  for (auto& r : results) {
    double m = 0;
    for (auto& s : r.scores) m += s.score();
    std::snprintf(b, sizeof b, " **%.3f** |", m / std::max<size_t>(1, r.scores.size()));
    o << b;
  }
  o << "\n";
  return o.str();
}

void writeRobustness(const std::string& dir, const std::vector<RobustnessResult>& results,
                     const RobustnessConfig& c, const std::string& base_scenario) {
  io::ensureDirectory(dir);
  // Scores, long format: one row per category and controller.
  std::ostringstream csv;
  csv << "category,controller,successes,trials,score\n";
  for (auto& r : results)
    for (auto& s : r.scores)
      csv << io::csvText(s.category) << "," << io::csvText(r.controller) << "," << s.successes << "," << s.trials << ","
          << io::formatDouble(s.score()) << "\n";
  io::writeFileAtomic(io::joinPath(dir, "robustness.csv"), csv.str());

  std::ostringstream lv;
  lv << "controller,category,parameter,level,value,unit,survived,balance_time\n";
  for (auto& r : results)
    for (auto& t : r.trials)
      lv << io::csvText(r.controller) << "," << io::csvText(t.category) << ","
         << io::csvText(t.parameter) << "," << t.level << "," << io::formatDouble(t.value) << ","
         << io::csvText(t.unit) << "," << (t.survived ? 1 : 0) << ","
         << io::formatDouble(t.balance_time) << "\n";
  io::writeFileAtomic(io::joinPath(dir, "robustness_levels.csv"), lv.str());

  std::string md = "# Robustness benchmark\n\nBase scenario " + base_scenario + "; " +
                   std::to_string(c.levels) +
                   " levels per category (model: per parameter); score = share of runs that stayed "
                   "inside the failure bounds.\n\n" +
                   robustnessMarkdown(results, c);
  for (auto& r : results)
    if (!r.skipped_parameters.empty()) {
      md += "\n" + r.controller + ": model parameters that are 0 in the model and were not varied: ";
      for (size_t i = 0; i < r.skipped_parameters.size(); ++i)
        md += (i ? ", " : "") + r.skipped_parameters[i];
      md += "\n";
      break;
    }
  io::writeFileAtomic(io::joinPath(dir, "robustness.md"), md);

  io::Json j = io::Json::object();
  j.set("base_scenario", base_scenario);
  j.set("levels", c.levels);
  io::Json ctls = io::Json::object();
  for (auto& r : results) {
    io::Json s = io::Json::object();
    double mean = 0;
    for (auto& sc : r.scores) {
      s.set(sc.category, sc.score());
      mean += sc.score();
    }
    s.set("mean", mean / std::max<size_t>(1, r.scores.size()));
    ctls.set(r.controller, s);
  }
  j.set("scores", ctls);
  io::writeFileAtomic(io::joinPath(dir, "robustness.json"), j.dump(2) + "\n");

  // Pictures: score bars, and survival share per level for each category.
  std::vector<std::string> cats;
  for (auto& k : kCategories) cats.push_back(k.name);
  std::vector<report::BarSeries> bars;
  for (auto& r : results) {
    report::BarSeries b;
    b.label = r.controller;
    for (auto& s : r.scores) b.values.push_back(s.score());
    bars.push_back(b);
  }
  io::writeFileAtomic(io::joinPath(dir, "robustness.svg"),
                      report::barChartSvg("Robustness score per category (share of successful runs)", cats,
                                          bars, "score [share of runs]", 1.0));
  std::vector<report::SvgPlot> panels;
  for (size_t k = 0; k < robustnessCategories().size(); ++k) {
    const CategoryInfo& info = kCategories[k];
    report::SvgPlot p(info.title, std::string("level [") + info.unit + "]", "share survived");
    p.size(720, 230).yRange(-0.05, 1.05);
    for (auto& r : results) {
      std::map<int, std::pair<double, int>> by_level;  // level → (sum survived, count)
      std::map<int, double> value;
      for (auto& t : r.trials)
        if (t.category == info.name) {
          by_level[t.level].first += t.survived;
          by_level[t.level].second += 1;
          value[t.level] = t.value;
        }
      report::Series s;
      s.label = r.controller;
      for (auto& [lvl, sc] : by_level) {
        s.x.push_back(value[lvl]);
        s.y.push_back(sc.first / sc.second);
      }
      // Line and dots at the measured levels, in the controller's own colour.
      static const char* colors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e"};
      s.color = colors[(&r - results.data()) % 4];
      report::Series dots = s;
      dots.label.clear();
      dots.markers = true;
      dots.width = 2.0;
      p.add(s).add(dots);
    }
    panels.push_back(p);
  }
  report::writeStack(io::joinPath(dir, "robustness_levels.svg"), panels,
                     "Survival per disturbance level (model: share of parameters)");
}

}  // namespace biped::scenario
