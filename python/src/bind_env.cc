// The core of biped.gym.BalanceEnv: one episode at a time of the plant a training config
// and a scenario describe, stepped from Python. Per episode: the plant drawn from the
// config's randomize: section (the identification's covariance with uncertainty=),
// the scenario's phase schedule, mismatch, pushes, sensor noise, actuation delay, lag
// and torque noise, both as one episode of the engine (control/episode.h) that the
// scenario runner and the trainer drive; the reward the trainer's. Every draw comes
// from streams of (seed, purpose, episode).
#include <chrono>
#include <cmath>
#include <optional>

#include "biped/core/error.h"
#include "biped/core/random.h"
#include "biped/learn/randomize.h"
#include "biped/learn/train_config.h"
#include "biped/model/mass_schedule.h"
#include "biped/model/model_yaml.h"
#include "biped/control/episode.h"
#include "biped/plant/plant.h"
#include "biped/scenario/scenario_spec.h"
#include "common.h"

namespace biped::python {

namespace {

// Stream purposes of the environment (apart from training's and the runner's).
enum EnvStream : uint64_t { kEnvInitial = 101, kEnvDraw = 102, kEnvSensor = 103, kEnvTorque = 104, kEnvPush = 105 };

struct EnvPush {
  double start, end, force;
  Torque2 pulse;
  bool is_torque;
};

class EnvCore {
 public:
  EnvCore(const Model& model, const learn::TrainConfig& cfg, std::optional<scenario::ScenarioSpec> scen,
          std::string plant_kind, PlantOptions options, long max_steps)
      : model_(model), cfg_(cfg), scen_(std::move(scen)), kind_(plantKindFrom(plant_kind, "plant")), options_(std::move(options)) {
    cfg_.validate("training config");
    if (scen_) scen_->validate();
    dt_ = scen_ && scen_->dt ? *scen_->dt : cfg_.dt > 0 ? cfg_.dt : model_.m.control_dt;
    max_steps_ = max_steps > 0 ? max_steps : scen_ ? std::lround(scen_->duration / dt_) : cfg_.max_steps;
    if (max_steps_ < 1) throw InputError("max_steps must be >= 1");
    for (double a : cfg_.ankle_levels)
      for (double k : cfg_.knee_levels) levels_.emplace_back(a, k);
    if (scen_) scen_->plantModel(model_.m);  // a bad mismatch fails here, not at reset
  }

  // `x0` (if given) replaces the drawn initial state (the draws are made all the same).
  py::array_t<double> reset(uint64_t seed, uint64_t episode, std::optional<State4> x0_given = std::nullopt) {
    Rng init = Rng::stream(seed, kEnvInitial, episode);
    Rng draw_rng = Rng::stream(seed, kEnvDraw, episode);
    Rng push_rng = Rng::stream(seed, kEnvPush, episode);
    const Rng sensor_rng = Rng::stream(seed, kEnvSensor, episode);
    const Rng torque_rng = Rng::stream(seed, kEnvTorque, episode);

    learn::EpisodeDraw d;
    d.plant_model = model_.m;
    if (cfg_.randomize.active()) d = learn::drawEpisode(cfg_.randomize, model_.m, draw_rng, 1.0);
    BipedModel pm = d.model_varied ? d.plant_model : model_.m;
    if (scen_) pm = scen_->plantModel(pm);
    pm.trunk.mass *= d.trunk_scale;
    pm.phase.trunk_mass_double_support *= d.trunk_scale;
    pm.phase.trunk_mass_single_support *= d.trunk_scale;
    spec_.model = pm;
    spec_.plant_kind = kind_;
    spec_.plant_options = options_;
    spec_.dt_s = dt_;
    spec_.bounds = cfg_.failure;
    if (scen_) {
      spec_.carried = scen_->phase.schedule(pm);
      spec_.told = scen_->phase.schedule(model_.m);
    } else if (cfg_.random_mass) {
      const double told = init.uniform(cfg_.mass_min, cfg_.mass_max);
      spec_.carried = MassSchedule::constant(told * d.trunk_scale);
      spec_.told = MassSchedule::constant(told);
    } else {
      spec_.carried = MassSchedule::fromModel(pm);
      spec_.told = MassSchedule::fromModel(model_.m);
    }

    State4 x0;
    if (scen_) {
      for (int i = 0; i < 4; ++i) x0[i] = scen_->initial[i] + scen_->randomize.initial[i] * init.uniform(-1.0, 1.0);
    } else {
      for (int i = 0; i < 4; ++i) x0[i] = init.uniform(-cfg_.initial[i], cfg_.initial[i]);
    }

    if (x0_given) x0 = *x0_given;

    Disturbances& dist = spec_.disturbances;
    dist.pushes.clear();
    if (scen_)
      for (const auto& p : scen_->pushes) {
        const double start = std::max(0.0, p.time + scen_->randomize.push_time * push_rng.uniform(-1.0, 1.0));
        PushEvent ev{start, start + p.duration, p.is_torque ? 0.0 : p.force, Torque2::Zero()};
        if (p.is_torque) ev.torque_Nm = Torque2(p.torque[0], p.torque[1]);
        dist.pushes.push_back(ev);
      }
    if (d.push) dist.pushes.push_back({d.push_time, d.push_time + d.push_duration, d.push_force, Torque2::Zero()});
    // The scenario's and the draw's noise are independent: their variances add.
    for (int i = 0; i < 4; ++i) {
      const double s = scen_ ? scen_->sensor_noise.sigma[i] : 0.0;
      dist.sensor_sigma[i] = std::sqrt(s * s + d.sensor_sigma[i] * d.sensor_sigma[i]);
    }
    const double st = scen_ ? scen_->actuation.torque_noise : 0.0;
    dist.torque_noise_Nm = std::sqrt(st * st + d.torque_sigma * d.torque_sigma);
    const double delay = (scen_ ? scen_->actuation.delay + scen_->actuation.delay_steps * dt_ : 0.0) + d.delay;
    dist.actuation.delay = {delay, delay};
    dist.actuation.lag = (scen_ ? scen_->actuation.lag : 0.0) + d.lag;
    draw_ = d;
    if (!ep_) ep_ = std::make_unique<Episode>(spec_);
    ep_->reset(spec_, x0, NoiseStreams::two(sensor_rng, torque_rng));
    steps_ = 0;
    prev_ = 0.0;
    applied_ = Torque2::Zero();
    done_ = false;
    started_ = true;
    observe();
    return array(obs_.data(), 5);
  }

