#include "biped/learn/state_grid.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>

#include "biped/io/csv.h"
#include "biped/core/error.h"
#include "biped/control/lqr.h"
#include "biped/plant/linearize.h"

namespace biped::learn {

const char* coordinatesName(Coordinates c) {
  switch (c) {
    case Coordinates::kAngles: return "angles";
    case Coordinates::kModal: return "modal";
    case Coordinates::kEigen: return "eigen";
  }
  return "modal";
}

Coordinates parseCoordinates(const std::string& s) {
  if (s == "angles") return Coordinates::kAngles;
  if (s == "modal") return Coordinates::kModal;
  if (s == "eigen") return Coordinates::kEigen;
  throw std::invalid_argument("unknown coordinates '" + s + "' (expected angles, modal or eigen)");
}

const char* interpolationName(Interpolation i) {
  return i == Interpolation::kQuadratic ? "quadratic" : "multilinear";
}

Interpolation parseInterpolation(const std::string& s) {
  if (s == "multilinear") return Interpolation::kMultilinear;
  if (s == "quadratic") return Interpolation::kQuadratic;
  throw std::invalid_argument("unknown interpolation '" + s + "' (expected multilinear or quadratic)");
}

const std::array<std::string, 4>& axisNames(Coordinates c) {
  static const std::array<std::string, 4> angles = {"theta1", "theta2", "omega1", "omega2"};
  static const std::array<std::string, 4> modal = {"s", "f", "s_rate", "f_rate"};
  static const std::array<std::string, 4> eigen = {"mode1", "mode2", "mode3", "mode4"};
  return c == Coordinates::kAngles ? angles : c == Coordinates::kModal ? modal : eigen;
}

Eigen::Matrix4d eigenTransform(const BipedModel& model, double trunk_mass,
                               std::vector<double>* eigenvalues) {
  // LQR's design model: the smoothed Coulomb slope is no damping beyond ±v_f, and as one
  // it would turn a friction joint's modes into a locked joint's.
  const LinearModel lin = designLinearization(model, trunk_mass);
  Eigen::EigenSolver<Eigen::Matrix4d> es(lin.A);
  if (es.info() != Eigen::Success)
    throw InputError("eigen coordinates: no eigen-decomposition of the linearization at " +
                     io::formatDouble(trunk_mass) + " kg");
  std::vector<int> order = {0, 1, 2, 3};
  const auto ev = es.eigenvalues();
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    if (ev[a].real() != ev[b].real()) return ev[a].real() > ev[b].real();
    return ev[a].imag() > ev[b].imag();
  });
  Eigen::Matrix4d V;
  if (eigenvalues) eigenvalues->clear();
  for (int k = 0; k < 4; ++k) {
    const int i = order[k];
    Eigen::Vector4cd v = es.eigenvectors().col(i);
    Eigen::Vector4d col;
    if (std::fabs(ev[i].imag()) < 1e-9 * std::max(1.0, std::abs(ev[i]))) {
      col = v.real();
    } else {
      // A complex pair spans the real and imaginary parts: one each.
      if (ev[i].imag() > 0) col = v.real();
      else col = v.imag();
    }
    const int big = std::fabs(col[0]) >= std::fabs(col[1]) ? 0 : 1;
    const double scale = col[big];
    if (std::fabs(scale) < 1e-12)
      throw InputError("eigen coordinates: a mode of the linearization at " +
                       io::formatDouble(trunk_mass) + " kg has no angle part; use modal");
    V.col(k) = col / scale;
    if (eigenvalues) eigenvalues->push_back(ev[i].real());
  }
  Eigen::FullPivLU<Eigen::Matrix4d> lu(V);
  if (!lu.isInvertible() || lu.rcond() < 1e-10)
    throw InputError("eigen coordinates: the linearization at " + io::formatDouble(trunk_mass) +
                     " kg has no eigenbasis (repeated eigenvalues); use modal");
  return lu.inverse();
}

Eigen::Vector4d eigenExtents(const BipedModel& model, double trunk_mass, double theta1_rad,
                             double theta2_rad) {
  const Eigen::Matrix4d T = eigenTransform(model, trunk_mass);
  Eigen::Vector4d e = Eigen::Vector4d::Zero();
  for (double s1 : {-1.0, 1.0})
    for (double s2 : {-1.0, 1.0})
      e = e.cwiseMax((T * Eigen::Vector4d(s1 * theta1_rad, s2 * theta2_rad, 0, 0)).cwiseAbs());
  return e;
}

namespace {
void checkAscending(const std::vector<double>& e) {
  for (size_t i = 0; i < e.size(); ++i) {
    if (!std::isfinite(e[i])) throw std::invalid_argument("edges must be finite numbers");
    if (i > 0 && !(e[i] > e[i - 1])) throw std::invalid_argument("edges must be strictly ascending");
  }
}
}  // namespace

