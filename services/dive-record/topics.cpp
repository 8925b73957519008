// The topics dive-record writes and their CSV columns (after recv_ns,writer,vehicle_id,seq,stamp_ns).
#include "topics.hpp"

namespace dive::record {

std::vector<std::unique_ptr<TopicRecorder>> make_recorders(const dds::Participant& participant,
                                                           const dds::QosProfiles& qos,
                                                           const std::filesystem::path& dir) {
  std::vector<std::unique_ptr<TopicRecorder>> recorders;
  recorders.push_back(std::make_unique<Recorder<dive_VehicleState>>(
      participant, qos, dir, "vehicle_state.csv",
      "step,sim_time_s,depth_m,pitch_rad,heave_velocity_mps,depth_rate_mps,pitch_rate_radps,bow_applied_rad,stern_applied_rad",
      [](std::ostream& o, const dive_VehicleState& s) {
        o << s.step << ',' << s.sim_time_s << ',' << s.depth_m << ',' << s.pitch_rad << ',' << s.heave_velocity_mps << ','
          << s.depth_rate_mps << ',' << s.pitch_rate_radps << ',' << s.bow_applied_rad << ',' << s.stern_applied_rad;
      }));
  recorders.push_back(std::make_unique<Recorder<dive_HydroplaneCommand>>(
      participant, qos, dir, "hydroplane_command.csv", "step,bow_rad,stern_rad,source_id",
      [](std::ostream& o, const dive_HydroplaneCommand& c) {
        o << c.step << ',' << c.bow_rad << ',' << c.stern_rad << ',' << csv_text(dds::get_string(c.source_id));
      }));
  recorders.push_back(std::make_unique<Recorder<dive_AutopilotStatus>>(
      participant, qos, dir, "autopilot_status.csv",
      "step,omega1,omega2,mu1,mu2,sigma1,sigma2,prediction_error,tracking_error_m,reference_depth_m,at_bound,"
      "bow_saturated,stern_saturated,rejected,healthy,in_control",
      [](std::ostream& o, const dive_AutopilotStatus& s) {
        o << s.step << ',' << s.omega_hat[0] << ',' << s.omega_hat[1] << ',' << s.mu_hat[0] << ',' << s.mu_hat[1] << ','
          << s.sigma_hat[0] << ',' << s.sigma_hat[1] << ',' << s.prediction_error_norm << ',' << s.tracking_error_m << ','
          << s.reference_depth_m << ',' << int(s.at_projection_bound) << ',' << s.bow_saturated << ','
          << s.stern_saturated << ',' << s.reference_rejected_count << ',' << s.healthy << ',' << s.in_control;
      }));
  recorders.push_back(std::make_unique<Recorder<dive_SupervisorEvent>>(
      participant, qos, dir, "supervisor_event.csv", "mode,reason,since_ns,detail",
      [](std::ostream& o, const dive_SupervisorEvent& e) {
        o << e.mode << ',' << e.reason << ',' << e.since_ns << ',' << csv_text(dds::get_string(e.detail));
      }));
  recorders.push_back(std::make_unique<Recorder<dive_DepthReference>>(
      participant, qos, dir, "depth_reference.csv",
      "request_id,target_depth_m,command_omega_radps,mission_resend",
      [](std::ostream& o, const dive_DepthReference& r) {
        o << r.request_id << ',' << r.target_depth_m << ',' << r.command_omega_radps << ',' << r.mission_resend;
      }));
  recorders.push_back(std::make_unique<Recorder<dive_PlantStatus>>(
      participant, qos, dir, "plant_status.csv",
      "step,sim_time_s,lockstep,rate_hz,time_multiplier,overruns,commands_applied,commands_rejected,command_timeouts,"
      "command_timed_out,state_write_timeouts,state_write_errors,states_published,sensor_dropped,command_source,"
      "previous_command_source,command_source_changes,source_changed_ns,source_changed_step",
      [](std::ostream& o, const dive_PlantStatus& s) {
        o << s.step << ',' << s.sim_time_s << ',' << s.lockstep << ',' << s.rate_hz << ',' << s.time_multiplier << ','
          << s.overruns << ',' << s.commands_applied << ',' << s.commands_rejected << ',' << s.command_timeouts << ','
          << s.command_timed_out << ',' << s.state_write_timeouts << ',' << s.state_write_errors << ','
          << s.states_published << ',' << s.sensor_dropped << ',' << csv_text(dds::get_string(s.command_source)) << ','
          << csv_text(dds::get_string(s.previous_command_source)) << ',' << s.command_source_changes << ','
          << s.source_changed_ns << ',' << s.source_changed_step;
      }));
  return recorders;
}

}  // namespace dive::record
