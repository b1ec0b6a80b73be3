#include "sim/dense/tsdf_fusion.h"

#include <cmath>
#include <memory>
#include <unordered_set>

#include <open3d/geometry/PointCloud.h>
#include <open3d/pipelines/integration/UniformTSDFVolume.h>
#include <open3d/utility/Helper.h>

#include "base/check.h"
#include "base/cpu_features.h"
#include "sim/dense/tsdf_fusion_kernels.h"
#include "sim/dense/tsdf_fusion_lanes.h"

namespace uavrecon::dense::internal {

void FuseUnitScalar(const UnitFusion& unit) {
  for (int x = 0; x < unit.resolution; ++x) {
    for (int y = 0; y < unit.resolution; ++y) FuseColumnScalar(unit, x, y);
  }
}

namespace {

using open3d::pipelines::integration::ScalableTSDFVolume;
using open3d::pipelines::integration::UniformTSDFVolume;

// What IntegrateWithDepthToCameraDistanceMultiplier computes before its loop from the call's
// arguments alone: the same for every unit of one fusion.
UnitFusion FusionOfCall(const open3d::camera::PinholeCameraIntrinsic& intrinsic, const Eigen::Matrix4f& extrinsic_f,
                        const open3d::geometry::Image& depth_m, const open3d::geometry::Image& distance_per_depth) {
  UnitFusion u;
  for (int k = 0; k < 3; ++k) {
    for (int j = 0; j < 4; ++j) u.rotation[k][j] = extrinsic_f(k, j);
  }
  u.fx = static_cast<float>(intrinsic.GetFocalLength().first);
  u.fy = static_cast<float>(intrinsic.GetFocalLength().second);
  u.cx = static_cast<float>(intrinsic.GetPrincipalPoint().first);
  u.cy = static_cast<float>(intrinsic.GetPrincipalPoint().second);
  u.safe_width = intrinsic.width_ - 0.0001f;
  u.safe_height = intrinsic.height_ - 0.0001f;
  u.width = depth_m.width_;
  u.depth_m = reinterpret_cast<const float*>(depth_m.data_.data());
  u.distance_per_depth = reinterpret_cast<const float*>(distance_per_depth.data_.data());
  return u;
}

// `call` (FusionOfCall) completed with what that loop derives from `volume`.
UnitFusion UnitFusionOf(const UnitFusion& call, const Eigen::Matrix4f& extrinsic_f, UniformTSDFVolume& volume) {
  UnitFusion u = call;
  u.resolution = volume.resolution_;
  for (int axis = 0; axis < 3; ++axis) u.origin_m[axis] = volume.origin_(axis);
  u.voxel_m = static_cast<float>(volume.voxel_length_);
  u.half_voxel_m = u.voxel_m * 0.5f;
  for (int k = 0; k < 3; ++k) u.z_step[k] = extrinsic_f(k, 2) * u.voxel_m;  // extrinsic_scaled_f(k, 2)
  u.truncation_m = static_cast<float>(volume.sdf_trunc_);
  u.inverse_truncation = 1.0f / u.truncation_m;
  // tsdf_ and weight_ are the last two floats of each voxel (TSDFVoxel), voxels contiguous.
  static_assert(sizeof(open3d::geometry::TSDFVoxel) % sizeof(float) == 0);
  UAVRECON_CHECK(&volume.voxels_[0].weight_ == &volume.voxels_[0].tsdf_ + 1);
  u.tsdf = &volume.voxels_[0].tsdf_;
  u.voxel_stride = static_cast<ptrdiff_t>(sizeof(open3d::geometry::TSDFVoxel) / sizeof(float));
  return u;
}

// ScalableTSDFVolume::LocateVolumeUnit.
Eigen::Vector3i LocateUnit(const ScalableTSDFVolume& tsdf, const Eigen::Vector3d& point) {
  return Eigen::Vector3i(static_cast<int>(std::floor(point(0) / tsdf.volume_unit_length_)),
                         static_cast<int>(std::floor(point(1) / tsdf.volume_unit_length_)),
                         static_cast<int>(std::floor(point(2) / tsdf.volume_unit_length_)));
}

// ScalableTSDFVolume::OpenVolumeUnit.
UniformTSDFVolume& OpenUnit(ScalableTSDFVolume* tsdf, const Eigen::Vector3i& index) {
  auto& unit = tsdf->volume_units_[index];
  if (!unit.volume_) {
    unit.volume_ = std::make_shared<UniformTSDFVolume>(tsdf->volume_unit_length_, tsdf->volume_unit_resolution_,
                                                       tsdf->sdf_trunc_, tsdf->color_type_,
                                                       index.cast<double>() * tsdf->volume_unit_length_);
    unit.index_ = index;
  }
  return *unit.volume_;
}

}  // namespace

void FuseDepth(const open3d::geometry::Image& depth_m, const open3d::camera::PinholeCameraIntrinsic& intrinsic,
               const Eigen::Matrix4d& extrinsic, const open3d::geometry::Image& distance_per_depth,
               FusionKernel kernel, ScalableTSDFVolume* tsdf) {
  UAVRECON_CHECK(depth_m.num_of_channels_ == 1 && depth_m.bytes_per_channel_ == 4 &&
                 depth_m.width_ == intrinsic.width_ && depth_m.height_ == intrinsic.height_);
  UAVRECON_CHECK(kernel != FusionKernel::kAvx2 || base::CpuHasAvx2());
  const auto points = open3d::geometry::PointCloud::CreateFromDepthImage(depth_m, intrinsic, extrinsic, 1000.0,
                                                                         1000.0, tsdf->depth_sampling_stride_);
  const Eigen::Matrix4f extrinsic_f = extrinsic.cast<float>();
  const UnitFusion call = FusionOfCall(intrinsic, extrinsic_f, depth_m, distance_per_depth);
  const Eigen::Vector3d reach(tsdf->sdf_trunc_, tsdf->sdf_trunc_, tsdf->sdf_trunc_);
  std::unordered_set<Eigen::Vector3i, open3d::utility::hash_eigen<Eigen::Vector3i>> touched;
  for (const Eigen::Vector3d& point : points->points_) {
    const Eigen::Vector3i lo = LocateUnit(*tsdf, point - reach), hi = LocateUnit(*tsdf, point + reach);
    for (int x = lo(0); x <= hi(0); ++x) {
      for (int y = lo(1); y <= hi(1); ++y) {
        for (int z = lo(2); z <= hi(2); ++z) {
          if (!touched.insert(Eigen::Vector3i(x, y, z)).second) continue;
          const UnitFusion unit = UnitFusionOf(call, extrinsic_f, OpenUnit(tsdf, Eigen::Vector3i(x, y, z)));
          // The AVX2 kernel declines units whose edge is not a multiple of its eight lanes.
          if (kernel != FusionKernel::kAvx2 || !FuseUnitAvx2(unit)) FuseUnitScalar(unit);
        }
      }
    }
  }
}

}  // namespace uavrecon::dense::internal
