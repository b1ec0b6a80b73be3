// The short mission the mission tests fly: the default spec at 320x240 with a 1.5 m initial
// helix and one NBV round, in under a minute of sim time, to keep the suite quick.
#ifndef UAVRECON_TESTS_SIM_MISSION_SHORT_MISSION_H_
#define UAVRECON_TESTS_SIM_MISSION_SHORT_MISSION_H_

#include "sim/spec/defaults.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::mission {

inline uavrecon::v1::MissionSpec ShortMission() {
  uavrecon::v1::MissionSpec spec = spec::DefaultMissionSpec();
  spec.mutable_camera()->set_width_px(320);
  spec.mutable_camera()->set_height_px(240);
  auto* planner = spec.mutable_planner();
  planner->set_helix_height_m(1.5);
  planner->set_initial_helix_rotations(0.5);
  planner->mutable_termination()->set_max_mission_time_s(45.0);
  spec.mutable_limits()->set_max_sim_time_s(60.0);
  return spec;
}

}  // namespace uavrecon::mission

#endif  // UAVRECON_TESTS_SIM_MISSION_SHORT_MISSION_H_
