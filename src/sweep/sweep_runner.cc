#include "biped/sweep/sweep_runner.h"

#include <cmath>
#include <cstdio>
#include <mutex>

#include "biped/io/atomic_file.h"
#include "biped/io/csv.h"
#include "biped/io/format.h"
#include "biped/core/error.h"
#include "core/parallel.h"
#include "biped/learn/evaluator.h"
#include "biped/learn/q_policy.h"
#include "biped/learn/trainer.h"

namespace biped::sweep {

std::string cellPath(const std::string& dir, size_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "cell_%04zu.json", index);
  return io::joinPath(io::joinPath(dir, "cells"), name);
}

void writeSpec(const SweepSpec& spec, const std::string& dir) {
  io::ensureDirectory(io::joinPath(dir, "cells"));
  io::writeFileAtomic(io::joinPath(dir, "sweep.yaml"), spec.toYaml());
}

io::Json runCell(const SweepSpec& spec, size_t index) {
  const BipedModel model = cellModel(spec);
  const learn::TrainConfig cfg = cellConfig(spec, index);
  learn::Trainer trainer(cfg, model);
  trainer.run(cfg.episodes);
  auto table = std::make_shared<const learn::QTable>(trainer.policy().table);

  io::Json out = io::Json::object();
  out.set("index", static_cast<long>(index));
  out.set("config", spec.configs[index / spec.seeds.size()].name);
  out.set("seed", cfg.seed);
  out.set("episodes", cfg.episodes);
  out.set("env_steps", trainer.envSteps());
  out.set("longest_training_episode_steps", trainer.longestEpisode());
  io::Json evals = io::Json::array();
  std::vector<double> masses = spec.eval_masses;
  if (masses.empty()) masses.push_back(0.0);
  for (double mass : masses) {
    learn::EvalSpec es;
    es.episodes = spec.eval_episodes;
    es.seed = static_cast<uint64_t>(spec.eval_seed);
    es.duration = spec.eval_duration;
    es.dt = trainer.dt();
    es.plant = spec.eval_plant;
    es.trunk_mass = mass;
    es.bounds = cfg.failure;
    es.threads = 1;
    const learn::EvalResult r = learn::evaluateController(
        model, learn::QPolicyController(table), es);
    io::Json e = io::Json::object();
    e.set("trunk_mass", mass > 0 ? io::Json(mass) : io::Json());
    e.set("success_rate", r.success_rate);
    e.set("mean_balance_time", r.mean_balance_time);
    e.set("amplitude_theta1", r.amplitude_theta1);
    e.set("amplitude_theta2", r.amplitude_theta2);
    e.set("longest_episode_steps", r.longest_steps);
    evals.push(e);
  }
  out.set("evaluations", evals);
  return out;
}

size_t runAll(const SweepSpec& spec, const std::string& dir, int threads, const CellDone& on_cell) {
  writeSpec(spec, dir);
  std::vector<size_t> todo;
  for (size_t i = 0; i < spec.cellCount(); ++i) {
    FILE* f = std::fopen(cellPath(dir, i).c_str(), "r");
    if (f) std::fclose(f);
    else todo.push_back(i);
  }
  std::mutex mu;
  size_t done = 0;
  core::parallelFor(
      static_cast<long>(todo.size()), threads, [] { return 0; },
      [&](long k, int&) {
        const size_t index = todo[static_cast<size_t>(k)];
        const io::Json r = runCell(spec, index);
        io::writeFileAtomic(cellPath(dir, index), r.dump());
        std::lock_guard<std::mutex> lock(mu);
        ++done;
        if (on_cell) on_cell(done, todo.size(), index, r);
      });
  return todo.size();
}

namespace {
struct Stat {
  std::vector<double> v;
  double mean() const {
    double s = 0;
    int n = 0;
    for (double x : v)
      if (std::isfinite(x)) s += x, ++n;
    return n ? s / n : NAN;
  }
  double spread() const {  // sample standard deviation; 0 for one value
    const double m = mean();
    double s = 0;
    int n = 0;
    for (double x : v)
      if (std::isfinite(x)) s += (x - m) * (x - m), ++n;
    return n > 1 ? std::sqrt(s / (n - 1)) : 0.0;
  }
  double max() const {
    double m = -INFINITY;
    for (double x : v) m = std::max(m, x);
    return m;
  }
};
std::string fmt(double v, int digits = 3) { return io::formatFixed(v, digits); }
}  // namespace

