#pragma once
// Domain randomization for training: what the `randomize:` section of a training
// config asks to vary per episode, and the draw of one episode from it. Only the
// training plant varies (its model, the noise on what the table sees, the torque on
// the joint, the actuation delay and lag, pushes on the body); the controller's own
// model stays the calibrated one. Episode e's draw depends only on (seed, e), so a
// resumed run or a run on another thread draws the same plants.
//
// `uncertainty` draws the fitted parameters of an identification (identify.json:
// values and covariance) from the multivariate normal N(value, K² Σ), clipped at
// physical bounds, so a policy is trained on the calibrated plant and its error bars.
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "biped/learn/rng.h"
#include "biped/model/biped_model.h"

namespace biped::identify {
struct Result;  // identify/result.h
}

namespace biped::learn {

// A closed interval drawn uniformly; lo == hi is a fixed value.
struct Interval {
  double lo = 0.0, hi = 0.0;
  bool active() const { return lo != 0.0 || hi != 0.0; }
};

// One model field varied per episode: multiplied by a scale in [lo, hi] or set to a
// value in [lo, hi]. Scaling a link's length or its com scales the link as a whole
// (length and com together: the mass keeps its place on the link), as the robustness
// benchmark does; "trunk.mass" scales the carried trunk mass of every phase.
struct FieldRange {
  std::string field;
  bool scale = true;
  Interval range;
};

// The identification's fitted parameters as a distribution.
struct Uncertainty {
  std::string source;                // identify.json it was read from (provenance)
  double scale = 1.0;                // K: draws from N(value, K² Σ)
  std::vector<std::string> parameters;
  std::vector<double> mean;          // the fitted values
  std::vector<std::vector<double>> covariance;  // Σ, parameters × parameters
  std::vector<std::string> held;     // parameters without an error bar: kept at their value
  bool active() const { return !parameters.empty(); }
  // F with F Fᵀ = Σ (lower triangular, row-major; Σ positive semi-definite), set by
  // factorize() from `covariance`: draws are value + K F z, z standard normal.
  std::vector<double> factor;
  // False when Σ is not positive semi-definite (F Fᵀ then differs from Σ).
  bool factorize();
};

// The distribution of an identification's result (identify/result.h): its values, and
// Σ from "covariance" or, when absent, "correlation" (in the parameters' order) times
// the standard errors. Parameters with a null std_error are held at their value.
// Throws InputError naming the file and key on a parameter that is not a field of
// `model`, or a covariance that is not symmetric positive semi-definite.
Uncertainty uncertaintyOf(const identify::Result& result, const BipedModel& model, double scale);
// uncertaintyOf(identify::readResult(path), ...): identify.json of biped identify (a
// malformed file is an InputError naming it and the key).
Uncertainty readUncertainty(const std::string& path, const BipedModel& model, double scale);

// A push on the body during an episode: with `probability` per episode, one push of
// impulse |J| in `impulse` (N s, random sign) lasting `duration` s, starting uniformly
// in `window` (s).
struct PushSpec {
  double probability = 0.0;
  Interval impulse{0.0, 0.0};
  double duration = 0.1;
  Interval window{0.5, 4.0};
};

// How the ranges widen: every range is scaled about its nominal value by a factor that
// goes from `start` to 1 over the first `over` fraction of the episodes (linear).
struct Curriculum {
  double start = 1.0;
  double over = 0.0;  // 0: full ranges from the first episode
  double factor(double progress) const;
};

struct RandomizeSpec {
  std::vector<FieldRange> fields;
  Uncertainty uncertainty;
  Interval sensor_theta;   // rad, σ of the noise on θ1, θ2 (per episode, then per step)
  Interval sensor_omega;   // rad/s, σ on ω1, ω2
  Interval torque_noise;   // N m, σ of the noise added to the applied torque per step
  Interval delay;          // s, actuation delay (fractions of a control step exact)
  Interval lag;            // s, first-order lag time constant of the torque
  PushSpec push;
  Curriculum curriculum;
  bool active() const;
};

// Everything one episode's plant differs by.
struct EpisodeDraw {
  BipedModel plant_model;    // the plant's model (the nominal one when no field varies)
  bool model_varied = false; // plant_model was drawn (else it is the nominal model)
  double trunk_scale = 1.0;  // carried trunk mass = told mass × this
  std::array<double, 4> sensor_sigma{};  // θ1, θ2, ω1, ω2
  double torque_sigma = 0.0;
  double delay = 0.0, lag = 0.0;
  bool push = false;
  double push_time = 0.0, push_duration = 0.0, push_force = 0.0;  // s, s, N
};

// The draw of one episode. `progress` in [0, 1] sets the curriculum factor.
EpisodeDraw drawEpisode(const RandomizeSpec& spec, const BipedModel& nominal, Rng& rng,
                        double progress = 1.0);

// The share of the delay × lag rectangle of `spec` (at full width, a 16 × 16 grid of
// cell midpoints) where the model's own LQR (default weights, designed at each of
// `masses`) diverges on the linearized plant (control/actuation_margin.h) at one of
// the masses. Episodes drawn there can be balanced by no controller of that design and
// teach a table only failure: a training run spending most of its episodes there
// collapses (a warning for biped train). 0 when neither delay nor lag is randomized.
double unbalanceableActuationShare(const RandomizeSpec& spec, const BipedModel& model, double dt_s,
                                   const std::vector<double>& masses);

// The lower physical bound of a model field (0 for springs, dampers, friction,
// inertias; a small positive value for masses and lengths).
double physicalLowerBound(const std::string& field);

// The resolved `randomize:` section of a training config (reads back to the same spec,
// uncertainty included); each line starts with `indent`. Its reader is internal
// (src/learn/randomize_yaml.h), called by the training-config reader.
std::string randomizeToYaml(const RandomizeSpec& s, const std::string& indent);

}  // namespace biped::learn
