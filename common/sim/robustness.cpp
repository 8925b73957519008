#include "sim/robustness.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <thread>

#include "model/units.hpp"
#include "sim/bisect.hpp"

namespace dive::sim {

using model::kDegPerRad;

const char* parameter_name(SweptParameter p) {
  switch (p) {
    case SweptParameter::filter_gain_kf: return "filter_gain_kf";
    case SweptParameter::gamma: return "gamma";
  }
  return "?";
}

const char* channel_name(DelayChannel c) {
  switch (c) {
    case DelayChannel::actuator: return "actuator";
    case DelayChannel::sensor: return "sensor";
    case DelayChannel::split: return "split";
  }
  return "?";
}

SimConfig config_for_case(const SimConfig& pilot, const RobustCase& c, const RobustnessOptions& opt, double dt_s) {
  SimConfig cfg = pilot;
  cfg.scenario.target_depth_ft = c.target_depth_ft;
  cfg.scenario.initial_depth_ft = 0.0;
  cfg.plant.nonlinear.enabled = c.nonlinear;
  cfg.scenario.sample_time_s = dt_s;
  cfg.scenario.duration_s = opt.duration_s;
  cfg.scenario.settle_hold_s = opt.hold_s;
  cfg.autopilot.max_substep_s = std::min(cfg.autopilot.max_substep_s, dt_s);
  return cfg;
}

model::SensorParams scaled_noise(const model::SensorParams& unit, double multiple) {
  model::SensorParams s = unit;
  s.depth_noise_std_ft *= multiple;
  s.pitch_noise_std_rad *= multiple;
  s.heave_noise_std_ftps *= multiple;
  s.pitch_rate_noise_std_radps *= multiple;
  return s;
}

RunStats fly(const SimConfig& cfg, const RobustnessOptions& opt) {
  RunStats st;
  const double target = cfg.scenario.target_depth_ft, end = cfg.scenario.duration_s;
  const double last_hold_from = end - cfg.scenario.settle_hold_s;
  double sum_sq_err = 0.0, sum_sq_bow = 0.0, sum_sq_stern = 0.0, rate_time = 0.0;
  long settled_samples = 0;
  double hold_min = INFINITY, hold_max = -INFINITY;
  double last_t = 0.0;
  model::PlaneAngles last_applied{};
  bool have_last = false;
  auto observer = [&](const SimSample& s) {
    ++st.answered_samples;
    const double h = s.state.depth_ft;
    if (s.time_s >= opt.settled_from_s) {
      const double err = std::abs(h - target);
      sum_sq_err += err * err;
      st.settled_max_ft = std::max(st.settled_max_ft, err);
      ++settled_samples;
    }
    if (s.time_s >= last_hold_from) {
      hold_min = std::min(hold_min, h);
      hold_max = std::max(hold_max, h);
    }
    if (have_last && s.time_s > last_t) {
      // The planes' rate between answered samples (a dropped sample widens the interval).
      const double dt = s.time_s - last_t;
      const double d_bow = (s.applied.bow_rad - last_applied.bow_rad) * kDegPerRad;
      const double d_stern = (s.applied.stern_rad - last_applied.stern_rad) * kDegPerRad;
      st.peak_plane_rate_degps = std::max({st.peak_plane_rate_degps, std::abs(d_bow) / dt, std::abs(d_stern) / dt});
      if (last_t >= opt.settled_from_s) {
        // Rates weighted by their interval: the RMS over time, whatever the dropouts.
        sum_sq_bow += d_bow * d_bow / dt;
        sum_sq_stern += d_stern * d_stern / dt;
        rate_time += dt;
        st.total_variation_deg += std::abs(d_bow) + std::abs(d_stern);
      }
    }
    last_t = s.time_s;
    last_applied = s.applied;
    have_last = true;
  };
  const SimResult r = run_scenario(cfg, observer);
  st.metrics = r.metrics;
  st.held = r.metrics.converged;
  if (settled_samples > 0) st.settled_rms_ft = std::sqrt(sum_sq_err / static_cast<double>(settled_samples));
  if (rate_time > 0.0) {
    st.rms_bow_rate_degps = std::sqrt(sum_sq_bow / rate_time);
    st.rms_stern_rate_degps = std::sqrt(sum_sq_stern / rate_time);
  }
  st.last_hold_peak_to_peak_ft = hold_max >= hold_min ? hold_max - hold_min : 0.0;
  return st;
}

namespace {

void run_parallel(const std::vector<std::function<void()>>& tasks, unsigned jobs) {
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < tasks.size();) tasks[i]();
  };
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t threads = std::min<std::size_t>(jobs > 0 ? jobs : hw, std::max<std::size_t>(1, tasks.size()));
  std::vector<std::jthread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
}

