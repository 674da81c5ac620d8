// biped record: a synthetic recorded log (LQR balancing plus an excitation torque,
// sensor noise on the measured columns) for trying out identification.
#include <cstdio>

#include "cli/command.h"
#include "cli/identify_options.h"
#include "biped/identify/recorder.h"
#include "biped/io/atomic_file.h"
#include "biped/io/csv.h"
#include "biped/io/json.h"
#include "biped/model/model_yaml.h"

namespace biped::cli {
namespace {

struct Args {
  ModelArgs model;
  PlantArgs plant;
  ControllerArgs controller;
  identify::RecordOptions rec;
  std::string initial = "0,0,0,0";
  std::string excitation = "chirp";  // parsed into rec.excitation.kind
  std::string out;
};

void run(Args& a) {
  const BipedModel model = a.model.load();
  a.rec.initial = parseState(a.initial, "--initial");
  a.rec.plant = a.plant.plantKind();
  a.rec.plant_options = a.plant.options;
  a.rec.lqr_mass = a.controller.lqr_mass > 0 ? a.controller.lqr_mass : defaultLqrMass(model);
  const identify::RecordResult r = identify::record(model, a.rec);
  const auto& ex = a.rec.excitation;
  // The log is plain CSV; what made it goes to a JSON beside it.
  io::Json meta = io::Json::object();
  meta.set("command", "biped record");
  meta.set("model", a.model.path);
  meta.set("model_hash", modelHashHex(model));
  io::Json sets = io::Json::array();
  for (const auto& s : a.model.sets) sets.push(s);
  meta.set("set", sets);
  meta.set("plant", plantKindName(a.rec.plant));
  meta.set("lqr_mass", a.rec.lqr_mass);
  meta.set("controller_rate_hz", a.rec.rate_hz);
  meta.set("control_at_rows", a.rec.control_at_rows);
  meta.set("log_rate_hz", a.rec.log_rate_hz);
  meta.set("log_jitter_s", a.rec.log_jitter_s);
  const bool own_clock = (a.rec.log_rate_hz > 0 || a.rec.log_jitter_s > 0) && !a.rec.control_at_rows;
  meta.set("torque_timing", own_clock ? "held_sampled" : "zoh");
  meta.set("excitation", identify::excitationName(ex.kind));
  meta.set("amplitude", ex.amplitude);
  meta.set("f_min", ex.f_min);
  meta.set("f_max", ex.f_max);
  meta.set("noise", a.rec.noise);
  meta.set("velocity_noise", r.velocity_noise);
  meta.set("quantization", a.rec.quantization);
  meta.set("outlier_rows", static_cast<unsigned long>(r.outliers));
  meta.set("seed", static_cast<unsigned long>(a.rec.seed));
  meta.set("ankle_delay", model.ankle.delay);
  meta.set("knee_delay", model.knee.delay);
  r.measured.writeCsv(a.out);
  io::writeFileAtomic(io::metadataPath(a.out), meta.dump(2) + "\n");
  std::printf("wrote %s: %zu rows over %.3f s, %zu controller commands at %g Hz%s\n", a.out.c_str(),
              r.measured.samples.size(), r.measured.samples.back().t, r.commands, a.rec.rate_hz,
              own_clock ? " (a logger clock of its own: each row holds the command in force at its instant; "
                          "identify with --torque-timing held_sampled)"
                        : " (torque held between rows)");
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
  cmd->add_option("--rate", r.rate_hz,
                  "Control rate in Hz (the command is held until the next); also the log's rate unless --log-rate")
      ->capture_default_str();
  cmd->add_option("--log-rate", r.log_rate_hz,
                  "Logger rate in Hz, a clock apart from the controller's: each row holds the command in force "
                  "at its instant (identify with --torque-timing held_sampled --controller-rate RATE); 0: rows at "
                  "the control instants")
      ->capture_default_str();
  cmd->add_option("--log-jitter", r.log_jitter_s,
                  "Each logger step is 1/log-rate plus a uniform jitter of +- this many s (uneven rows)")
      ->capture_default_str();
  cmd->add_flag("--control-at-rows", r.control_at_rows,
                "The controller runs at the logger's (uneven) rows: the torque is held exactly from row to row");
  cmd->add_option("--quantization", r.quantization,
                  "Encoder resolution of the angles in rad (measured angles rounded to it; 0: none)")
      ->capture_default_str();
  cmd->add_option("--excitation", args->excitation, "Excitation torque: multisine, chirp or none")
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
  cmd->add_option("--seed", r.seed, "Seed of the noise, the logger's clock and the glitches (SplitMix64)")
      ->capture_default_str();
  cmd->add_option("--initial", args->initial, "Initial state theta1,theta2,omega1,omega2")
      ->capture_default_str();
  cmd->add_option("--fall-angle", r.fall_angle, "Fail if |theta1| or |theta2| exceeds this (rad)")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Log CSV to write (time,theta1,theta2,omega1,omega2,tau1,tau2,trunk_mass; docs/formats.md)")->required();
  cmd->callback([args] {
    args->rec.excitation.kind = parseExcitationKind(args->excitation);
    run(*args);
  });
}

}  // namespace

BIPED_COMMAND("record", setup);

}  // namespace biped::cli