  struct EnvStep {
    double reward;
    bool terminated, truncated;
  };

  // The step itself, without Python objects (what time_steps measures).
  EnvStep advanceStep(double ankle, double knee) {
    if (!started_) throw InputError("BalanceEnv: step() before reset()");
    if (done_) throw InputError("BalanceEnv: step() after the episode ended; call reset()");
    if (!std::isfinite(ankle) || !std::isfinite(knee)) throw InputError("BalanceEnv: action is not finite");
    const Torque2 command = ep_->clampTorque(Torque2(ankle, knee));
    const biped::StepResult res = ep_->step(command);
    const bool failed = res.failed();
    applied_ = res.applied;
    ++steps_;
    const State4 x = ep_->state();
    double r;
    if (failed) {
      r = cfg_.reward.failure;
      if (res.failure != Failure::kSimulation) ep_->measure();  // the terminal state, measured
    } else {
      const auto& rw = cfg_.reward;
      const double du = command[0] - prev_;
      r = rw.step - rw.angle_cost * (x[0] * x[0] + x[1] * x[1]) - rw.rate_cost * (x[2] * x[2] + x[3] * x[3]) -
          rw.torque_cost * command[0] * command[0] - rw.torque_rate_cost * du * du;
    }
    prev_ = command[0];
    const bool truncated = !failed && steps_ >= max_steps_;
    done_ = failed || truncated;
    observe();
    return {r, failed, truncated};
  }

  py::tuple step(double ankle, double knee) {
    const EnvStep s = advanceStep(ankle, knee);
    const State4 x = ep_->state();
    py::dict info;
    info["time"] = ep_->time();
    info["state"] = array(x.data(), 4);
    info["torque"] = array(applied_.data(), 2);
    info["trunk_mass"] = ep_->carriedMass();  // carried from now on
    return py::make_tuple(array(obs_.data(), 5), s.reward, s.terminated, s.truncated, info);
  }

  // Seconds per step of `n` steps in C++ alone under the linear feedback u = -k·obs
  // (a new episode when one ends; resets not counted), for the benchmark table.
  double timeSteps(long n, const std::vector<double>& k, uint64_t seed) {
    if (k.size() != 4) throw InputError("time_steps: k needs 4 gains");
    double total = 0.0;
    uint64_t episode = 0;
    reset(seed, episode);
    py::gil_scoped_release nogil;
    for (long i = 0; i < n;) {
      const auto t0 = std::chrono::steady_clock::now();
      long j = i;
      for (; j < n; ++j) {
        const double u = -(k[0] * obs_[0] + k[1] * obs_[1] + k[2] * obs_[2] + k[3] * obs_[3]);
        const EnvStep s = advanceStep(u, 0.0);
        if (s.terminated || s.truncated) {
          ++j;
          break;
        }
      }
      total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      i = j;
      if (done_) {
        py::gil_scoped_acquire gil;
        reset(seed, ++episode);
      }
    }
    return total / static_cast<double>(n);
  }

  py::tuple stepIndex(long a) {
    if (a < 0 || a >= static_cast<long>(levels_.size()))
      throw InputError("BalanceEnv: action " + std::to_string(a) + " outside 0.." + std::to_string(levels_.size() - 1));
    return step(levels_[static_cast<size_t>(a)].first, levels_[static_cast<size_t>(a)].second);
  }

