// Balance the paper's biped with LQR on the Simbody plant through the double- to
// single-support transition (trunk mass 4 → 8.5 kg over 0.5 s at t = 1 s).
// Prints the final state and "balanced: yes" when it stayed inside the failure bounds.
#include <cstdio>

#include "biped/control/lqr.h"
#include "biped/control/metrics.h"
#include "biped/control/trajectory.h"
#include "biped/model/model_yaml.h"
#include "biped/plant/simbody_plant.h"

int main() {
  // The paper's model (models/paper_biped.yaml) with a time schedule for the trunk mass.
  const biped::BipedModel model = biped::parseModel(R"(
shank: {length: 0.2, mass: 0.5}
trunk: {length: 0.2, mass: 8.5}
ankle: {stiffness: 0.01, damping: 0.001, torque_limit: 10}
knee: {}
phase:
  trunk_mass_double_support: 4.0
  trunk_mass_single_support: 8.5
  schedule: time
  transitions: [{start: 1.0, duration: 0.5, to: single}]
)", "balance_lqr model");

  // One LQR designed at the middle of the two support phases holds across both.
  const biped::LqrController lqr = biped::LqrController::design(model, 6.25, model.control_dt);
  biped::SimbodyPlant plant(model);
  biped::LqrController controller = lqr;
  const biped::Trajectory run =
      biped::rollout(plant, controller, biped::State4(0.03, -0.02, 0.0, 0.0), 5.0, model.control_dt);

  const biped::Sample& last = run.samples.back();
  const bool balanced = biped::firstFailure(run, biped::FailureBounds{}) < 0;
  std::printf("t = %.2f s, trunk mass %.1f kg, theta1 = %.2e rad, theta2 = %.2e rad\n", last.t,
              last.trunk_mass, last.x[0], last.x[1]);
  std::printf("balanced: %s\n", balanced ? "yes" : "no");
  return balanced ? 0 : 1;
}
