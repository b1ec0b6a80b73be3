#include "sim/dense/tsdf_fusion.h"

#include <cmath>
#include <memory>
#include <unordered_set>

#include <open3d/geometry/PointCloud.h>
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

// What IntegrateWithDepthToCameraDistanceMultiplier computes before its loop from the call's
// arguments and the unit's size: the same for every unit of one fusion.
UnitFusion FusionOfCall(const open3d::camera::PinholeCameraIntrinsic& intrinsic, const Eigen::Matrix4f& extrinsic_f,
                        const open3d::geometry::Image& depth_m, const open3d::geometry::Image& distance_per_depth,
                        const TsdfBlocks& blocks) {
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
  u.resolution = blocks.resolution();
  u.voxel_m = static_cast<float>(blocks.block_voxel_length_m());
  u.half_voxel_m = u.voxel_m * 0.5f;
  for (int k = 0; k < 3; ++k) u.z_step[k] = extrinsic_f(k, 2) * u.voxel_m;  // extrinsic_scaled_f(k, 2)
  u.truncation_m = static_cast<float>(blocks.sdf_trunc_m());
  u.inverse_truncation = 1.0f / u.truncation_m;
  u.voxel_stride = 2;
  return u;
}

// `call` (FusionOfCall) completed with the block's corner and voxels.
UnitFusion UnitFusionOf(const UnitFusion& call, const TsdfBlocks& blocks, TsdfBlocks::Block& block) {
  UnitFusion u = call;
  const Eigen::Vector3d origin_m = blocks.BlockOrigin(block.index);
  for (int axis = 0; axis < 3; ++axis) u.origin_m[axis] = origin_m(axis);
  u.tsdf = block.voxels.data();
  return u;
}

// ScalableTSDFVolume::LocateVolumeUnit.
Eigen::Vector3i LocateBlock(const TsdfBlocks& blocks, const Eigen::Vector3d& point) {
  const double length_m = blocks.block_length_m();
  return Eigen::Vector3i(static_cast<int>(std::floor(point(0) / length_m)),
                         static_cast<int>(std::floor(point(1) / length_m)),
                         static_cast<int>(std::floor(point(2) / length_m)));
}

}  // namespace

void FuseDepth(const open3d::geometry::Image& depth_m, const open3d::camera::PinholeCameraIntrinsic& intrinsic,
               const Eigen::Matrix4d& extrinsic, const open3d::geometry::Image& distance_per_depth,
               FusionKernel kernel, TsdfBlocks* blocks) {
  UAVRECON_CHECK(depth_m.num_of_channels_ == 1 && depth_m.bytes_per_channel_ == 4 &&
                 depth_m.width_ == intrinsic.width_ && depth_m.height_ == intrinsic.height_);
  UAVRECON_CHECK(kernel != FusionKernel::kAvx2 || base::CpuHasAvx2());
  const auto points = open3d::geometry::PointCloud::CreateFromDepthImage(depth_m, intrinsic, extrinsic, 1000.0,
                                                                         1000.0, blocks->depth_sampling_stride());
  const Eigen::Matrix4f extrinsic_f = extrinsic.cast<float>();
  const UnitFusion call = FusionOfCall(intrinsic, extrinsic_f, depth_m, distance_per_depth, *blocks);
  const double trunc_m = blocks->sdf_trunc_m();
  const Eigen::Vector3d reach(trunc_m, trunc_m, trunc_m);
  std::unordered_set<Eigen::Vector3i, open3d::utility::hash_eigen<Eigen::Vector3i>> touched;
  for (const Eigen::Vector3d& point : points->points_) {
    const Eigen::Vector3i lo = LocateBlock(*blocks, point - reach), hi = LocateBlock(*blocks, point + reach);
    for (int x = lo(0); x <= hi(0); ++x) {
      for (int y = lo(1); y <= hi(1); ++y) {
        for (int z = lo(2); z <= hi(2); ++z) {
          if (!touched.insert(Eigen::Vector3i(x, y, z)).second) continue;
          const UnitFusion unit = UnitFusionOf(call, *blocks, blocks->Open(Eigen::Vector3i(x, y, z)));
          // The AVX2 kernel declines units whose edge is not a multiple of its eight lanes.
          if (kernel != FusionKernel::kAvx2 || !FuseUnitAvx2(unit)) FuseUnitScalar(unit);
        }
      }
    }
  }
}

}  // namespace uavrecon::dense::internal
