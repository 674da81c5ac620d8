#include "biped/control/metrics.h"

#include <algorithm>
#include <cmath>

namespace biped {

bool FailureBounds::violated(const State4& x) const {
  return !(std::fabs(x[0]) <= theta1 && std::fabs(x[1]) <= theta2);  // NaN counts as failure
}

double limitCycleAmplitude(const Trajectory& t, int which, double tail_fraction) {
  const size_t n = t.samples.size();
  if (n == 0) return 0.0;
  const size_t start = static_cast<size_t>(std::floor(n * (1.0 - tail_fraction)));
  double lo = INFINITY, hi = -INFINITY;
  for (size_t i = std::min(start, n - 1); i < n; ++i) {
    lo = std::min(lo, t.samples[i].x[which]);
    hi = std::max(hi, t.samples[i].x[which]);
  }
  return 0.5 * (hi - lo);
}

long firstFailure(const Trajectory& t, const FailureBounds& b) {
  for (size_t i = 0; i < t.samples.size(); ++i)
    if (b.violated(t.samples[i].x)) return static_cast<long>(i);
  return -1;
}

}  // namespace biped
