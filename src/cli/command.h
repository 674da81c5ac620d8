#pragma once
// Subcommand registry and the options every subcommand shares. Each cmd_*.cc file
// registers one subcommand with a static BIPED_COMMAND(...) line; main.cc adds them
// all in name order. The subcommand files are thin: parse, call the library, print.
#include <CLI/CLI.hpp>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "biped/control/controller.h"
#include "biped/model/biped_model.h"
#include "biped/plant/plant.h"

namespace biped::cli {

using Setup = void (*)(CLI::App& root);
struct CommandEntry {
  std::string name;
  Setup setup;
};
std::vector<CommandEntry>& commandRegistry();
bool registerCommand(const char* name, Setup setup);

#define BIPED_COMMAND(name, fn) \
  static const bool biped_registered_##fn = ::biped::cli::registerCommand(name, &fn)

// --model M and --set PATH=VALUE (repeatable).
struct ModelArgs {
  std::string path;
  std::vector<std::string> sets;
  BipedModel load() const;
};
void addModelOptions(CLI::App* cmd, ModelArgs& args, bool required = true);

// --plant simbody|analytic, --integrator, --accuracy, --substep.
struct PlantArgs {
  std::string kind = "simbody";
  PlantKind plantKind() const { return plantKindFrom(kind, "--plant"); }
  PlantOptions options;
};
void addPlantOptions(CLI::App* cmd, PlantArgs& args, const std::string& default_kind);

// --controller none|lqr|POLICY_FILE and the LQR design options.
struct ControllerArgs {
  std::string spec = "none";
  double lqr_mass = 0.0;  // 0: the midpoint of the model's phase masses
  std::string policy;     // --policy P (same as --controller P)
  // --lqr-estimator: LQR seen through the state estimator a policy can use
  // (learn/estimator.h): "" none, "kalman" (default noise levels) or
  // "kalman:SIGMA_THETA,SIGMA_OMEGA,SIGMA_TORQUE"; for tables that show where a gain
  // comes from.
  std::string lqr_estimator;
};
void addLqrOptions(CLI::App* cmd, ControllerArgs& args);
// Builds the controller named by args for `model` at control period dt.
std::unique_ptr<Controller> makeController(const ControllerArgs& args, const BipedModel& model,
                                           double dt_s);
// A controller from a trained policy file (learn/), checked against `model`.
std::unique_ptr<Controller> makePolicyController(const std::string& path, const BipedModel& model,
                                                 double dt_s);
// The trunk mass an LQR is designed at by default: midway between double and single
// support, so one design holds across the 4 → 8.5 kg transition (docs/learn.md, "Why the paper cannot balance").
double defaultLqrMass(const BipedModel& model);

// --set routing for subcommands that read several files. "PREFIX.path=value" goes to
// the list of PREFIX (one of `prefixes`, e.g. "scenario", "config", "plant") without
// the prefix; "model.path=value" and a bare path whose first key is a model file's
// top-level key (isModelPath) go to "model"; every other bare path to `fallback`.
std::map<std::string, std::vector<std::string>> routeSets(const std::vector<std::string>& sets,
                                                          const std::vector<std::string>& prefixes,
                                                          const std::string& fallback = "model");

// --threads N (1..64): worker threads of a batch; results do not depend on it.
void addThreadsOption(CLI::App* cmd, int& threads, const std::string& what = "Parallel runs");

// A default file the program ships (e.g. "models/scenarios/dsp_to_ssp.yaml") from any
// working directory: `rel` if it exists here, else under $BIPED_DATA_DIR, the source
// tree of this build, or the installed data directory; else `rel` (the reader names it).
std::string dataFile(const std::string& rel);

// "a,b,c,d" → 4 numbers; throws InputError naming the option.
State4 parseState(const std::string& text, const std::string& option);

}  // namespace biped::cli
