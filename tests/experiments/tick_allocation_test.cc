// An organism's control tick allocates nothing: operator new is counted over evaluation
// windows of different lengths on the paper caterpillar with its spiking-network CPGs
// (experiments/caterpillar_cpg.toml), on-line windows (no reset) and the replay trace off.
// A window may allocate when it starts; the ticks after that may not, so a window of 400
// ticks allocates exactly what one of 100 does. Its own executable: it replaces the global
// operator new and delete.

#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

#include <gtest/gtest.h>

#include "evorof/common/rng.h"
#include "tests/experiments/organism_run.h"
#include "experiments/locomotion/organism_world.h"

namespace {
std::atomic<long> allocations{0};
}

void* operator new(std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t& t) noexcept {
  return operator new(size, t);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace evorof::locomotion {
namespace {

struct Caterpillar {
  Caterpillar() : experiment(testing::Load("experiments/caterpillar_cpg.toml")) {
    const OrganismEnvironment& environment = testing::Organism(experiment);
    world = std::make_unique<OrganismWorld>(environment.settings().world,
                                            environment.settings().fitness_options());
    for (int m = 0; m < world->modules(); ++m) {
      controllers.push_back(experiment.prototype->Clone());
      Rng rng(DeriveSeed(5, {static_cast<std::uint64_t>(m)}));
      controllers.back()->Initialize(rng);
      brains.push_back(controllers.back()->MakeBrain());
      pointers.push_back(brains.back().get());
    }
  }
  long AllocationsOfAWindow(int ticks) {
    const long before = allocations.load();
    world->RunWindow(pointers, 0, ticks);
    return allocations.load() - before;
  }
  Experiment experiment;
  std::unique_ptr<OrganismWorld> world;
  std::vector<std::unique_ptr<Evolvable>> controllers;
  std::vector<std::unique_ptr<Brain>> brains;
  std::vector<Brain*> pointers;
};

TEST(TickAllocation, ATickOfTheSpikingCaterpillarAllocatesNothing) {
  Caterpillar c;
  ASSERT_EQ(c.world->modules(), 5);
  c.AllocationsOfAWindow(200);  // warm-up: buffers reach their sizes
  const long short_window = c.AllocationsOfAWindow(100);
  const long long_window = c.AllocationsOfAWindow(400);
  EXPECT_EQ(long_window, short_window)
      << "300 more ticks allocated " << long_window - short_window << " times";
  // the counter counts: a window does allocate something (its result) at its start
  EXPECT_GT(short_window, 0);
}

}  // namespace
}  // namespace evorof::locomotion