SimConfig with_delay_steps(SimConfig cfg, DelayChannel ch, long n) {
  const double dt = cfg.scenario.sample_time_s;
  // n * dt is exactly n steps (model::delay_steps allows the round-off of the product).
  const long to_actuator = ch == DelayChannel::actuator ? n : ch == DelayChannel::sensor ? 0 : n - n / 2;
  cfg.plant.actuator_delay_s = static_cast<double>(to_actuator) * dt;
  cfg.plant.sensor_delay_s = static_cast<double>(n - to_actuator) * dt;
  return cfg;
}

DelayMargin search_delay(const SimConfig& base, DelayChannel ch, const RobustnessOptions& opt) {
  DelayMargin out;
  out.channel = ch;
  const double dt = base.scenario.sample_time_s;
  auto at = [&](long n) {
    ++out.runs;
    return fly(with_delay_steps(base, ch, n), opt);
  };
  RunStats held = at(0);
  out.without_delay = held;
  out.held_without_delay = held.held;
  if (!held.held) return out;
  // Doubling brackets the first loss, bisection narrows it to one step: [lo held, hi lost].
  long lo = 0, hi = 1;
  RunStats lost;
  for (;; hi *= 2) {
    if (hi > opt.max_delay_steps) {
      out.margin_s = static_cast<double>(lo) * dt;
      out.at_margin = held;
      return out;
    }
    RunStats s = at(hi);
    if (!s.held) {
      lost = s;
      break;
    }
    lo = hi;
    held = s;
  }
  const Bracket<long> b = bisect_threshold(lo, hi, 1L, [&](long n) {
    RunStats s = at(n);
    (s.held ? held : lost) = s;  // every evaluation moves one end: these stay the ends' runs
    return s.held;
  });
  lo = b.pass;
  hi = b.fail;
  out.bounded = true;
  out.margin_s = static_cast<double>(lo) * dt;
  out.first_lost_s = static_cast<double>(hi) * dt;
  out.at_margin = held;
  out.at_first_lost = lost;
  return out;
}

RateLimitResult search_rate(const SimConfig& base, const RobustnessOptions& opt) {
  RateLimitResult out;
  auto at = [&](double rate_degps) {
    SimConfig c = base;
    c.plant.plane_rate_limit_degps = rate_degps;
    ++out.runs;
    return fly(c, opt);
  };
  out.unlimited = at(0.0);
  if (!out.unlimited.held) return out;
  const double ts0 = out.unlimited.metrics.settling_time_s;
  auto passes = [&](const RunStats& s) {
    return s.held && std::abs(s.metrics.settling_time_s - ts0) <= opt.ts_tolerance * ts0;
  };
  double hi = opt.max_rate_degps, lo = opt.min_rate_degps;
  RunStats at_hi = at(hi);
  if (!passes(at_hi)) {
    out.failing_rate_degps = hi;
    out.at_failing_rate = at_hi;
    return out;
  }
  RunStats at_lo = at(lo);
  out.found = true;
  if (passes(at_lo)) {
    out.all_pass = true;
    out.min_rate_degps = lo;
    out.at_min_rate = at_lo;
    return out;
  }
  // Geometric bisection (in log rate): the rates of interest span four decades. Passing is fast enough,
  // so the passing end is the high one.
  // The ends keep the rates actually flown (exp(log(x)) need not give x back).
  bisect_threshold(std::log(hi), std::log(lo), std::log1p(opt.rate_resolution), [&](double x) {
    const double rate = std::exp(x);
    const RunStats s = at(rate);
    const bool ok = passes(s);
    (ok ? hi : lo) = rate;
    (ok ? at_hi : at_lo) = s;
    return ok;
  });
  out.min_rate_degps = hi;
  out.at_min_rate = at_hi;
  out.failing_rate_degps = lo;
  out.at_failing_rate = at_lo;
  return out;
}

}  // namespace

