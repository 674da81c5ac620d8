// biped record: a synthetic recorded log (LQR balancing plus an excitation torque,
// sensor noise on the measured columns) for trying out identification.
#include <cstdio>

#include "cli/command.h"
#include "biped/identify/recorder.h"
#include "biped/io/csv.h"
#include "biped/model/model_yaml.h"

namespace biped::cli {
namespace {

struct Args {
  ModelArgs model;
  PlantArgs plant;
  ControllerArgs controller;
  identify::RecordOptions rec;
  std::string initial = "0,0,0,0";
  std::string out;
};

void run(Args& a) {
  const BipedModel model = a.model.load();
  a.rec.initial = parseState(a.initial, "--initial");
  a.rec.plant = a.plant.kind;
  a.rec.plant_options = a.plant.options;
  a.rec.lqr_mass = a.controller.lqr_mass > 0 ? a.controller.lqr_mass : defaultLqrMass(model);
  const identify::RecordResult r = identify::record(model, a.rec);
  const auto& ex = a.rec.excitation;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "biped record: plant %s, LQR at %g kg, %g Hz, excitation %s %g N m over %g-%g Hz, "
                "noise %g rad / %g rad/s, %zu outlier rows, seed %llu, model %s (hash %s)",
                a.rec.plant.c_str(), a.rec.lqr_mass, a.rec.rate_hz, ex.kind.c_str(), ex.amplitude,
                ex.f_min, ex.f_max, a.rec.noise, r.velocity_noise, r.outliers,
                static_cast<unsigned long long>(a.rec.seed), a.model.path.c_str(),
                modelHashHex(model).c_str());
  std::string comment = buf;
  for (const auto& s : a.model.sets) comment += " --set " + s;
  r.measured.writeCsv(a.out, comment);
  std::printf("wrote %s: %zu rows over %.3f s at %g Hz (torque held between rows)\n", a.out.c_str(),
              r.measured.samples.size(), r.measured.samples.back().t, a.rec.rate_hz);
  std::printf("max |theta1| = %.4f rad, max |theta2| = %.4f rad, max |tau1| = %.3f N m, "
              "max |tau2| = %.3f N m, torque at its limit in %.1f %% of rows\n",
              r.max_theta[0], r.max_theta[1], r.max_tau[0], r.max_tau[1], 100.0 * r.saturated);
}

void setup(CLI::App& root) {
  auto args = std::make_shared<Args>();
  auto* cmd = root.add_subcommand(
      "record", "Write a synthetic recorded log: LQR balancing plus an excitation torque, with sensor noise");
  addModelOptions(cmd, args->model);
  addPlantOptions(cmd, args->plant, "simbody");
  addLqrOptions(cmd, args->controller);
  auto& r = args->rec;
  cmd->add_option("--duration", r.duration_s, "Recorded time in s")->capture_default_str();
  cmd->add_option("--rate", r.rate_hz, "Sample and control rate in Hz (torque held between samples)")
      ->capture_default_str();
  cmd->add_option("--excitation", r.excitation.kind, "Excitation torque: multisine, chirp or none")
      ->check(CLI::IsMember({"multisine", "chirp", "none"}))
      ->capture_default_str();
  cmd->add_option("--amplitude", r.excitation.amplitude, "Peak excitation torque in N m")
      ->capture_default_str();
  cmd->add_option("--fmin", r.excitation.f_min, "Lowest excitation frequency in Hz")->capture_default_str();
  cmd->add_option("--fmax", r.excitation.f_max, "Highest excitation frequency in Hz")->capture_default_str();
  cmd->add_option("--components", r.excitation.components, "Multisine: number of sines")
      ->capture_default_str();
  cmd->add_option("--noise", r.noise, "Angle sensor noise sigma in rad")->capture_default_str();
  cmd->add_option("--velocity-noise", r.velocity_noise,
                  "Rate sensor noise sigma in rad/s (default: 10/s times --noise)");
  cmd->add_option("--outliers", r.outlier_fraction,
                  "Share of rows with a logging glitch (e.g. 0.01); the controller saw clean values")
      ->capture_default_str();
  cmd->add_option("--outlier-size", r.outlier_size, "Glitch sigma on the angles in rad (rates alike)")
      ->capture_default_str();
  cmd->add_option("--seed", r.seed, "Seed of the noise (std::mt19937_64)")->capture_default_str();
  cmd->add_option("--initial", args->initial, "Initial state theta1,theta2,omega1,omega2")
      ->capture_default_str();
  cmd->add_option("--fall-angle", r.fall_angle, "Fail if |theta1| or |theta2| exceeds this (rad)")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Log CSV to write (SPEC columns)")->required();
  cmd->callback([args] { run(*args); });
}

}  // namespace

BIPED_COMMAND("record", setup);

}  // namespace biped::cli
