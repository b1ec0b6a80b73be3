#include "sim/planner/plan_proto.h"

#include "sim/geometry/angles.h"

namespace uavrecon::planner {

void SetVector(const Eigen::Vector3d& v, uavrecon::v1::Vector3* out) {
  out->set_x(v.x());
  out->set_y(v.y());
  out->set_z(v.z());
}

void AddPlannedView(const ViewPose& pose, const Eigen::Vector3d& target_m, int target_count,
                    uavrecon::v1::NbvPlan* plan) {
  uavrecon::v1::NextBestView* view = plan->add_views();
  SetVector(pose.position_m, view->mutable_position_m());
  view->set_yaw_deg(geometry::RadToDeg(pose.yaw_rad));
  view->set_pitch_deg(geometry::RadToDeg(pose.pitch_rad));
  SetVector(target_m, view->mutable_voxel_centroid_m());
  view->set_voxel_points(target_count);
}

}  // namespace uavrecon::planner