RobustnessReport run_robustness(const std::vector<Pilot>& pilots, const std::vector<RobustCase>& cases,
                                const std::vector<Pilot>& noise_pilots, const RobustCase& noise_case,
                                const model::SensorParams& noise_unit, const RobustnessOptions& opt) {
  RobustnessReport rep;
  rep.options = opt;
  rep.cases = cases;
  rep.noise_case = noise_case.label;
  const DelayChannel channels[] = {DelayChannel::actuator, DelayChannel::sensor, DelayChannel::split};
  rep.delay.resize(cases.size() * pilots.size() * 3);
  rep.rate.resize(cases.size() * pilots.size());
  rep.noise.resize(noise_pilots.size() * opt.noise_multiples.size());
  std::vector<std::function<void()>> tasks;
  for (std::size_t c = 0; c < cases.size(); ++c) {
    for (std::size_t p = 0; p < pilots.size(); ++p) {
      const SimConfig cfg = config_for_case(pilots[p].config, cases[c], opt, opt.sample_time_s);
      for (std::size_t k = 0; k < 3; ++k) {
        DelayMargin* slot = &rep.delay[(c * pilots.size() + p) * 3 + k];
        tasks.push_back([=, &cases, &pilots] {
          *slot = search_delay(cfg, channels[k], opt);
          slot->case_label = cases[c].label;
          slot->pilot = pilots[p].name;
        });
      }
      RateLimitResult* slot = &rep.rate[c * pilots.size() + p];
      tasks.push_back([=, &cases, &pilots] {
        *slot = search_rate(cfg, opt);
        slot->case_label = cases[c].label;
        slot->pilot = pilots[p].name;
      });
    }
  }
  for (std::size_t p = 0; p < noise_pilots.size(); ++p) {
    for (std::size_t m = 0; m < opt.noise_multiples.size(); ++m) {
      NoisePoint* slot = &rep.noise[p * opt.noise_multiples.size() + m];
      SimConfig cfg = config_for_case(noise_pilots[p].config, noise_case, opt, opt.noise_sample_time_s);
      cfg.sensor = scaled_noise(noise_unit, opt.noise_multiples[m]);
      tasks.push_back([=, &noise_pilots] {
        slot->pilot = noise_pilots[p].name;
        slot->multiple = opt.noise_multiples[m];
        slot->sensor = cfg.sensor;
        slot->stats = fly(cfg, opt);
        // The dropped samples are the answered samples missing from a full run.
        slot->dropped = static_cast<std::uint64_t>(std::lround(cfg.scenario.duration_s / cfg.scenario.sample_time_s) -
                                                   slot->stats.answered_samples);
      });
    }
  }
  run_parallel(tasks, opt.jobs);

  // Curves of the first case, over a range the searches found: Ts against the delay up to 1.5x the
  // largest first-lost delay of any pilot, and against the plane rate over the searched decades.
  if (cases.empty()) return rep;
  tasks.clear();
  rep.curves.reserve(3 * pilots.size());  // the tasks hold pointers into the curves
  for (const DelayChannel ch : {DelayChannel::actuator, DelayChannel::sensor}) {
    double widest_s = 0.0;
    for (const auto& d : rep.delay)
      if (d.case_label == cases[0].label && d.channel == ch)
        widest_s = std::max(widest_s, d.bounded ? d.first_lost_s : d.margin_s);
    const long last_step = std::max<long>(opt.curve_points, std::lround(1.5 * widest_s / opt.sample_time_s));
    for (const auto& pilot : pilots) {
      rep.curves.push_back({pilot.name, std::string(channel_name(ch)) + " delay",
                            std::vector<CurvePoint>(static_cast<std::size_t>(opt.curve_points))});
    }
    for (std::size_t p = 0; p < pilots.size(); ++p) {
      Curve& curve = rep.curves[rep.curves.size() - pilots.size() + p];
      const SimConfig cfg = config_for_case(pilots[p].config, cases[0], opt, opt.sample_time_s);
      for (int i = 0; i < opt.curve_points; ++i) {
        const long n = last_step * i / (opt.curve_points - 1);
        CurvePoint* pt = &curve.points[static_cast<std::size_t>(i)];
        pt->x = static_cast<double>(n) * opt.sample_time_s;
        tasks.push_back([=] { pt->stats = fly(with_delay_steps(cfg, ch, n), opt); });
      }
    }
  }
  for (const auto& pilot : pilots) {
    rep.curves.push_back({pilot.name, "plane rate", std::vector<CurvePoint>(static_cast<std::size_t>(opt.curve_points))});
    Curve& curve = rep.curves.back();
    const SimConfig cfg = config_for_case(pilot.config, cases[0], opt, opt.sample_time_s);
    for (int i = 0; i < opt.curve_points; ++i) {
      const double f = static_cast<double>(i) / (opt.curve_points - 1);
      CurvePoint* pt = &curve.points[static_cast<std::size_t>(i)];
      pt->x = opt.min_rate_degps * std::pow(opt.max_rate_degps / opt.min_rate_degps, f);
      tasks.push_back([=] {
        SimConfig c = cfg;
        c.plant.plane_rate_limit_degps = pt->x;
        pt->stats = fly(c, opt);
      });
    }
  }
  run_parallel(tasks, opt.jobs);
  return rep;
}

