#include "sim/planner/planner_spec.h"

#include <algorithm>

namespace uavrecon::planner {

using uavrecon::v1::PlannerSpec;

MotionLimits LimitsForRadius(const PlannerSpec& spec, double radius_m) {
  MotionLimits limits;
  limits.angular_velocity_rad_s = spec.angular_velocity_rad_s();
  limits.vertical_velocity_m_s = spec.vertical_velocity_m_s();
  limits.horizontal_velocity_m_s = spec.angular_velocity_rad_s() * radius_m;
  limits.yaw_rate_rad_s = spec.angular_velocity_rad_s();
  limits.pitch_rate_rad_s = spec.angular_velocity_rad_s();
  const double speed_m_s = std::max(limits.horizontal_velocity_m_s, limits.vertical_velocity_m_s);
  // A smoothstep from 0 to v over T peaks at 1.5 v / T.
  limits.blend_time_s = std::max(kMinBlendTime_s, 1.5 * speed_m_s / kMaxBlendAcceleration_m_s2);
  return limits;
}

}  // namespace uavrecon::planner
