// biped evaluate: success rate, balance time and residual limit cycle of a controller
// (a trained policy or LQR) over many episodes from random initial states
// (learn/evaluator.h), on the Simbody plant by default.
#include <cmath>
#include <cstdio>

#include "cli/command.h"
#include "biped/control/lqr.h"
#include "biped/io/atomic_file.h"
#include "biped/io/csv.h"
#include "biped/io/error.h"
#include "biped/io/json.h"
#include "biped/learn/evaluator.h"
#include "biped/learn/q_policy.h"
#include "biped/model/model_yaml.h"
#include "biped/report/svg_plot.h"

namespace biped::cli {
namespace {

struct Args {
  ModelArgs model;
  PlantArgs plant;
  ControllerArgs controller;
  long episodes = 200;
  long seed = 1000;
  double duration = 10.0;
  double dt = 0.0;
  std::string initial = "0.05";
  int threads = 1;
  std::string json;
  std::string plots;
};

State4 parseRange(const std::string& text) {
  if (text.find(',') == std::string::npos) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(v) || v < 0)
      throw InputError("--initial '" + text + "': expected a number >= 0 or four comma-separated numbers");
    return State4::Constant(v);
  }
  State4 r = parseState(text, "--initial");
  if ((r.array() < 0).any()) throw InputError("--initial '" + text + "': ranges must be >= 0");
  return r;
}

void run(const Args& a) {
  const BipedModel model = a.model.load();
  const double dt = a.dt > 0 ? a.dt : model.control_dt;
  if (a.episodes < 1) throw InputError("--episodes must be >= 1");
  if (!(a.duration >= dt)) throw InputError("--duration must be at least one control period");
  auto proto = makeController(a.controller, model, dt);
  learn::EvalSpec spec;
  spec.episodes = a.episodes;
  spec.seed = static_cast<uint64_t>(a.seed);
  spec.duration = a.duration;
  spec.dt = dt;
  spec.initial = parseRange(a.initial);
  spec.plant = a.plant.kind;
  spec.plant_options = a.plant.options;
  spec.threads = a.threads;
  const learn::EvalResult r = learn::evaluateController(model, *proto, spec);

  const std::string ctl_name = a.controller.policy.empty() ? a.controller.spec : a.controller.policy;
  io::Json j = io::Json::object();
  j.set("success_rate", r.success_rate);
  j.set("mean_balance_time", r.mean_balance_time);
  j.set("amplitude_theta1", r.amplitude_theta1);
  j.set("amplitude_theta2", r.amplitude_theta2);
  j.set("episodes", r.episodes);
  j.set("successes", r.successes);
  j.set("longest_episode_steps", r.longest_steps);
  j.set("duration", spec.duration);
  j.set("dt", dt);
  j.set("seed", a.seed);
  j.set("initial_range", io::Json::arrayOf(std::vector<double>(spec.initial.data(), spec.initial.data() + 4)));
  j.set("plant", spec.plant);
  j.set("controller", ctl_name);
  j.set("trunk_mass", model.initialTrunkMass());
  j.set("model", a.model.path);
  j.set("model_hash", modelHashHex(model));
  j.set("amplitude_definition",
        "half the peak-to-peak range of the angle over the last half of each successful episode, "
        "mean over the successful episodes (null when none succeeded)");
  io::writeFileAtomic(a.json, j.dump() + "\n");

  auto amp = [](double v) { return std::isfinite(v) ? io::formatDouble(std::round(v * 1e4) / 1e4) : std::string("-"); };
  std::printf("%s on the %s plant, trunk mass %s kg, %ld episodes of %s s from |x| <= %s (seed %ld):\n",
              ctl_name.c_str(), spec.plant.c_str(), io::formatDouble(model.initialTrunkMass()).c_str(),
              r.episodes, io::formatDouble(spec.duration).c_str(), a.initial.c_str(), a.seed);
  std::printf("  success %.3f (%ld/%ld), mean balance time %.2f s, amplitude theta1 %s rad, theta2 %s rad\n",
              r.success_rate, r.successes, r.episodes, r.mean_balance_time, amp(r.amplitude_theta1).c_str(),
              amp(r.amplitude_theta2).c_str());
  std::printf("wrote %s\n", a.json.c_str());

  if (!a.plots.empty()) {
    auto ctl = proto->clone();
    const Trajectory tr = learn::evaluationEpisode(model, *ctl, spec, r.best_episode);
    io::ensureDirectory(a.plots);
    const std::string what = ctl_name + ", episode " + std::to_string(r.best_episode);
    report::SvgPlot p1("Phase portrait, link 1 (" + what + ")", "theta1 [rad]", "omega1 [rad/s]");
    p1.add({"theta1", tr.column(1), tr.column(3)});
    p1.write(io::joinPath(a.plots, "phase_theta1.svg"));
    report::SvgPlot p2("Phase portrait, link 2 (" + what + ")", "theta2 [rad]", "omega2 [rad/s]");
    p2.add({"theta2", tr.column(2), tr.column(4)});
    p2.write(io::joinPath(a.plots, "phase_theta2.svg"));
    tr.writeCsv(io::joinPath(a.plots, "trajectory.csv"));
    io::Json meta = io::Json::object();
    meta.set("command", "biped evaluate");
    meta.set("controller", ctl_name);
    meta.set("episode", r.best_episode);
    io::writeFileAtomic(io::joinPath(a.plots, "trajectory.meta.json"), meta.dump());
    std::printf("plots of the best episode in %s/\n", a.plots.c_str());
  }
}

void setup(CLI::App& root) {
  auto args = std::make_shared<Args>();
  auto* cmd = root.add_subcommand("evaluate", "Success rate and limit cycle of a controller over random starts");
  addModelOptions(cmd, args->model);
  addPlantOptions(cmd, args->plant, "simbody");
  auto* pol = cmd->add_option("--policy", args->controller.policy, "Trained policy.qtable");
  auto* ctl = cmd->add_option("--controller", args->controller.spec,
                              "Controller: lqr, none, or a policy.qtable path");
  ctl->excludes(pol);
  addLqrOptions(cmd, args->controller);
  cmd->add_option("--episodes", args->episodes, "Episodes")->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed of the initial states (keep it apart from training seeds)")
      ->capture_default_str();
  cmd->add_option("--duration", args->duration, "Seconds per episode (success = balanced all of it)")
      ->capture_default_str();
  cmd->add_option("--dt", args->dt, "Control period in s (default: the model's control_dt)");
  cmd->add_option("--initial", args->initial,
                  "Initial states uniform in +-R per component, or R1,R2,R3,R4 (rad, rad/s)")
      ->capture_default_str();
  cmd->add_option("--threads", args->threads, "Worker threads")->capture_default_str();
  cmd->add_option("--json", args->json, "Result JSON to write")->required();
  cmd->add_option("--plots", args->plots, "Also write phase portraits of the best episode here");
  cmd->callback([args, ctl] {
    if (args->controller.policy.empty() && ctl->count() == 0)
      throw InputError("evaluate needs --policy P or --controller lqr|none|P");
    run(*args);
  });
}

}  // namespace

BIPED_COMMAND("evaluate", setup);

}  // namespace biped::cli
