// The one table of mode and reason names (supervision/mode.hpp) against idl/dive.idl: every enumerator
// on the wire has its IDL name, and a value no enumerator has is named, not indexed past the table.
#include "supervision/mode.hpp"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "dds/dive_topics.hpp"

namespace dive::supervision {
namespace {

// Each IDL enumerator and its name as spelled in idl/dive.idl without the MODE_ / REASON_ prefix.
const std::vector<std::pair<dive_Mode, std::string>> kIdlModes{
    {dive_MODE_NOMINAL, "NOMINAL"}, {dive_MODE_BACKUP, "BACKUP"}, {dive_MODE_SAFE, "SAFE"}};
const std::vector<std::pair<dive_Reason, std::string>> kIdlReasons{
    {dive_REASON_NONE, "NONE"},
    {dive_REASON_STATE_DEADLINE, "STATE_DEADLINE"},
    {dive_REASON_COMMAND_DEADLINE, "COMMAND_DEADLINE"},
    {dive_REASON_LIVELINESS_LOST, "LIVELINESS_LOST"},
    {dive_REASON_SATURATION, "SATURATION"},
    {dive_REASON_TRACKING_ERROR, "TRACKING_ERROR"},
    {dive_REASON_PREDICTION_ERROR, "PREDICTION_ERROR"},
    {dive_REASON_ESTIMATE_PINNED, "ESTIMATE_PINNED"},
    {dive_REASON_NON_FINITE, "NON_FINITE"},
    {dive_REASON_OPERATING_LIMIT, "OPERATING_LIMIT"},
    {dive_REASON_OPERATOR_RESUME, "OPERATOR_RESUME"},
    {dive_REASON_RECOVERED, "RECOVERED"},
    {dive_REASON_TIME_RESET, "TIME_RESET"}};

TEST(ModeNames, EveryIdlModeHasItsName) {
  for (const auto& [value, name] : kIdlModes) EXPECT_EQ(mode_name(value), name) << "dive_Mode " << value;
  // No name beyond the IDL's last enumerator: the table and the IDL have the same length.
  EXPECT_EQ(kModeNames.size(), kIdlModes.size());
}

TEST(ModeNames, EveryIdlReasonHasItsName) {
  for (const auto& [value, name] : kIdlReasons) EXPECT_EQ(reason_name(value), name) << "dive_Reason " << value;
  EXPECT_EQ(kReasonNames.size(), kIdlReasons.size());
}

TEST(ModeNames, TheSupervisorsEnumsUseTheSameNames) {
  EXPECT_EQ(to_string(Mode::Backup), "BACKUP");
  EXPECT_EQ(to_string(Reason::TimeReset), "TIME_RESET");
  EXPECT_EQ(static_cast<int>(Mode::Safe), dive_MODE_SAFE);
  EXPECT_EQ(static_cast<int>(Reason::TimeReset), dive_REASON_TIME_RESET);
}

TEST(ModeNames, OutOfRangeValuesAreNamedUnknown) {
  EXPECT_EQ(mode_name(3), "UNKNOWN(3)");
  EXPECT_EQ(mode_name(-1), "UNKNOWN(-1)");
  EXPECT_EQ(reason_name(13), "UNKNOWN(13)");
  EXPECT_EQ(reason_name(7000000000LL), "UNKNOWN(7000000000)");
  EXPECT_EQ(to_string(static_cast<Reason>(42)), "UNKNOWN(42)");
}

}  // namespace
}  // namespace dive::supervision
