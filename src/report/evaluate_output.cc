#include "biped/report/evaluate_output.h"

#include "biped/io/atomic_file.h"
#include "biped/io/csv.h"

namespace biped::report {

io::Json evaluationJson(const learn::EvalResult& r, const learn::EvalSpec& spec, const EvaluationInfo& info) {
  io::Json j = io::Json::object();
  j.set("success_rate", r.success_rate);
  j.set("mean_balance_time", r.mean_balance_time);
  j.set("amplitude_theta1", r.amplitude_theta1);  // NaN (none succeeded) is written as null
  j.set("amplitude_theta2", r.amplitude_theta2);
  j.set("episodes", r.episodes);
  j.set("successes", r.successes);
  j.set("longest_episode_steps", r.longest_steps);
  j.set("duration", spec.duration);
  j.set("dt", spec.dt);
  j.set("seed", static_cast<long>(spec.seed));
  j.set("initial_range", io::Json::arrayOf(std::vector<double>(spec.initial.data(), spec.initial.data() + 4)));
  j.set("plant", plantKindName(spec.plant));
  j.set("controller", info.controller);
  j.set("trunk_mass", info.trunk_mass);
  j.set("model", info.model);
  j.set("model_hash", info.model_hash);
  j.set("amplitude_definition",
        "half the peak-to-peak range of the angle over the last half of each successful episode, "
        "mean over the successful episodes (null when none succeeded)");
  return j;
}

void writeEpisode(const std::string& dir, const Trajectory& t, const std::string& what, const PlotBounds& b,
                  const io::Json& meta) {
  io::ensureDirectory(dir);
  const std::string csv = io::joinPath(dir, "trajectory.csv");
  t.writeCsv(csv);
  io::writeFileAtomic(io::metadataPath(csv), meta.dump());
  writeTrajectoryPlots(plotData(t), dir, what, b);
}

}  // namespace biped::report
