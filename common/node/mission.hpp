#pragma once
// The mission re-send protocol between the watchdog and the autopilot (issue 9, "one truth for the
// mission"): the latest request the autopilot accepted is the mission, whoever sent it and whatever
// its id. The watchdog learns it from the autopilot's status and re-sends it only to an autopilot that
// reports none (a restarted one), flagged `mission_resend`; an autopilot that has a mission ignores
// re-sends, so a re-send can never overwrite a newer request.
namespace dive::node {

// The watchdog repeats a re-send this often until the autopilot's status shows a mission.
inline constexpr double kMissionResendIntervalS = 1.0;
// An autopilot applies a re-send only this fresh: the reference topic is transient-local, so a
// restarted autopilot also receives the watchdog's last re-send as a late joiner, possibly of a mission
// since replaced. Two and a half intervals let one re-send be lost and the next still count.
inline constexpr double kMissionResendMaxAgeS = 2.5 * kMissionResendIntervalS;

}  // namespace dive::node
