#pragma once
// The state discretization of a tabular learner: a box grid over four continuous
// coordinates of the state, optionally times a grid over the carried trunk mass. The
// grid owns only bin edges; how the edges were chosen (the paper's Table 1, uniform,
// geometric) is the business of GridAxisSpec. A cell index is the mixed-radix number
// of the per-axis bins, axis 0 fastest.
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "biped/model/biped_model.h"
#include "biped/plant/plant.h"

namespace biped::learn {

// What the four grid axes measure.
enum class Coordinates {
  kAngles,  // (θ1, θ2, ω1, ω2) as measured
  kModal,   // s = (θ1 + θ2)/2, f = (θ1 − θ2)/2 and their rates: lean and knee fold
  kEigen,   // the modes of the plant linearized at upright, z = V⁻¹ x (see eigenTransform)
};
const char* coordinatesName(Coordinates c);
Coordinates parseCoordinates(const std::string& s);  // throws std::invalid_argument
// Names of the four axes ("theta1", ... or "s", "f", "s_rate", "f_rate", or
// "mode1".."mode4" from the most unstable eigenvalue down).
const std::array<std::string, 4>& axisNames(Coordinates c);

// How one axis is cut. Either generated (bins > 0) or explicit interior edges.
//  - generated, symmetric about 0: `bins` bins; the finite ones cover [−range, range]
//    with widths growing by `ratio` away from 0 (ratio 1: uniform), and the two outer
//    bins extend to ±infinity. An even count puts an edge at 0 (the sign is known);
//    an odd count has a central bin around 0.
//  - explicit: `edges` ascending; k edges make k + 1 bins, the outer ones unbounded.
struct GridAxisSpec {
  int bins = 0;
  double range = 0.0;
  double ratio = 1.0;
  std::vector<double> edges;
  // The interior edges; throws std::invalid_argument on an impossible spec.
  std::vector<double> resolve() const;
};

// The trunk-mass axis (absent when `edges` is empty after resolve): either explicit
// edges or `bins` equal bins over [min, max] (outer bins unbounded).
struct MassAxisSpec {
  int bins = 0;
  double min = 0.0, max = 0.0;
  std::vector<double> edges;
  std::vector<double> resolve() const;
  bool enabled() const { return bins > 1 || !edges.empty(); }
  // A representative mass of every bin (bin centres; outer bins of explicit edges
  // half a neighbouring width outside).
  std::vector<double> centers() const;
};

// The eigen coordinates of `model` carrying `trunk_mass` kg: T = V⁻¹ where the columns
// of V are the eigenvectors of LQR's design model (designLinearization: the twin at
// upright, Coulomb friction left out),
// ordered by decreasing real part (complex pairs as real and imaginary parts), each
// scaled so its angle part has max-norm 1: z_i is the amplitude of mode i in rad.
// Decoupled: near upright ż_i = λ_i z_i + b_i τ. Throws InputError if there is no
// eigenbasis (repeated eigenvalues).
Eigen::Matrix4d eigenTransform(const BipedModel& model, double trunk_mass,
                               std::vector<double>* eigenvalues = nullptr);

// How far a failure box reaches along each mode of eigenTransform(model, trunk_mass):
// the largest |z_i| over its corners at rest, (±theta1_rad, ±theta2_rad, 0, 0), in rad.
Eigen::Vector4d eigenExtents(const BipedModel& model, double trunk_mass, double theta1_rad,
                             double theta2_rad);

// The table rows a state reads, with their weights (summing to 1): one row of weight 1
// for a box grid, the 2^k corners of the surrounding grid box with multilinear weights,
// or up to 3^k nodes with quadratic B-spline weights.
struct Features {
  static constexpr int kMax = 81;
  std::array<uint32_t, kMax> row{};
  std::array<float, kMax> weight{};
  int count = 0;
};

// How an interpolating grid reads between its nodes.
enum class Interpolation {
  kMultilinear,  // the 2^4 surrounding nodes: values continuous, gradients jump at nodes
  kQuadratic,    // a quadratic B-spline over the nodes (3 per axis): gradients continuous too
};
const char* interpolationName(Interpolation i);           // multilinear | quadratic
Interpolation parseInterpolation(const std::string& s);  // throws std::invalid_argument

// Optional parts of a grid beyond the four box axes and the mass axis.
struct GridOptions {
  // Multilinear interpolation: the table holds values at the grid's nodes (each axis's
  // edges; an axis without edges is one node) instead of one value per box, and a
  // state reads the 2^4 nodes around it. Outside the outermost nodes the value is
  // held (clamped).
  bool interpolate = false;
  // The read between the nodes. Quadratic: each axis's knots are the midpoints between
  // its nodes, so node j's basis function peaks at node j and reaches the two
  // neighbouring nodes' half-cells; its gradient is continuous, so a command read from
  // it near upright is a smooth feedback rather than the multilinear secant slopes'
  // staircase. Beyond the outermost nodes the state is clamped as for multilinear.
  Interpolation interpolation = Interpolation::kMultilinear;
  // A table dimension for the previous ankle command (N m): bins cut at these edges
  // (empty: none). With an actuation delay the plant is Markov in (x, u_prev).
  std::vector<double> previous_command_edges;
};

// One axis of the quadratic read: the nodes (up to 3) and weights at coordinate v of
// an axis whose nodes are p (v clamped to them; fewer than 2 nodes: node 0, weight 1).
// Returns the count.
int quadraticAxisWeights(const std::vector<double>& p, double v, size_t* node, double* w);

class StateGrid {
 public:
  StateGrid() = default;
  // `transforms`: the eigen coordinates' T, one per mass bin or a single one (ignored
  // for angles and modal, which have fixed transforms).
  StateGrid(Coordinates c, std::array<std::vector<double>, 4> edges,
            std::vector<double> mass_edges = {}, std::vector<Eigen::Matrix4d> transforms = {},
            GridOptions options = {});

