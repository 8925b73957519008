// dive-plant: the vehicle emulator. Steps the nonlinear model, applies the received hydroplane
// command (saturated; non-finite rejected; none for command_timeout_s -> safe angles), adds the
// disturbance, publishes the state. --mode realtime (monotonic absolute deadlines) or lockstep
// (advance one step only when the command answering the current step has arrived).
// --environment FILE adds a soak profile's gust steps and sensor model (noise, dropped samples):
// the published state is then the measurement; a dropped sample is simply not published (in
// lockstep the plant then advances on the last command, as a vehicle would).
#include <spdlog/spdlog.h>

#include <chrono>
#include <thread>

#include "config/config_loader.hpp"
#include "dds/dive_topics.hpp"
#include "dds/reader.hpp"
#include "dds/shutdown.hpp"
#include "dds/strings.hpp"
#include "dds/waitset.hpp"
#include "config/environment_config.hpp"
#include "dds/writer.hpp"
#include "model/environment.hpp"
#include "model/plane_actuator.hpp"
#include "model/units.hpp"
#include "node/cli_options.hpp"
#include "node/plant_link.hpp"
#include "node/service_config.hpp"
#include "node/wire.hpp"

namespace {
using Clock = std::chrono::steady_clock;
using dive::model::kRadPerDeg;

struct Plant {
  dive::model::DivePlaneModel model;
  dive::model::DisturbanceGenerator disturbance;
  dive::model::GustSchedule gusts;
  dive::model::PlaneActuator actuator;
  dive::model::PlantState state{};
  std::uint64_t step = 0;
  double dt_s;
  void advance(const dive::model::PlaneAngles& command) {
    const auto applied = actuator.apply(command, dt_s);
    auto d = disturbance.next(dt_s);
    const auto gust = gusts.at(static_cast<double>(step) * dt_s);
    d.force_z += gust.force_z;
    d.moment_m += gust.moment_m;
    state = model.step_rk4(state, applied, d, dt_s);
    ++step;
  }
};
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dive-plant: dive-plane vehicle emulator on DDS"};
  dive::node::CommonOptions common;
  dive::node::add_common_options(app, common);
  std::string mode;
  std::optional<double> rate_hz, multiplier, disturbance, initial_depth_m;
  std::optional<std::uint64_t> seed, max_steps;
  app.add_option("--mode", mode, "realtime | lockstep (default from services.yaml)")
      ->check(CLI::IsMember({"realtime", "lockstep"}));
  app.add_option("--rate-hz", rate_hz, "Step rate")->check(CLI::Range(1.0, 1000.0));
  app.add_option("--time-multiplier", multiplier, "Realtime: simulated s per wall s")->check(CLI::Range(0.01, 1000.0));
  app.add_option("--disturbance", disturbance, "Disturbance scale (Table 5: 1, 5, 10)")->check(CLI::Range(0.0, 1000.0));
  app.add_option("--seed", seed, "Disturbance seed");
  app.add_option("--initial-depth-m", initial_depth_m, "Depth at start")->check(CLI::Range(0.0, 1000.0));
  app.add_option("--max-steps", max_steps, "Stop after this many steps (0 = run until signalled)");
  std::string environment_file;
  app.add_option("--environment", environment_file, "Gust steps and sensor model (YAML, see config/profiles)")
      ->check(CLI::ExistingFile);
  CLI11_PARSE(app, argc, argv);
  dive::node::apply_logging(common);

