// biped simulate: one run of a controller (or a torque sequence) on a plant, written
// as the trajectory CSV (docs/formats.md, motion logs).
#include <cmath>
#include <cstdio>

#include "cli/command.h"
#include "biped/control/trajectory.h"
#include "biped/io/atomic_file.h"
#include "biped/io/csv.h"
#include "biped/core/error.h"
#include "biped/io/json.h"
#include "biped/model/model_yaml.h"
#include "biped/report/plots.h"

namespace biped::cli {
namespace {

// Replays `time,tau1[,tau2]`, each row held until the next.
class TorqueSequence final : public Controller {
 public:
  explicit TorqueSequence(const std::string& path) {
    auto table = io::CsvTable::read(path);
    t_ = table.column("time");
    tau1_ = table.column("tau1");
    tau2_ = table.has("tau2") ? table.column("tau2") : std::vector<double>(t_.size(), 0.0);
    for (size_t i = 1; i < t_.size(); ++i)
      if (!(t_[i] > t_[i - 1]))
        throw InputError(path + ":" + std::to_string(table.line(i)) +
                         ": column 'time': not strictly increasing (" + io::formatDouble(t_[i]) +
                         " after " + io::formatDouble(t_[i - 1]) + ")");
  }
  Torque2 act(const Observation& obs) override {
    // Last row with time <= t (+ a rounding margin); zero before the first row.
    size_t i = 0;
    while (i < t_.size() && t_[i] <= obs.t + 1e-9) ++i;
    if (i == 0) return Torque2::Zero();
    return Torque2(tau1_[i - 1], tau2_[i - 1]);
  }
  std::string name() const override { return "torque-csv"; }
  std::unique_ptr<Controller> clone() const override { return std::make_unique<TorqueSequence>(*this); }

 private:
  std::vector<double> t_, tau1_, tau2_;
};

struct Args {
  ModelArgs model;
  PlantArgs plant;
  ControllerArgs controller;
  std::string initial = "0.05,0,0,0";
  double duration = 10.0;
  double dt = 0.0;
  std::string torque_csv;
  std::string out;
  std::string plots;
};

void run(const Args& a) {
  const BipedModel model = a.model.load();
  const double dt = a.dt > 0 ? a.dt : model.control_dt;
  if (!(a.duration > 0)) throw InputError("--duration must be > 0 s");
  const State4 x0 = parseState(a.initial, "--initial");
  auto plant = makePlant(a.plant.plantKind(), model, a.plant.options);
  std::unique_ptr<Controller> ctl;
  if (!a.torque_csv.empty()) ctl = std::make_unique<TorqueSequence>(a.torque_csv);
  else ctl = makeController(a.controller, model, dt);
  const Trajectory tr = rollout(*plant, *ctl, x0, a.duration, dt);
  const std::string what = "plant " + plant->name() + ", controller " + ctl->name();
  tr.writeCsv(a.out);
  io::Json meta = io::Json::object();
  meta.set("command", "biped simulate");
  meta.set("plant", plant->name());
  meta.set("controller", ctl->name());
  meta.set("dt", dt);
  meta.set("model", a.model.path);
  meta.set("model_hash", modelHashHex(model));
  io::writeFileAtomic(io::metadataPath(a.out), meta.dump());
  double max1 = 0, max2 = 0;
  for (auto& s : tr.samples) {
    max1 = std::max(max1, std::fabs(s.x[0]));
    max2 = std::max(max2, std::fabs(s.x[1]));
  }
  const State4 xf = tr.samples.back().x;
  std::printf("wrote %s: %zu rows over %.3f s (%s)\n", a.out.c_str(), tr.samples.size(),
              tr.samples.back().t, what.c_str());
  std::printf("max |theta1| = %.4f rad, max |theta2| = %.4f rad; final state (%.3g, %.3g, %.3g, %.3g)\n",
              max1, max2, xf[0], xf[1], xf[2], xf[3]);
  if (!a.plots.empty()) {
    report::PlotBounds b;
    b.torque_limit1 = model.ankle.torque_limit;
    b.torque_limit2 = model.knee.torque_limit;
    io::ensureDirectory(a.plots);
    report::writeTrajectoryPlots(report::plotData(tr), a.plots, what, b);
    std::string dir = a.plots;
    while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
    std::printf("plots in %s (phase_theta1.svg, phase_theta2.svg, time_series.svg)\n",
                io::joinPath(dir, "").c_str());
  }
}

void setup(CLI::App& root) {
  auto args = std::make_shared<Args>();
  auto* cmd = root.add_subcommand("simulate", "Simulate one run and write its trajectory CSV");
  addModelOptions(cmd, args->model);
  addPlantOptions(cmd, args->plant, "simbody");
  cmd->add_option("--initial", args->initial, "Initial state theta1,theta2,omega1,omega2 (rad, rad/s)")
      ->capture_default_str();
  cmd->add_option("--duration", args->duration, "Simulated time in s")->capture_default_str();
  cmd->add_option("--dt", args->dt, "Control period in s (default: the model's control_dt, 0.02)");
  auto* tcsv = cmd->add_option("--torque-csv", args->torque_csv,
                               "Open-loop torques: CSV time,tau1[,tau2], each row held until the next");
  cmd->add_option("--controller", args->controller.spec,
                  "Controller: none, lqr, or the path of a policy.qtable")
      ->capture_default_str()
      ->excludes(tcsv);
  addLqrOptions(cmd, args->controller);
  cmd->add_option("--out", args->out, "Trajectory CSV to write")->required();
  cmd->add_option("--plots", args->plots, "Also write SVG phase portraits and time series here");
  cmd->callback([args] { run(*args); });
}

}  // namespace

BIPED_COMMAND("simulate", setup);

}  // namespace biped::cli
