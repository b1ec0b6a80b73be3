// The dense surface model (issue 17): depth maps fused into a truncated signed distance field
// (Curless and Levoy 1996; KinectFusion, Newcombe et al. 2011) as Open3D's ScalableTSDFVolume
// makes it (voxel blocks allocated where depth lands, so memory follows the observed surface,
// not a bounding box), in our own blocks of 8-byte voxels (tsdf_blocks.h) fused by our own
// copy of its voxel loop (tsdf_fusion.h: the same voxels bit for bit, AVX2 where the CPU has
// it). The surface is extracted as points with normals (the TSDF's zero crossings) or as a
// triangle mesh (marching cubes), by Open3D.
//
// Poses are whatever the caller gives: the mission gives SLAM's estimates, never the truth.
// Integration runs on the calling thread only (Open3D's OpenMP loops are limited to one thread
// per call), so the model depends only on the depth maps, the poses and their order.
//
// Not thread-safe: one caller at a time.
#ifndef UAVRECON_SIM_DENSE_TSDF_MODEL_H_
#define UAVRECON_SIM_DENSE_TSDF_MODEL_H_

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "sim/geometry/stereo_camera_model.h"

namespace uavrecon::dense {

struct TsdfOptions {
  double voxel_size_m = 0.02;
  double truncation_m = 0.08;  // at least 2 voxels
};

// OK, or INVALID_ARGUMENT naming the first option out of its range.
absl::Status ValidateTsdfOptions(const TsdfOptions& options);

struct DenseCloud {
  std::vector<Eigen::Vector3f> points_m;
  std::vector<Eigen::Vector3f> normals;  // unit, one per point
};

struct DenseMesh {
  std::vector<Eigen::Vector3f> vertices_m;
  std::vector<Eigen::Vector3f> normals;  // unit, one per vertex
  std::vector<Eigen::Vector3i> triangles;  // vertex indices, counter-clockwise seen from outside
};

struct DenseSurface {
  DenseCloud cloud;
  DenseMesh mesh;
};

class TsdfModel {
 public:
  // INVALID_ARGUMENT for invalid options or a camera without a positive size and focal length.
  static absl::StatusOr<std::unique_ptr<TsdfModel>> Create(const TsdfOptions& options,
                                                           const geometry::StereoCameraModel& camera);
  ~TsdfModel();
  TsdfModel(const TsdfModel&) = delete;
  TsdfModel& operator=(const TsdfModel&) = delete;

  // Fuses `depth_m` (CV_32FC1 of the camera's size, metres along the optical axis, 0 where
  // there is none) seen by the left camera at `T_world_camera`. INVALID_ARGUMENT, and the
  // model unchanged, for another image type or size, a non-finite pose, a corrupted map (a
  // depth that is negative or not finite) or an empty one (no pixel with depth).
  absl::Status Integrate(const cv::Mat& depth_m, const Eigen::Isometry3d& T_world_camera);

  // The surface as it stands (both are empty before the first integration). Open3D's
  // extraction runs on a copy of the voxels in its own form (tsdf_blocks.h), made per call.
  DenseCloud ExtractCloud() const;
  DenseMesh ExtractMesh() const;
  // Both, the same values, from one copy that frees the voxels as they are copied (so the two
  // forms are never held whole at once; what the end of a mission takes). Leaves the model as
  // Create made it, with no frames integrated.
  DenseSurface TakeSurface();
  // ExtractCloud().points_m, the same values in the same order, without the normals: Open3D
  // estimates each normal from six trilinear TSDF lookups through its hash map of volume
  // units, 80% of the extraction's time (bench/dense_bench.cc), which the readers that only
  // count or score points (the planner's dense map, the periodic scores) do not need.
  std::vector<Eigen::Vector3f> ExtractPoints() const;

  int64_t integrated_frames() const { return integrated_frames_; }
  const TsdfOptions& options() const { return options_; }

 private:
  struct Volume;
  TsdfModel(const TsdfOptions& options, const geometry::StereoCameraModel& camera);

  TsdfOptions options_;
  geometry::StereoCameraModel camera_;
  std::unique_ptr<Volume> volume_;
  int64_t integrated_frames_ = 0;
};

}  // namespace uavrecon::dense

#endif  // UAVRECON_SIM_DENSE_TSDF_MODEL_H_