std::vector<double> GridAxisSpec::resolve() const {
  if (bins <= 0) {
    if (edges.empty()) throw std::invalid_argument("give either bins (with range) or edges");
    checkAscending(edges);
    return edges;
  }
  if (!edges.empty()) throw std::invalid_argument("give either bins or edges, not both");
  if (bins == 1) return {};
  if (!(range > 0)) throw std::invalid_argument("range must be > 0");
  if (!(ratio > 0)) throw std::invalid_argument("ratio must be > 0");
  // h finite bins on each side of 0 (odd counts: the central bin is shared).
  const bool even = bins % 2 == 0;
  const int h = even ? bins / 2 - 1 : bins / 2;
  std::vector<double> pos;  // positive edges, ascending, the last one at `range`
  for (int j = 1; j <= h; ++j) {
    const double frac = std::fabs(ratio - 1.0) < 1e-12
                            ? static_cast<double>(j) / h
                            : (std::pow(ratio, j) - 1.0) / (std::pow(ratio, h) - 1.0);
    pos.push_back(range * frac);
  }
  std::vector<double> out;
  for (auto it = pos.rbegin(); it != pos.rend(); ++it) out.push_back(-*it);
  if (even) out.push_back(0.0);
  out.insert(out.end(), pos.begin(), pos.end());
  return out;
}

std::vector<double> MassAxisSpec::resolve() const {
  if (bins <= 1) {
    checkAscending(edges);
    return edges;
  }
  if (!edges.empty()) throw std::invalid_argument("give either bins (with min, max) or edges");
  if (!(max > min)) throw std::invalid_argument("max must be > min");
  std::vector<double> out;
  for (int j = 1; j < bins; ++j) out.push_back(min + (max - min) * j / bins);
  return out;
}

std::vector<double> MassAxisSpec::centers() const {
  if (bins > 1) {
    std::vector<double> c;
    for (int j = 0; j < bins; ++j) c.push_back(min + (max - min) * (j + 0.5) / bins);
    return c;
  }
  const std::vector<double> e = resolve();
  if (e.empty()) return {};
  if (e.size() == 1) return {e[0], e[0]};
  std::vector<double> c = {e[0] - 0.5 * (e[1] - e[0])};
  for (size_t j = 1; j < e.size(); ++j) c.push_back(0.5 * (e[j - 1] + e[j]));
  c.push_back(e.back() + 0.5 * (e.back() - e[e.size() - 2]));
  return c;
}

StateGrid::StateGrid(Coordinates c, std::array<std::vector<double>, 4> edges,
                     std::vector<double> mass_edges, std::vector<Eigen::Matrix4d> transforms,
                     GridOptions options)
    : coords_(c), options_(std::move(options)) {
  if (c == Coordinates::kEigen) {
    const size_t want = mass_edges.size() + 1;
    if (transforms.size() != 1 && transforms.size() != want)
      throw std::invalid_argument("eigen coordinates need one transform or one per mass bin (" +
                                  std::to_string(want) + "), got " + std::to_string(transforms.size()));
    for (const auto& t : transforms)
      if (!t.allFinite()) throw std::invalid_argument("eigen transform is not finite");
    transforms_ = std::move(transforms);
    for (const auto& t : transforms_) {
      Eigen::FullPivLU<Eigen::Matrix4d> lu(t);
      if (!lu.isInvertible()) throw std::invalid_argument("eigen transform is singular");
      inverses_.push_back(lu.inverse());
    }
  }
  for (int i = 0; i < 4; ++i) edges_[i] = std::move(edges[i]);
  edges_[4] = std::move(mass_edges);
  checkAscending(options_.previous_command_edges);
  cells_ = 1;
  for (int i = 0; i < 6; ++i) {
    if (i < 5) checkAscending(edges_[i]);
    size_t n;
    if (i < 4 && options_.interpolate) {
      if (edges_[i].size() == 1)
        throw std::invalid_argument("interpolation needs 0 or at least 2 edges per axis (axis " +
                                    std::to_string(i + 1) + " has 1)");
      n = std::max<size_t>(1, edges_[i].size());
    } else if (i < 5) {
      n = edges_[i].size() + 1;
    } else {
      n = options_.previous_command_edges.size() + 1;
    }
    extent_[i] = n;
    stride_[i] = cells_;
    cells_ *= n;
    if (cells_ > (size_t{1} << 31)) throw std::invalid_argument("grid has more than 2^31 rows");
  }
}

size_t StateGrid::previousBin(double previous_tau) const {
  const auto& e = options_.previous_command_edges;
  return static_cast<size_t>(std::upper_bound(e.begin(), e.end(), previous_tau) - e.begin());
}

