// How every planner publishes a view of its plan (uavrecon.v1.NextBestView): one place for the
// conversion, so the helix-free strategies' plans read the same in nbvs.csv and the viewer.
#ifndef UAVRECON_SIM_PLANNER_PLAN_PROTO_H_
#define UAVRECON_SIM_PLANNER_PLAN_PROTO_H_

#include <Eigen/Core>

#include "sim/planner/nbv_positioning.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::planner {

// `v` as a proto vector (the planner library's one conversion: plans, external observations).
void SetVector(const Eigen::Vector3d& v, uavrecon::v1::Vector3* out);

// Appends to `plan` the view `pose` (angles in degrees) looking at `target_m` (a voxel centroid,
// the centroid of frontier voxels or of ground-truth samples), with `target_count` (its points,
// voxels or samples: what the view was planned for).
void AddPlannedView(const ViewPose& pose, const Eigen::Vector3d& target_m, int target_count,
                    uavrecon::v1::NbvPlan* plan);

}  // namespace uavrecon::planner

#endif  // UAVRECON_SIM_PLANNER_PLAN_PROTO_H_
