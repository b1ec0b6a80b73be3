// The wall clock the mission's stage times are read from (reporting only: no result depends
// on it). Internal to sim/mission.
#ifndef UAVRECON_SIM_MISSION_STAGE_CLOCK_H_
#define UAVRECON_SIM_MISSION_STAGE_CLOCK_H_

#include <chrono>

namespace uavrecon::mission::internal {

using Clock = std::chrono::steady_clock;

inline double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace uavrecon::mission::internal

#endif  // UAVRECON_SIM_MISSION_STAGE_CLOCK_H_
