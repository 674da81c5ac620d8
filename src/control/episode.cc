// The episode engine (control/episode.h).
#include "biped/control/episode.h"

#include <cmath>

#include "biped/core/error.h"
#include "biped/io/format.h"

namespace biped {

namespace {

// Whether two models give the same plant up to its trunk-mass schedule (the episode
// sets the schedule itself), compared field by field without allocating.
bool sameLink(const LinkParams& a, const LinkParams& b) {
  return a.length == b.length && a.mass == b.mass && a.com == b.com && a.inertia == b.inertia;
}
bool sameJoint(const JointParams& a, const JointParams& b) {
  return a.stiffness == b.stiffness && a.damping == b.damping && a.coulomb == b.coulomb &&
         a.coulomb_velocity == b.coulomb_velocity && a.armature == b.armature &&
         a.torque_gain == b.torque_gain &&
         a.torque_limit == b.torque_limit && a.delay == b.delay;
}
bool samePlant(const EpisodeSpec& a, const EpisodeSpec& b) {
  const PlantOptions &oa = a.plant_options, &ob = b.plant_options;
  return a.plant_kind == b.plant_kind && oa.integrator == ob.integrator && oa.accuracy == ob.accuracy &&
         oa.fixed_step == ob.fixed_step && oa.substep == ob.substep && a.model.gravity == b.model.gravity &&
         sameLink(a.model.shank, b.model.shank) && sameLink(a.model.trunk, b.model.trunk) &&
         sameJoint(a.model.ankle, b.model.ankle) && sameJoint(a.model.knee, b.model.knee);
}

double quantize(double x, double q) { return q > 0 ? q * std::round(x / q) : x; }

}  // namespace

void Disturbances::validate(const std::string& where) const {
  auto fail = [&](const std::string& what) { throw InputError(where + ": " + what); };
  for (int i = 0; i < 4; ++i)
    if (!(sensor_sigma[i] >= 0 && std::isfinite(sensor_sigma[i])))
      fail("Disturbances::sensor_sigma[" + std::to_string(i) + "] must be >= 0");
  if (!(quantization_rad >= 0 && std::isfinite(quantization_rad)))
    fail("Disturbances::quantization_rad must be >= 0");
  if (!(torque_noise_Nm >= 0 && std::isfinite(torque_noise_Nm))) fail("Disturbances::torque_noise_Nm must be >= 0");
  actuation.validate(where);
  for (const PushEvent& p : pushes)
    if (!(std::isfinite(p.start_s) && p.end_s >= p.start_s && std::isfinite(p.end_s) && std::isfinite(p.force_N) &&
          p.torque_Nm.allFinite()))
      fail("Disturbances::pushes: each push needs finite values and end_s >= start_s");
}

const char* failureName(Failure f) {
  switch (f) {
    case Failure::kTheta1: return "theta1";
    case Failure::kTheta2: return "theta2";
    case Failure::kSimulation: return "simulation";
    default: return "";
  }
}

Failure boundsFailure(const FailureBounds& b, const State4& x) {
  if (!b.violated(x)) return Failure::kNone;
  return std::fabs(x[0]) > b.theta1 || !std::isfinite(x[0]) ? Failure::kTheta1 : Failure::kTheta2;
}

EpisodeSpec EpisodeSpec::of(const BipedModel& model, PlantKind kind, const PlantOptions& options) {
  EpisodeSpec s;
  s.model = model;
  s.plant_kind = kind;
  s.plant_options = options;
  s.dt_s = model.control_dt;
  s.carried = MassSchedule::fromModel(model);
  s.told = s.carried;
  return s;
}

Episode::Episode(const EpisodeSpec& spec)
    : spec_(spec), owned_(makePlant(spec.plant_kind, spec.model, spec.plant_options)), plant_(owned_.get()),
      act_(spec.disturbances.actuation) {
  if (!(spec_.dt_s > 0)) throw InputError("EpisodeSpec::dt_s must be > 0 s");
  spec_.disturbances.validate("episode");
  plant_->setSchedule(spec_.carried);
  cuts_.reserve(8);
}

Episode::Episode(Plant& plant, const EpisodeSpec& spec)
    : spec_(spec), plant_(&plant), act_(spec.disturbances.actuation) {
  if (!(spec_.dt_s > 0)) throw InputError("EpisodeSpec::dt_s must be > 0 s");
  spec_.disturbances.validate("episode");
  cuts_.reserve(8);
}

Episode::~Episode() = default;
Episode::Episode(Episode&&) noexcept = default;
Episode& Episode::operator=(Episode&&) noexcept = default;

void Episode::reset(const State4& x0, const NoiseStreams& noise) { begin(x0, noise); }

void Episode::reset(const EpisodeSpec& spec, const State4& x0, const NoiseStreams& noise) {
  if (!samePlant(spec, spec_)) {
    if (!owned_) throw InputError("Episode::reset: another robot on a plant the caller owns");
    owned_ = makePlant(spec.plant_kind, spec.model, spec.plant_options);
    plant_ = owned_.get();
  }
  // New parameters into the same actuator: its buffers stay (an episode draws its own).
  act_.setParams(spec.disturbances.actuation);
  spec_ = spec;  // copy-assignment: no allocation once the containers have their size
  if (!(spec_.dt_s > 0)) throw InputError("EpisodeSpec::dt_s must be > 0 s");
  plant_->setSchedule(spec_.carried);
  begin(x0, noise);
}

void Episode::begin(const State4& x0, const NoiseStreams& noise) {
  const Disturbances& d = spec_.disturbances;
  through_actuator_ = d.actuation.any() || !d.pushes.empty();
  motor_ = {spec_.model.ankle.torque_limit > 0, spec_.model.knee.torque_limit > 0};
  noise_ = noise;
  clock_ = 0.0;
  k_ = 0;
  plant_->setBodyForce(0.0);
  plant_->reset(0.0, x0);
  act_.reset();
  failure_ = boundsFailure(spec_.bounds, x0);
  measure();
}

void Episode::holdBefore(const Torque2& held) { act_.reset(plant_->clampTorque(held)); }

const Observation& Episode::measure() {
  const Disturbances& d = spec_.disturbances;
  State4 y = plant_->state();
  for (int i = 0; i < 4; ++i)
    if (d.sensor_sigma[i] > 0) y[i] += d.sensor_sigma[i] * noise_.sensor.normal();
  if (d.quantization_rad > 0)
    for (int i = 0; i < 2; ++i) y[i] = quantize(y[i], d.quantization_rad);
  obs_.t = clock_;
  obs_.x = y;
  obs_.trunk_mass = spec_.told.massAt(clock_, y[0], y[1]);
  return obs_;
}

double Episode::carriedMass() const {
  const State4 x = plant_->state();
  return plant_->schedule().massAt(clock_, x[0], x[1]);
}

StepResult Episode::step(const Torque2& command) {
  StepResult r;
  const Disturbances& d = spec_.disturbances;
  const double t = clock_, dt = spec_.dt_s;
  const Torque2 u = plant_->clampTorque(command);
  Torque2 noise = Torque2::Zero();
  if (d.torque_noise_Nm > 0)
    for (int j = 0; j < 2; ++j)
      if (motor_[j]) noise[j] = d.torque_noise_Nm * torqueRng().normal();
  try {
    if (!through_actuator_) {
      // (Without noise the command as it is: adding a zero would turn a −0 into +0.)
      r.applied = plant_->step(d.torque_noise_Nm > 0 ? Torque2(u + noise) : u, dt);
    } else {
      act_.command(plant_->time(), u);
      // Cut the step where pushes start or end (the actuator cuts where a delayed
      // command switches), so impulses and delays are exact, not rounded to the grid.
      cuts_.clear();
      for (const PushEvent& p : d.pushes)
        for (double e : {p.start_s, p.end_s})
          if (e > t && e < t + dt) cuts_.push_back(e);
      step_noise_ = noise;
      // Captures `this` only, so the std::function holds it without allocating.
      r.applied = act_.advance(*plant_, dt, cuts_, [this](double a, double b) {
        const double mid = 0.5 * (a + b);  // on the plant's clock, as the pieces are
        double force = 0.0;
        Torque2 pulse = Torque2::Zero();
        for (const PushEvent& p : spec_.disturbances.pushes) {
          if (mid < p.start_s || mid >= p.end_s) continue;
          pulse += p.torque_Nm;
          force += p.force_N;
        }
        plant_->setBodyForce(force);
        return Torque2(step_noise_ + pulse);
      });
      plant_->setBodyForce(0.0);
    }
  } catch (const SimulationError& e) {
    plant_->setBodyForce(0.0);
    ++k_;
    failure_ = r.failure = Failure::kSimulation;
    r.message = e.what();
    return r;
  }
  ++k_;
  clock_ = k_ * dt;
  failure_ = r.failure = boundsFailure(spec_.bounds, plant_->state());
  if (!r.failed()) measure();
  return r;
}

Torque2 Episode::hold(const Torque2& command, double span_s) {
  const Torque2 applied = plant_->step(command, span_s);
  clock_ = plant_->time();
  return applied;
}

EpisodeRun runEpisode(Episode& ep, Controller& controller, const State4& x0, double duration_s,
                      const NoiseStreams& noise) {
  EpisodeRun run;
  ep.reset(x0, noise);
  controller.reset();
  const long steps = std::lround(duration_s / ep.spec().dt_s);
  Trajectory& tr = run.trajectory;
  tr.samples.reserve(static_cast<size_t>(steps) + 1);
  auto row = [&] {
    Sample s;
    s.t = ep.time();
    s.x = ep.state();
    s.trunk_mass = ep.carriedMass();
    return s;
  };
  run.failure = ep.failure();
  while (run.steps < steps && run.failure == Failure::kNone) {
    Sample s = row();
    const StepResult r = ep.step(controller.act(ep.observation()));
    ++run.steps;
    run.failure = r.failure;
    if (r.failure == Failure::kSimulation) {
      run.message = r.message;
      tr.samples.push_back(s);  // the failing step began here (torque 0: nothing applied)
      return run;
    }
    s.tau = r.applied;
    tr.samples.push_back(s);
  }
  tr.samples.push_back(row());  // the final state (or the one out of bounds), torque 0
  return run;
}

}  // namespace biped
