#include "cli/command.h"

#include <cmath>
#include <sstream>

#include "biped/control/lqr.h"
#include "biped/io/error.h"
#include "biped/model/model_yaml.h"

namespace biped::cli {

std::vector<CommandEntry>& commandRegistry() {
  static std::vector<CommandEntry> registry;
  return registry;
}

bool registerCommand(const char* name, Setup setup) {
  commandRegistry().push_back({name, setup});
  return true;
}

BipedModel ModelArgs::load() const { return loadModel(path, sets); }

void addModelOptions(CLI::App* cmd, ModelArgs& args, bool required) {
  auto* opt = cmd->add_option("--model", args.path, "Model YAML file (e.g. models/paper_biped.yaml)");
  if (required) opt->required();
  cmd->add_option("--set", args.sets,
                  "Override one model field by its dotted YAML path, e.g. --set ankle.stiffness=2.5 "
                  "(repeatable)")
      ->take_last()
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

void addPlantOptions(CLI::App* cmd, PlantArgs& args, const std::string& default_kind) {
  args.kind = default_kind;
  cmd->add_option("--plant", args.kind, "Plant backend: simbody (reference) or analytic (closed-form twin)")
      ->check(CLI::IsMember({"simbody", "analytic"}))
      ->capture_default_str();
  cmd->add_option("--integrator", args.options.integrator,
                  "vern7 (Verner 7(6), error-controlled, both plants) or, as before it, Simbody's "
                  "rkm, rkf, rk3, rk2 (the twin then uses RK4 at --substep)")
      ->check(CLI::IsMember({"vern7", "rkm", "rkf", "rk3", "rk2"}))
      ->capture_default_str();
  cmd->add_option("--accuracy", args.options.accuracy, "Integrator error tolerance (vern7 and Simbody's)")
      ->check(CLI::Range(1e-14, 0.5))
      ->capture_default_str();
  cmd->add_option("--fixed-step", args.options.fixed_step,
                  "Simbody fixed step in s (0: error-controlled)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--substep", args.options.substep, "Analytic twin's largest step in s (RK4's fixed step; vern7 takes at least dt/substep)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
}

void addLqrOptions(CLI::App* cmd, ControllerArgs& args) {
  cmd->add_option("--lqr-mass", args.lqr_mass,
                  "Trunk mass (kg) the LQR is designed at (default: midway between the model's "
                  "double- and single-support masses)");
}

double defaultLqrMass(const BipedModel& m) {
  return 0.5 * (m.phase.trunk_mass_double_support + m.phase.trunk_mass_single_support);
}

std::unique_ptr<Controller> makeController(const ControllerArgs& args, const BipedModel& model,
                                           double dt) {
  const std::string spec = args.policy.empty() ? args.spec : args.policy;
  if (spec == "none") return std::make_unique<ZeroController>();
  if (spec == "lqr") {
    const double mass = args.lqr_mass > 0 ? args.lqr_mass : defaultLqrMass(model);
    return std::make_unique<LqrController>(LqrController::design(model, mass, dt));
  }
  return makePolicyController(spec, model, dt);
}

State4 parseState(const std::string& text, const std::string& option) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    char* end = nullptr;
    double d = std::strtod(cell.c_str(), &end);
    if (cell.empty() || *end != '\0' || !std::isfinite(d))
      throw InputError(option + " '" + text + "': '" + cell + "' is not a finite number");
    v.push_back(d);
  }
  if (v.size() != 4)
    throw InputError(option + " '" + text + "': expected 4 numbers theta1,theta2,omega1,omega2");
  return State4(v[0], v[1], v[2], v[3]);
}

}  // namespace biped::cli
