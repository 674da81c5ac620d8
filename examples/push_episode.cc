// Drive the episode engine step by step: the paper's biped on Simbody in single
// support under LQR, measured through noisy sensors, with a 5 ms actuation delay,
// torque noise on the ankle motor and a 0.6 N s push on the trunk at t = 1 s.
// Prints the largest lean after the push and "recovered: yes" when it stayed upright.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "biped/control/episode.h"
#include "biped/control/lqr.h"
#include "biped/model/model_yaml.h"

int main() {
  const biped::BipedModel model = biped::parseModel(R"(
shank: {length: 0.2, mass: 0.5}
trunk: {length: 0.2, mass: 8.5}
ankle: {stiffness: 0.01, damping: 0.001, torque_limit: 10}
knee: {}
phase: {trunk_mass_double_support: 4.0, trunk_mass_single_support: 8.5}
)", "push_episode model");

  // What the robot is and what happens to it (immutable while the episode runs).
  biped::EpisodeSpec spec = biped::EpisodeSpec::of(model, biped::PlantKind::kSimbody);
  spec.disturbances.sensor_sigma = {0.002, 0.002, 0.05, 0.05};  // rad, rad, rad/s, rad/s
  spec.disturbances.torque_noise_Nm = 0.2;
  spec.disturbances.actuation.delay = {0.005, 0.005};          // s (LQR falls at 10 ms)
  spec.disturbances.pushes.push_back({1.0, 1.1, 6.0, biped::Torque2::Zero()});  // 6 N for 0.1 s

  biped::LqrController lqr = biped::LqrController::design(model, 8.5, spec.dt_s);
  biped::Episode episode(spec);
  episode.reset(biped::State4(0.02, -0.01, 0.0, 0.0),
                biped::NoiseStreams::two(biped::Rng(1), biped::Rng(2)));  // seeded noise
  double lean = 0.0;
  bool upright = true;
  while (episode.time() < 4.0 - 1e-9) {
    // The controller sees only the measurement (and the trunk mass it is told).
    const biped::StepResult r = episode.step(lqr.act(episode.observation()));
    if (r.failed()) {
      std::printf("fell at t = %.2f s (%s)\n", episode.time(), biped::failureName(r.failure));
      upright = false;
      break;
    }
    if (episode.time() > 1.0) lean = std::max(lean, std::fabs(episode.state()[0]));
  }
  std::printf("largest |theta1| after the push: %.4f rad\n", lean);
  std::printf("recovered: %s\n", upright ? "yes" : "no");
  return upright ? 0 : 1;
}
