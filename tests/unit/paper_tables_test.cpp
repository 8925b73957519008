// Closed loop against the numbers printed in Lee & Singh (2014). Tolerances from issue 2:
// settling time within 0.5 %, max |bow| and |stern| within 2 %.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/reproduction.hpp"

using namespace dive::sim;

namespace {
const ReproductionOptions kOptions{};

ManoeuvreMetrics run_row(const PaperRow& row, double widened_bound = 0.0) {
  SimConfig cfg = config_for_row(SimConfig{}, row, kOptions);
  if (widened_bound > 0.0) {
    cfg.autopilot.mu_bounds = {-widened_bound, widened_bound, 1e-4};
    cfg.autopilot.sigma_bounds = {-widened_bound, widened_bound, 1e-4};
    cfg.autopilot.omega_bounds.upper = widened_bound;
  }
  return run_scenario(cfg).metrics;
}

void expect_matches_paper(const PaperRow& row, const ManoeuvreMetrics& m) {
  ASSERT_TRUE(m.converged) << row.label;
  EXPECT_NEAR(m.settling_time_s, *row.settling_time_s, 0.005 * *row.settling_time_s) << row.label;
  EXPECT_NEAR(m.max_bow_deg, *row.max_bow_deg, 0.02 * *row.max_bow_deg) << row.label;
  EXPECT_NEAR(m.max_stern_deg, *row.max_stern_deg, 0.02 * *row.max_stern_deg) << row.label;
}

std::vector<PaperRow> rows_where(const std::function<bool(const PaperRow&)>& keep) {
  std::vector<PaperRow> out;
  for (const auto& r : paper_rows())
    if (keep(r)) out.push_back(r);
  return out;
}

std::string label_name(const testing::TestParamInfo<PaperRow>& info) {
  std::string s = "T" + info.param.table + "_" + info.param.label;
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}
}  // namespace

class PaperRowTest : public testing::TestWithParam<PaperRow> {};

TEST_P(PaperRowTest, MatchesThePaper) { expect_matches_paper(GetParam(), run_row(GetParam())); }

INSTANTIATE_TEST_SUITE_P(Table3, PaperRowTest, testing::ValuesIn(rows_where([](const PaperRow& r) {
                           return r.table == "3";
                         })), label_name);
INSTANTIATE_TEST_SUITE_P(Table4AuAtLeast06, PaperRowTest, testing::ValuesIn(rows_where([](const PaperRow& r) {
                           return r.table == "4" && r.au >= 0.6;
                         })), label_name);
INSTANTIATE_TEST_SUITE_P(Table1GammaAtLeast100, PaperRowTest, testing::ValuesIn(rows_where([](const PaperRow& r) {
                           return r.table == "1" && r.gamma >= 100 && r.gamma <= 1000;
                         })), label_name);

// Open question (a): with the paper's projection bounds au <= 0.5 cannot converge (the needed
// mu_hat exceeds 20); with wider bounds the paper's Table 4 rows come back (docs/reproduction.md).
TEST(PaperTable4, LowAuConvergesOnlyWithWiderBounds) {
  for (const auto& row : rows_where([](const PaperRow& r) { return r.table == "4" && r.au <= 0.4 && r.au >= 0.3; })) {
    EXPECT_FALSE(run_row(row).converged) << row.label;
    expect_matches_paper(row, run_row(row, 100.0));
  }
}

TEST(PaperTable1, TinyGammaSaturatesBothPlanes) {
  const auto rows = rows_where([](const PaperRow& r) { return r.table == "1" && r.gamma < 0.5; });
  ASSERT_EQ(rows.size(), 1u);
  const ManoeuvreMetrics m = run_row(rows[0]);
  EXPECT_DOUBLE_EQ(m.max_bow_deg, 30.0);
  EXPECT_DOUBLE_EQ(m.max_stern_deg, 30.0);
}

// Open question (b): our theta_m is the paper's divided by pi (the paper's rad->deg conversion).
TEST(PaperTable3, PitchPeakIsThePapersOverPi) {
  for (const auto& row : rows_where([](const PaperRow& r) { return r.table == "3"; })) {
    const ManoeuvreMetrics m = run_row(row);
    EXPECT_NEAR(m.max_pitch_deg * M_PI, *row.max_pitch_deg, 0.05 * *row.max_pitch_deg) << row.label;
  }
}