std::string missingCells(const std::string& dir) {
  const SweepSpec spec = SweepSpec::load(io::joinPath(dir, "sweep.yaml"));
  std::string missing;
  for (size_t i = 0; i < spec.cellCount(); ++i) {
    FILE* f = std::fopen(cellPath(dir, i).c_str(), "r");
    if (!f) {
      missing += (missing.empty() ? "" : ", ") + std::to_string(i);
      continue;
    }
    std::fclose(f);
  }
  return missing;
}

std::string collect(const std::string& dir) {
  const std::string missing = missingCells(dir);
  if (!missing.empty())
    throw InputError(dir + ": cells not done yet: " + missing + " (run them by their index: runCell)");
  const SweepSpec spec = SweepSpec::load(io::joinPath(dir, "sweep.yaml"));
  std::vector<io::Json> cells;
  for (size_t i = 0; i < spec.cellCount(); ++i) {
    const std::string path = cellPath(dir, i);
    cells.push_back(io::Json::parse(io::readFile(path), path));
  }
  const size_t n_seeds = spec.seeds.size();
  const size_t n_evals = spec.eval_masses.empty() ? 1 : spec.eval_masses.size();
  // Header row first (no comment line); an empty cell is a missing value: trunk_mass
  // empty means the model's own schedule, an amplitude empty means no successes.
  std::string csv =
      "config,trunk_mass,seeds,success_rate_mean,success_rate_std,mean_balance_time_mean,"
      "mean_balance_time_std,amplitude_theta1_mean,amplitude_theta2_mean,"
      "longest_episode_steps_max,env_steps_mean\n";
  std::string md = "Mean ± sample standard deviation over the seeds; amplitudes over the successful "
                   "episodes (n/a: none succeeded); trunk mass \"schedule\": the model's own.\n\n"
                   "| config | trunk mass (kg) | seeds | success rate | mean balance time (s) | "
                   "amplitude θ1 (rad) | amplitude θ2 (rad) | longest episode (steps) | env steps |\n"
                   "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (size_t c = 0; c < spec.configs.size(); ++c) {
    for (size_t e = 0; e < n_evals; ++e) {
      Stat sr, bt, a1, a2, longest, steps;
      for (size_t s = 0; s < n_seeds; ++s) {
        const io::Json& cell = cells[c * n_seeds + s];
        const io::Json& ev = cell["evaluations"][e];
        sr.v.push_back(ev["success_rate"].number());
        bt.v.push_back(ev["mean_balance_time"].number());
        a1.v.push_back(ev["amplitude_theta1"].isNumber() ? ev["amplitude_theta1"].number() : NAN);
        a2.v.push_back(ev["amplitude_theta2"].isNumber() ? ev["amplitude_theta2"].number() : NAN);
        longest.v.push_back(ev["longest_episode_steps"].number());
        steps.v.push_back(cell["env_steps"].number());
      }
      const double mass = spec.eval_masses.empty() ? NAN : spec.eval_masses[e];
      const std::string& name = spec.configs[c].name;
      // Machine output: a missing value is an empty cell.
      auto num = [](double v) { return std::isfinite(v) ? io::formatDouble(v) : std::string(); };
      csv += io::csvText(name) + "," + (std::isfinite(mass) ? num(mass) : "") + "," + std::to_string(n_seeds) + "," +
             num(sr.mean()) + "," + num(sr.spread()) + "," + num(bt.mean()) + "," + num(bt.spread()) +
             "," + num(a1.mean()) + "," + num(a2.mean()) + "," + num(longest.max()) + "," +
             num(steps.mean()) + "\n";
      md += "| " + name + " | " + (std::isfinite(mass) ? fmt(mass, 2) : "schedule") + " | " +
            std::to_string(n_seeds) + " | " + fmt(sr.mean()) + " ± " + fmt(sr.spread()) + " | " +
            fmt(bt.mean(), 2) + " ± " + fmt(bt.spread(), 2) + " | " + fmt(a1.mean(), 4) +
            " | " + fmt(a2.mean(), 4) + " | " + fmt(longest.max(), 0) + " | " +
            fmt(steps.mean(), 0) + " |\n";
    }
  }
  io::writeFileAtomic(io::joinPath(dir, "results.csv"), csv);
  io::writeFileAtomic(io::joinPath(dir, "results.md"), md);
  return md;
}

}  // namespace biped::sweep
