// biped evaluate: success rate, balance time and residual limit cycle of a controller
// (a trained policy or LQR) over many episodes from random initial states
// (learn/evaluator.h), on the Simbody plant by default.
#include <cmath>
#include <cstdio>

#include "cli/command.h"
#include "cli/progress.h"
#include "biped/control/lqr.h"
#include "biped/io/atomic_file.h"
#include "biped/io/csv.h"
#include "biped/io/format.h"
#include "biped/core/error.h"
#include "biped/io/json.h"
#include "biped/learn/evaluator.h"
#include "biped/learn/q_policy.h"
#include "biped/model/model_yaml.h"
#include "biped/report/evaluate_output.h"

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
  spec.plant = a.plant.plantKind();
  spec.plant_options = a.plant.options;
  spec.threads = a.threads;
  ProgressBar bar("evaluate", spec.episodes);
  spec.on_episode = [&](long done, long) { bar.update(done); };
  const learn::EvalResult r = learn::evaluateController(model, *proto, spec);
  bar.finish();

  const std::string ctl_name = a.controller.policy.empty() ? a.controller.spec : a.controller.policy;
  report::EvaluationInfo info;
  info.controller = ctl_name;
  info.model = a.model.path;
  info.model_hash = modelHashHex(model);
  info.trunk_mass = model.initialTrunkMass();
  io::writeFileAtomic(a.json, report::evaluationJson(r, spec, info).dump() + "\n");

  auto amp = [](double v) { return io::formatGeneral(v, 4); };
  std::printf("%s on the %s plant, trunk mass %s kg, %ld episodes of %s s from |x| <= %s (seed %ld):\n",
              ctl_name.c_str(), plantKindName(spec.plant), io::formatDouble(model.initialTrunkMass()).c_str(),
              r.episodes, io::formatDouble(spec.duration).c_str(), a.initial.c_str(), a.seed);
  std::printf("  success %.3f (%ld/%ld), mean balance time %.2f s, amplitude theta1 %s rad, theta2 %s rad\n",
              r.success_rate, r.successes, r.episodes, r.mean_balance_time, amp(r.amplitude_theta1).c_str(),
              amp(r.amplitude_theta2).c_str());
  std::printf("wrote %s\n", a.json.c_str());

  if (!a.plots.empty()) {
    auto ctl = proto->clone();
    const Trajectory tr = learn::evaluationEpisode(model, *ctl, spec, r.best_episode);
    report::PlotBounds b;
    b.theta1 = spec.bounds.theta1;
    b.theta2 = spec.bounds.theta2;
    b.torque_limit1 = model.ankle.torque_limit;
    b.torque_limit2 = model.knee.torque_limit;
    io::Json meta = io::Json::object();
    meta.set("command", "biped evaluate");
    meta.set("controller", ctl_name);
    meta.set("episode", r.best_episode);
    report::writeEpisode(a.plots, tr, ctl_name + ", episode " + std::to_string(r.best_episode), b, meta);
    std::printf("plots of the best episode in %s\n", io::joinPath(a.plots, "").c_str());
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
  addThreadsOption(cmd, args->threads, "Parallel episodes");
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
