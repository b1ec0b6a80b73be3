// Positioning next best views on the polar cylinder (thesis 3.4, Algorithm 3, and 4.2), and
// NBV+'s top views (ours, thesis 6.2 item 3: objects beyond the thesis's homogeneous cylinder).
#ifndef UAVRECON_SIM_PLANNER_NBV_POSITIONING_H_
#define UAVRECON_SIM_PLANNER_NBV_POSITIONING_H_

#include <Eigen/Core>
#include <optional>
#include <span>

namespace uavrecon::planner {

// Unit surface normal at `centroid_m` from its neighbouring map points by PCA (the eigenvector
// of the smallest covariance eigenvalue), oriented away from the z axis (or up when the point
// is on the axis). Returns nullopt for fewer than 3 points or a degenerate (collinear) set.
// Thread-safe (pure).
std::optional<Eigen::Vector3d> EstimateSurfaceNormal(std::span<const Eigen::Vector3f> neighbours_m,
                                                     const Eigen::Vector3d& centroid_m);

// A view pose: position, camera yawed to face the axis, pitch (positive looks down).
struct ViewPose {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  double pitch_rad = 0.0;
};

struct NbvPlacement {
  double polar_radius_m = 4.0;
  double z_offset_m = 0.5;  // thesis 4.2: NBVs raised by 0.5 m ...
  double pitch_rad = 0.0;   // ... and pitched 10 deg down
  double min_z_m = 0.0;     // flight envelope: the NBV's z is clamped into [min_z_m, max_z_m]
  double max_z_m = 1e9;
};

// Thesis 3.4, Algorithm 3: moves the centroid (inside the cylinder) outward along the
// horizontal part of `normal` to where it meets the polar cylinder, keeping the centroid's
// height, then raises it by z_offset_m and sets the pitch (4.2). A normal with no horizontal
// component cannot reach the cylinder; then (and whenever the normal points inward) the
// horizontal direction from the axis is used. Requires the
// centroid strictly inside the cylinder and a unit normal. Thread-safe (pure).
ViewPose PositionNbvOnCylinder(const Eigen::Vector3d& centroid_m, const Eigen::Vector3d& normal,
                               const NbvPlacement& placement);

// NBV+ (e): a view from the cylinder at the centroid's bearing, raised so that the optical
// axis, pitched down by top_pitch_rad (> 0), passes through the centroid. `fallback_theta_rad`
// is used for a centroid on the axis. Thread-safe (pure).
ViewPose PositionTopView(const Eigen::Vector3d& centroid_m, double polar_radius_m,
                         double top_pitch_rad, double fallback_theta_rad);

}  // namespace uavrecon::planner

#endif  // UAVRECON_SIM_PLANNER_NBV_POSITIONING_H_
