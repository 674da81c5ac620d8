// biped scenario: one scenario (phase sequence, pushes, noise, delay, mismatch) with a
// learned policy or LQR on the Simbody plant; --runs N repeats it randomized and
// reports the survival rate (docs/formats.md, scenario outputs).
#include <cstdio>
#include <thread>

#include "cli/command.h"
#include "cli/progress.h"
#include "biped/io/atomic_file.h"
#include "biped/io/csv.h"
#include "biped/core/error.h"
#include "biped/model/model_yaml.h"
#include "biped/scenario/runner.h"
#include "biped/report/scenario_output.h"
#include "biped/scenario/scenario_spec.h"

namespace biped::cli {
namespace {

struct Args {
  ModelArgs model;
  PlantArgs plant;
  ControllerArgs controller;
  std::string scenario;
  std::string plant_model;
  std::string out;
  int runs = 0;
  long seed = 1;
  int threads = 2;
};

void run(const Args& a) {
  if (a.controller.policy.empty() && a.controller.spec.empty())
    throw InputError("give --policy P or --controller lqr");
  if (a.runs < 0) throw InputError("--runs must be >= 1");
  // --set: "scenario." to the scenario file, "plant." to the plant's model only, the
  // rest to --model (and so to the plant too when there is no --plant-model).
  ModelArgs margs = a.model;
  auto routed = routeSets(a.model.sets, {"scenario", "plant"});
  margs.sets = routed["model"];
  const std::vector<std::string>& scen_sets = routed["scenario"];
  const std::vector<std::string>& plant_sets = routed["plant"];
  const BipedModel model = margs.load();
  std::vector<std::string> robot_sets = a.plant_model.empty() ? margs.sets : std::vector<std::string>{};
  robot_sets.insert(robot_sets.end(), plant_sets.begin(), plant_sets.end());
  const BipedModel robot = loadModel(a.plant_model.empty() ? a.model.path : a.plant_model, robot_sets);
  const scenario::ScenarioSpec spec = scenario::loadScenario(a.scenario, scen_sets);
  const BipedModel plant_model = spec.plantModel(robot);  // validates the mismatch early
  const double dt = spec.dt ? *spec.dt : model.control_dt;
  scenario::RunOptions opt;
  opt.plant_kind = a.plant.plantKind();
  opt.plant_options = a.plant.options;
  const ControllerArgs cargs = a.controller;
  const auto proto = makeController(cargs, model, dt);
  const std::string ctl_name = proto->name();

  std::vector<scenario::RunResult> results;
  const uint64_t seed = static_cast<uint64_t>(a.seed);
  if (a.runs >= 1) {
    ProgressBar bar("scenario", a.runs);
    opt.on_run = [&](long done, long) { bar.update(done); };
    results = scenario::runBatch(spec, model, robot, *proto, a.runs, seed, a.threads, opt);
  } else {
    auto ctl = proto->clone();
    results.push_back(scenario::runScenario(spec, model, robot, *ctl, seed, false, opt));
  }
  report::ScenarioRunInfo info;
  info.scenario = spec.name.empty() ? a.scenario : spec.name;
  info.controller = ctl_name;
  info.plant = a.plant.kind;
  info.model_hash = modelHashHex(model);
  info.plant_model_hash = modelHashHex(plant_model);
  info.scenario_yaml = scenario::resolvedScenarioYaml(a.scenario, scen_sets);
  info.dt = dt;
  info.runs = a.runs;
  info.seed = seed;
  const io::Json metrics = report::writeScenario(a.out, results, spec, plant_model, info);
  const std::string& name = info.scenario;
  const auto& first = results.front();
  const auto& m = first.metrics;
  std::printf("scenario %s, controller %s, plant %s: %s", name.c_str(), ctl_name.c_str(),
              a.plant.kind.c_str(), m.survived ? "survived" : "FELL");
  if (!m.survived) std::printf(" at t = %.2f s (%s)", *m.time_to_failure, m.failure.c_str());
  std::printf("%s\n", a.runs >= 1 ? " (run 0)" : "");
  std::printf("peak |theta1| %.4f rad, |theta2| %.4f rad; RMS %.4f / %.4f rad; limit cycle %.4f / %.4f rad; "
              "torque RMS %.3f N m\n",
              m.peak_theta1, m.peak_theta2, m.rms_theta1, m.rms_theta2, m.limit_cycle_theta1,
              m.limit_cycle_theta2, m.control_effort_rms);
  if (a.runs >= 1)
    std::printf("runs %d (seed %ld): survival rate %.3f (%d of %d), mean balance time %.3f s\n",
                a.runs, a.seed, metrics["survival_rate"].number(),
                static_cast<int>(metrics["survivors"].number()), a.runs,
                metrics["mean_balance_time"].number());
  std::printf("wrote %s{trajectory.csv, metrics.json, phase_theta1.svg, phase_theta2.svg, "
              "time_series.svg, scenario.yaml}\n",
              io::joinPath(a.out, "").c_str());
}

void setup(CLI::App& root) {
  auto args = std::make_shared<Args>();
  args->controller.spec.clear();
  auto* cmd = root.add_subcommand(
      "scenario", "Run a phase-transition scenario (pushes, noise, delay, mismatch) with a policy or LQR");
  addModelOptions(cmd, args->model);
  cmd->footer(
      "--set paths starting with 'scenario.' change the scenario file (e.g. --set scenario.duration=3), "
      "'plant.' the plant's model only (e.g. --set plant.ankle.damping=0.05: the robot differs from "
      "what the controller was designed on), all others --model.");
  addPlantOptions(cmd, args->plant, "simbody");
  auto* pol = cmd->add_option("--policy", args->controller.policy, "Trained policy file (policy.qtable)");
  cmd->add_option("--controller", args->controller.spec, "Controller: lqr or none (instead of --policy)")
      ->excludes(pol);
  addLqrOptions(cmd, args->controller);
  cmd->add_option("--scenario", args->scenario, "Scenario YAML (e.g. models/scenarios/dsp_to_ssp.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--plant-model", args->plant_model,
                  "Model of the robot the plant simulates (default: --model); the controller "
                  "is always built on --model");
  cmd->add_option("--out", args->out, "Output directory")->required();
  cmd->add_option("--runs", args->runs,
                  "Repeat N times with randomized initial state, noise and push timing");
  cmd->add_option("--seed", args->seed, "Seed of the noise and randomization")->capture_default_str();
  addThreadsOption(cmd, args->threads);
  cmd->callback([args] { run(*args); });
}

}  // namespace

BIPED_COMMAND("scenario", setup);

}  // namespace biped::cli