void StateGrid::features(const State4& x, double trunk_mass, double previous_tau, Features& f) const {
  if (!options_.interpolate) {
    f.count = 1;
    f.row[0] = static_cast<uint32_t>(cell(x, trunk_mass, previous_tau));
    f.weight[0] = 1.0f;
    return;
  }
  const auto c = coordinates(x, trunk_mass);
  size_t base = 0;
  if (!edges_[4].empty()) base += stride_[4] * massBin(trunk_mass);
  if (hasPreviousCommand()) base += stride_[5] * previousBin(previous_tau);
  if (options_.interpolation == Interpolation::kQuadratic) {
    quadraticFeatures(c, base, f);
    return;
  }
  // Per axis: the lower node and the weight of the upper one.
  double w_up[4];
  int axes[4], k = 0;
  for (int i = 0; i < 4; ++i) {
    const auto& p = edges_[i];
    if (p.size() < 2) {
      w_up[i] = 0.0;
      continue;
    }
    const double v = std::clamp(c[i], p.front(), p.back());
    size_t j = static_cast<size_t>(std::upper_bound(p.begin(), p.end(), v) - p.begin());
    j = std::clamp<size_t>(j, 1, p.size() - 1) - 1;
    w_up[i] = (v - p[j]) / (p[j + 1] - p[j]);
    base += stride_[i] * j;
    axes[k++] = i;
  }
  // The 2^k corners by doubling: corner m takes axis b's upper node where bit b of m
  // is set. Each weight is the product over b = 0..k-1 in that order (as one loop per
  // corner would form it, so the same doubles): 2(2^k − 1) multiplications, not k·2^k.
  double w[16];
  size_t rows[16];
  w[0] = 1.0;
  rows[0] = base;
  for (int b = 0; b < k; ++b) {
    const int i = axes[b], half = 1 << b;
    for (int m = 0; m < half; ++m) {
      w[m + half] = w[m] * w_up[i];
      w[m] *= 1.0 - w_up[i];
      rows[m + half] = rows[m] + stride_[i];
    }
  }
  f.count = 1 << k;
  for (int m = 0; m < f.count; ++m) {
    f.row[m] = static_cast<uint32_t>(rows[m]);
    f.weight[m] = static_cast<float>(w[m]);
  }
}

int quadraticAxisWeights(const std::vector<double>& p, double v, size_t* node, double* w) {
  const size_t n = p.size();
  if (n < 2) {
    node[0] = 0;
    w[0] = 1.0;
    return 1;
  }
  v = std::clamp(v, p.front(), p.back());
  // Knot t(k), k = -1..n+1: the midpoints between nodes, continued past both ends by
  // the outermost spacing; node j's interval is [t(j), t(j+1)].
  auto t = [&](long k) {
    if (k <= 0) return p[0] - (p[1] - p[0]) * (0.5 - static_cast<double>(k));
    if (k >= static_cast<long>(n)) return p[n - 1] + (p[n - 1] - p[n - 2]) * (0.5 + static_cast<double>(k) - static_cast<double>(n));
    return 0.5 * (p[k - 1] + p[k]);
  };
  // The node whose interval holds v.
  size_t j = static_cast<size_t>(std::upper_bound(p.begin(), p.end(), v) - p.begin());
  if (j == n) j = n - 1;
  else if (j > 0 && v - p[j - 1] <= p[j] - v) j = j - 1;
  const long i = static_cast<long>(j);
  const double t0 = t(i - 1), t1 = t(i), t2 = t(i + 1), t3 = t(i + 2);
  // Cox–de Boor on the interval [t1, t2]: degree 1, then degree 2.
  const double a = (v - t1) / (t2 - t1);
  const double n1_lo = 1.0 - a, n1_hi = a;
  const double b_prev = (t2 - v) / (t2 - t0) * n1_lo;
  const double b_next = (v - t1) / (t3 - t1) * n1_hi;
  const double b_mid = 1.0 - b_prev - b_next;
  // Nodes j-1, j, j+1; a basis function past an end node is folded into that node
  // (the value beyond it held, as the clamp does).
  int m = 0;
  if (j > 0) { node[m] = j - 1; w[m++] = b_prev; }
  node[m] = j;
  w[m++] = b_mid + (j == 0 ? b_prev : 0.0) + (j + 1 == n ? b_next : 0.0);
  if (j + 1 < n) { node[m] = j + 1; w[m++] = b_next; }
  return m;
}

void StateGrid::quadraticFeatures(const std::array<double, 4>& c, size_t base, Features& f) const {
  f.count = 1;
  f.row[0] = static_cast<uint32_t>(base);
  double w[Features::kMax];
  w[0] = 1.0;
  for (int i = 0; i < 4; ++i) {
    size_t node[3];
    double wa[3];
    const int m = quadraticAxisWeights(edges_[i], c[i], node, wa);
    // Each existing entry times the axis's m weights (the axis's first node in place).
    const int count = f.count;
    for (int e = count - 1; e >= 0; --e) {
      for (int k = m - 1; k >= 0; --k) {
        const int at = e * m + k;
        f.row[at] = static_cast<uint32_t>(f.row[e] + stride_[i] * node[k]);
        w[at] = w[e] * wa[k];
      }
    }
    f.count = count * m;
  }
  for (int e = 0; e < f.count; ++e) f.weight[e] = static_cast<float>(w[e]);
}

