// The motion limits derived from a PlannerSpec, and the planner's own constants. (The spec's
// rules for the planner section are spec::ValidatePlannerSpec, sim/spec/validate.h.)
#ifndef UAVRECON_SIM_PLANNER_PLANNER_SPEC_H_
#define UAVRECON_SIM_PLANNER_PLANNER_SPEC_H_

#include "absl/status/status.h"
#include "sim/planner/polar_trajectory.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::planner {

// Motion limits on a cylinder of `radius_m` from the spec's rates: tangential speed
// omega * radius for straight horizontal moves, and blend windows long enough to keep the peak
// blend acceleration at or below kMaxBlendAcceleration_m_s2 (at least kMinBlendTime_s).
MotionLimits LimitsForRadius(const uavrecon::v1::PlannerSpec& spec, double radius_m);

inline constexpr double kMaxBlendAcceleration_m_s2 = 0.5;  // ours: gentle for the controller
inline constexpr double kMinBlendTime_s = 1.0;             // ours
// A phase ends when its trajectory has ended and the vehicle is this close to its end, or
// kArrivalTimeout_s after the trajectory ended (ours: the thesis's H_CUR == H_INIT test).
inline constexpr double kArrivalTolerance_m = 0.25;
inline constexpr double kArrivalTimeout_s = 10.0;

}  // namespace uavrecon::planner

#endif  // UAVRECON_SIM_PLANNER_PLANNER_SPEC_H_
