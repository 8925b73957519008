#pragma once
// The numbers Lee & Singh (2014) report, Tables 1-5, as acceptance targets. Data only.
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

namespace dive::sim {

struct PaperRow {
  std::string table;        // "1".."5"
  std::string label;        // what varies, e.g. "Gamma = 100"
  double depth_ft = 10.0;
  double au = 1.6;
  double gamma = 1000.0;
  double omega = 0.1;       // reference-model omega_i
  double disturbance = 0.0; // Table 5 scale
  // Paper values; nullopt where the paper says "NC" (not controlled).
  std::optional<double> settling_time_s, max_bow_deg, max_stern_deg, max_pitch_deg;
};

inline std::string format_g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

inline std::vector<PaperRow> paper_rows() {
  std::vector<PaperRow> rows;
  auto add = [&](PaperRow r) { rows.push_back(std::move(r)); };
  // Table 1: h* = 10 ft, au = 1.6, effect of Gamma.
  const double t1[][5] = {{0.1, 120.2224, 30.0, 30.0, 0.3406},      {1, 120.3567, 14.8440, 5.8910, 0.0140},
                          {10, 120.3032, 9.6143, 1.2550, 0.0028},     {100, 120.3046, 9.6133, 1.2527, 0.0029},
                          {500, 120.3007, 9.6134, 1.2524, 0.0029},    {800, 120.2999, 9.6133, 1.2523, 0.0029},
                          {1000, 120.2985, 9.6232, 1.2490, 0.0029},   {5000, 98.3757, 13.9122, 2.0753, 0.0006}};
  for (const auto& r : t1)
    add({"1", "Gamma = " + format_g(r[0]), 10, 1.6, r[0], 0.1, 0, r[1], r[2], r[3], r[4]});
  // Table 2: saturation, au = 1.6, larger depths with smaller omega_i.
  const double t2[][6] = {{50, 0.08, 149.5369, 30.0, 7.9188, 0.5866}, {60, 0.07, 170.9839, 30.0, 7.7124, 0.6561},
                          {70, 0.06, 200.3521, 30.0, 2.9597, 0.1555}, {90, 0.05, 240.2922, 30.0, 3.7158, 0.3222}};
  for (const auto& r : t2)
    add({"2", "h* = " + format_g(r[0]) + " ft", r[0], 1.6, 1000, r[1], 0, r[2], r[3], r[4], r[5]});
  // Table 3: au = 1.6, no disturbance.
  const double t3[][5] = {{10, 120.2985, 9.6232, 1.2490, 0.0029}, {20, 120.2975, 19.2265, 2.5046, 0.0058},
                          {30, 120.2977, 28.8696, 3.7466, 0.0087}};
  for (const auto& r : t3)
    add({"3", "h* = " + format_g(r[0]) + " ft", r[0], 1.6, 1000, 0.1, 0, r[1], r[2], r[3], r[4]});
  // Table 4: h* = 30 ft, effect of the uncertainty factor au.
  const double t4[][5] = {{1.8, 120.3012, 28.8747, 3.7659, 0.0097}, {1.6, 120.2977, 28.8696, 3.7466, 0.0081},
                          {1.4, 120.2943, 28.8050, 3.7475, 0.0076}, {1.2, 120.2907, 28.7705, 3.7385, 0.0065},
                          {0.8, 120.2837, 28.7022, 3.7206, 0.0043}, {0.6, 120.2804, 28.6687, 3.7117, 0.0032},
                          {0.4, 120.2769, 28.6360, 3.7036, 0.0021}, {0.3, 120.2766, 28.6205, 3.6997, 0.0016},
                          {0.2, 120.2747, 28.6087, 6.6375, 0.0011}};
  for (const auto& r : t4)
    add({"4", "au = " + format_g(r[0]), 30, r[0], 1000, 0.1, 0, r[1], r[2], r[3], r[4]});
  // Table 5: h* = 30 ft, au = 1.6, random disturbance 1x, 5x, 10x (10x: not controlled).
  add({"5", "1x", 30, 1.6, 1000, 0.1, 1, 120.2393, 30.0, 5.9972, 0.0117});
  add({"5", "5x", 30, 1.6, 1000, 0.1, 5, 120.0490, 30.0, 22.6765, 0.1136});
  add({"5", "10x", 30, 1.6, 1000, 0.1, 10, std::nullopt, std::nullopt, std::nullopt, std::nullopt});
  return rows;
}

}  // namespace dive::sim