  // The four grid coordinates of a state (carried with trunk_mass kg).
  std::array<double, 4> coordinates(const State4& x, double trunk_mass = 0.0) const;
  const std::vector<Eigen::Matrix4d>& transforms() const { return transforms_; }
  // Cell of a state carried with `trunk_mass` kg after the previous ankle command
  // `previous_tau` (N m; ignored without that axis), in [0, cells()). Box grids only.
  size_t cell(const State4& x, double trunk_mass, double previous_tau = 0.0) const;
  // The rows (and weights) a state reads: one cell for a box grid, the surrounding
  // nodes when interpolating.
  void features(const State4& x, double trunk_mass, double previous_tau, Features& f) const;
  // Table rows: cells of a box grid, nodes × mass bins × previous-command bins when
  // interpolating.
  size_t cells() const { return cells_; }
  bool interpolates() const { return options_.interpolate; }
  bool quadratic() const { return options_.interpolate && options_.interpolation == Interpolation::kQuadratic; }
  bool hasPreviousCommand() const { return !options_.previous_command_edges.empty(); }
  const GridOptions& options() const { return options_; }
  // The grid coordinates at the centre of a row (box grids: the box centre, outer
  // boxes half a neighbouring width outside; interpolating: the node), and the
  // representative previous command of its bin.
  std::array<double, 4> rowCoordinates(size_t row) const;
  double rowPreviousCommand(size_t row) const;
  // The state whose coordinates are `z` (inverse of coordinates()).
  State4 stateOf(const std::array<double, 4>& z, double trunk_mass = 0.0) const;
  size_t binsOf(int axis) const { return edges_[axis].size() + 1; }  // axis 4: mass
  // Rows along axis 0..3 (bins, or nodes when interpolating), 4 mass, 5 previous command.
  size_t extent(int axis) const { return extent_[axis]; }
  Coordinates coordinateKind() const { return coords_; }
  const std::vector<double>& edges(int axis) const { return edges_[axis]; }  // 0..3, 4 = mass
  bool hasMassAxis() const { return !edges_[4].empty(); }
  // Per-axis indices of a row (inverse of the mixed radix): 0..3 bins or nodes, 4 the
  // mass bin, 5 the previous-command bin.
  std::array<size_t, 6> bins(size_t cell) const;
  // "16x16x16x10" (+ "x3 mass").
  std::string shape() const;

 private:
  Coordinates coords_ = Coordinates::kModal;
  std::array<std::vector<double>, 5> edges_;
  GridOptions options_;
  std::array<size_t, 6> stride_{}, extent_{};
  size_t cells_ = 1;
  std::vector<Eigen::Matrix4d> transforms_;  // eigen only
  std::vector<Eigen::Matrix4d> inverses_;    // eigen only
  void quadraticFeatures(const std::array<double, 4>& c, size_t base, Features& f) const;
 public:
  size_t massBin(double trunk_mass) const;
  size_t previousBin(double previous_tau) const;
};

}  // namespace biped::learn
