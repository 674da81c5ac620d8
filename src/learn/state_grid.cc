#include "learn/state_grid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace biped::learn {

const char* coordinatesName(Coordinates c) { return c == Coordinates::kAngles ? "angles" : "modal"; }

Coordinates parseCoordinates(const std::string& s) {
  if (s == "angles") return Coordinates::kAngles;
  if (s == "modal") return Coordinates::kModal;
  throw std::invalid_argument("unknown coordinates '" + s + "' (expected angles or modal)");
}

const std::array<std::string, 4>& axisNames(Coordinates c) {
  static const std::array<std::string, 4> angles = {"theta1", "theta2", "omega1", "omega2"};
  static const std::array<std::string, 4> modal = {"s", "f", "s_rate", "f_rate"};
  return c == Coordinates::kAngles ? angles : modal;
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

StateGrid::StateGrid(Coordinates c, std::array<std::vector<double>, 4> edges,
                     std::vector<double> mass_edges)
    : coords_(c) {
  for (int i = 0; i < 4; ++i) edges_[i] = std::move(edges[i]);
  edges_[4] = std::move(mass_edges);
  cells_ = 1;
  for (int i = 0; i < 5; ++i) {
    checkAscending(edges_[i]);
    stride_[i] = cells_;
    cells_ *= edges_[i].size() + 1;
    if (cells_ > (size_t{1} << 32)) throw std::invalid_argument("grid has more than 2^32 cells");
  }
}

std::array<double, 4> StateGrid::coordinates(const State4& x) const {
  if (coords_ == Coordinates::kAngles) return {x[0], x[1], x[2], x[3]};
  return {0.5 * (x[0] + x[1]), 0.5 * (x[0] - x[1]), 0.5 * (x[2] + x[3]), 0.5 * (x[2] - x[3])};
}

size_t StateGrid::cell(const State4& x, double trunk_mass) const {
  const auto c = coordinates(x);
  size_t idx = 0;
  for (int i = 0; i < 4; ++i) {
    const auto& e = edges_[i];
    idx += stride_[i] * static_cast<size_t>(std::upper_bound(e.begin(), e.end(), c[i]) - e.begin());
  }
  if (!edges_[4].empty()) {
    const auto& e = edges_[4];
    idx += stride_[4] *
           static_cast<size_t>(std::upper_bound(e.begin(), e.end(), trunk_mass) - e.begin());
  }
  return idx;
}

std::array<size_t, 5> StateGrid::bins(size_t cell) const {
  std::array<size_t, 5> b{};
  for (int i = 0; i < 5; ++i) {
    b[i] = cell % (edges_[i].size() + 1);
    cell /= edges_[i].size() + 1;
  }
  return b;
}

std::string StateGrid::shape() const {
  std::string s;
  for (int i = 0; i < 4; ++i) s += (i ? "x" : "") + std::to_string(binsOf(i));
  if (hasMassAxis()) s += " x" + std::to_string(binsOf(4)) + " mass";
  return s;
}

}  // namespace biped::learn
