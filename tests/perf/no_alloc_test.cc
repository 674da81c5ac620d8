// The inner step loops allocate nothing: a counting global operator new, switched on
// only around the loop under test.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "biped/control/lqr.h"
#include "biped/learn/trainer.h"
#include "biped/model/model_yaml.h"
#include "biped/plant/analytic_plant.h"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
// Every form of new and delete goes through malloc/free here, so they always match
// (the standard library also uses nothrow and array forms).
void* operator new[](std::size_t n) { return ::operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return ::operator new(n, t); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

namespace biped {
namespace {

struct Counting {
  Counting() { g_allocations = 0; g_counting = true; }
  ~Counting() { g_counting = false; }
  long count() const { return g_allocations.load(); }
};

BipedModel paper() { return loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml"); }

TEST(NoAllocation, TwinStepWithLqrInTheLoop) {
  const BipedModel m = paper();
  LqrController lqr = LqrController::design(m, 6.25, 0.02);
  AnalyticPlant p(m);
  p.reset(0, State4(0.05, -0.03, 0, 0));
  long n;
  {
    Counting c;
    for (int k = 0; k < 1000; ++k) p.step(lqr.act({p.time(), p.state(), p.trunkMass()}), 0.02);
    n = c.count();
  }
  EXPECT_EQ(n, 0);
}

TEST(NoAllocation, TrainingEpisodesAfterWarmUp) {
  const BipedModel m = paper();
  learn::TrainConfig cfg = learn::TrainConfig::defaults();
  cfg.planning = learn::PlanningSpec{};  // the episodes' own mechanism, without planning sweeps
  cfg.alpha = {0.2, 0.05, learn::ScheduleShape::kExponential, 1.0};  // the episodes learning
  cfg.check.every = 10000;
  cfg.progress_every = 1000;
  cfg.check.randomized = 0;
  cfg.episodes = 400;
  cfg.seed = 3;
  // Greedy checks and progress rows run between episodes, not in the step loop.
  cfg.check.every = 0;
  cfg.progress_every = 1000;
  learn::Trainer t(cfg, m);
  t.run(200);  // warm up: traces and buffers reach their working size
  long n;
  {
    Counting c;
    t.run(399);  // the last episode writes the final progress row
    n = c.count();
  }
  EXPECT_EQ(n, 0) << "allocations in 200 training episodes";
}

}  // namespace
}  // namespace biped
