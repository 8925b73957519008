// Closed-loop speed of what dive-sim runs: one batch step of sim::run_scenario (the World stepped by
// one sample, one DepthAutopilot answering it: sample clock, command generator, L1 law RK4) and a full
// 300 s Table 3 case at 1 ms. Target (issue 2): <= 0.5 us per step, a 300 s case in <= 150 ms.
#include <benchmark/benchmark.h>

#include "control/depth_autopilot.hpp"
#include "model/world.hpp"
#include "sim/closed_loop.hpp"

using namespace dive;

// The body of run_scenario's loop, on the same two objects and with the same parameters (the default
// sample clock is run_scenario's batch clock at 1 ms), without the metrics and the observer.
static void BM_ClosedLoopStep(benchmark::State& state) {
  sim::SimConfig cfg;
  cfg.scenario.target_depth_ft = 10.0;
  cfg.scenario.sample_time_s = 0.001;
  const auto& sc = cfg.scenario;
  model::World world({cfg.plant, cfg.disturbance, {}, {}, sc.initial_depth_ft});
  control::DepthAutopilot autopilot(sim::depth_autopilot_params(cfg, control::SampleClockParams{}),
                                    sim::design_input_matrix(world.model(), sc.uncertainty_au));
  autopilot.set_target(sc.target_depth_ft, sc.max_depth_rate_ftps);
  const double dt = sc.sample_time_s;
  long k = 0;
  model::PlaneAngles command = world.applied();
  bool every_sample_a_step = true;
  for (auto _ : state) {
    if (const auto measured = world.measure()) {
      const auto out = autopilot.update({*measured, static_cast<double>(k) * dt, world.applied()});
      every_sample_a_step &= k == 0 || out.tick.verdict == control::SampleClock::Verdict::Step;
      command = out.command;
    }
    world.step(command, dt);
    ++k;
    benchmark::DoNotOptimize(world.state());
  }
  // A sample the clock did not integrate would make the step cheaper than dive-sim's: refuse the figure.
  if (!every_sample_a_step) state.SkipWithError("a sample was not a Step of the sample clock");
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
