// Which ground-truth surface samples a stereo view sees, by ray casting against the true mesh
// (issue 24's known-model baseline; docs/planner.md "Known-model baseline"). The test mirrors
// what the dense model needs to get depth for a point (sim/dense): both cameras see it, inside
// the part of the left image where block matching has a match, within the fused depth range
// and the trusted distance, not too slanted along the image rows (across them is allowed more:
// a horizontal top seen from 0.4 m above it at 3-5 m, 82-85 deg off its normal, was fused on
// every reference mission's first flight, docs/planner.md), with nothing of the object in
// between.
#ifndef UAVRECON_SIM_KNOWN_MODEL_SAMPLE_VISIBILITY_H_
#define UAVRECON_SIM_KNOWN_MODEL_SAMPLE_VISIBILITY_H_

#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sim/geometry/stereo_camera_model.h"
#include "sim/world/scene.h"

namespace uavrecon::known_model {

struct SampleVisibilityOptions {
  // Depth along the optical axis, as the dense model cuts it (DenseSpec min/max_depth_m).
  double min_depth_m = 0.5;
  double max_depth_m = 4.4;
  // Distance from the left camera (CoverageSpec.max_view_distance_m).
  double max_distance_m = 4.0;
  // Largest slant of the surface, seen from either camera, along the image rows (the
  // baseline: block matching assumes a window's disparity constant along the row; the
  // CoverageSpec's max_incidence_deg) and across them (it only foreshortens the texture
  // vertically: KnownModelSpec.max_slant_across_rows_deg). The slant is the angle between the
  // normal and the line of sight, in the plane of the line of sight and the camera's x axis
  // (along) or its y axis (across).
  double max_slant_along_rows_rad = 1.2217;   // 70 deg
  double max_slant_across_rows_rad = 1.4835;  // 85 deg
  // Left-image columns with no StereoBM match: num_disparities plus half the block; and a
  // border of half the block on the other sides of both images.
  double left_band_px = 71.0;
  double border_px = 5.0;
  // Length at the sample's end of each line of sight not tested for occlusion, so the sample's
  // own triangle does not hide it (the ground truth lies on the triangles).
  double occlusion_clearance_m = 0.01;
};

// Indices (ascending) of the samples `points_m` (with unit `normals`, same length) that the
// stereo pair with its left camera at `T_world_left` sees, by `options`' rules; the right camera
// sits camera.baseline_m along the left's +x axis. Occlusion by scene.SegmentBlocked from each
// camera centre. Thread-safe.
std::vector<int> VisibleSamples(const world::Scene& scene, std::span<const Eigen::Vector3f> points_m,
                                std::span<const Eigen::Vector3f> normals, const geometry::StereoCameraModel& camera,
                                const Eigen::Isometry3d& T_world_left, const SampleVisibilityOptions& options);

}  // namespace uavrecon::known_model

#endif  // UAVRECON_SIM_KNOWN_MODEL_SAMPLE_VISIBILITY_H_
