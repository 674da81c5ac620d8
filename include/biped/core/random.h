#pragma once
// Deterministic random numbers for everything that must give the same bytes on any
// standard library: SplitMix64 with our own bit-to-double conversion and our own
// normal draw (no std:: distributions, whose output differs between libraries).
// Streams are derived from (seed, purpose, index) by hashing, so a draw does not
// depend on what ran before it (resumed runs, other threads, other thread counts).
#include <cmath>
#include <cstdint>

namespace biped {

class Rng {
 public:
  explicit Rng(uint64_t seed) : s_(seed) {}
  // A stream for one (seed, purpose, index) triple, e.g. (seed, kEpisode, 17).
  static Rng stream(uint64_t seed, uint64_t purpose, uint64_t index) {
    Rng r(seed);
    r.s_ = mix(r.s_ ^ mix(purpose + 0x9e3779b97f4a7c15ULL) ^ mix(index * 0xbf58476d1ce4e5b9ULL + 1));
    return r;
  }
  uint64_t next() {
    s_ += 0x9e3779b97f4a7c15ULL;
    return mix(s_);
  }
  // Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n), n > 0 (multiply-shift; bias < 2^-32 for small n).
  uint32_t below(uint32_t n) {
    return static_cast<uint32_t>(((next() >> 32) * static_cast<uint64_t>(n)) >> 32);
  }
  // Standard normal (Marsaglia's polar method; both values of a pair are used).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, s;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * f;
    has_spare_ = true;
    return u * f;
  }
  uint64_t state() const { return s_; }

  static uint64_t mix(uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

 private:
  uint64_t s_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace biped
