// Closed-loop speed: one integration step (plant RK4 + L1 law RK4 + command generator) and a full
// 300 s Table 3 case at 1 ms. Target (issue 2): <= 0.5 us per step, a 300 s case in <= 150 ms.
#include <benchmark/benchmark.h>

#include <numbers>

#include "sim/closed_loop.hpp"

using namespace dive;

static void BM_ClosedLoopStep(benchmark::State& state) {
  const sim::SimConfig cfg;
  const model::DivePlaneModel plant(cfg.plant);
  control::CommandGenerator command(cfg.command);
  control::L1Autopilot autopilot(cfg.autopilot, sim::design_input_matrix(plant, 1.6));
  model::PlantState s{};
  autopilot.reset(sim::controller_state(s, cfg.plant.speed_ftps));
  const double dt = 0.001, rad = std::numbers::pi / 180.0;
  for (auto _ : state) {
    const auto x = sim::controller_state(s, cfg.plant.speed_ftps);
    const auto u = autopilot.update(x, control::Vector2(command.reference(), 0.0), dt);
    s = plant.step_rk4(s, {u(0) * rad, u(1) * rad}, {}, dt);
    command.step(10.0, dt);
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ClosedLoopStep);

static void BM_Full300sCase(benchmark::State& state) {
  sim::SimConfig cfg;
  cfg.scenario.target_depth_ft = 10.0;
  cfg.scenario.sample_time_s = 0.001;
  long steps = 0;
  for (auto _ : state) {
    const auto r = sim::run_scenario(cfg);
    steps += r.steps;
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(steps);
}
BENCHMARK(BM_Full300sCase)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
