// Identify the ankle's spring and damper from a recorded log: record 20 s of the
// paper's biped balancing under LQR with a chirp excitation and sensor noise (a
// synthetic robot whose truth is known), write it as a log CSV, read it back and fit.
// Prints each fitted parameter with its 95 % interval and the truth.
#include <cstdio>
#include <string>

#include "biped/identify/identify.h"
#include "biped/identify/recorder.h"
#include "biped/model/model_yaml.h"

int main(int argc, char** argv) {
  const std::string log_path = argc > 1 ? argv[1] : "identify_log_example.csv";
  const std::string model_text = R"(
shank: {length: 0.2, mass: 0.5}
trunk: {length: 0.2, mass: 8.5}
ankle: {stiffness: 0.01, damping: 0.001, torque_limit: 10}
knee: {}
)";
  const biped::BipedModel prior = biped::parseModel(model_text, "prior");
  // The robot: a stiffer, damped ankle the identification has to find.
  const biped::BipedModel robot =
      biped::parseModel(model_text, "robot", {"ankle.stiffness=2.5", "ankle.damping=0.15"});

  biped::identify::RecordOptions rec;
  rec.duration_s = 20.0;
  rec.lqr_mass = 8.5;
  rec.seed = 1;
  const biped::identify::RecordResult log = biped::identify::record(robot, rec);
  log.measured.writeCsv(log_path);

  biped::identify::IdentifyOptions opt;
  opt.fit = {biped::identify::Target::kAnkleStiffness, biped::identify::Target::kAnkleDamping};
  opt.method = biped::identify::FitMethod::kEquation;
  const std::vector<biped::identify::PreparedLog> logs = {biped::identify::prepareLog(
      biped::identify::readMotionLog(log_path), prior, opt.differentiator)};
  const biped::identify::IdentifyResult r = biped::identify::identify(prior, logs, opt);
  for (const auto& e : r.estimates)
    std::printf("%s = %.4g, 95 %% interval [%.4g, %.4g], truth %.4g\n", e.path.c_str(), e.value,
                e.lo, e.hi, biped::fieldValue(robot, e.path));
  return 0;
}
