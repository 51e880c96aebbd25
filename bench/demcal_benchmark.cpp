// Google Benchmark target for the scenes of bench/scenes.h. Items per second are
// particle-steps per second. The scenes are settled once per process (not timed).
//   build/bin/demcal_benchmark --benchmark_filter=SceneA
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "bench/scenes.h"

namespace {

using namespace demcal;

const Simulation<2>& settled_2d(bool size_pair) {
  static std::map<bool, std::unique_ptr<Simulation<2>>> cache;
  auto& slot = cache[size_pair];
  if (!slot) {
    bench::SceneOptions o;
    o.size_pair = size_pair;
    slot = std::make_unique<Simulation<2>>(bench::make_scene_2d(o));
    slot->initialize();
    bench::settle(*slot, 4.0);
  }
  return *slot;
}

const Simulation<3>& settled_3d() {
  static std::unique_ptr<Simulation<3>> slot;
  if (!slot) {
    slot = std::make_unique<Simulation<3>>(bench::make_scene_3d({}));
    slot->initialize();
    bench::settle(*slot, 4.0);
  }
  return *slot;
}

template <class Sim>
void run_steps(benchmark::State& state, Sim sim) {
  sim.options.threads = static_cast<int>(state.range(0));
  for (auto _ : state) sim.step();
  state.SetItemsProcessed(state.iterations() * sim.particles.size());
  state.counters["contacts"] = static_cast<double>(sim.contact_count());
}

void SceneA(benchmark::State& state) { run_steps(state, settled_2d(false)); }
void SceneB(benchmark::State& state) { run_steps(state, settled_2d(true)); }
void SceneC(benchmark::State& state) { run_steps(state, settled_3d()); }

BENCHMARK(SceneA)->Arg(1)->Arg(2)->UseRealTime()->MinTime(2.0);
BENCHMARK(SceneB)->Arg(1)->Arg(2)->UseRealTime()->MinTime(2.0);
BENCHMARK(SceneC)->Arg(1)->Arg(2)->UseRealTime()->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
