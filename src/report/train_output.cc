// The output layer of biped train (report/train_output.h).
#include "biped/report/train_output.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "biped/io/atomic_file.h"
#include "biped/io/csv.h"
#include "biped/learn/q_table.h"

namespace biped::report {

namespace {

// Rows of the table some update has moved away from their initial value.
long visitedCells(const learn::QTable& t, const learn::QTable& initial) {
  long n = 0;
  for (size_t c = 0; c < t.cells(); ++c) {
    const float* q = t.row(c);
    const float* q0 = initial.row(c);
    for (size_t a = 0; a < t.actionCount(); ++a)
      if (q[a] != q0[a]) {
        ++n;
        break;
      }
  }
  return n;
}

// The check row the written policy comes from (the best one with keep_best).
const learn::CheckRow* chosenCheck(const learn::Trainer& t) {
  if (t.checks().empty()) return nullptr;
  const learn::CheckRow* chosen = &t.checks().back();
  for (const auto& c : t.checks())
    if (c.episode == t.bestEpisode()) chosen = &c;
  return chosen;
}

// Names of the check columns: one per mass, then the randomized plants.
std::vector<std::string> checkNames(const learn::TrainConfig& c) {
  std::vector<std::string> names;
  if (c.check.masses.empty()) names.push_back("model");
  for (double m : c.check.masses) names.push_back(io::formatDouble(m) + " kg");
  if (c.check.randomized > 0 && c.randomize.active()) names.push_back("randomized");
  return names;
}

// One check as JSON: episode, score, success per check set, amplitude.
io::Json checkJson(const learn::CheckRow& row, const learn::TrainConfig& c) {
  io::Json j = io::Json::object();
  j.set("episode", row.episode);
  j.set("score", row.score);
  io::Json per = io::Json::object();
  const auto names = checkNames(c);
  for (size_t m = 0; m < row.success.size() && m < names.size(); ++m) {
    std::string key = names[m];
    if (key.size() > 3 && key.compare(key.size() - 3, 3, " kg") == 0) key.resize(key.size() - 3);
    per.set(key, row.success[m]);
  }
  j.set("success", per);
  j.set("amplitude", row.amplitude);
  return j;
}

// The written table's smallest and largest value, and the largest any value can truly
// be: every reward is at most max(step, failure), and costs only subtract.
struct ValueRange {
  float lo = 0.0f, hi = 0.0f;
  double bound = 0.0;
  bool runaway() const { return hi > bound + 1e-6 * std::max(1.0, std::fabs(bound)); }
};
ValueRange valueRange(const learn::QTable& table, const learn::TrainConfig& c) {
  ValueRange r;
  const auto& v = table.values();
  if (!v.empty()) {
    const auto mm = std::minmax_element(v.begin(), v.end());
    r.lo = *mm.first;
    r.hi = *mm.second;
  }
  r.bound = std::max({0.0, c.reward.step, c.reward.failure}) / (1.0 - c.gamma);
  return r;
}

}  // namespace

void writeTrainerFiles(const learn::Trainer& t, const std::string& dir) {
  io::ensureDirectory(dir);
  learn::writePolicy(io::joinPath(dir, "policy.qtable"), t.policy());
  io::CsvWriter p(learn::progressColumns());
  for (const auto& r : t.progress())
    p.addRow({double(r.episode), r.steps, r.ret, r.epsilon, r.alpha, r.balance_time, double(r.env_steps)});
  p.write(io::joinPath(dir, "progress.csv"));
  if (t.checks().empty()) return;
  std::vector<std::string> cols = {"episode", "score", "amplitude"};
  const auto& masses = t.config().check.masses;
  if (masses.empty()) cols.push_back("success");
  for (double m : masses) cols.push_back("success_mass_" + io::formatDouble(m));
  if (t.config().check.randomized > 0 && t.config().randomize.active()) cols.push_back("success_randomized");
  io::CsvWriter c(cols);
  for (const auto& r : t.checks()) {
    std::vector<double> row = {double(r.episode), r.score, r.amplitude};
    row.insert(row.end(), r.success.begin(), r.success.end());
    c.addRow(row);
  }
  c.write(io::joinPath(dir, "checks.csv"));
}

io::Json trainSummaryJson(const std::vector<std::unique_ptr<learn::Trainer>>& trainers, size_t best,
                          const TrainRunInfo& info) {
  const learn::Trainer& t = *trainers[best];
  const learn::TrainConfig& c = t.config();
  const learn::Policy policy = t.policy();
  long total_steps = 0;
  for (const auto& tr : trainers) total_steps += tr->envSteps();
  io::Json s = io::Json::object();
  s.set("seed", c.seed);
  s.set("seeds", io::Json::arrayOf(info.seeds));
  s.set("episodes", c.episodes);
  s.set("env_steps", t.envSteps());
  s.set("env_steps_all_seeds", total_steps);
  s.set("policy_episode", policy.info.episodes);
  s.set("policy_env_steps", policy.info.env_steps);
  s.set("wall_time_s", info.wall_time_s);
  s.set("threads", info.threads);
  s.set("steps_per_second", info.wall_time_s > 0 ? total_steps / info.wall_time_s : 0.0);
  s.set("plant", plantKindName(c.plant));
  s.set("dt", t.dt());
  s.set("grid", t.table().grid().shape());
  s.set("cells", static_cast<long>(t.table().cells()));
  s.set("actions", static_cast<long>(t.table().actionCount()));
  s.set("cells_visited", visitedCells(policy.table, t.initialTable()));
  s.set("longest_episode_steps", t.longestEpisode());
  s.set("estimator", learn::estimatorKindName(c.estimator.kind));
  s.set("prior", learn::priorName(c.prior));
  {
    // Sweeps happen before every episode e with e % every == 0.
    const long sweeps = c.planning.active()
                            ? ((t.episode() + c.planning.every - 1) / c.planning.every) * c.planning.sweeps
                            : 0;
    s.set("planning_sweeps", sweeps);
    const ValueRange vr = valueRange(policy.table, c);
    s.set("value_range", io::Json::arrayOf(std::vector<double>{vr.lo, vr.hi}));
    s.set("value_bound", vr.bound);
    s.set("planning_updates", sweeps * static_cast<long>(t.table().cells() * t.table().actionCount()));
  }
  s.set("randomized", c.randomize.active());
  if (c.randomize.uncertainty.active()) {
    const auto& u = c.randomize.uncertainty;
    io::Json j = io::Json::object();
    j.set("source", info.uncertainty.empty() ? u.source : info.uncertainty);
    j.set("scale", u.scale);
    j.set("drawn", io::Json::arrayOf(u.parameters));
    j.set("held", io::Json::arrayOf(u.held));
    s.set("uncertainty", j);
  }
  if (!t.progress().empty()) {
    s.set("last_block_mean_steps", t.progress().back().steps);
    s.set("last_block_mean_return", t.progress().back().ret);
  }
  if (const learn::CheckRow* chosen = chosenCheck(t)) {
    s.set("best_check_episode", t.bestEpisode());
    s.set("best_check_score", t.bestScore());
    io::Json per = io::Json::object();
    const auto names = checkNames(c);
    for (size_t m = 0; m < chosen->success.size() && m < names.size(); ++m) {
      std::string key = names[m];
      if (key.size() > 3 && key.compare(key.size() - 3, 3, " kg") == 0) key.resize(key.size() - 3);
      per.set(key, chosen->success[m]);
    }
    s.set("check_success_by_mass", per);
    io::Json all = io::Json::array();
    for (const auto& tr : trainers) all.push(learn::checkScore(*tr));
    s.set("best_check_score_by_seed", all);
    // The learning's share: the starting table's check against the written table's.
    if (const learn::CheckRow* start = t.startCheck()) {
      s.set("start_table_check", checkJson(*start, c));
      s.set("trained_table_check", checkJson(*chosen, c));
      s.set("learning_gain", chosen->score - start->score);
    }
  }
  s.set("model", info.model);
  s.set("model_hash", info.model_hash);
  return s;
}

void writeTrainRun(const std::string& out, const std::vector<std::string>& seed_dirs,
                   const std::vector<std::unique_ptr<learn::Trainer>>& trainers, size_t best,
                   const TrainRunInfo& info) {
  io::ensureDirectory(out);
  for (size_t i = 0; i < trainers.size(); ++i) {
    writeTrainerFiles(*trainers[i], seed_dirs[i]);
    if (trainers.size() > 1 && i == best) writeTrainerFiles(*trainers[i], out);
  }
  io::writeFileAtomic(io::joinPath(out, "config.yaml"),
                      learn::trainConfigToYaml(trainers[best]->config(),
                                               "biped train: fully resolved training config (model " +
                                                   info.model + ", hash " + info.model_hash + ")"));
  io::writeFileAtomic(io::joinPath(out, "summary.json"), trainSummaryJson(trainers, best, info).dump() + "\n");
}

std::string trainSummaryText(const std::vector<std::unique_ptr<learn::Trainer>>& trainers, size_t best,
                             const TrainRunInfo& info, const std::string& out) {
  const learn::Trainer& t = *trainers[best];
  const learn::TrainConfig& c = t.config();
  long total_steps = 0;
  for (const auto& tr : trainers) total_steps += tr->envSteps();
  char b[512];
  std::string s;
  std::snprintf(b, sizeof b, "trained %ld episodes (%ld environment steps, %s plant, %s grid, %zu actions) in %.1f s",
                c.episodes, total_steps, plantKindName(c.plant), t.table().grid().shape().c_str(),
                t.table().actionCount(), info.wall_time_s);
  s += b;
  if (trainers.size() > 1) {
    std::snprintf(b, sizeof b, " over %zu seeds on %d threads; kept seed %ld", trainers.size(), info.threads, c.seed);
    s += b;
  }
  s += "\n";
  if (c.randomize.uncertainty.active()) {
    const auto& u = c.randomize.uncertainty;
    s += "training plants drawn from " + (info.uncertainty.empty() ? u.source : info.uncertainty) +
         " (scale " + io::formatDouble(u.scale) + "):";
    for (const auto& p : u.parameters) s += " " + p;
    if (!u.held.empty()) {
      s += "; held at their value (no error bar):";
      for (const auto& p : u.held) s += " " + p;
    }
    s += "\n";
  }
  if (const learn::CheckRow* chosen = chosenCheck(t)) {
    std::snprintf(b, sizeof b, "greedy check on the %s plant (best at episode %ld):", plantKindName(c.plant), t.bestEpisode());
    s += b;
    const auto names = checkNames(c);
    for (size_t m = 0; m < chosen->success.size() && m < names.size(); ++m) {
      std::snprintf(b, sizeof b, " %s %.2f", names[m].c_str(), chosen->success[m]);
      s += b;
    }
    s += "\n";
    if (const learn::CheckRow* start = t.startCheck()) {
      std::snprintf(b, sizeof b, "learning's share: check score %.4f of the starting table (%s) -> %.4f of the written one (episode %ld)",
                    start->score, c.prior == learn::Prior::kLqr ? "the LQR prior" : "no prior", chosen->score, chosen->episode);
      s += b;
      s += chosen->episode == 0 ? "; training did not improve on the starting table\n" : "\n";
    }
  }
  const ValueRange vr = valueRange(t.policy().table, c);
  if (vr.runaway()) {
    std::snprintf(b, sizeof b,
                  "WARNING: the table's largest value %.4g is above %.4g, the most any return can be: its values "
                  "have run away and only their differences steer (learning.planning.states=averaged keeps "
                  "them within the rewards' bounds)\n",
                  vr.hi, vr.bound);
    s += b;
  }
  s += "wrote " + io::joinPath(out, "{policy.qtable, progress.csv, config.yaml, summary.json}") + "\n";
  return s;
}

}  // namespace biped::report
