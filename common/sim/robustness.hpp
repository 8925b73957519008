#pragma once
// Robustness of a depth law on the paper's manoeuvres (issue 13, `dive-sim robustness`):
//  - time-delay margin: the largest actuator / sensor / split loop transport delay at which control is
//    still held (doubling, then bisection on whole plant steps: exact to one step);
//  - rate limit: the smallest plane rate at which Ts stays within a tolerance of the unlimited Ts
//    (geometric bisection);
//  - noise: settled error and plane activity at multiples of a sensor model's sigmas.
// "Held" is ManoeuvreMetrics::converged over a long run: finite, never beyond the divergence pitch,
// and inside the settling band (2 % of h*) for the last hold_s of duration_s. Lost is anything else:
// diverged, a limit cycle wider than the band, or not settled yet after duration_s.
// Pure: configs in, numbers out; the independent searches and runs go to `jobs` threads.
#include <string>
#include <vector>

#include "sim/closed_loop.hpp"

namespace dive::sim {

struct RobustnessOptions {
  double sample_time_s = 0.001;        // delay and rate searches: the paper's step (the delay resolution)
  double noise_sample_time_s = 0.02;   // noise sweep: the services' 50 Hz, the rate the sensor sigmas are for
  double duration_s = 600.0;           // 5x the nominal Ts: a slow recovery is not counted as a loss
  double hold_s = 60.0;                // held = inside the band for the last minute
  double settled_from_s = 300.0;       // the noise sweep's settled window [settled_from_s, duration_s]
  long max_delay_steps = 20000;        // search ceiling (20 s at 1 ms)
  double ts_tolerance = 0.05;          // rate limit: |Ts - Ts(unlimited)| <= 5 % of Ts(unlimited)
  double min_rate_degps = 0.01, max_rate_degps = 100.0;
  double rate_resolution = 0.01;       // bisection stops when hi / lo <= 1 + this
  int curve_points = 25;               // Ts against delay / rate, for the plots (headline case)
  std::vector<double> noise_multiples{0.0, 0.5, 1.0, 2.0, 4.0, 8.0};
  unsigned jobs = 0;                   // threads; 0 = one per hardware thread
};

// A law under test: a name and the full configuration it flies (controller, gains, filter).
struct Pilot {
  std::string name;
  SimConfig config;
};

// A manoeuvre (the paper's Table 3 rows, Case 3): depth step from rest, optionally with Zn, Mn.
struct RobustCase {
  std::string label;
  double target_depth_ft = 30.0;
  bool nonlinear = false;
};

enum class DelayChannel { actuator, sensor, split };  // split: half in each (the actuator takes the odd step)
[[nodiscard]] const char* channel_name(DelayChannel c);

// What one run gives beyond the paper's metrics.
struct RunStats {
  ManoeuvreMetrics metrics;
  bool held = false;
  double settled_rms_ft = 0.0, settled_max_ft = 0.0;   // |h - h*| over the settled window
  double last_hold_peak_to_peak_ft = 0.0;              // depth excursion over the last hold_s
  double rms_bow_rate_degps = 0.0, rms_stern_rate_degps = 0.0;  // applied planes, settled window
  double total_variation_deg = 0.0;                    // sum |d bow| + |d stern| over the settled window
  double peak_plane_rate_degps = 0.0;                  // applied planes, whole run
  long answered_samples = 0;
};

struct DelayMargin {
  std::string case_label, pilot;
  DelayChannel channel = DelayChannel::actuator;
  bool held_without_delay = false;
  RunStats without_delay;      // the run at zero delay
  bool bounded = false;        // a lost delay was found below the ceiling
  double margin_s = 0.0;       // largest delay held
  double first_lost_s = 0.0;   // one step more: lost
  RunStats at_margin, at_first_lost;
  int runs = 0;
};

struct RateLimitResult {
  std::string case_label, pilot;
  RunStats unlimited;
  bool found = false;          // some rate in [min, max] keeps Ts within the tolerance
  bool all_pass = false;       // even the minimum rate does (min_rate is then an upper bound)
  double min_rate_degps = 0.0; // the smallest rate found to pass
  double failing_rate_degps = 0.0;  // the largest rate found to fail (just below)
  RunStats at_min_rate, at_failing_rate;
  int runs = 0;
};

struct CurvePoint {
  double x = 0.0;  // delay (s) or rate (deg/s)
  RunStats stats;
};
struct Curve {
  std::string pilot, quantity;  // quantity: "actuator delay", "sensor delay", "plane rate"
  std::vector<CurvePoint> points;
};

struct NoisePoint {
  std::string pilot;
  double multiple = 0.0;
  model::SensorParams sensor;
  RunStats stats;
  std::uint64_t dropped = 0;
};

struct RobustnessReport {
  RobustnessOptions options;
  std::vector<RobustCase> cases;
  std::vector<DelayMargin> delay;
  std::vector<RateLimitResult> rate;
  std::vector<Curve> curves;     // the first case's
  std::vector<NoisePoint> noise;
  std::string noise_case;
};

// The configuration a pilot flies for a case at a sample time (target, Zn/Mn, run length, band hold).
SimConfig config_for_case(const SimConfig& pilot, const RobustCase& c, const RobustnessOptions& opt, double dt_s);
// One run with the extra statistics (settled window from opt.settled_from_s).
RunStats fly(const SimConfig& cfg, const RobustnessOptions& opt);
// The sensor model at `multiple` times unit's noise sigmas (dropouts and seed as unit's).
model::SensorParams scaled_noise(const model::SensorParams& unit, double multiple);

// Everything: delay and rate searches for every case x pilot, the curves of cases[0], and the noise
// sweep of noise_pilots on noise_case at opt.noise_sample_time_s.
RobustnessReport run_robustness(const std::vector<Pilot>& pilots, const std::vector<RobustCase>& cases,
                                const std::vector<Pilot>& noise_pilots, const RobustCase& noise_case,
                                const model::SensorParams& noise_unit, const RobustnessOptions& opt);

std::string render_robustness_markdown(const RobustnessReport& r);

// The L1's time-delay margin against its own parameters (`dive-sim robustness --sweep-bandwidth`,
// `--sweep-gamma`): the low-pass filter gain kf (D(s) = 1/s, Kf = kf I, so kf sets the bandwidth of
// the filter C(s)) and the adaptation gain Gamma, each scaled by factors of the pilot's configured
// value with everything else held. The L1 literature (Hovakimyan & Cao) bounds the margin below as
// Gamma grows, by an amount set by C(s): a wider filter passes more of the fast adaptation, less margin.
enum class SweptParameter { filter_gain_kf, gamma };
[[nodiscard]] const char* parameter_name(SweptParameter p);

struct SweepPoint {
  SweptParameter parameter = SweptParameter::filter_gain_kf;
  double factor = 1.0;  // of the configured value
  double value = 0.0;   // the value flown
  DelayMargin margin;
  RunStats at_probe_delay;  // one run at ParameterSweep::probe_delay_s: how well it flies well inside the margin
};

struct ParameterSweep {
  RobustnessOptions options;
  std::string case_label, pilot;
  double target_depth_ft = 0.0;
  DelayChannel channel = DelayChannel::actuator;
  double configured_kf = 0.0, configured_gamma = 0.0;
  double probe_delay_s = 0.0;
  std::vector<SweepPoint> points;  // every kf factor, then every Gamma factor, each in the given order
};

// The margin search (as in run_robustness) at each factor of each parameter, and one run at
// probe_delay_s (rounded to whole steps): the margin says when the last hold_s leave the band, the
// probe how the response looks before that (a slowly decaying oscillation still counts as held).
// A factor-1 point is flown once and shared by both parameters.
ParameterSweep sweep_delay_margin(const Pilot& l1, const RobustCase& c, DelayChannel channel,
                                  const std::vector<SweptParameter>& parameters, const std::vector<double>& factors,
                                  double probe_delay_s, const RobustnessOptions& opt);

std::string render_sweep_markdown(const ParameterSweep& s);

}  // namespace dive::sim