namespace {
// The centre of bin b of an axis cut at `e` (outer bins half a neighbouring width out).
double binCentre(const std::vector<double>& e, size_t b) {
  if (e.empty()) return 0.0;
  if (e.size() == 1) return b == 0 ? e[0] - 0.5 : e[0] + 0.5;
  if (b == 0) return e[0] - 0.5 * (e[1] - e[0]);
  if (b == e.size()) return e.back() + 0.5 * (e.back() - e[e.size() - 2]);
  return 0.5 * (e[b - 1] + e[b]);
}
}  // namespace

std::array<double, 4> StateGrid::rowCoordinates(size_t row) const {
  const auto b = bins(row);
  std::array<double, 4> z{};
  for (int i = 0; i < 4; ++i) {
    const auto& e = edges_[i];
    if (options_.interpolate) z[i] = e.empty() ? 0.0 : e[b[i]];
    else z[i] = binCentre(e, b[i]);
  }
  return z;
}

double StateGrid::rowPreviousCommand(size_t row) const {
  if (!hasPreviousCommand()) return 0.0;
  const auto& e = options_.previous_command_edges;
  const size_t b = bins(row)[5];
  // Interior bins: their middle; outer bins: the edge pushed out by half a neighbour.
  return binCentre(e, b);
}

State4 StateGrid::stateOf(const std::array<double, 4>& z, double trunk_mass) const {
  switch (coords_) {
    case Coordinates::kAngles: return State4(z[0], z[1], z[2], z[3]);
    case Coordinates::kModal: return State4(z[0] + z[1], z[0] - z[1], z[2] + z[3], z[2] - z[3]);
    case Coordinates::kEigen: {
      const Eigen::Matrix4d& Ti = inverses_.size() == 1 ? inverses_[0] : inverses_[massBin(trunk_mass)];
      return Ti * Eigen::Vector4d(z[0], z[1], z[2], z[3]);
    }
  }
  return State4(z[0], z[1], z[2], z[3]);
}

size_t StateGrid::massBin(double trunk_mass) const {
  const auto& e = edges_[4];
  return static_cast<size_t>(std::upper_bound(e.begin(), e.end(), trunk_mass) - e.begin());
}

std::array<double, 4> StateGrid::coordinates(const State4& x, double trunk_mass) const {
  switch (coords_) {
    case Coordinates::kAngles: return {x[0], x[1], x[2], x[3]};
    case Coordinates::kModal:
      return {0.5 * (x[0] + x[1]), 0.5 * (x[0] - x[1]), 0.5 * (x[2] + x[3]), 0.5 * (x[2] - x[3])};
    case Coordinates::kEigen: {
      const Eigen::Matrix4d& T = transforms_.size() == 1 ? transforms_[0] : transforms_[massBin(trunk_mass)];
      const Eigen::Vector4d z = T * x;
      return {z[0], z[1], z[2], z[3]};
    }
  }
  return {x[0], x[1], x[2], x[3]};
}

size_t StateGrid::cell(const State4& x, double trunk_mass, double previous_tau) const {
  const auto c = coordinates(x, trunk_mass);
  size_t idx = 0;
  for (int i = 0; i < 4; ++i) {
    const auto& e = edges_[i];
    idx += stride_[i] * static_cast<size_t>(std::upper_bound(e.begin(), e.end(), c[i]) - e.begin());
  }
  if (!edges_[4].empty()) idx += stride_[4] * massBin(trunk_mass);
  if (hasPreviousCommand()) idx += stride_[5] * previousBin(previous_tau);
  return idx;
}

std::array<size_t, 6> StateGrid::bins(size_t cell) const {
  std::array<size_t, 6> b{};
  for (int i = 0; i < 6; ++i) {
    b[i] = cell % extent_[i];
    cell /= extent_[i];
  }
  return b;
}

std::string StateGrid::shape() const {
  std::string s;
  for (int i = 0; i < 4; ++i) s += (i ? "x" : "") + std::to_string(binsOf(i));
  if (hasMassAxis()) s += " x" + std::to_string(binsOf(4)) + " mass";
  if (hasPreviousCommand()) s += " x" + std::to_string(extent_[5]) + " previous command";
  if (options_.interpolate)
    s += std::string(" (") + interpolationName(options_.interpolation) + ", " + std::to_string(cells_) + " rows)";
  return s;
}

}  // namespace biped::learn
