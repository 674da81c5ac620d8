#include "cli/command.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "biped/control/lqr.h"
#include "biped/learn/estimator.h"
#include "biped/core/error.h"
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
                  "vern7 (Verner 7(6)) or dp5 (Dormand-Prince 5(4); smooth models only: far less "
                  "accurate with Coulomb friction), error-controlled, both "
                  "plants; or Simbody's own rkm, rkf, rk3, rk2 (the twin then uses RK4 at "
                  "--substep)")
      ->check(CLI::IsMember(PlantOptions::integrators()))
      ->capture_default_str();
  cmd->add_option("--accuracy", args.options.accuracy, "Integrator error tolerance (vern7's, dp5's and Simbody's)")
      ->check(CLI::Range(1e-14, 0.5))
      ->capture_default_str();
  cmd->add_option("--fixed-step", args.options.fixed_step,
                  "Simbody fixed step in s (0: error-controlled)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--substep", args.options.substep, "Analytic twin's largest step in s (RK4's fixed step; vern7 takes at least dt/substep)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  // The Simbody plant refuses a fixed step with its own integrators naming the field;
  // here it is the --fixed-step option.
  cmd->parse_complete_callback([&args] {
    const bool own = args.options.integrator == "vern7" || args.options.integrator == "dp5";
    if (args.kind == "simbody" && own && args.options.fixed_step != 0)
      throw InputError("simbody plant: --fixed-step applies to Simbody's own integrators "
                       "(rkm, rkf, rk3, rk2), not to " + args.options.integrator);
  });
}

void addLqrOptions(CLI::App* cmd, ControllerArgs& args) {
  cmd->add_option("--lqr-mass", args.lqr_mass,
                  "Trunk mass (kg) the LQR is designed at (default: midway between the model's "
                  "double- and single-support masses)");
  cmd->add_option("--lqr-estimator", args.lqr_estimator,
                  "Run the LQR behind a state estimator: kalman, or kalman:SIGMA_THETA,SIGMA_OMEGA,"
                  "SIGMA_TORQUE[,SIGMA_PUSH,GATE] (rad, rad/s, N m, N, NIS; the filter's assumed noise), as a policy trained "
                  "with estimator: kalman runs (docs/learn.md)");
}

namespace {
// "kalman", "kalman:a,b,c" or "kalman:a,b,c,d,e" → the estimator spec.
learn::EstimatorSpec parseEstimator(const std::string& text) {
  learn::EstimatorSpec e;
  const std::string kind = text.substr(0, text.find(':'));
  if (kind != "kalman")
    throw InputError("--lqr-estimator '" + text +
                     "': expected kalman or kalman:SIGMA_THETA,SIGMA_OMEGA,SIGMA_TORQUE[,SIGMA_PUSH,GATE]");
  e.kind = learn::EstimatorKind::kKalman;
  if (text.size() > kind.size()) {
    std::vector<double> v;
    std::stringstream ss(text.substr(kind.size() + 1));
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      char* end = nullptr;
      v.push_back(std::strtod(cell.c_str(), &end));
      if (cell.empty() || *end != '\0' || !std::isfinite(v.back()) || v.back() < 0)
        throw InputError("--lqr-estimator '" + text + "': '" + cell + "' is not a number >= 0");
    }
    if (v.size() != 3 && v.size() != 5)
      throw InputError("--lqr-estimator '" + text + "': expected three noise levels (or five with SIGMA_PUSH,GATE)");
    e.sigma_theta = v[0];
    e.sigma_omega = v[1];
    e.sigma_torque = v[2];
    if (v.size() == 5) {
      e.sigma_push = v[3];
      e.gate = v[4];
    }
  }
  return e;
}
}  // namespace

double defaultLqrMass(const BipedModel& m) {
  return 0.5 * (m.phase.trunk_mass_double_support + m.phase.trunk_mass_single_support);
}

std::unique_ptr<Controller> makeController(const ControllerArgs& args, const BipedModel& model,
                                           double dt) {
  const std::string spec = args.policy.empty() ? args.spec : args.policy;
  if (spec == "none") return std::make_unique<ZeroController>();
  if (spec == "lqr") {
    const double mass = args.lqr_mass > 0 ? args.lqr_mass : defaultLqrMass(model);
    auto lqr = std::make_unique<LqrController>(LqrController::design(model, mass, dt));
    if (args.lqr_estimator.empty()) return lqr;
    return std::make_unique<learn::EstimatingController>(std::move(lqr), model, dt,
                                                         parseEstimator(args.lqr_estimator));
  }
  return makePolicyController(spec, model, dt);
}

std::map<std::string, std::vector<std::string>> routeSets(const std::vector<std::string>& sets,
                                                          const std::vector<std::string>& prefixes,
                                                          const std::string& fallback) {
  std::map<std::string, std::vector<std::string>> out;
  for (const auto& p : prefixes) out[p];
  out["model"];
  out[fallback];
  for (const auto& s : sets) {
    const std::string first = s.substr(0, s.find_first_of(".="));
    const bool prefixed = s.size() > first.size() && s[first.size()] == '.';
    if (prefixed && (first == "model" || std::find(prefixes.begin(), prefixes.end(), first) != prefixes.end()))
      out[first].push_back(s.substr(first.size() + 1));
    else if (isModelPath(s.substr(0, s.find('='))))
      out["model"].push_back(s);
    else
      out[fallback].push_back(s);
  }
  return out;
}

void addThreadsOption(CLI::App* cmd, int& threads, const std::string& what) {
  cmd->add_option("--threads", threads, what + " (results do not depend on it)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
}

std::string dataFile(const std::string& rel) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(rel, ec)) return rel;
  std::vector<std::string> roots;
  if (const char* env = std::getenv("BIPED_DATA_DIR")) roots.push_back(env);
#ifdef BIPED_SOURCE_DATA_DIR
  roots.push_back(BIPED_SOURCE_DATA_DIR);
#endif
#ifdef BIPED_INSTALL_DATA_DIR
  roots.push_back(BIPED_INSTALL_DATA_DIR);
#endif
  for (const auto& root : roots) {
    const fs::path p = fs::path(root) / rel;
    if (fs::exists(p, ec)) return p.string();
  }
  return rel;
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
