// Default mission spec: the thesis's proposed-method experiment (Table 5.3), with every other
// parameter the mission needs at a documented value. defaults.cc names the source of each.
#ifndef UAVRECON_SIM_SPEC_DEFAULTS_H_
#define UAVRECON_SIM_SPEC_DEFAULTS_H_

#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::spec {

// Returns a fully filled spec that passes ValidateMissionSpec(). Thread-safe.
uavrecon::v1::MissionSpec DefaultMissionSpec();

// Standard gravity used everywhere in the simulation (m/s^2).
inline constexpr double kGravity_m_s2 = 9.80665;

}  // namespace uavrecon::spec

#endif  // UAVRECON_SIM_SPEC_DEFAULTS_H_