  try {
    auto sim_cfg = dive::config::load_sim_config(common.config_dir);
    auto svc = dive::node::load_service_config(common.config_dir).plant;
    if (!mode.empty()) svc.mode = mode;
    if (rate_hz) svc.rate_hz = *rate_hz;
    if (multiplier) svc.time_multiplier = *multiplier;
    if (disturbance) sim_cfg.disturbance.scale = *disturbance;
    if (seed) sim_cfg.disturbance.seed = *seed;
    if (initial_depth_m) svc.initial_depth_m = *initial_depth_m;
    const bool lockstep = svc.mode == "lockstep";
    const auto& pp = sim_cfg.plant;
    const auto environment =
        environment_file.empty() ? dive::config::EnvironmentConfig{} : dive::config::load_environment(environment_file);
    dive::model::SensorChannel sensor(environment.sensor);
    Plant plant{dive::model::DivePlaneModel(pp), dive::model::DisturbanceGenerator(sim_cfg.disturbance),
                dive::model::GustSchedule(environment.gusts),
                dive::model::PlaneActuator(pp.plane_limit_deg * kRadPerDeg, pp.plane_rate_limit_degps * kRadPerDeg),
                {}, 0, 1.0 / svc.rate_hz};
    plant.state.depth_ft = svc.initial_depth_m * dive::node::kFtPerM;
    const dive::model::PlaneAngles safe{svc.safe_bow_deg * kRadPerDeg, svc.safe_stern_deg * kRadPerDeg};

    namespace dds = dive::dds;
    const auto qos = dds::load_qos_profiles(common.config_dir + "/qos.yaml");
    dive::node::PlantLink link(common.domain, qos);
    auto& state_writer = link.state_writer;
    auto& command_reader = link.command_reader;
    dds::WaitSet waitset(link.participant);
    dds::ReadCondition command_ready(command_reader);
    waitset.attach(command_ready);
    dds::ShutdownSignal shutdown(waitset);

    spdlog::info("dive-plant: vehicle '{}' domain {} mode {} at {} Hz (dt {} s), disturbance {}x, {} gust steps, "
                 "sensor dropout probability {}",
                 common.vehicle_id, common.domain, svc.mode, svc.rate_hz, plant.dt_s, sim_cfg.disturbance.scale,
                 environment.gusts.size(), environment.sensor.dropout_probability);

    dive_VehicleState out{};
    dds::set_string(out.vehicle_id, common.vehicle_id);
    std::uint64_t seq = 0, write_timeouts = 0;
    // A reader that stops acknowledging (a SIGSTOPped or half-dead peer) can make a reliable write
    // time out; the vehicle keeps running and the missed sample shows as a sequence gap downstream.
    auto send = [&] {  // (re)sends `out` with a fresh sequence number and stamp
      out.seq = ++seq;
      out.stamp_ns = dds::wall_clock_ns();
      if (!state_writer.try_write(out) && (++write_timeouts == 1 || write_timeouts % 100 == 0)) {
        spdlog::warn("state write timed out at step {} (a reader is not acknowledging), {} so far", plant.step,
                     write_timeouts);
      }
    };
    auto publish = [&] {  // returns false when the sensor model dropped this sample
      const auto measured = sensor.measure(plant.state);
      if (!measured) return false;
      dive::node::fill_vehicle_state(out, *measured, plant.actuator.angles(), pp.speed_ftps);
      out.step = plant.step;
      out.sim_time_s = static_cast<double>(plant.step) * plant.dt_s;
      send();
      return true;
    };

    dive::model::PlaneAngles command = safe;
    auto last_valid_command = Clock::now();
    std::uint64_t rejected = 0, overruns = 0, timeouts = 0;
    bool timed_out = true;
    std::string source;  // who drives the planes: logged on every change (failover evidence)
    // Takes every pending command; returns true if one answering `step` (lockstep) arrived.
    auto take_commands = [&](std::uint64_t step) {
      bool answered = false;
      for (const auto& c : command_reader.take()) {
        if (dds::get_string(c.vehicle_id) != common.vehicle_id) continue;
        if (!dive::node::finite(c)) {
          ++rejected;
          spdlog::warn("rejected non-finite command from '{}' (seq {}), {} so far", dds::get_string(c.source_id), c.seq,
                       rejected);
          continue;
        }
        command = {c.bow_rad, c.stern_rad};
        if (const std::string src = dds::get_string(c.source_id); src != source) {
          spdlog::info("command source '{}' -> '{}' at step {} (wall {} ns)", source, src, plant.step, dds::wall_clock_ns());
          source = src;
        }
        last_valid_command = Clock::now();
        if (timed_out) spdlog::info("commands from '{}' resumed", dds::get_string(c.source_id));
        timed_out = false;
        answered |= c.step == step;
      }
      return answered;
    };
    auto apply_timeout = [&] {
      const double age = std::chrono::duration<double>(Clock::now() - last_valid_command).count();
      if (!timed_out && age > svc.command_timeout_s) {
        timed_out = true;
        ++timeouts;
        spdlog::warn("no valid command for {:.3f} s: planes to safe angles", age);
      }
      if (timed_out) command = safe;
    };

    const auto resend = std::chrono::duration<double>(svc.lockstep_resend_s);
    const auto period = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(plant.dt_s / svc.time_multiplier));
    auto next = Clock::now() + period;
    bool published = publish();
    while (!shutdown.requested() && !(max_steps && *max_steps > 0 && plant.step >= *max_steps)) {
      if (lockstep && published) {
        // Wait for the command answering this step; republish for late joiners.
        bool answered = take_commands(plant.step);
        while (!answered && !shutdown.requested()) {
          waitset.wait(std::chrono::duration_cast<dds::Duration>(resend));
          answered = take_commands(plant.step);
          if (!answered) send();
        }
        if (!answered) break;
      } else if (!lockstep) {
        std::this_thread::sleep_until(next);  // absolute deadline: no drift
        next += period;
        if (Clock::now() > next) {  // overran a whole period: count it, do not try to catch up
          ++overruns;
          next = Clock::now() + period;
        }
        take_commands(plant.step);
        apply_timeout();
      }
      plant.advance(command);
      published = publish();
    }
    spdlog::info("dive-plant: stopped after {} steps ({:.1f} s simulated), {} overruns, {} rejected commands, "
                 "{} command timeouts, {} state write timeouts, {} samples dropped by the sensor model",
                 plant.step, plant.step * plant.dt_s, overruns, rejected, timeouts, write_timeouts, sensor.dropped());
  } catch (const dive::config::ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("dive-plant: {}", e.what());
    return 1;
  }
  return 0;
}