  double dt() const { return dt_; }
  long maxSteps() const { return max_steps_; }
  const std::vector<std::pair<double, double>>& levels() const { return levels_; }
  double torqueLimit(int j) const { return j == 0 ? model_.m.ankle.torque_limit : model_.m.knee.torque_limit; }
  double time() const { return ep_ ? ep_->time() : 0.0; }
  py::array_t<double> state() const {
    if (!ep_) throw InputError("BalanceEnv: no episode yet; call reset()");
    return array(ep_->state().data(), 4);
  }
  const learn::TrainConfig& config() const { return cfg_; }
  py::dict episodeInfo() const {
    py::dict d;
    if (!started_) return d;
    const Disturbances& dist = ep_->spec().disturbances;
    d["plant_model"] = Model{ep_->plant().model(), "episode plant"};
    d["trunk_scale"] = draw_.trunk_scale;
    d["sensor_sigma"] = std::vector<double>(dist.sensor_sigma.begin(), dist.sensor_sigma.end());
    d["torque_sigma"] = draw_.torque_sigma;
    d["delay"] = dist.actuation.delay[0];
    d["lag"] = dist.actuation.lag;
    py::list pushes;
    for (const auto& p : dist.pushes) pushes.append(py::make_tuple(p.start_s, p.end_s, p.force_N));
    d["pushes"] = pushes;
    return d;
  }

 private:
  // What the agent observes: the episode's measurement and the mass it is told.
  void observe() {
    const Observation& o = ep_->observation();
    obs_ = {o.x[0], o.x[1], o.x[2], o.x[3], o.trunk_mass};
  }

  Model model_;
  learn::TrainConfig cfg_;
  std::optional<scenario::ScenarioSpec> scen_;
  PlantKind kind_;
  PlantOptions options_;
  double dt_ = 0.02;
  long max_steps_ = 0;
  std::vector<std::pair<double, double>> levels_;

  EpisodeSpec spec_;             // this episode's (storage reused between episodes)
  std::unique_ptr<Episode> ep_;
  learn::EpisodeDraw draw_;
  long steps_ = 0;
  double prev_ = 0.0;
  Torque2 applied_ = Torque2::Zero();
  bool done_ = false, started_ = false;
  std::array<double, 5> obs_{};
};

}  // namespace

void bindEnv(py::module_& m) {
  py::class_<EnvCore>(m, "EnvCore", "The C++ side of biped.gym.BalanceEnv")
      .def(py::init([](const Model& model, py::object config, const std::vector<std::string>& set,
                       py::object uncertainty, double uncertainty_scale, py::object scenario_path,
                       const std::vector<std::string>& scenario_set, const std::string& plant,
                       const std::string& integrator, double accuracy, long max_steps) {
             learn::TrainConfig cfg =
                 learn::loadTrainConfig(config.is_none() ? std::string() : py::str(config).cast<std::string>(), set);
             if (!uncertainty.is_none())
               cfg.randomize.uncertainty =
                   learn::readUncertainty(py::str(uncertainty).cast<std::string>(), model.m, uncertainty_scale);
             std::optional<scenario::ScenarioSpec> scen;
             if (!scenario_path.is_none()) scen = scenario::loadScenario(py::str(scenario_path), scenario_set);
             PlantOptions o;
             if (!integrator.empty()) o.integrator = integrator;
             if (accuracy > 0) o.accuracy = accuracy;
             o.validate("plant options");
             return std::make_unique<EnvCore>(model, cfg, std::move(scen), plant, o, max_steps);
           }),
           py::arg("model"), py::arg("config"), py::arg("set"), py::arg("uncertainty"), py::arg("uncertainty_scale"),
           py::arg("scenario"), py::arg("scenario_set"), py::arg("plant"), py::arg("integrator"), py::arg("accuracy"),
           py::arg("max_steps"))
      .def(
          "reset",
          [](EnvCore& e, uint64_t seed, uint64_t episode, py::object x0) {
            return x0.is_none() ? e.reset(seed, episode) : e.reset(seed, episode, toState(x0, "reset: x0"));
          },
          py::arg("seed"), py::arg("episode"), py::arg("x0") = py::none())
      .def("step", &EnvCore::step, py::arg("ankle"), py::arg("knee") = 0.0)
      .def("step_index", &EnvCore::stepIndex, py::arg("action"))
      .def("time_steps", &EnvCore::timeSteps, py::arg("n"), py::arg("k"), py::arg("seed") = 0,
           "Seconds per step of n steps in C++ alone (benchmark)")
      .def_property_readonly("dt", &EnvCore::dt)
      .def_property_readonly("max_steps", &EnvCore::maxSteps)
      .def_property_readonly("levels", &EnvCore::levels)
      .def("torque_limit", &EnvCore::torqueLimit, py::arg("joint"))
      .def_property_readonly("time", &EnvCore::time)
      .def_property_readonly("state", &EnvCore::state)
      .def_property_readonly("bounds", [](const EnvCore& e) {
        return py::make_tuple(e.config().failure.theta1, e.config().failure.theta2);
      })
      .def_property_readonly("reward_failure", [](const EnvCore& e) { return e.config().reward.failure; })
      .def_property_readonly("randomized", [](const EnvCore& e) { return e.config().randomize.active(); })
      .def("episode_info", &EnvCore::episodeInfo);
}

}  // namespace biped::python
