#pragma once
// The simulated vehicle and its surroundings as one pure object: the plant model, the planes'
// actuator (saturation, rate limit, transport delay), the random sea (DisturbanceGenerator), scripted gusts and the
// sensor model (transport delay, noise, dropouts). dive-plant steps it on DDS and dive-sim's batch loop steps it in-process, so both fly
// the same world. Pure: command and dt in, state out; deterministic for the configured seeds.
#include <cstdint>
#include <optional>
#include <vector>

#include "model/disturbance.hpp"
#include "model/dive_plane_model.hpp"
#include "model/environment.hpp"
#include "model/plane_actuator.hpp"
#include "model/transport_delay.hpp"

namespace dive::model {

struct WorldParams {
  PlantParams plant;
  DisturbanceParams disturbance;
  std::vector<GustStep> gusts;  // none: the paper's runs
  SensorParams sensor;          // default: perfect measurements
  double initial_depth_ft = 0.0;
};

class World {
 public:
  explicit World(const WorldParams& p);

  // Moves the planes toward `command` (rad; finite: the caller rejects anything else) and advances
  // the vehicle by dt_s under the sea and the gusts active at the start of the step. With an actuator
  // delay of N steps the planes move toward the command given N steps earlier (the initial planes
  // before that).
  void step(const PlaneAngles& command, double dt_s);

  // What the sensors report of the vehicle, or nullopt when the sensor model drops the sample. With a
  // sensor delay of N steps it is the state of N steps ago (the initial state before that). Draws the
  // sensor's noise: call once per published sample.
  [[nodiscard]] std::optional<PlantState> measure() { return sensor_.measure(sensed_); }

  [[nodiscard]] const PlantState& state() const { return state_; }
  [[nodiscard]] const PlaneAngles& applied() const { return actuator_.angles(); }
  [[nodiscard]] double time_s() const { return time_s_; }
  [[nodiscard]] std::uint64_t steps() const { return steps_; }
  [[nodiscard]] std::uint64_t sensor_dropped() const { return sensor_.dropped(); }
  [[nodiscard]] const DivePlaneModel& model() const { return model_; }

 private:
  DivePlaneModel model_;
  DisturbanceGenerator disturbance_;
  GustSchedule gusts_;
  PlaneActuator actuator_;
  TransportDelay<PlaneAngles> command_delay_;
  SensorChannel sensor_;
  PlantState state_{};
  TransportDelay<PlantState> sensor_delay_;
  PlantState sensed_{};  // the state the sensors see now: state_ as it was sensor_delay_ ago
  double time_s_ = 0.0;
  std::uint64_t steps_ = 0;
};

}  // namespace dive::model