ParameterSweep sweep_delay_margin(const Pilot& l1, const RobustCase& c, DelayChannel channel,
                                  const std::vector<SweptParameter>& parameters, const std::vector<double>& factors,
                                  double probe_delay_s, const RobustnessOptions& opt) {
  ParameterSweep out;
  out.options = opt;
  out.case_label = c.label;
  out.target_depth_ft = c.target_depth_ft;
  out.pilot = l1.name;
  out.channel = channel;
  out.configured_kf = l1.config.autopilot.filter_gain_kf;
  out.configured_gamma = l1.config.autopilot.gamma;
  const long probe_steps = std::lround(probe_delay_s / opt.sample_time_s);
  out.probe_delay_s = static_cast<double>(probe_steps) * opt.sample_time_s;
  const SimConfig base = config_for_case(l1.config, c, opt, opt.sample_time_s);
  for (const SweptParameter p : parameters) {
    for (const double f : factors) {
      const double configured = p == SweptParameter::gamma ? out.configured_gamma : out.configured_kf;
      out.points.push_back({p, f, configured * f, {}, {}});
    }
  }
  // The configured point (factor 1) is the same run for every parameter: searched once.
  const SweepPoint* shared = nullptr;
  std::vector<std::function<void()>> tasks;
  for (auto& pt : out.points) {
    if (pt.factor == 1.0) {
      if (shared) continue;
      shared = &pt;
    }
    SimConfig cfg = base;
    (pt.parameter == SweptParameter::gamma ? cfg.autopilot.gamma : cfg.autopilot.filter_gain_kf) = pt.value;
    SweepPoint* slot = &pt;
    tasks.push_back([=, &c, &l1] {
      slot->margin = search_delay(cfg, channel, opt);
      slot->margin.case_label = c.label;
      slot->margin.pilot = l1.name;
    });
    tasks.push_back([=] { slot->at_probe_delay = fly(with_delay_steps(cfg, channel, probe_steps), opt); });
  }
  run_parallel(tasks, opt.jobs);
  for (auto& pt : out.points) {
    if (pt.factor == 1.0 && &pt != shared) {
      pt.margin = shared->margin;
      pt.at_probe_delay = shared->at_probe_delay;
    }
  }
  return out;
}

}  // namespace dive::sim
