// biped robustness: the six-category robustness benchmark (after DFKI RealAIGym) for a
// learned policy and LQR in the same run, printed as one table.
#include <chrono>
#include <cstdio>

#include "cli/command.h"
#include "cli/progress.h"
#include "biped/io/atomic_file.h"
#include "biped/core/error.h"
#include "biped/report/robustness_output.h"
#include "biped/scenario/robustness.h"
#include "biped/scenario/scenario_spec.h"

namespace biped::cli {
namespace {

struct Args {
  ModelArgs model;
  PlantArgs plant;
  ControllerArgs controller;
  std::string scenario = dataFile("models/scenarios/dsp_to_ssp.yaml");
  std::string config;
  std::string out;
  int levels = 0;
  bool quick = false;
  int threads = 2;
};

void run(const Args& a) {
  if (a.controller.policy.empty() && a.controller.spec != "lqr")
    throw InputError("give --policy P (LQR is always included) or --controller lqr");
  ModelArgs margs = a.model;
  auto routed = routeSets(a.model.sets, {"scenario", "config"});
  margs.sets = routed["model"];
  const std::vector<std::string>& scen_sets = routed["scenario"];
  const std::vector<std::string>& cfg_sets = routed["config"];
  const BipedModel model = margs.load();
  const scenario::ScenarioSpec base = scenario::loadScenario(a.scenario, scen_sets);
  scenario::RobustnessConfig cfg = scenario::loadRobustnessConfig(a.config, cfg_sets);
  if (a.quick) cfg.levels = 5;
  if (a.levels > 0) cfg.levels = a.levels;
  const double dt = base.dt ? *base.dt : model.control_dt;
  scenario::RunOptions opt;
  opt.plant_kind = a.plant.plantKind();
  opt.plant_options = a.plant.options;

  std::vector<ControllerArgs> ctls;
  if (!a.controller.policy.empty()) {
    ControllerArgs p = a.controller;
    p.spec = p.policy;
    ctls.push_back(p);
  }
  ControllerArgs lqr = a.controller;
  lqr.policy.clear();
  lqr.spec = "lqr";
  ctls.push_back(lqr);

  std::vector<scenario::RobustnessResult> results;
  for (const auto& c : ctls) {
    const auto proto = makeController(c, model, dt);
    const std::string name = c.spec == "lqr" ? "lqr" : "policy";
    const auto t0 = std::chrono::steady_clock::now();
    {
      ProgressBar bar("robustness " + name, 0);
      scenario::RunOptions o = opt;
      o.on_run = [&](long done, long total) { bar.update(done, total); };
      results.push_back(scenario::runRobustness(base, model, *proto, name, cfg, a.threads, o));
    }
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr, "robustness: %s, %zu runs in %.1f s\n", name.c_str(),
                 results.back().trials.size(), secs);
  }
  std::printf("Robustness benchmark: base scenario %s, plant %s, %d levels per category\n",
              a.scenario.c_str(), a.plant.kind.c_str(), cfg.levels);
  std::printf("%s", report::robustnessMarkdown(results, cfg).c_str());
  if (!results.front().skipped_parameters.empty()) {
    std::printf("(model parameters at 0, not varied:");
    for (auto& p : results.front().skipped_parameters) std::printf(" %s", p.c_str());
    std::printf(")\n");
  }
  if (!a.out.empty()) {
    report::writeRobustness(a.out, results, cfg, a.scenario);
    io::writeFileAtomic(io::joinPath(a.out, "config.yaml"),
                        "# biped robustness configuration, fully resolved\n" +
                            scenario::robustnessConfigYaml(cfg));
    std::printf("wrote %s{robustness.csv, robustness.md, robustness.json, robustness_levels.csv, "
                "robustness.svg, robustness_levels.svg, config.yaml}\n",
                io::joinPath(a.out, "").c_str());
  }
}

void setup(CLI::App& root) {
  auto args = std::make_shared<Args>();
  args->controller.spec.clear();
  auto* cmd = root.add_subcommand(
      "robustness",
      "Robustness benchmark (model inaccuracy, velocity noise, torque noise, torque response, "
      "time delay, perturbations) for a policy and LQR");
  addModelOptions(cmd, args->model);
  cmd->footer("--set paths starting with 'scenario.' change the base scenario, 'config.' the "
              "benchmark configuration (e.g. --set config.velocity_noise.max=0.2), all others the model.");
  addPlantOptions(cmd, args->plant, "simbody");
  auto* pol = cmd->add_option("--policy", args->controller.policy,
                              "Trained policy file (policy.qtable); LQR is run beside it");
  cmd->add_option("--controller", args->controller.spec, "lqr: benchmark LQR only")->excludes(pol);
  addLqrOptions(cmd, args->controller);
  cmd->add_option("--scenario", args->scenario, "Base scenario every run starts from")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  cmd->add_option("--config", args->config,
                  "Benchmark configuration YAML (levels, maxima; default: built in; keys in docs/formats.md)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--levels", args->levels, "Levels per category (default 21)")->check(CLI::Range(2, 1000));
  cmd->add_flag("--quick", args->quick, "5 levels per category (for tests and a first look)");
  cmd->add_option("--out", args->out, "Write the tables and figures to this directory");
  addThreadsOption(cmd, args->threads);
  cmd->callback([args] { run(*args); });
}

}  // namespace

BIPED_COMMAND("robustness", setup);

}  // namespace biped::cli
