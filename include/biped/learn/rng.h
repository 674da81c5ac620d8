#pragma once
// Deterministic random numbers for training and evaluation. Every random draw in
// learn/ comes from a stream derived from (seed, purpose, index) by hashing, so an
// episode's draws do not depend on what ran before it: a resumed run, a run on
// another thread, or a run with a different number of threads draws the same
// numbers. SplitMix64 with our own bit-to-double conversion (no std::
// distributions, whose output differs between standard libraries).
#include <cstdint>

namespace biped::learn {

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
  uint64_t state() const { return s_; }

 private:
  static uint64_t mix(uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  uint64_t s_;
};

// Purposes of the random streams (keep the numbers stable: they fix the bytes).
enum RngPurpose : uint64_t {
  kTrainEpisode = 1,   // initial state, trunk mass, exploration of one training episode
  kEvalEpisode = 2,    // initial state of one evaluation episode
  kGreedyCheck = 3,    // initial states of the periodic greedy checks during training
};

}  // namespace biped::learn
