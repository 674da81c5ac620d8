// The quadratic read of an interpolating grid (learn/state_grid.h): a partition of unity
// of non-negative weights whose value has a continuous gradient, unlike the multilinear
// read, whose gradient jumps at every node.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "biped/learn/q_table.h"
#include "biped/learn/state_grid.h"

namespace biped::learn {
namespace {

// The read of coefficients c (one per node) at v along one axis with nodes p.
double readAxis(const std::vector<double>& p, const std::vector<double>& c, double v) {
  size_t node[3];
  double w[3];
  const int m = quadraticAxisWeights(p, v, node, w);
  double s = 0.0;
  for (int k = 0; k < m; ++k) s += w[k] * c[node[k]];
  return s;
}

// A geometric axis as the default recipe cuts it (fine near 0).
std::vector<double> geometricAxis() {
  GridAxisSpec a;
  a.bins = 12;
  a.range = 0.1;
  a.ratio = 1.3;
  return a.resolve();
}

TEST(QuadraticRead, WeightsAreAPartitionOfUnity) {
  const std::vector<double> p = geometricAxis();
  for (double v = -0.12; v <= 0.12; v += 0.0007) {
    size_t node[3];
    double w[3];
    const int m = quadraticAxisWeights(p, v, node, w);
    ASSERT_GE(m, 2);
    double sum = 0.0;
    for (int k = 0; k < m; ++k) {
      EXPECT_GE(w[k], 0.0) << v;
      sum += w[k];
    }
    EXPECT_NEAR(sum, 1.0, 1e-12) << v;
  }
}

TEST(QuadraticRead, UniformAxisIsTheCardinalQuadraticBSpline) {
  const std::vector<double> p = {-2, -1, 0, 1, 2};
  for (double s : {-0.45, -0.2, 0.0, 0.3, 0.49}) {
    size_t node[3];
    double w[3];
    ASSERT_EQ(quadraticAxisWeights(p, 0.0 + s, node, w), 3);
    EXPECT_EQ(node[0], 1u);
    EXPECT_NEAR(w[0], 0.5 * (0.5 - s) * (0.5 - s), 1e-12);
    EXPECT_NEAR(w[1], 0.75 - s * s, 1e-12);
    EXPECT_NEAR(w[2], 0.5 * (0.5 + s) * (0.5 + s), 1e-12);
  }
  // Coefficients on a line are read back as that line between the inner nodes.
  const std::vector<double> c = {-4, -2, 0, 2, 4};
  for (double v = -1.0; v <= 1.0; v += 0.05) EXPECT_NEAR(readAxis(p, c, v), 2.0 * v, 1e-12);
}

TEST(QuadraticRead, GradientIsContinuousWhereMultilinearJumps) {
  // Node values of a quadratic bowl on a geometric axis: the read's slope on the two
  // sides of every node and every midpoint agrees; the multilinear secants' do not.
  const std::vector<double> p = geometricAxis();
  std::vector<double> c;
  for (double x : p) c.push_back(x * x);
  const double h = 1e-7;
  double worst_quadratic = 0.0, worst_multilinear = 0.0;
  std::vector<double> points = p;
  for (size_t j = 1; j < p.size(); ++j) points.push_back(0.5 * (p[j - 1] + p[j]));
  for (double v : points) {
    if (v <= p.front() + 2 * h || v >= p.back() - 2 * h) continue;
    const double left = (readAxis(p, c, v) - readAxis(p, c, v - h)) / h;
    const double right = (readAxis(p, c, v + h) - readAxis(p, c, v)) / h;
    worst_quadratic = std::max(worst_quadratic, std::fabs(right - left));
    // The multilinear slopes on both sides of a node are the neighbouring secants.
    for (size_t j = 1; j + 1 < p.size(); ++j)
      if (v == p[j])
        worst_multilinear = std::max(worst_multilinear, std::fabs((c[j + 1] - c[j]) / (p[j + 1] - p[j]) -
                                                                  (c[j] - c[j - 1]) / (p[j] - p[j - 1])));
  }
  EXPECT_LT(worst_quadratic, 1e-5);
  EXPECT_GT(worst_multilinear, 0.01);
  // Symmetric values have zero slope at upright: no relay there.
  EXPECT_NEAR((readAxis(p, c, 1e-6) - readAxis(p, c, -1e-6)) / 2e-6, 0.0, 1e-6);
}

TEST(QuadraticRead, GridReadsUpToThreeNodesPerAxis) {
  GridOptions o;
  o.interpolate = true;
  o.interpolation = Interpolation::kQuadratic;
  const std::vector<double> p = {-1, -0.5, 0, 0.5, 1};
  const StateGrid g(Coordinates::kAngles, {p, p, {-1, 0, 1}, {}}, {5.0}, {}, o);
  EXPECT_TRUE(g.quadratic());
  Features f;
  g.features(State4(0.1, -0.2, 0.3, 7.0), 8.0, 0.0, f);
  EXPECT_EQ(f.count, 27);  // 3 × 3 × 3 × 1 (the axis without edges is one node)
  double sum = 0.0;
  for (int i = 0; i < f.count; ++i) {
    sum += f.weight[i];
    EXPECT_EQ(g.bins(f.row[i])[4], 1u);  // the mass bin
  }
  EXPECT_NEAR(sum, 1.0, 1e-6);
  // At an end node the basis past it is folded in: two nodes on that axis.
  g.features(State4(1.5, 0.0, 0.0, 0.0), 4.0, 0.0, f);
  EXPECT_EQ(f.count, 2 * 3 * 3);
  // A table linear in θ1 is read as that line between the inner nodes.
  QTable t(g, makeActions({0.0}, {0.0}));
  for (size_t r = 0; r < g.cells(); ++r) t.row(r)[0] = static_cast<float>(g.rowCoordinates(r)[0]);
  g.features(State4(0.37, 0.1, 0.0, 0.0), 4.0, 0.0, f);
  EXPECT_NEAR(t.value(f, 0), 0.37, 1e-6);
}

TEST(QuadraticRead, PolicyFileKeepsTheRead) {
  GridOptions o;
  o.interpolate = true;
  o.interpolation = Interpolation::kQuadratic;
  const std::vector<double> p = {-1, 0, 1};
  Policy policy;
  policy.table = QTable(StateGrid(Coordinates::kAngles, {p, p, p, p}, {}, {}, o), makeActions({-1.0, 1.0}, {0.0}));
  for (size_t i = 0; i < policy.table.values().size(); ++i) policy.table.values()[i] = 0.01f * static_cast<float>(i);
  const std::string bytes = encodePolicy(policy);
  const Policy back = decodePolicy(bytes, "mem");
  EXPECT_TRUE(back.table.grid().quadratic());
  EXPECT_EQ(encodePolicy(back), bytes);
  // The multilinear read of the same values is another table file.
  Policy linear = policy;
  o.interpolation = Interpolation::kMultilinear;
  linear.table = QTable(StateGrid(Coordinates::kAngles, {p, p, p, p}, {}, {}, o), policy.table.actions());
  linear.table.values() = policy.table.values();
  EXPECT_FALSE(decodePolicy(encodePolicy(linear), "mem").table.grid().quadratic());
}

}  // namespace
}  // namespace biped::learn
