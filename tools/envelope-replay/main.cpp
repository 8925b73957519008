// envelope-replay: the real supervision::ReferenceModelResponse and control::CommandGenerator for the
// Python tooling (tools/dive/envelope.py), which must not re-implement them. Text in, text out.
//
//   envelope-replay envelope OMEGA_RADPS ZETA
//     stdin:  sim_time_s reference_depth_m in_control depth_m depth_rate_mps   (one recorded step a line)
//     stdout: sim_time_s depth_m model_depth_m, for every step the model ran on
//     The model restarts at the vehicle's depth and rate on the first line, on every line where the law is
//     not in control and whenever time does not advance (a restarted plant), as dive-watchdog's detector does.
//
//   envelope-replay response OMEGA_RADPS ZETA FROM TO DURATION_S DT_S
//     stdout: t_s depth: the ideal depth response to a step FROM -> TO (command generator, zeta = ZETA
//     for both its stages, followed by the reference model), the envelope the tracking detector compares
//     a healthy take-over against.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>

#include "control/command_generator.hpp"
#include "supervision/reference_model.hpp"

namespace {

constexpr int kExitUsage = 2;

bool parse(const char* text, double& out) {
  char* end = nullptr;
  out = std::strtod(text, &end);
  return end != text && *end == '\0' && std::isfinite(out);
}

int envelope(double omega_radps, double zeta) {
  dive::supervision::ReferenceModelResponse model(omega_radps, zeta);
  bool running = false;
  double t_prev = 0.0;
  std::string line;
  while (std::getline(std::cin, line)) {
    std::istringstream in(line);
    double t = 0.0, reference = 0.0, depth = 0.0, rate = 0.0;
    int in_control = 0;
    if (!(in >> t >> reference >> in_control >> depth >> rate)) {
      std::cerr << "envelope-replay: unreadable line: " << line << "\n";
      return kExitUsage;
    }
    if (!running || in_control == 0 || t <= t_prev) {
      model.reset(depth, rate);
      running = true;
    } else {
      std::printf("%.6f %.9g %.9g\n", t, depth, model.step(reference, t - t_prev));
    }
    t_prev = t;
  }
  return 0;
}

int response(double omega_radps, double zeta, double from, double to, double duration_s, double dt_s) {
  dive::control::CommandGenerator generator({omega_radps, zeta, omega_radps, zeta});
  dive::supervision::ReferenceModelResponse model(omega_radps, zeta);
  generator.reset(from);
  model.reset(from, 0.0);
  std::printf("%.6f %.9g\n", 0.0, from);
  const long steps = std::lround(duration_s / dt_s);
  for (long k = 1; k <= steps; ++k) std::printf("%.6f %.9g\n", k * dt_s, model.step(generator.step(to, dt_s), dt_s));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string cmd = argc > 1 ? argv[1] : "";
  double v[6] = {};
  const int want = cmd == "envelope" ? 2 : cmd == "response" ? 6 : -1;
  bool ok = want > 0 && argc == want + 2;
  for (int i = 0; ok && i < want; ++i) ok = parse(argv[i + 2], v[i]);
  if (!ok || v[0] <= 0.0 || v[1] <= 0.0 || (cmd == "response" && (v[4] <= 0.0 || v[5] <= 0.0))) {
    std::cerr << "usage: envelope-replay envelope OMEGA_RADPS ZETA < steps\n"
                 "       envelope-replay response OMEGA_RADPS ZETA FROM TO DURATION_S DT_S\n"
                 "(numbers finite; omega, zeta, duration and dt > 0)\n";
    return kExitUsage;
  }
  return cmd == "envelope" ? envelope(v[0], v[1]) : response(v[0], v[1], v[2], v[3], v[4], v[5]);
}