TEST(PaperTable5, OneAndFiveTimesDisturbanceAreControlledTenTimesIsNot) {
  const auto rows = rows_where([](const PaperRow& r) { return r.table == "5"; });
  const ManoeuvreMetrics one = run_row(rows[0]);
  EXPECT_TRUE(one.converged);
  EXPECT_NEAR(one.settling_time_s, *rows[0].settling_time_s, 0.005 * *rows[0].settling_time_s);
  EXPECT_DOUBLE_EQ(one.max_bow_deg, 30.0);  // paper: delta_B hits 30
  const ManoeuvreMetrics five = run_row(rows[1]);
  EXPECT_TRUE(five.converged);
  EXPECT_NEAR(five.settling_time_s, *rows[1].settling_time_s, 0.01 * *rows[1].settling_time_s);
  const ManoeuvreMetrics ten = run_row(rows[2]);
  EXPECT_FALSE(ten.converged);
}

// Table 2: deep commands with slower omega_i: the bow plane saturates and the target is still reached.
// (Stern peaks differ from the paper for 50/60/90 ft: docs/reproduction.md.)
TEST(PaperTable2, SaturatedManoeuvresSettleAtThePapersTime) {
  for (const auto& row : rows_where([](const PaperRow& r) { return r.table == "2"; })) {
    const ManoeuvreMetrics m = run_row(row);
    ASSERT_TRUE(m.converged) << row.label;
    EXPECT_DOUBLE_EQ(m.max_bow_deg, 30.0) << row.label;
    EXPECT_NEAR(m.settling_time_s, *row.settling_time_s, 0.01 * *row.settling_time_s) << row.label;
  }
}

// Control-rate sweep (issue 3): the services sample the state at 1/rate and sub-step the law at 1 ms.
// Table 3 holds from 1 ms up to 50 ms samples; 50 Hz (20 ms) is the default in config/services.yaml.
TEST(ControlRate, Table3HoldsUpTo50msSamplesWith1msSubsteps) {
  const auto rows = rows_where([](const PaperRow& r) { return r.table == "3" && r.depth_ft == 10.0; });
  ASSERT_EQ(rows.size(), 1u);
  for (double sample_s : {0.001, 0.01, 0.02, 0.05}) {
    SimConfig cfg = config_for_row(SimConfig{}, rows[0], kOptions);
    cfg.scenario.sample_time_s = sample_s;
    cfg.autopilot.max_substep_s = 0.001;
    const ManoeuvreMetrics m = run_scenario(cfg).metrics;
    SCOPED_TRACE(sample_s);
    expect_matches_paper(rows[0], m);
  }
}

// The vehicle's dynamics do not depend on its depth (h is a pure integrator), so Table 3's 10 ft step
// must need the paper's planes from any depth. With the paper's fixed origin at the surface the law
// carries the absolute depth in its estimates (from 100 m the same step saturated the bow); with the
// origin following the vehicle (depth_origin_span_ft) the paper's figures hold at 50, 150 and 300 m.
TEST(DepthOrigin, Table3StepFliesThePapersPlanesFromAnyDepth) {
  const auto rows = rows_where([](const PaperRow& r) { return r.table == "3" && r.depth_ft == 10.0; });
  ASSERT_EQ(rows.size(), 1u);
  for (double start_m : {50.0, 150.0, 300.0}) {
    SimConfig cfg = config_for_row(SimConfig{}, rows[0], kOptions);
    cfg.autopilot.depth_origin_span_ft = 30.0 / 0.3048;
    cfg.scenario.initial_depth_ft = start_m / 0.3048;
    cfg.scenario.target_depth_ft = cfg.scenario.initial_depth_ft + 10.0;
    const ManoeuvreMetrics m = run_scenario(cfg).metrics;
    SCOPED_TRACE(start_m);
    ASSERT_TRUE(m.converged);
    EXPECT_NEAR(m.max_bow_deg, *rows[0].max_bow_deg, 0.003 * *rows[0].max_bow_deg);
    EXPECT_NEAR(m.max_stern_deg, *rows[0].max_stern_deg, 0.003 * *rows[0].max_stern_deg);
  }
  // The fixed origin (the paper's reading, span 0) is what fails from depth: the guard of this test.
  SimConfig fixed = config_for_row(SimConfig{}, rows[0], kOptions);
  fixed.autopilot.depth_origin_span_ft = 0.0;
  fixed.scenario.initial_depth_ft = 100.0 / 0.3048;
  fixed.scenario.target_depth_ft = fixed.scenario.initial_depth_ft + 10.0;
  EXPECT_GT(run_scenario(fixed).metrics.max_bow_deg, 2.0 * *rows[0].max_bow_deg);
}
