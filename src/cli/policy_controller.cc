// --controller POLICY / --policy P in every subcommand: a trained policy.qtable,
// checked against the model it is about to drive (learn/q_policy.h).
#include <sys/stat.h>

#include <iostream>

#include "cli/command.h"
#include "biped/io/csv.h"
#include "biped/core/error.h"
#include "biped/learn/q_policy.h"

namespace biped::cli {

std::unique_ptr<Controller> makePolicyController(const std::string& path, const BipedModel& model,
                                                 double dt) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw InputError("unknown controller '" + path +
                     "' (expected none, lqr or the path of a policy.qtable file)");
  learn::Policy policy = learn::readPolicy(path);
  const learn::PolicyFit fit = learn::checkPolicyFit(policy, path, model, dt);
  if (fit.dt_mismatch)  // the period is the --dt option here
    throw InputError(path + ": the policy was trained at control period dt = " + io::formatDouble(policy.info.dt) +
                     " s and cannot run at dt = " + io::formatDouble(dt) +
                     " s (its actions are held for its own dt); run with --dt " + io::formatDouble(policy.info.dt) +
                     " or retrain");
  if (!fit.refusal.empty()) throw InputError(fit.refusal);
  for (const auto& w : fit.warnings) std::cerr << "biped: warning: " << w << "\n";
  return learn::makePolicyController(policy, path, "q-policy");
}

}  // namespace biped::cli
