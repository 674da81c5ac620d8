// The segments of multiple shooting (identify/shooting.h).
#include "identify/shooting.h"

namespace biped::identify::shooting {

std::vector<Segment> makeSegments(const std::vector<PreparedLog>& logs, double L, bool link) {
  std::vector<Segment> segs;
  for (const auto& P : logs) {
    const MotionLog& log = P.log;
    const int channels = log.hasVelocities() ? 4 : 2;
    const double sig[4] = {P.smooth.angle_noise[0], P.smooth.angle_noise[1],
                           P.smooth.rate_noise[0], P.smooth.rate_noise[1]};
    const size_t n = log.size();
    const size_t begin = segs.size();
    size_t s = 0;
    while (s + 1 < n) {
      size_t e = s;
      while (e + 1 < n && log.t[e + 1] - log.t[s] <= L + 1e-9) ++e;
      Segment g;
      g.log = &P;
      g.torque[0] = &P.torque[0];
      g.torque[1] = &P.torque[1];
      g.first = s;
      g.last = e;
      g.channels = channels;
      g.linked = true;
      for (int c = 0; c < channels; ++c) g.inv_sigma[c] = 1.0 / std::max(sig[c], 1e-12);
      segs.push_back(g);
      s = e;
    }
    if (segs.size() == begin) continue;
    // The last segment of a log ends on its last row; a short tail joins the one before.
    if (segs.size() - begin > 1 && segs.back().rows() * channels < 16) {
      segs.pop_back();
      segs.back().last = n - 1;
    }
    segs.back().linked = false;
    segs.back().owns_last = true;
    if (!link)
      for (size_t k = begin; k < segs.size(); ++k) segs[k].linked = false;
  }
  return segs;
}

std::array<double, 4> initialState(const PreparedLog& P, size_t row) {
  const SmoothedLog& s = P.smooth;
  return {s.theta[0][row], s.theta[1][row], s.omega[0][row], s.omega[1][row]};
}

std::vector<const double*> freeOf(const Segment& g, const std::vector<double>& u) {
  std::vector<const double*> out;
  for (const auto& f : g.free) out.push_back(&u[f.index]);
  return out;
}
const double* const* ptr(const std::vector<const double*>& v) { return v.empty() ? nullptr : v.data(); }

std::vector<std::vector<TorqueSignal>> filledSignals(const std::vector<PreparedLog>& logs,
                                                     const std::vector<Segment>& segs, const std::vector<double>& u) {
  std::vector<std::vector<TorqueSignal>> out;
  for (const auto& L : logs) out.push_back({L.torque[0], L.torque[1]});
  for (const auto& g : segs)
    for (const auto& f : g.free) out[static_cast<size_t>(g.log - logs.data())][f.joint].value[f.knot] = u[f.index];
  return out;
}

}  // namespace biped::identify::shooting
